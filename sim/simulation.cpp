#include "sim/simulation.h"

#include "core/cpg/distributed_network.h"
#include "core/cpg/network.h"
#include "core/util/error.h"
#include "sim/ode_thread.h"
#include "sim/ode_world.h"
#include "sim/part_geometry.h"
#include "sim/roombot_geom.h"
#include "sim/warm_start.h"

#include <ode/ode.h>

#include <cmath>
#include <optional>

namespace roombots::sim {

namespace {

// part-part collisions use an approximation: a sphere at the centre of each cube (Proxy,
// sim/ode_world.h). Cubes of one module never collide (its mechanics keep them apart), nor
// cubes held rigidly apart, as the two cubes joined at a connection are (proxyPairs()).
constexpr int kMaxContacts = 8;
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

namespace {

double wrapAngle(double a) {
    return std::remainder(a, 2 * M_PI);
}

// The direction in which the contact g slides (body a relative to body b, b null: the
// ground), in the contact's tangent plane; none when it barely slides (below 1 mm/s), where
// any direction does.
std::optional<Eigen::Vector3d> slipDirection(const dContactGeom& g, dBodyID a, dBodyID b) {
    constexpr double kMinSlip = 1e-3;  // [m/s]
    dVector3 va{0, 0, 0}, vb{0, 0, 0};
    if (a)
        dBodyGetPointVel(a, g.pos[0], g.pos[1], g.pos[2], va);
    if (b)
        dBodyGetPointVel(b, g.pos[0], g.pos[1], g.pos[2], vb);
    const Eigen::Vector3d n(g.normal[0], g.normal[1], g.normal[2]);
    Eigen::Vector3d v(va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]);
    v -= v.dot(n) * n;
    const double speed = v.norm();
    if (!(speed > kMinSlip))
        return std::nullopt;
    return v / speed;
}

// ODE's QuickStep shuffles its constraints with dRandInt(), which steps one process-wide
// seed: evaluations in parallel threads would disturb each other and results would depend on
// the thread count. This definition replaces ODE's (the executable's symbol wins the dynamic
// link) with the same generator on a per-thread seed that every Simulation resets, so each
// evaluation sees the same sequence whatever else runs.
thread_local quint32 odeRandomSeed = 0;

}  // namespace

}  // namespace roombots::sim

extern "C" int dRandInt(int n) {
    using roombots::sim::odeRandomSeed;
    odeRandomSeed = 1664525u * odeRandomSeed + 1013904223u;
    return static_cast<int>((static_cast<quint64>(odeRandomSeed) * static_cast<quint64>(n)) >> 32);
}

namespace roombots::sim {

// the ODE objects of one simulation
struct Simulation::Ode {
    dThreadingImplementationID threading = nullptr;
    dWorldID world = nullptr;
    dJointGroupID contacts = nullptr;
    dGeomID ground = nullptr;
    std::vector<dBodyID> bodies;
    std::vector<dJointID> hinges;
    std::unique_ptr<HingeWarmStart> warmStart;  // QuickStep only: the exact solver needs none
    std::vector<dGeomID> parts;                 // part geometries (collide with the ground)
    std::vector<Proxy> proxies;                 // cube spheres (collide with each other)
    std::vector<std::pair<size_t, size_t>> proxyPairs;  // the pairs that may collide
    double friction = 1.0;
    double softErp = 0, softCfm = 0;
    double timeStep = 0.001;  // [s]
    double gravity = 9.81;    // [m/s^2]
    bool broken = false;      // an ODE error interrupted a step

    ~Ode() {
        for (dGeomID g : parts)
            dGeomDestroy(g);
        for (const Proxy& p : proxies)
            dGeomDestroy(p.geom);
        if (ground)
            dGeomDestroy(ground);
        if (contacts)
            dJointGroupDestroy(contacts);
        if (world)
            dWorldDestroy(world);
        // after an ODE error (ode_thread.h) the threading implementation may still hold the
        // interrupted step's jobs, and freeing it would fail an assertion: it is left (a few
        // hundred bytes)
        if (threading && !broken)
            dThreadingFreeImplementation(threading);
    }

