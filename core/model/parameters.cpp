#include "core/model/parameters.h"

#include "core/model/config_xml.h"
#include "core/util/error.h"

#include <QCryptographicHash>

namespace roombots::model {

QString ParamRef::key() const {
    switch (kind) {
        case Kind::Global:
            return QStringLiteral("global:%1").arg(param);
        case Kind::Neuron:
            return QStringLiteral("neuron:%1:%2").arg(neuron, param);
        case Kind::Link:
            return QStringLiteral("link:%1:%2:%3").arg(neuron, from, param);
    }
    return QString();
}

std::optional<ParamRef> ParamRef::fromKey(const QString& key) {
    const QStringList parts = key.split(QLatin1Char(':'));
    ParamRef r;
    if (parts.size() == 2 && parts[0] == QLatin1String("global")) {
        r.kind = Kind::Global;
        r.param = parts[1];
    } else if (parts.size() == 3 && parts[0] == QLatin1String("neuron")) {
        r.kind = Kind::Neuron;
        r.neuron = parts[1];
        r.param = parts[2];
    } else if (parts.size() == 4 && parts[0] == QLatin1String("link")) {
        r.kind = Kind::Link;
        r.neuron = parts[1];
        r.from = parts[2];
        r.param = parts[3];
    } else {
        return std::nullopt;
    }
    return r;
}

namespace {

// one open parameter found in the network, with where it goes
void collect(std::vector<OpenParameter>& out, const cpg::ParamSpec& p, const QString& ownName,
             const ParamRef& ref) {
    if (!p.open)
        return;
    if (!p.share.isEmpty())
        for (OpenParameter& o : out)
            if (o.share == p.share) {
                o.targets.push_back(ref);
                return;
            }
    OpenParameter o;
    o.name = p.share.isEmpty() ? ownName : p.share;
    o.min = p.min;
    o.max = p.max;
    o.share = p.share;
    o.targets.push_back(ref);
    out.push_back(o);
}

}  // namespace

std::vector<OpenParameter> openParameters(const RobotDesign& design) {
    std::vector<OpenParameter> out;
    const cpg::NetworkSpec& net = design.network();
    for (const auto& [name, p] : net.globals)
        collect(out, p, name, {ParamRef::Kind::Global, QString(), QString(), name});
    for (const cpg::NeuronSpec& n : net.neurons) {
        for (const auto& [name, p] : n.params)
            collect(out, p, n.id + QLatin1Char('.') + name,
                    {ParamRef::Kind::Neuron, n.id, QString(), name});
        for (const cpg::LinkSpec& l : n.links)
            for (const auto& [name, p] : l.params)
                collect(out, p, QStringLiteral("%1.%2.%3").arg(n.id, l.from, name),
                        {ParamRef::Kind::Link, n.id, l.from, name});
    }
    return out;
}

void applyParameter(cpg::NetworkSpec& network, const ParamRef& ref, double value) {
    auto set = [&](cpg::ParamMap& params) {
        const auto it = params.find(ref.param);
        if (it == params.end())
            throw Error(QStringLiteral("parameter '%1' does not exist").arg(ref.key()));
        it->second.value = value;
    };
    if (ref.kind == ParamRef::Kind::Global)
        return set(network.globals);
    for (cpg::NeuronSpec& n : network.neurons) {
        if (n.id != ref.neuron)
            continue;
        if (ref.kind == ParamRef::Kind::Neuron)
            return set(n.params);
        for (cpg::LinkSpec& l : n.links)
            if (l.from == ref.from)
                return set(l.params);
    }
    throw Error(QStringLiteral("parameter '%1' does not exist").arg(ref.key()));
}

optim::ParameterSpace parameterSpace(const RobotConfig& config) {
    std::vector<optim::Dimension> dims;
    for (const OpenParameter& p : openParameters(config.design)) {
        QStringList keys;
        for (const ParamRef& r : p.targets)
            keys << r.key();
        dims.push_back({p.name, p.min, p.max, keys});
    }
    return optim::ParameterSpace(dims);
}

RobotConfig withParameters(const RobotConfig& config, const Eigen::VectorXd& x) {
    const std::vector<OpenParameter> open = openParameters(config.design);
    if (x.size() != static_cast<Eigen::Index>(open.size()))
        throw Error(
            QStringLiteral("expected %1 parameter values, got %2").arg(open.size()).arg(x.size()));
    RobotConfig c = config;
    cpg::NetworkSpec net = c.design.network();
    for (size_t i = 0; i < open.size(); ++i)
        for (const ParamRef& ref : open[i].targets)
            applyParameter(net, ref, x[static_cast<Eigen::Index>(i)]);
    const EditResult r = c.design.setNetwork(net);
    if (!r.ok())
        throw Error(r.reason());
    return c;
}

optim::SettingsMap objectiveBinding(const RobotConfig& config) {
    using optim::formatSetting;
    // the file as the objective sees it: open parameters at their lower bounds, no name, no
    // optimizer
    RobotConfig canonical = config;
    canonical.name.clear();
    canonical.description.clear();
    canonical.optimizer = OptimizerSpec();
    const optim::ParameterSpace space = parameterSpace(config);
    canonical = withParameters(canonical, space.lower());
    const QByteArray hash =
        QCryptographicHash::hash(writeConfig(canonical), QCryptographicHash::Sha256).toHex();

    const SimulationSettings& sim = config.simulation;
    const ServoSettings& servo = config.servo;
    optim::SettingsMap b;
    b[QStringLiteral("objective")] = QString::fromLatin1(hash.left(32));
    b[QStringLiteral("duration")] = formatSetting(sim.duration);
    b[QStringLiteral("engine")] = choiceName(sim.engine);
    b[QStringLiteral("time_step")] = formatSetting(engineTimeStep(sim));
    b[QStringLiteral("control_step")] = formatSetting(sim.controlStep);
    b[QStringLiteral("settle_time")] =
        sim.settleAuto ? QStringLiteral("auto") : formatSetting(sim.settleTime);
    b[QStringLiteral("gravity")] = formatSetting(sim.gravity);
    b[QStringLiteral("friction")] = formatSetting(sim.friction);
    b[QStringLiteral("solver")] = choiceName(sim.solver);
    b[QStringLiteral("solver_iterations")] = QString::number(sim.solverIterations);
    b[QStringLiteral("idle_joints")] = choiceName(sim.idleJoints);
    b[QStringLiteral("contact_stiffness")] = formatSetting(sim.contactStiffness);
    b[QStringLiteral("contact_damping")] = formatSetting(sim.contactDamping);
    b[QStringLiteral("trials")] = QString::number(sim.trials);
    // (named where they are not the defaults: checkpoints of files without them still resume)
    if (sim.frictionCreep != kFrictionCreep)
        b[QStringLiteral("friction_creep")] = formatSetting(sim.frictionCreep);
    if (sim.massScale != 1.0)
        b[QStringLiteral("mass_scale")] = formatSetting(sim.massScale);
    if (sim.robustness != 0) {
        b[QStringLiteral("robustness")] = QString::number(sim.robustness);
        b[QStringLiteral("robustness_seed")] = QString::number(sim.robustnessSeed);
    }
    if (servo.brakeTorque != kServoBrakeTorque)
        b[QStringLiteral("servo_brake_torque")] = formatSetting(servo.brakeTorque);
    if (sim.cpg != CpgMode::Central) {
        b[QStringLiteral("cpg")] = choiceName(sim.cpg);
        b[QStringLiteral("bus_delay")] = formatSetting(sim.busDelay);
        b[QStringLiteral("bus_loss")] = formatSetting(sim.busLoss);
        b[QStringLiteral("bus_seed")] = QString::number(sim.busSeed);
    }
    b[QStringLiteral("servo_controller")] = choiceName(servo.controller);
    b[QStringLiteral("servo_kp")] = formatSetting(servo.kp);
    b[QStringLiteral("servo_ki")] = formatSetting(servo.ki);
    b[QStringLiteral("servo_kd")] = formatSetting(servo.kd);
    b[QStringLiteral("servo_max_speed")] = formatSetting(servo.maxSpeed);
    b[QStringLiteral("servo_max_torque")] = formatSetting(servo.maxTorque);
    return b;
}

}  // namespace roombots::model
