#include "sim/simulation.h"

#include "core/cpg/distributed_network.h"
#include "core/cpg/network.h"
#include "core/util/error.h"

#include <algorithm>
#include <cmath>

namespace roombots::sim {

namespace {

// instability limits
constexpr double kMaxSpeed = 50.0;   // [m/s]
constexpr double kMaxHeight = 20.0;  // [m]
constexpr double kMinHeight = -0.5;  // [m]

}  // namespace

std::vector<bool> rigidJoints(const model::RobotConfig& config) {
    const model::RobotDesign& d = config.design;
    std::vector<bool> rigid(static_cast<size_t>(d.moduleCount() * model::kJointCount), false);
    if (config.simulation.idleJoints != model::IdleJoints::Rigid)
        return rigid;
    rigid.assign(rigid.size(), true);
    for (const cpg::NeuronSpec& n : d.network().neurons) {
        const int m = d.indexOf(n.module);
        if (m >= 0 && n.joint >= 0 && n.joint < model::kJointCount)
            rigid[static_cast<size_t>(m * model::kJointCount + n.joint)] = false;
    }
    return rigid;
}

std::unique_ptr<cpg::DistributedNetwork> distributedCpg(const model::RobotConfig& config) {
    const model::RobotDesign& d = config.design;
    std::vector<int> nodes;
    for (const cpg::NeuronSpec& n : d.network().neurons)
        nodes.push_back(d.indexOf(n.module));
    std::vector<std::pair<int, int>> tree;
    for (int m = 0; m < d.moduleCount(); ++m)
        if (d.parentIndex(m) >= 0)
            tree.push_back({d.parentIndex(m), m});
    const model::SimulationSettings& s = config.simulation;
    return std::make_unique<cpg::DistributedNetwork>(
        d.network(), nodes, d.moduleCount(), tree, s.controlStep,
        cpg::BusSettings{s.busDelay, s.busLoss, static_cast<quint32>(s.busSeed)});
}

Simulation::Simulation(const model::RobotConfig& config)
    : config_(config),
      model_(PhysicsModel::build(config.design, rigidJoints(config), config.simulation.massScale)) {
    const model::SimulationSettings& s = config_.simulation;
    timeStep_ = model::engineTimeStep(s);
    physicsSteps_ = std::max(1, static_cast<int>(std::lround(s.controlStep / timeStep_)));

    // the CPG, and which neuron drives which joint
    network_ = std::make_unique<cpg::Network>(config_.design.network());
    // a neuron too stiff for the control step is refused now, naming it, not at the first step
    network_->substeps(controlStep());
    if (s.cpg == model::CpgMode::Distributed)
        bus_ = distributedCpg(config_);
    neuronOfJoint_.assign(model_.joints.size(), -1);
    for (size_t j = 0; j < model_.joints.size(); ++j) {
        const JointModel& jm = model_.joints[j];
        neuronOfJoint_[j] = network_->indexOf(
            config_.design.modules()[static_cast<size_t>(jm.module)].id, jm.joint);
    }

    world_ = createWorld(model_, config_);
    servos_.resize(model_.joints.size());
    for (size_t j = 0; j < model_.joints.size(); ++j) {
        servos_[j].angle = model_.joints[j].initialAngle;
        servos_[j].target = model_.joints[j].initialAngle;
    }
}

Simulation::~Simulation() = default;

const cpg::Network& Simulation::network() const {
    return bus_ ? bus_->view() : *network_;
}

double servoVelocity(ServoState& sv, const model::ServoSettings& s, double dt) {
    const double error = sv.target - sv.angle;
    double velocity = s.kp * error;
    if (s.controller == model::ServoController::Pid) {
        sv.integral += error * dt;
        velocity += s.ki * sv.integral + s.kd * (error - sv.lastError) / dt;
    }
    sv.lastError = error;
    return std::clamp(velocity, -s.maxSpeed, s.maxSpeed);
}

std::unique_ptr<PhysicsWorld> createWorld(const PhysicsModel& model,
                                          const model::RobotConfig& config) {
    if (config.simulation.engine == model::Engine::Mujoco)
        return createMujocoWorld(model, config);
    return createOdeWorld(model, config);
}

bool Simulation::stepCpg(double dt) {
    for (size_t j = 0; j < servos_.size(); ++j)
        if (neuronOfJoint_[j] >= 0) {
            if (bus_)
                bus_->setMeasuredServoAngle(neuronOfJoint_[j], servos_[j].angle);
            else
                network_->setMeasuredServoAngle(neuronOfJoint_[j], servos_[j].angle);
        }
    try {
        // (throws naming the neuron whose state or servo target is no longer a number)
        if (bus_)
            bus_->step();
        else
            network_->step(dt);
    } catch (const Error& e) {
        // the servos keep their last targets; the simulation ends here
        instability_ =
            QStringLiteral("the CPG failed at t = %1 s: %2").arg(time_ + dt).arg(e.message());
        unstableNeuron_ = e.subject();
        return false;
    }
    const cpg::Network& cpg = network();
    for (size_t j = 0; j < servos_.size(); ++j)
        if (neuronOfJoint_[j] >= 0)
            servos_[j].target = cpg.servoTarget(neuronOfJoint_[j]);
    return true;
}

void Simulation::step() {
    advance(true);
}

void Simulation::replaceCpg(const cpg::NetworkSpec& spec) {
    if (bus_)
        throw Error(QStringLiteral("the CPG of a distributed simulation cannot be replaced"));
    auto next = std::make_unique<cpg::Network>(spec);
    next->substeps(controlStep());
    if (next->neuronCount() != network_->neuronCount())
        throw Error(QStringLiteral("the new CPG has %1 neurons, the running one %2")
                        .arg(next->neuronCount())
                        .arg(network_->neuronCount()));
    for (int i = 0; i < next->neuronCount(); ++i)
        if (next->neuron(i).id != network_->neuron(i).id)
            throw Error(QStringLiteral("the new CPG's neuron %1 is '%2', not '%3'")
                            .arg(i)
                            .arg(next->neuron(i).id, network_->neuron(i).id));
    next->setStates(network_->states());
    network_ = std::move(next);
}

void Simulation::hold() {
    advance(false);
}

void Simulation::advance(bool cpg) {
    if (instability_)
        return;
    // the CPG, fed with the measured angles, sets the servo targets
    const double dt = controlStep();
    if (cpg) {
        if (!stepCpg(dt))
            return;
    } else {
        // held: the servos at the CPG's targets of now (the posture its gait starts from)
        const cpg::Network& net = network();
        for (size_t j = 0; j < servos_.size(); ++j)
            if (neuronOfJoint_[j] >= 0)
                servos_[j].target = net.servoTarget(neuronOfJoint_[j]);
    }
    // physics, with the servos' loop at the physics rate like Webots'
    try {
        for (int k = 0; k < physicsSteps_; ++k) {
            world_->step(servos_);
            lastContacts_ = world_->contactCount();
            contactSum_ += lastContacts_;
            ++physicsStepCount_;
        }
    } catch (const Error& e) {
        // the engine met a problem it cannot solve (ode_thread.h): this simulation is over
        instability_ = QStringLiteral("t = %1 s: %2").arg(time_).arg(e.message());
        return;
    }
    time_ += dt;
    checkStability();
}

void Simulation::checkStability() {
    for (size_t i = 0; i < model_.bodies.size(); ++i) {
        const Eigen::Vector3d p = world_->bodyPose(i).translation();
        const Eigen::Vector3d v = world_->bodyVelocity(i);
        if (!std::isfinite(p.sum() + v.sum())) {
            instability_ =
                QStringLiteral("the simulation became unstable at t = %1 s (not a number)")
                    .arg(time_);
            unstableBody_ = static_cast<int>(i);
            return;
        }
        const double speed = v.norm();
        if (speed > kMaxSpeed) {
            instability_ =
                QStringLiteral("the simulation exploded at t = %1 s (a body moved at %2 m/s)")
                    .arg(time_)
                    .arg(speed, 0, 'g', 3);
            unstableBody_ = static_cast<int>(i);
            return;
        }
        if (p.z() > kMaxHeight || p.z() < kMinHeight) {
            instability_ =
                QStringLiteral("a part flew off or fell through the ground at t = %1 s (z = %2 m)")
                    .arg(time_)
                    .arg(p.z(), 0, 'g', 3);
            unstableBody_ = static_cast<int>(i);
            return;
        }
    }
}

Eigen::Vector3d Simulation::centerOfMass() const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < model_.bodies.size(); ++i)
        sum += model_.bodies[i].mass * world_->bodyPose(i).translation();
    return sum / model_.totalMass;
}

