// The ODE engine: the report's. Bodies with their exact part geometries against the ground,
// cube proxies against each other, hinges whose motors are the Roombots servos (a velocity
// command with a torque limit, as Webots' motors), QuickStep with its hinges warm-started.
#include "core/util/error.h"
#include "sim/ode_thread.h"
#include "sim/ode_world.h"
#include "sim/part_geometry.h"
#include "sim/physics_world.h"
#include "sim/roombot_geom.h"
#include "sim/warm_start.h"

#include <ode/ode.h>

#include <QtGlobal>
#include <array>
#include <cmath>
#include <optional>

namespace roombots::sim {

namespace {

// part-part collisions use an approximation: a sphere at the centre of each cube (Proxy,
// sim/ode_world.h). Cubes of one module never collide (its mechanics keep them apart), nor
// cubes held rigidly apart, as the two cubes joined at a connection are (proxyPairs()).
constexpr int kMaxContacts = 8;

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
// link) with the same generator on a per-thread seed that every world resets, so each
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

namespace {

class OdeWorld final : public PhysicsWorld {
public:
    OdeWorld(const PhysicsModel& model, const model::RobotConfig& config);
    ~OdeWorld() override;

    void step(std::vector<ServoState>& servos) override;
    int contactCount() const override { return lastContacts_; }
    Eigen::Isometry3d bodyPose(size_t b) const override;
    Eigen::Vector3d bodyVelocity(size_t b) const override {
        return vectorFromOde(dBodyGetLinearVel(bodies_[b]));
    }
    Eigen::Vector3d bodySpin(size_t b) const override {
        return vectorFromOde(dBodyGetAngularVel(bodies_[b]));
    }
    void push(const Eigen::Vector3d& v) override;
    void setForce(size_t b, const Eigen::Vector3d& f) override {
        forces_.resize(bodies_.size(), Eigen::Vector3d::Zero());
        forces_[b] = f;
    }

private:
    // the state a step starts from, to take it again
    struct Snapshot {
        std::vector<std::array<double, 13>> bodies;  // position, quaternion, velocities
        HingeWarmStart::Held warmStart;
        quint32 seed = 0;
    };
    void snapshot(Snapshot& into) const;  // (into's buffers reused step after step)
    void restore(const Snapshot& s);
    // forces, contacts and one physics step with the hinges' motors as set
    void advance();
    double reach(dGeomID g) const;
    void addContact(const dContactGeom& g, dBodyID a, dBodyID b, double weight = 1.0);
    void collide();

    const model::ServoSettings servo_;
    dThreadingImplementationID threading_ = nullptr;
    dWorldID world_ = nullptr;
    dJointGroupID contacts_ = nullptr;
    dGeomID ground_ = nullptr;
    std::vector<dBodyID> bodies_;
    std::vector<Eigen::Vector3d> forces_;             // applied every step (setForce), per body
    Snapshot before_;                                 // the state of the step being taken
    std::vector<std::pair<size_t, double>> overrun_;  // its joints beyond the speed limit
    std::vector<dJointID> hinges_;                    // per joint; null where it is rigid
    std::vector<double> rawAngles_;                   // last hinge angles from ODE, for unwrapping
    std::unique_ptr<HingeWarmStart> warmStart_;       // QuickStep only: the exact solver needs none
    std::vector<dGeomID> parts_;                      // part geometries (collide with the ground)
    std::vector<Proxy> proxies_;                      // cube spheres (collide with each other)
    std::vector<std::pair<size_t, size_t>> proxyPairs_;  // the pairs that may collide
    double friction_ = 1.0;
    double frictionCreep_ = model::kFrictionCreep;  // [m/(s N)]
    double softErp_ = 0, softCfm_ = 0;
    double timeStep_ = 0.001;  // [s]
    double gravity_ = 9.81;    // [m/s^2]
    bool exactSolver_ = false;
    bool broken_ = false;  // an ODE error interrupted a step
    int lastContacts_ = 0;
};

OdeWorld::OdeWorld(const PhysicsModel& model, const model::RobotConfig& config)
    : servo_(config.servo) {
    ensureOdeThread();
    odeRandomSeed = 0;
    const model::SimulationSettings& s = config.simulation;
    friction_ = s.friction;
    frictionCreep_ = s.frictionCreep;
    timeStep_ = s.timeStep;
    gravity_ = s.gravity;
    exactSolver_ = s.solver == model::Solver::Exact;
    world_ = dWorldCreate();
    // a stepping "threading implementation" of its own: ODE's default one is shared by all
    // worlds and breaks when worlds step in parallel threads
    threading_ = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                         threading_);
    configureWorld(world_, s);
    // contacts as a spring-damper (soft ERP/CFM): absorbs the solver's residual at rest
    const ContactSoftness soft = contactSoftness(s);
    softErp_ = soft.erp;
    softCfm_ = soft.cfm;
    contacts_ = dJointGroupCreate(0);
    ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);

