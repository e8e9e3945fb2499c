#include "sim/gait_evaluation.h"

#include "core/model/config_xml.h"
#include "core/util/error.h"
#include "sim/simulation.h"

#include <QElapsedTimer>
#include <cmath>

namespace roombots::sim {

GaitResult evaluateGait(const model::RobotConfig& config, double duration,
                        const StepObserver& observer) {
    GaitResult r;
    QElapsedTimer clock;
    clock.start();
    try {
        Simulation sim(config);
        const double total = duration > 0 ? duration : config.simulation.duration;
        const double settle = std::min(config.simulation.settleTime, total);
        const int steps = static_cast<int>(std::lround(total / sim.controlStep()));
        const int settleSteps = static_cast<int>(std::lround(settle / sim.controlStep()));
        Eigen::Vector3d start = sim.centerOfMass();
        double squaredError = 0;
        long long samples = 0;
        for (int i = 0; i < steps; ++i) {
            if (i == settleSteps)
                start = sim.centerOfMass();
            sim.step();
            if (sim.instability()) {
                r.error = *sim.instability();
                break;
            }
            for (size_t j = 0; j < sim.servos().size(); ++j)
                if (sim.neuronOfJoint(static_cast<int>(j)) >= 0) {
                    const double e = sim.servos()[j].target - sim.servos()[j].angle;
                    squaredError += e * e;
                    ++samples;
                }
            if (observer)
                observer(sim);
        }
        const Eigen::Vector3d end = sim.centerOfMass();
        r.duration = sim.time();
        r.timeStep = sim.timeStep();
        r.bodies = static_cast<int>(sim.physicsModel().bodies.size());
        r.joints = static_cast<int>(sim.physicsModel().joints.size());
        r.contactsMean = sim.meanContactCount();
        r.trackingErrorRms = samples ? std::sqrt(squaredError / static_cast<double>(samples)) : 0.0;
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
    return r;
}

optim::ParameterSpace parameterSpace(const model::RobotConfig& config) {
    std::vector<optim::Dimension> dims;
    for (const model::OpenParameter& p : model::openParameters(config.design))
        dims.push_back({p.name, p.min, p.max, p.targets});
    return optim::ParameterSpace(dims);
}

model::RobotConfig withParameters(const model::RobotConfig& config, const Eigen::VectorXd& x) {
    const std::vector<model::OpenParameter> open = model::openParameters(config.design);
    if (x.size() != static_cast<Eigen::Index>(open.size()))
        throw Error(
            QStringLiteral("expected %1 parameter values, got %2").arg(open.size()).arg(x.size()));
    model::RobotConfig c = config;
    cpg::NetworkSpec net = c.design.network();
    for (size_t i = 0; i < open.size(); ++i)
        for (const QString& key : open[i].targets)
            model::applyParameter(net, key, x[static_cast<Eigen::Index>(i)]);
    const model::EditResult r = c.design.setNetwork(net);
    if (!r.ok())
        throw Error(r.reason());
    return c;
}

GaitCalculator::GaitCalculator(model::RobotConfig config) : config_(std::move(config)) {}

optim::Evaluation GaitCalculator::evaluate(const Eigen::VectorXd& x) {
    const GaitResult r = evaluateGait(withParameters(config_, x));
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