std::vector<Eigen::Isometry3d> Simulation::bodyPoses() const {
    std::vector<Eigen::Isometry3d> poses;
    poses.reserve(model_.bodies.size());
    for (size_t i = 0; i < model_.bodies.size(); ++i)
        poses.push_back(world_->bodyPose(i));
    return poses;
}

std::vector<model::PartPoses> Simulation::partPoses() const {
    const std::vector<Eigen::Isometry3d> bodies = bodyPoses();
    std::vector<model::PartPoses> result(static_cast<size_t>(config_.design.moduleCount()));
    for (size_t b = 0; b < model_.bodies.size(); ++b)
        for (const PartRef& ref : model_.bodies[b].parts)
            result[static_cast<size_t>(ref.module)][static_cast<size_t>(ref.part)] =
                bodies[b] * ref.offset;
    return result;
}

double Simulation::meanContactCount() const {
    return physicsStepCount_
               ? static_cast<double>(contactSum_) / static_cast<double>(physicsStepCount_)
               : 0.0;
}

double Simulation::maxBodySpin() const {
    double best = 0;
    for (size_t i = 0; i < model_.bodies.size(); ++i)
        best = std::max(best, world_->bodySpin(i).norm());
    return best;
}

double Simulation::maxBodySpeed() const {
    double best = 0;
    for (size_t i = 0; i < model_.bodies.size(); ++i)
        best = std::max(best, world_->bodyVelocity(i).norm());
    return best;
}

void Simulation::push(const Eigen::Vector3d& v) {
    world_->push(v);
}

}  // namespace roombots::sim