    // bodies with their part geometries and cube proxies
    for (const BodyModel& bm : model.bodies)
        bodies_.push_back(createBody(world_, bm, &parts_, &proxies_));
    proxyPairs_ = proxyPairs(proxies_, model);

    // a hinge with a motor per joint that turns; a rigid joint has none (null) and stays at its
    // design angle
    rawAngles_.assign(model.joints.size(), 0.0);
    std::vector<dJointID> hinges;
    for (size_t j = 0; j < model.joints.size(); ++j) {
        dJointID h = model.isHinge(j)
                         ? createHinge(world_, bodies_, model.joints[j], servo_.maxTorque)
                         : nullptr;
        hinges_.push_back(h);
        if (h)
            hinges.push_back(h);
    }
    if (!exactSolver_)
        warmStart_ = std::make_unique<HingeWarmStart>(hinges);
}

OdeWorld::~OdeWorld() {
    for (dGeomID g : parts_)
        dGeomDestroy(g);
    for (const Proxy& p : proxies_)
        dGeomDestroy(p.geom);
    if (ground_)
        dGeomDestroy(ground_);
    if (contacts_)
        dJointGroupDestroy(contacts_);
    if (world_)
        dWorldDestroy(world_);
    // after an ODE error (ode_thread.h) the threading implementation may still hold the
    // interrupted step's jobs, and freeing it would fail an assertion: it is left (a few
    // hundred bytes)
    if (threading_ && !broken_)
        dThreadingFreeImplementation(threading_);
}

// twice the distance a point of part geometry g can move in one step [m]: the speed of its
// ball's centre, plus the spin times the ball's radius, plus what gravity adds in a step
double OdeWorld::reach(dGeomID g) const {
    const Eigen::Vector3d c = roombotGeomBallCentre(g);
    const dBodyID b = dGeomGetBody(g);
    dVector3 v;
    dBodyGetPointVel(b, c.x(), c.y(), c.z(), v);
    const dReal* w = dBodyGetAngularVel(b);
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
                         std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * model::kSphereRadius +
                         gravity_ * timeStep_;
    return 2 * speed * timeStep_;
}

// a contact whose spring and damper are weight (0, 1] times the settings'. A gap (its depth
// below the surface layer, or negative: found ahead of impact) may close freely within the
// step, and only what the step would go beyond it meets the spring and damper: ODE clips a
// contact's depth at zero, so the gap enters as the normal motion -gap / h.
void OdeWorld::addContact(const dContactGeom& g, dBodyID a, dBodyID b, double weight) {
    dContact c{};
    c.surface.mode = dContactApprox1;
    c.surface.mu = friction_;
    c.surface.mode |= dContactSoftERP | dContactSoftCFM;
    c.surface.soft_erp = softErp_;  // k h / (k h + c): the same for k and c scaled alike
    c.surface.soft_cfm = softCfm_ / weight;
    // friction's compliance (friction_creep: ODE's force-dependent slip), scaled like the spring
    c.surface.mode |= dContactSlip1 | dContactSlip2;
    c.surface.slip1 = c.surface.slip2 = frictionCreep_ / weight;
    c.geom = g;
    const double depth = g.depth - kContactSurfaceLayer;
    if (depth < 0) {
        c.surface.mode |= dContactMotionN;
        c.surface.motionN = depth / timeStep_;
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
    dJointID j = dJointCreateContact(world_, contacts_, &c);
    dJointAttach(j, a, b);
}

void OdeWorld::collide() {
    int contacts = 0;
    dContactGeom found[kMaxContacts];
    // parts against the ground: the exact part geometry, with the points that may reach the
    // ground within this step. Found only once they touched, parts sank up to v h before their
    // contacts existed (a fall from 30 cm: 4.1 mm at 2 ms, 0.8 mm at 0.25 ms), and the
    // hexapod's distance at 1 ms was 8.6% from 0.25 ms (now 1.9%).
    for (dGeomID g : parts_) {
        setRoombotGeomMargin(g, reach(g));
        const int n = dCollide(g, ground_, kMaxContacts, found, sizeof(dContactGeom));
        // the share of the contact spring each carries: the force is continuous in the pose
        double depths[kMaxContacts], weights[kMaxContacts];
        for (int i = 0; i < n; ++i)
            depths[i] = found[i].depth;
        contactWeights(depths, n, weights);
        for (int i = 0; i < n; ++i)
            if (weights[i] > 0) {
                addContact(found[i], dGeomGetBody(g), nullptr, weights[i]);
                // counted once it touches, not while it is only near (a gap: depth < 0)
                if (found[i].depth >= 0)
                    ++contacts;
            }
    }
    // cubes of different bodies against each other: proxy spheres
    for (const auto& [a, b] : proxyPairs_) {
        const dGeomID ga = proxies_[a].geom, gb = proxies_[b].geom;
        if (dCollide(ga, gb, 1, found, sizeof(dContactGeom))) {
            addContact(found[0], dGeomGetBody(ga), dGeomGetBody(gb));
            ++contacts;
        }
    }
    lastContacts_ = contacts;
}

void OdeWorld::advance() {
    for (size_t b = 0; b < forces_.size(); ++b)
        if (!forces_[b].isZero())
            dBodyAddForce(bodies_[b], forces_[b].x(), forces_[b].y(), forces_[b].z());
    collide();
    if (exactSolver_) {
        dWorldStep(world_, timeStep_);
    } else {
        warmStart_->apply();
        dWorldQuickStep(world_, timeStep_);
        warmStart_->update();
    }
    dJointGroupEmpty(contacts_);
}

void OdeWorld::step(std::vector<ServoState>& servos) {
    try {
        // the servos: the hinge motors' velocity, with the P (or PID) loop at the physics rate
        // like Webots'
        for (size_t j = 0; j < servos.size(); ++j)
            if (hinges_[j]) {
                dJointSetHingeParam(hinges_[j], dParamFMax, servo_.maxTorque);
                dJointSetHingeParam(hinges_[j], dParamVel,
                                    servoVelocity(servos[j], servo_, timeStep_));
            }
        // a servo whose joint the step takes beyond the speed limit (a load overran it) is held
        // at the limit by its gearbox (servoOverrun): the step is taken again from the same
        // state with those motors at the limit and the braking torque, as MuJoCo's solver is
        // asked again (mujoco_engine.cpp)
        const bool holds = servo_.brakeTorque > servo_.maxTorque;
        if (holds)
            snapshot(before_);
        advance();
        if (holds) {
            overrun_.clear();
            for (size_t j = 0; j < servos.size(); ++j)
                if (hinges_[j]) {
                    const double rate = dJointGetHingeAngleRate(hinges_[j]);
                    if (servoOverrun(servo_, rate))
                        overrun_.emplace_back(j, std::copysign(servo_.maxSpeed, rate));
                }
            if (!overrun_.empty()) {
                restore(before_);
                for (const auto& [j, limit] : overrun_) {
                    dJointSetHingeParam(hinges_[j], dParamFMax, servo_.brakeTorque);
                    dJointSetHingeParam(hinges_[j], dParamVel, limit);
                }
                advance();
            }
        }
        for (size_t j = 0; j < servos.size(); ++j) {
            if (!hinges_[j])
                continue;
            const double raw = dJointGetHingeAngle(hinges_[j]);
            servos[j].angle += wrapAngle(raw - rawAngles_[j]);
            rawAngles_[j] = raw;
        }
    } catch (const Error&) {
        // ODE met a problem it cannot solve (ode_thread.h)
        broken_ = true;
        throw;
    }
}

void OdeWorld::snapshot(Snapshot& s) const {
    s.bodies.clear();
    for (dBodyID b : bodies_) {
        const dReal* p = dBodyGetPosition(b);
        const dReal* q = dBodyGetQuaternion(b);
        const dReal* v = dBodyGetLinearVel(b);
        const dReal* w = dBodyGetAngularVel(b);
        s.bodies.push_back(
            {{p[0], p[1], p[2], q[0], q[1], q[2], q[3], v[0], v[1], v[2], w[0], w[1], w[2]}});
    }
    if (warmStart_)
        warmStart_->held(s.warmStart);
    s.seed = odeRandomSeed;
}

void OdeWorld::restore(const Snapshot& s) {
    for (size_t i = 0; i < bodies_.size(); ++i) {
        const std::array<double, 13>& x = s.bodies[i];
        dBodySetPosition(bodies_[i], x[0], x[1], x[2]);
        const dQuaternion q = {x[3], x[4], x[5], x[6]};
        dBodySetQuaternion(bodies_[i], q);
        dBodySetLinearVel(bodies_[i], x[7], x[8], x[9]);
        dBodySetAngularVel(bodies_[i], x[10], x[11], x[12]);
    }
    if (warmStart_)
        warmStart_->restore(s.warmStart);
    odeRandomSeed = s.seed;
}

Eigen::Isometry3d OdeWorld::bodyPose(size_t b) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rotationFromOde(dBodyGetRotation(bodies_[b]));
    t.translation() = vectorFromOde(dBodyGetPosition(bodies_[b]));
    return t;
}

void OdeWorld::push(const Eigen::Vector3d& v) {
    for (dBodyID b : bodies_) {
        const dReal* now = dBodyGetLinearVel(b);
        dBodySetLinearVel(b, now[0] + v.x(), now[1] + v.y(), now[2] + v.z());
    }
}

}  // namespace

std::unique_ptr<PhysicsWorld> createOdeWorld(const PhysicsModel& model,
                                             const model::RobotConfig& config) {
    return std::make_unique<OdeWorld>(model, config);
}

}  // namespace roombots::sim