    // twice the distance a point of part geometry g can move in one step [m]: the speed of its
    // ball's centre, plus the spin times the ball's radius, plus what gravity adds in a step
    double reach(dGeomID g) const {
        const Eigen::Vector3d c = roombotGeomBallCentre(g);
        const dBodyID b = dGeomGetBody(g);
        dVector3 v;
        dBodyGetPointVel(b, c.x(), c.y(), c.z(), v);
        const dReal* w = dBodyGetAngularVel(b);
        const double speed =
            std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
            std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * model::kSphereRadius +
            gravity * timeStep;
        return 2 * speed * timeStep;
    }

    // a contact whose spring and damper are weight (0, 1] times the settings'. A gap (its depth
    // below the surface layer, or negative: found ahead of impact) may close freely within the
    // step, and only what the step would go beyond it meets the spring and damper: ODE clips a
    // contact's depth at zero, so the gap enters as the normal motion -gap / h.
    void addContact(const dContactGeom& g, dBodyID a, dBodyID b, double weight = 1.0) {
        dContact c{};
        c.surface.mode = dContactApprox1;
        c.surface.mu = friction;
        c.surface.mode |= dContactSoftERP | dContactSoftCFM;
        c.surface.soft_erp = softErp;  // k h / (k h + c): the same for k and c scaled alike
        c.surface.soft_cfm = softCfm / weight;
        // friction's compliance (kFrictionSlip), scaled like the spring
        c.surface.mode |= dContactSlip1 | dContactSlip2;
        c.surface.slip1 = c.surface.slip2 = kFrictionSlip / weight;
        c.geom = g;
        const double depth = g.depth - kContactSurfaceLayer;
        if (depth < 0) {
            c.surface.mode |= dContactMotionN;
            c.surface.motionN = depth / timeStep;
            c.geom.depth = 0;
        }
        // ODE's friction is a pyramid with edges along the first friction direction, which by
        // default is fixed in the world: a contact sliding diagonally to it gets up to sqrt(2)
        // more friction, and a gait's distance depends on its heading. Aligning the first
        // direction with the sliding velocity makes the friction of a sliding contact the
        // Coulomb cone's, whatever the heading.
        if (const std::optional<Eigen::Vector3d> slip = slipDirection(g, a, b)) {
            c.surface.mode |= dContactFDir1;
            c.fdir1[0] = (*slip)[0];
            c.fdir1[1] = (*slip)[1];
            c.fdir1[2] = (*slip)[2];
        }
        dJointID j = dJointCreateContact(world, contacts, &c);
        dJointAttach(j, a, b);
    }
};

Simulation::Simulation(const model::RobotConfig& config)
    : config_(config), model_(PhysicsModel::build(config.design, rigidJoints(config))) {
    ensureOdeThread();
    odeRandomSeed = 0;
    const model::SimulationSettings& s = config_.simulation;
    timeStep_ = s.timeStep;
    exactSolver_ = s.solver == model::Solver::Exact;
    physicsSteps_ = std::max(1, static_cast<int>(std::lround(s.controlStep / s.timeStep)));

    // the CPG, and which neuron drives which joint
    network_ = std::make_unique<cpg::Network>(config_.design.network());
    if (s.cpg == model::CpgMode::Distributed)
        bus_ = distributedCpg(config_);
    neuronOfJoint_.assign(model_.joints.size(), -1);
    for (size_t j = 0; j < model_.joints.size(); ++j) {
        const JointModel& jm = model_.joints[j];
        neuronOfJoint_[j] = network_->indexOf(
            config_.design.modules()[static_cast<size_t>(jm.module)].id, jm.joint);
    }

    ode_ = std::make_unique<Ode>();
    Ode& o = *ode_;
    o.friction = s.friction;
    o.timeStep = s.timeStep;
    o.gravity = s.gravity;
    o.world = dWorldCreate();
    // a stepping "threading implementation" of its own: ODE's default one is shared by all
    // worlds and breaks when worlds step in parallel threads
    o.threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(o.world, dThreadingImplementationGetFunctions(o.threading),
                                         o.threading);
    configureWorld(o.world, s);
    // contacts as a spring-damper (soft ERP/CFM): absorbs the solver's residual at rest
    const ContactSoftness soft = contactSoftness(s);
    o.softErp = soft.erp;
    o.softCfm = soft.cfm;
    o.contacts = dJointGroupCreate(0);
    o.ground = dCreatePlane(nullptr, 0, 0, 1, 0);

    // bodies with their part geometries and cube proxies
    for (const BodyModel& bm : model_.bodies)
        o.bodies.push_back(createBody(o.world, bm, &o.parts, &o.proxies));
    o.proxyPairs = proxyPairs(o.proxies, model_);

    // a hinge with a motor per joint that turns; a rigid joint has none (null) and stays at its
    // design angle
    const model::ServoSettings& servo = config_.servo;
    servos_.resize(model_.joints.size());
    rawAngles_.assign(model_.joints.size(), 0.0);
    std::vector<dJointID> hinges;
    for (size_t j = 0; j < model_.joints.size(); ++j) {
        const JointModel& jm = model_.joints[j];
        dJointID h =
            model_.isHinge(j) ? createHinge(o.world, o.bodies, jm, servo.maxTorque) : nullptr;
        o.hinges.push_back(h);
        if (h)
            hinges.push_back(h);
        servos_[j].angle = jm.initialAngle;
        servos_[j].target = jm.initialAngle;
    }
    if (!exactSolver_)
        o.warmStart = std::make_unique<HingeWarmStart>(hinges);
}

Simulation::~Simulation() = default;

const cpg::Network& Simulation::network() const {
    return bus_ ? bus_->view() : *network_;
}

void Simulation::readJointAngles() {
    for (size_t j = 0; j < servos_.size(); ++j) {
        if (!ode_->hinges[j])
            continue;
        const double raw = dJointGetHingeAngle(ode_->hinges[j]);
        servos_[j].angle += wrapAngle(raw - rawAngles_[j]);
        rawAngles_[j] = raw;
    }
}

void Simulation::updateServos(double dt) {
    const model::ServoSettings& s = config_.servo;
    const bool pid = s.controller == model::ServoController::Pid;
    for (size_t j = 0; j < servos_.size(); ++j) {
        if (!ode_->hinges[j])
            continue;
        ServoState& sv = servos_[j];
        const double error = sv.target - sv.angle;
        double velocity = s.kp * error;
        if (pid) {
            sv.integral += error * dt;
            velocity += s.ki * sv.integral + s.kd * (error - sv.lastError) / dt;
        }
        sv.lastError = error;
        velocity = std::clamp(velocity, -s.maxSpeed, s.maxSpeed);
        dJointSetHingeParam(ode_->hinges[j], dParamVel, velocity);
    }
}

void Simulation::physicsStep() {
    Ode& o = *ode_;
    int contacts = 0;
    dContactGeom found[kMaxContacts];
    // parts against the ground: the exact part geometry, with the points that may reach the
    // ground within this step. Found only once they touched, parts sank up to v h before their
    // contacts existed (a fall from 30 cm: 4.1 mm at 2 ms, 0.8 mm at 0.25 ms), and the
    // hexapod's distance at 1 ms was 8.6% from 0.25 ms (now 1.9%).
    for (dGeomID g : o.parts) {
        setRoombotGeomMargin(g, o.reach(g));
        const int n = dCollide(g, o.ground, kMaxContacts, found, sizeof(dContactGeom));
        // the share of the contact spring each carries: the force is continuous in the pose
        double depths[kMaxContacts], weights[kMaxContacts];
        for (int i = 0; i < n; ++i)
            depths[i] = found[i].depth;
        contactWeights(depths, n, weights);
        for (int i = 0; i < n; ++i)
            if (weights[i] > 0) {
                o.addContact(found[i], dGeomGetBody(g), nullptr, weights[i]);
                // counted once it touches, not while it is only near (a gap: depth < 0)
                if (found[i].depth >= 0)
                    ++contacts;
            }
    }
    // cubes of different bodies against each other: proxy spheres
    for (const auto& [a, b] : o.proxyPairs) {
        const dGeomID ga = o.proxies[a].geom, gb = o.proxies[b].geom;
        if (dCollide(ga, gb, 1, found, sizeof(dContactGeom))) {
            o.addContact(found[0], dGeomGetBody(ga), dGeomGetBody(gb));
            ++contacts;
        }
    }
    if (exactSolver_) {
        dWorldStep(o.world, timeStep_);
    } else {
        o.warmStart->apply();
        dWorldQuickStep(o.world, timeStep_);
        o.warmStart->update();
    }
    dJointGroupEmpty(o.contacts);
    lastContacts_ = contacts;
    contactSum_ += contacts;
    ++physicsStepCount_;
}

void Simulation::stepCpg(double dt) {
    for (size_t j = 0; j < servos_.size(); ++j)
        if (neuronOfJoint_[j] >= 0) {
            if (bus_)
                bus_->setMeasuredServoAngle(neuronOfJoint_[j], servos_[j].angle);
            else
                network_->setMeasuredServoAngle(neuronOfJoint_[j], servos_[j].angle);
        }
    if (bus_)
        bus_->step();
    else
        network_->step(dt);
    const cpg::Network& cpg = network();
    for (size_t j = 0; j < servos_.size(); ++j)
        if (neuronOfJoint_[j] >= 0)
            servos_[j].target = cpg.servoTarget(neuronOfJoint_[j]);
}

void Simulation::step() {
    advance(true);
}

void Simulation::replaceCpg(const cpg::NetworkSpec& spec) {
    if (bus_)
        throw Error(QStringLiteral("the CPG of a distributed simulation cannot be replaced"));
    auto next = std::make_unique<cpg::Network>(spec);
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
        stepCpg(dt);
    } else {
        // held: the servos at the CPG's targets of now (the posture its gait starts from)
        const cpg::Network& net = network();
        for (size_t j = 0; j < servos_.size(); ++j)
            if (neuronOfJoint_[j] >= 0)
                servos_[j].target = net.servoTarget(neuronOfJoint_[j]);
    }
    // physics, with the servos' P (or PID) loop at the physics rate like Webots'
    try {
        for (int k = 0; k < physicsSteps_; ++k) {
            updateServos(timeStep_);
            physicsStep();
            readJointAngles();
        }
    } catch (const Error& e) {
        // ODE met a problem it cannot solve (ode_thread.h): this simulation is over
        ode_->broken = true;
        instability_ = QStringLiteral("t = %1 s: %2").arg(time_).arg(e.message());
        return;
    }
    time_ += dt;
    checkStability();
}

