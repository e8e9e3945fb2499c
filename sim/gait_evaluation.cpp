#include "sim/gait_evaluation.h"

#include "core/cpg/phase_locking.h"
#include "core/model/config_xml.h"
#include "core/util/error.h"
#include "sim/simulation.h"

#include <QElapsedTimer>
#include <array>
#include <cmath>
#include <random>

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
    if (r.ok)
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

namespace {

// the draws of perturbed model k: uniform in [0, 1), from the standard's mt19937_64 (the same
// sequence on every platform), seeded by the robustness seed and k
std::array<double, 5> perturbationDraws(const model::RobotConfig& config, int k) {
    std::seed_seq seq{static_cast<quint32>(config.simulation.robustnessSeed),
                      static_cast<quint32>(k), 0x52424f42u};
    std::mt19937_64 random(seq);
    std::array<double, 5> u{};
    for (double& x : u)
        x = static_cast<double>(random() >> 11) * 0x1.0p-53;
    return u;
}

struct Perturbation {
    double friction = 1, stiffness = 1, gain = 1, mass = 1, turn = 0;
};

Perturbation perturbation(const model::RobotConfig& config, int k) {
    const std::array<double, 5> u = perturbationDraws(config, k);
    Perturbation p;
    p.friction = 0.7 + 0.6 * u[0];
    p.stiffness = std::pow(3.0, 2 * u[1] - 1);
    p.gain = 0.8 + 0.4 * u[2];
    p.mass = 0.9 + 0.2 * u[3];
    p.turn = 360 * u[4];
    return p;
}

}  // namespace

model::RobotConfig perturbedModel(const model::RobotConfig& config, int k) {
    const Perturbation p = perturbation(config, k);
    model::RobotConfig c = turnedStart(config, p.turn);
    c.simulation.robustness = 0;
    c.simulation.friction *= p.friction;
    c.simulation.contactStiffness *= p.stiffness;
    c.servo.kp *= p.gain;
    c.simulation.massScale *= p.mass;
    return c;
}

QString perturbationText(const model::RobotConfig& config, int k) {
    const Perturbation p = perturbation(config, k);
    return QStringLiteral("friction x%1, contact stiffness x%2, kp x%3, mass x%4, turned %5 deg")
        .arg(p.friction, 0, 'f', 2)
        .arg(p.stiffness, 0, 'f', 2)
        .arg(p.gain, 0, 'f', 2)
        .arg(p.mass, 0, 'f', 2)
        .arg(p.turn, 0, 'f', 0);
}

GaitResult evaluateGait(const model::RobotConfig& config, double duration,
                        const StepObserver& observer) {
    if (const int n = config.simulation.robustness; n > 0) {
        GaitResult total;
        std::vector<double> distances;
        double wallTime = 0, distance = 0, speed = 0;
        for (int k = 0; k < n; ++k) {
            GaitResult r = evaluateGait(perturbedModel(config, k), duration,
                                        k == 0 ? observer : StepObserver());
            wallTime += r.wallTime;
            if (!r.ok) {
                r.error = QStringLiteral("perturbed model %1 of %2 (%3): %4")
                              .arg(k + 1)
                              .arg(n)
                              .arg(perturbationText(config, k), r.error);
                r.wallTime = wallTime;
                return r;
            }
            if (k == 0)
                total = r;
            distances.insert(distances.end(), r.trialDistances.begin(), r.trialDistances.end());
            distance += r.distance;
            speed += r.speed;
        }
        total.trialDistances = distances;
        total.wallTime = wallTime;
        total.distance = distance / n;
        total.speed = speed / n;
        total.objective = 1.0 / (1.0 + total.distance);
        total.realTimeFactor =
            wallTime > 0 ? n * std::max(1, config.simulation.trials) * total.duration / wallTime
                         : 0.0;
        return total;
    }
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
            PreflightProblem p{*sim.instability(), sim.unstableNeuron(), true};
            if (!p.subject.isEmpty()) {
                p.physical = false;  // the CPG failed, at its neuron
                return p;
            }
            const int body = sim.unstableBody();
            const auto& bodies = sim.physicsModel().bodies;
            if (body >= 0 && body < static_cast<int>(bodies.size()) &&
                !bodies[static_cast<size_t>(body)].parts.empty()) {
                const int module = bodies[static_cast<size_t>(body)].parts.front().module;
                p.subject = config.design.modules()[static_cast<size_t>(module)].id;
            }
            return p;
        }
    } catch (const Error& e) {
        return PreflightProblem{e.message(), e.subject(), false};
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
