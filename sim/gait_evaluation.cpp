#include "sim/gait_evaluation.h"

#include "core/cpg/phase_locking.h"
#include "core/model/config_xml.h"
#include "core/util/error.h"
#include "sim/simulation.h"

#include <QElapsedTimer>
#include <cmath>

namespace roombots::sim {

namespace {

// one run of config from its own start (from rest with settle_time="auto")
GaitResult runOnce(const model::RobotConfig& config, double duration,
                   const StepObserver& observer) {
    GaitResult r;
    QElapsedTimer clock;
    clock.start();
    try {
        Simulation sim(config);
        if (config.simulation.settleAuto) {
            r.restTime = comeToRest(sim, observer);
            if (sim.instability())
                throw Error(*sim.instability());
        }
        const double rest = sim.time();
        const double total = duration > 0 ? duration : config.simulation.duration;
        const double settle = std::min(config.simulation.settleTime, total);
        const int steps = static_cast<int>(std::lround(total / sim.controlStep()));
        const int settleSteps = static_cast<int>(std::lround(settle / sim.controlStep()));
        Eigen::Vector3d start = sim.centerOfMass();
        double squaredError = 0, squaredPhaseError = 0;
        long long samples = 0, phaseSamples = 0;
        for (int i = 0; i < steps; ++i) {
            if (i == settleSteps)
                start = sim.centerOfMass();
            sim.step();
            if (sim.instability()) {
                r.error = *sim.instability();
                break;
            }
            const PhysicsModel& pm = sim.physicsModel();
            for (size_t j = 0; j < sim.servos().size(); ++j) {
                const ServoState& servo = sim.servos()[j];
                if (sim.neuronOfJoint(static_cast<int>(j)) >= 0) {
                    const double e = servo.target - servo.angle;
                    squaredError += e * e;
                    ++samples;
                } else if (pm.isHinge(j)) {
                    r.idleDeflectionMax = std::max(
                        r.idleDeflectionMax, std::abs(servo.angle - pm.joints[j].initialAngle));
                }
            }
            if (2 * i >= steps)
                for (const cpg::LinkPhaseError& e : cpg::linkPhaseErrors(sim.network())) {
                    squaredPhaseError += e.radians * e.radians;
                    ++phaseSamples;
                }
            if (observer)
                observer(sim);
        }
        const Eigen::Vector3d end = sim.centerOfMass();
        r.duration = sim.time() - rest;
        r.timeStep = sim.timeStep();
        r.bodies = static_cast<int>(sim.physicsModel().bodies.size());
        r.joints = sim.physicsModel().hingeCount();
        r.contactsMean = sim.meanContactCount();
        r.trackingErrorRms = samples ? std::sqrt(squaredError / static_cast<double>(samples)) : 0.0;
        if (phaseSamples > 0)
            r.phaseErrorRms =
                std::sqrt(squaredPhaseError / static_cast<double>(phaseSamples)) * 180.0 / M_PI;
        if (r.error.isEmpty()) {
            r.distance = (end - start).head<2>().norm();
            const double measured = r.duration - settle;
            r.speed = measured > 0 ? r.distance / measured : 0.0;
            r.objective = 1.0 / (1.0 + r.distance);
            r.ok = true;
        }
    } catch (const Error& e) {
        r.error = e.message();
    }
    r.wallTime = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
    r.realTimeFactor = r.wallTime > 0 ? r.duration / r.wallTime : 0.0;
    r.trialDistances = {r.distance};
    return r;
}

}  // namespace

bool RestDetector::update(const Simulation& sim) {
    constexpr double kQuietSpeed = 0.005;  // [m/s]
    constexpr double kQuietSpin = 0.05;    // [rad/s]
    constexpr double kQuietTime = 0.1;     // [s]
    if (atRest_)
        return true;
    const bool quiet = sim.maxBodySpeed() < kQuietSpeed && sim.maxBodySpin() < kQuietSpin;
    quietSteps_ = quiet ? quietSteps_ + 1 : 0;
    atRest_ = quietSteps_ * sim.controlStep() >= kQuietTime - 1e-9 ||
              sim.time() >= model::kMaxRestTime - 1e-9;
    return atRest_;
}

double comeToRest(Simulation& sim, const StepObserver& observer) {
    RestDetector rest;
    const double start = sim.time();
    while (!rest.atRest() && !sim.instability()) {
        sim.hold();
        if (observer)
            observer(sim);
        rest.update(sim);
    }
    return sim.time() - start;
}

model::RobotConfig turnedStart(const model::RobotConfig& config, double degrees) {
    model::RobotConfig turned = config;
    model::RootPose pose = turned.design.rootPose();
    pose.yaw += degrees;
    turned.design.setRootPose(pose);
    return turned;
}

GaitResult evaluateGait(const model::RobotConfig& config, double duration,
                        const StepObserver& observer) {
    const int trials = std::max(1, config.simulation.trials);
    if (trials == 1)
        return runOnce(config, duration, observer);
    GaitResult total;  // the first trial's counts, the means of the measures
    std::vector<double> distances;
    double wallTime = 0, distance = 0, speed = 0, contacts = 0, squaredError = 0,
           idleDeflection = 0, squaredPhaseError = 0;
    for (int k = 0; k < trials; ++k) {
        // the same experiment turned about the vertical: the ground is isotropic
        const double turn = 360.0 * k / trials;  // [deg]
        GaitResult r =
            runOnce(turnedStart(config, turn), duration, k == 0 ? observer : StepObserver());
        wallTime += r.wallTime;
        if (!r.ok) {
            r.error = QStringLiteral("trial %1 of %2 (turned %3 deg): %4")
                          .arg(k + 1)
                          .arg(trials)
                          .arg(turn)
                          .arg(r.error);
            r.wallTime = wallTime;
            r.trialDistances = distances;
            return r;
        }
        if (k == 0)
            total = r;
        distances.push_back(r.distance);
        distance += r.distance;
        speed += r.speed;
        contacts += r.contactsMean;
        squaredError += r.trackingErrorRms * r.trackingErrorRms;
        idleDeflection = std::max(idleDeflection, r.idleDeflectionMax);
        squaredPhaseError += r.phaseErrorRms * r.phaseErrorRms;
    }
    total.trialDistances = distances;
    total.wallTime = wallTime;
    total.distance = distance / trials;
    total.speed = speed / trials;
    total.objective = 1.0 / (1.0 + total.distance);
    total.contactsMean = contacts / trials;
    total.trackingErrorRms = std::sqrt(squaredError / trials);
    total.idleDeflectionMax = idleDeflection;
    if (total.phaseErrorRms >= 0)  // (measured in one trial, measured in all)
        total.phaseErrorRms = std::sqrt(squaredPhaseError / trials);
    total.realTimeFactor = total.wallTime > 0 ? trials * total.duration / total.wallTime : 0.0;
    return total;
}

std::optional<PreflightProblem> preflight(const model::RobotConfig& config, double seconds) {
    try {
        Simulation sim(config);
        const int steps = std::max(1, static_cast<int>(std::lround(seconds / sim.controlStep())));
        for (int i = 0; i < steps; ++i) {
            sim.step();
            if (!sim.instability())
                continue;
            PreflightProblem p{*sim.instability(), QString()};
            const int body = sim.unstableBody();
            const auto& bodies = sim.physicsModel().bodies;
            if (body >= 0 && body < static_cast<int>(bodies.size()) &&
                !bodies[static_cast<size_t>(body)].parts.empty()) {
                const int module = bodies[static_cast<size_t>(body)].parts.front().module;
                p.module = config.design.modules()[static_cast<size_t>(module)].id;
            }
            return p;
        }
    } catch (const Error& e) {
        return PreflightProblem{e.message(), e.subject()};
    }
    return std::nullopt;
}

GaitCalculator::GaitCalculator(model::RobotConfig config) : config_(std::move(config)) {}

optim::Evaluation GaitCalculator::evaluate(const Eigen::VectorXd& x) {
    const GaitResult r = evaluateGait(model::withParameters(config_, x));
    if (!r.ok)
        return optim::Evaluation::failure(r.error);
    return optim::Evaluation::success(r.objective);
}

std::unique_ptr<optim::OFCalculator> GaitCalculator::clone() const {
    return std::make_unique<GaitCalculator>(config_);
}

std::unique_ptr<optim::OFCalculator> makeCalculatorFromConfigBytes(const QByteArray& config,
                                                                   const QString& origin) {
    const model::ConfigReadResult r = model::parseConfig(config, origin);
    if (!r.config)
        throw Error(r.errorText());
    return std::make_unique<GaitCalculator>(*r.config);
}

}  // namespace roombots::sim