void Simulation::checkStability() {
    for (size_t i = 0; i < ode_->bodies.size(); ++i) {
        const dReal* p = dBodyGetPosition(ode_->bodies[i]);
        const dReal* v = dBodyGetLinearVel(ode_->bodies[i]);
        if (!std::isfinite(p[0] + p[1] + p[2] + v[0] + v[1] + v[2])) {
            instability_ =
                QStringLiteral("the simulation became unstable at t = %1 s (not a number)")
                    .arg(time_);
            unstableBody_ = static_cast<int>(i);
            return;
        }
        const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (speed > kMaxSpeed) {
            instability_ =
                QStringLiteral("the simulation exploded at t = %1 s (a body moved at %2 m/s)")
                    .arg(time_)
                    .arg(speed, 0, 'g', 3);
            unstableBody_ = static_cast<int>(i);
            return;
        }
        if (p[2] > kMaxHeight || p[2] < kMinHeight) {
            instability_ =
                QStringLiteral("a part flew off or fell through the ground at t = %1 s (z = %2 m)")
                    .arg(time_)
                    .arg(p[2], 0, 'g', 3);
            unstableBody_ = static_cast<int>(i);
            return;
        }
    }
}

Eigen::Vector3d Simulation::centerOfMass() const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < ode_->bodies.size(); ++i) {
        sum += model_.bodies[i].mass * vectorFromOde(dBodyGetPosition(ode_->bodies[i]));
    }
    return sum / model_.totalMass;
}

std::vector<Eigen::Isometry3d> Simulation::bodyPoses() const {
    std::vector<Eigen::Isometry3d> poses;
    poses.reserve(ode_->bodies.size());
    for (dBodyID b : ode_->bodies) {
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.linear() = rotationFromOde(dBodyGetRotation(b));
        t.translation() = vectorFromOde(dBodyGetPosition(b));
        poses.push_back(t);
    }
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
    for (dBodyID b : ode_->bodies) {
        const dReal* w = dBodyGetAngularVel(b);
        best = std::max(best, std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
    }
    return best;
}

double Simulation::maxBodySpeed() const {
    double best = 0;
    for (dBodyID b : ode_->bodies) {
        const dReal* v = dBodyGetLinearVel(b);
        best = std::max(best, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
    return best;
}

void Simulation::push(const Eigen::Vector3d& v) {
    for (dBodyID b : ode_->bodies) {
        const dReal* now = dBodyGetLinearVel(b);
        dBodySetLinearVel(b, now[0] + v.x(), now[1] + v.y(), now[2] + v.z());
    }
}

}  // namespace roombots::sim
