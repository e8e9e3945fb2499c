// The physics: bodies and joints from a design, resting contacts, servos, determinism.
#include "core/model/config_xml.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/ode_thread.h"
#include "sim/ode_world.h"
#include "sim/part_geometry.h"
#include "sim/simulation.h"

#include <ode/ode.h>

#include "tests/support/support.h"

#include <QtTest>
#include <set>
#include <thread>

using namespace roombots;

namespace {

// an example (configs/NAME), or a fixture of these tests (data/NAME)
model::RobotConfig loadConfig(const char* name) {
    const QString file = QLatin1String(name);
    if (!file.startsWith(QLatin1String("data/")))
        return testing::loadExample(file);
    const model::ConfigReadResult r =
        model::readConfigFile(QStringLiteral(ROOMBOTS_SOURCE_DIR "/tests/sim/") + file);
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return *r.config;
}

// a lone module without CPG at the given root pose and joints
model::RobotConfig loneModule(const model::RootPose& pose,
                              const std::array<double, 3>& joints = {0, 0, 0}) {
    model::RobotConfig c;
    model::RobotDesign d(QStringLiteral("m"));
    d.setRootPose(pose);
    d.setJoints(QStringLiteral("m"), joints);
    c.design = d;
    return c;
}

// a second module on the first, floating, its CPG driving one joint towards the angle that
// brings one of its cubes nearest one of the first module's (by kinematics): where they
// would overlap, as near as nearest [m]
struct Collision {
    model::RobotConfig config;
    int joint = 0;
    int degrees = 0;
    double nearest = 1e9;
};
Collision collidingModules() {
    Collision best;
    for (model::Face pf : model::allFaces())
        for (model::Face cf : {model::Face::AmX, model::Face::AmY, model::Face::AmZ})
            for (int rot = 0; rot < 4; ++rot) {
                model::RobotDesign d(QStringLiteral("m0"));
                model::RootPose pose;
                pose.z = 0.3;
                d.setRootPose(pose);
                if (!d.addModule(QStringLiteral("m0"), pf, QStringLiteral("m1"), cf, rot).ok())
                    continue;
                for (int joint = 0; joint < 3; ++joint)
                    for (int deg = 10; deg < 360; deg += 10) {
                        model::JointAngles angles = model::designJointAngles(d);
                        angles[1][size_t(joint)] = deg * M_PI / 180;
                        const auto target = model::forwardKinematics(d, angles);
                        for (const auto& a : model::cubeCentres(target[0]))
                            for (const auto& b : model::cubeCentres(target[1]))
                                if ((a - b).norm() < best.nearest) {
                                    best.config.design = d;
                                    best.joint = joint;
                                    best.degrees = deg;
                                    best.nearest = (a - b).norm();
                                }
                    }
            }
    roombots::cpg::NetworkSpec net;
    roombots::cpg::NeuronSpec n;
    n.id = QStringLiteral("n");
    n.module = QStringLiteral("m1");
    n.joint = best.joint;
    n.servoOffset = best.degrees;
    for (const char* p : {"frequency", "amplitude", "offset"})
        n.params[QLatin1String(p)].value = 0.0;
    net.neurons.push_back(n);
    if (!best.config.design.setNetwork(net).ok())
        qFatal("the colliding case's CPG is invalid");
    best.config.simulation.gravity = 0;  // floating: only the joint moves things
    return best;
}

// the distance between the nearest cube centres of modules 0 and 1 [m]
double closestCubes(const sim::Simulation& s) {
    const auto parts = s.partPoses();
    double closest = 1e9;
    for (const auto& a : model::cubeCentres(parts[0]))
        for (const auto& b : model::cubeCentres(parts[1]))
            closest = std::min(closest, (a - b).norm());
    return closest;
}

double run(sim::Simulation& s, double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / s.controlStep()));
    for (int i = 0; i < steps; ++i)
        s.step();
    return s.maxBodySpeed();
}

// the distance the gait of the config file walks in 10 s from its start at a time step [s]
// and QuickStep iterations, its idle joints held by servos or rigid [m]
double walk10s(const char* file, double step, int iterations,
               model::IdleJoints idleJoints = model::IdleJoints::Servo, int starts = 1) {
    model::RobotConfig c = loadConfig(file);
    c.simulation.timeStep = step;
    c.simulation.solverIterations = iterations;
    c.simulation.idleJoints = idleJoints;
    if (starts == 1) {
        sim::Simulation s(c);
        const Eigen::Vector3d start = s.centerOfMass();
        run(s, 10.0);
        return (s.centerOfMass() - start).head<2>().norm();
    }
    // the mean over starts turned 360/starts degrees apart, as an evaluation's trials
    c.simulation.duration = 10;
    c.simulation.settleTime = 0;
    c.simulation.settleAuto = false;
    c.simulation.trials = starts;
    const sim::GaitResult r = sim::evaluateGait(c);
    return r.ok ? r.distance : -1;
}

}  // namespace

class TestSimulation : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void bodiesAndJoints() {
        // the quadruped: each module's 4 parts, fused where modules connect
        model::RobotConfig c = loadConfig("quadruped.xml");
        c.simulation.idleJoints = model::IdleJoints::Servo;  // a hinge per joint
        sim::Simulation s(c);
        const sim::PhysicsModel& m = s.physicsModel();
        QCOMPARE(int(m.joints.size()), 15);
        QCOMPARE(int(m.bodies.size()), 5 * 4 - 4);  // four connections fuse four pairs of parts
        QVERIFY(std::abs(m.totalMass - 5 * model::kModuleMass) < 1e-12);
        for (const sim::JointModel& j : m.joints)
            QVERIFY(j.body1 != j.body2);
        // the initial part poses are the kinematics'
        const auto fk = model::forwardKinematics(s.config().design);
        const auto parts = s.partPoses();
        for (size_t i = 0; i < fk.size(); ++i)
            for (int k = 0; k < 4; ++k)
                QVERIFY((fk[i][size_t(k)].matrix() - parts[i][size_t(k)].matrix()).norm() < 1e-9);
    }

    void idleJointsHeldRigidAreNoHinges() {
        // the 0.25-Hz quadruped: 7 joints driven, 8 idle (legs' J0 and J2, the spine's J1)
        model::RobotConfig servo = loadConfig("quadruped-optimized.xml");
        servo.simulation.idleJoints = model::IdleJoints::Servo;
        model::RobotConfig rigid = servo;
        rigid.simulation.idleJoints = model::IdleJoints::Rigid;
        sim::Simulation s(rigid);
        const sim::PhysicsModel& m = s.physicsModel();
        const std::vector<bool> fused = sim::rigidJoints(rigid);
        QCOMPARE(int(m.joints.size()), 15);
        int hinges = 0;
        for (size_t j = 0; j < m.joints.size(); ++j) {
            // a joint is a hinge exactly when a neuron drives it
            QCOMPARE(m.isHinge(j), s.neuronOfJoint(int(j)) >= 0);
            QCOMPARE(bool(fused[j]), !m.isHinge(j));
            hinges += m.isHinge(j) ? 1 : 0;
        }
        QCOMPARE(hinges, 7);
        QCOMPARE(int(m.bodies.size()), 16 - 8);  // each rigid joint joins two bodies
        QVERIFY(std::abs(m.totalMass - 5 * model::kModuleMass) < 1e-12);
        QVERIFY(sim::rigidJoints(servo) == std::vector<bool>(15, false));
        // the idle joints keep their design angle: the parts either side keep the design's
        // relative pose while the robot walks
        const auto design = model::forwardKinematics(rigid.design);
        run(s, 5.0);
        QVERIFY(!s.instability());
        const auto parts = s.partPoses();
        for (size_t j = 0; j < m.joints.size(); ++j) {
            if (m.isHinge(j))
                continue;
            const size_t i = j / 3, k = j % 3;
            const Eigen::Isometry3d was = design[i][k].inverse() * design[i][k + 1],
                                    is = parts[i][k].inverse() * parts[i][k + 1];
            QVERIFY((was.matrix() - is.matrix()).norm() < 1e-9);
        }
        // the servos held them nearly still: the gait walks as far (10 s at 1 ms / 40: 0.5454 m
        // held by servos, 0.5358 m rigid; 30 s from 8 starts, 2.023 and 2.026 m)
        sim::Simulation held(servo);
        const Eigen::Vector3d start = held.centerOfMass();
        run(held, 10.0);
        const double servoDistance = (held.centerOfMass() - start).head<2>().norm();
        sim::Simulation fast(rigid);
        run(fast, 10.0);
        const double rigidDistance = (fast.centerOfMass() - start).head<2>().norm();
        qInfo("10 s: %.4f m idle joints held by servos, %.4f m rigid", servoDistance,
              rigidDistance);
        QVERIFY(servoDistance > 0.3);
        QVERIFY2(std::abs(rigidDistance / servoDistance - 1) < 0.05,
                 qPrintable(QString::number(rigidDistance / servoDistance)));
    }

    void moduleLyingOnTwoFacesComesToRest() {
        // flat on A-z and B-z, dropped from 1 cm: the report's oscillating case
        model::RootPose pose;
        pose.z = model::kHalfEdge + 0.01;
        sim::Simulation s(loneModule(pose));
        const double speed = run(s, 2.0);
        QVERIFY2(speed < 1e-3, qPrintable(QString::number(speed)));
        QVERIFY(!s.instability());
        // resting on the faces: the cube centres half an edge above the ground
        QVERIFY(std::abs(s.centerOfMass().z() - model::kHalfEdge) < 0.01);
    }

    void slidingFrictionIsTheSameInEveryDirection() {
        // a module lying on its faces, pushed at 1 m/s, slides v^2 / (2 mu g) whatever the
        // direction: ODE's friction pyramid with world-fixed edges would stop it sqrt(2) times
        // sooner along a diagonal (friction 0.3: low enough for the cube not to tip over)
        constexpr double mu = 0.3;
        auto slide = [](double degrees) {
            model::RootPose pose;
            pose.z = model::kHalfEdge;
            model::RobotConfig c = loneModule(pose);
            c.simulation.friction = mu;
            sim::Simulation s(c);
            run(s, 0.5);  // settled on the ground
            const Eigen::Vector3d start = s.centerOfMass();
            const double a = degrees * M_PI / 180;
            s.push(Eigen::Vector3d(std::cos(a), std::sin(a), 0));
            run(s, 1.0);
            return (s.centerOfMass() - start).head<2>().norm();
        };
        const double expected = 1.0 / (2 * mu * 9.81);
        const double along = slide(0), diagonal = slide(45), other = slide(-120);
        QVERIFY2(std::abs(along - expected) < 0.1 * expected, qPrintable(QString::number(along)));
        QVERIFY2(std::abs(diagonal - along) < 0.02 * along,
                 qPrintable(QStringLiteral("%1 vs %2").arg(diagonal).arg(along)));
        QVERIFY2(std::abs(other - along) < 0.02 * along,
                 qPrintable(QStringLiteral("%1 vs %2").arg(other).arg(along)));
    }

    void aFallIsCaughtAtTheSameDepthWhateverTheStep() {
        // a module lying on its faces falls from 30 cm and lands at 2.4 m/s. Its contacts are
        // found before impact, so the deepest it sinks is the contact spring-damper's, not
        // that plus the distance it falls in the step in which it first touches (4.9 mm at
        // 2 ms, five times the damper's own; the coarse step's damping is a little stiffer)
        auto deepest = [](double timeStep) {
            model::RootPose pose;
            pose.z = model::kHalfEdge + 0.3;
            model::RobotConfig c = loneModule(pose);
            c.simulation.timeStep = timeStep;
            c.simulation.controlStep = timeStep;
            sim::Simulation s(c);
            double lowest = 1;
            for (int i = 0; i < static_cast<int>(std::lround(0.4 / timeStep)); ++i) {
                s.step();
                lowest = std::min(lowest, s.centerOfMass().z());
            }
            return model::kHalfEdge - lowest;
        };
        const double fine = deepest(0.00025), coarse = deepest(0.002);
        QVERIFY2(fine > 0 && fine < 0.003, qPrintable(QString::number(fine)));
        QVERIFY2(coarse > 0.5 * fine && coarse < 1.5 * fine,
                 qPrintable(
                     QStringLiteral("%1 m at 2 ms against %2 m at 0.25 ms").arg(coarse).arg(fine)));
    }

    void contactsAreCountedOnceTheyTouch() {
        // the falling module's contacts exist a few steps ahead of impact (its reach is
        // 2 (v + g h) h, 4.8 mm at 2.4 m/s); they count only once its face is on the ground
        model::RootPose pose;
        pose.z = model::kHalfEdge + 0.3;
        model::RobotConfig c = loneModule(pose);
        c.simulation.controlStep = c.simulation.timeStep;  // one physics step per step()
        sim::Simulation s(c);
        int airborne = 0, nearGround = 0, touching = 0;
        for (int i = 0; i < 400; ++i) {
            const double gap = s.centerOfMass().z() - model::kHalfEdge;  // before the step
            s.step();
            if (gap > 1e-6) {
                ++airborne;
                nearGround += gap < 0.004;
                QVERIFY2(s.lastContactCount() == 0,
                         qPrintable(QStringLiteral("%1 contacts %2 mm above the ground")
                                        .arg(s.lastContactCount())
                                        .arg(gap * 1000)));
            } else {
                touching += s.lastContactCount() > 0;
            }
        }
        QVERIFY(nearGround > 0);  // the look-ahead steps were seen
        QVERIFY(airborne > 200);
        QVERIFY(touching > 100);
        QVERIFY(s.meanContactCount() > 0);
    }

    void odeErrorsAreThrownNotFatal() {
        // ODE aborts the process after reporting an error; here it is thrown, and the
        // simulations after it run as usual
        sim::ensureOdeThread();
        QVERIFY_EXCEPTION_THROWN(dBodyCreate(nullptr), roombots::Error);
        sim::Simulation s(loadConfig("snake.xml"));
        run(s, 0.5);
        QVERIFY(!s.instability());
    }

    void moduleStandingVerticallyComesToRest() {
        // on its A-x end face: a single flat disk carries the module
        model::RootPose pose;
        pose.z = model::kEdge + 0.005;  // the module's centre, its A-x face 5 mm above ground
        pose.pitch = -90;               // -x turns to -z
        sim::Simulation s(loneModule(pose));
        const double speed = run(s, 2.0);
        QVERIFY2(speed < 1e-3, qPrintable(QString::number(speed)));
        // still standing: the module's axis vertical, centre of mass at a above the ground
        QVERIFY2(std::abs(s.centerOfMass().z() - model::kEdge) < 0.01,
                 qPrintable(QString::number(s.centerOfMass().z())));
    }

    void servoReachesItsTargetAtLimitedSpeed() {
        // a module lying flat turns its centre joint to 90 degrees: the hinge follows the P
        // servo, no faster than the speed limit
        model::RootPose pose;
        pose.z = model::kHalfEdge + 0.001;
        model::RobotConfig c = loneModule(pose);
        roombots::cpg::NetworkSpec net;
        roombots::cpg::NeuronSpec n;
        n.id = QStringLiteral("n");
        n.module = QStringLiteral("m");
        n.joint = 1;
        n.servoOffset = 90;
        n.params[QStringLiteral("frequency")].value = 0.0;
        n.params[QStringLiteral("amplitude")].value = 0.0;
        n.params[QStringLiteral("offset")].value = 0.0;
        net.neurons.push_back(n);
        QVERIFY(c.design.setNetwork(net).ok());
        sim::Simulation s(c);
        double previous = 0, fastest = 0;
        for (int i = 0; i < 150; ++i) {
            s.step();
            const double a = s.servos()[1].angle;
            fastest = std::max(fastest, std::abs(a - previous) / s.controlStep());
            previous = a;
        }
        QVERIFY2(std::abs(s.servos()[1].angle - M_PI / 2) < 0.02,
                 qPrintable(QString::number(s.servos()[1].angle)));
        QVERIFY(fastest <= model::kServoMaxSpeed * 1.05);
        QVERIFY(fastest > model::kServoMaxSpeed * 0.5);  // it did run at the limit for a while
    }

    void robotWalksOnTheGroundNotInIt() {
        // contacts are springs of 10^5 N/m: a walking quadruped (1.75 kg) presses its parts
        // a fraction of a millimetre into the ground. With ODE's push-out velocity capped at
        // 1 cm/s a contact carried at most 8.5 N, and parts sank up to 30 mm.
        sim::Simulation s(loadConfig("quadruped.xml"));
        double deepest = 0;
        for (int i = 0; i < 1000; ++i) {  // 10 s
            s.step();
            QVERIFY(!s.instability());
            if (s.time() < 0.5)
                continue;  // dropped from its start pose
            const std::vector<model::PartPoses> poses = s.partPoses();
            for (const model::PartPoses& module : poses)
                for (int part = 0; part < 4; ++part) {
                    std::array<sim::PlaneContact, sim::kMaxPlaneContacts> found;
                    const int n = sim::collidePartWithPlane(part, module[size_t(part)],
                                                            Eigen::Vector3d::UnitZ(), 0, found);
                    for (int k = 0; k < n; ++k)
                        deepest = std::max(deepest, found[size_t(k)].depth);
                }
        }
        QVERIFY2(deepest > 0, "the robot stands on the ground");
        QVERIFY2(deepest < 0.003, qPrintable(QString::number(deepest)));
    }

    void hingesHoldTogetherWithFewIterations() {
        // QuickStep's hinges are warm started (sim/warm_start.h). At 10 iterations the walking
        // quadruped's hinges open by 6.5 um on average, 0.11 mm at most. Without it (and with
        // rigid friction) 23 um and 0.47 mm, 3.7 um and 0.084 mm at 40 iterations, and the
        // gait walked 0.76 m at 10 iterations, 1.8 m at 640.
        model::RobotConfig c = loadConfig("quadruped-optimized.xml");
        c.simulation.solverIterations = 10;
        c.simulation.idleJoints = model::IdleJoints::Servo;  // all 15 hinges
        sim::Simulation s(c);
        const sim::PhysicsModel& pm = s.physicsModel();
        // each hinge's anchor in the frames of its two bodies
        const std::vector<Eigen::Isometry3d> start = s.bodyPoses();
        std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> local;
        for (const sim::JointModel& j : pm.joints)
            local.emplace_back(start[size_t(j.body1)].inverse() * j.anchor,
                               start[size_t(j.body2)].inverse() * j.anchor);
        double widest = 0, sum = 0;
        int n = 0;
        for (int i = 0; i < 500; ++i) {  // 5 s
            s.step();
            QVERIFY(!s.instability());
            const std::vector<Eigen::Isometry3d> poses = s.bodyPoses();
            for (size_t k = 0; k < pm.joints.size(); ++k) {
                const sim::JointModel& j = pm.joints[k];
                const double g = (poses[size_t(j.body1)] * local[k].first -
                                  poses[size_t(j.body2)] * local[k].second)
                                     .norm();
                widest = std::max(widest, g);
                sum += g;
                ++n;
            }
        }
        const double mean = sum / n;
        qInfo("hinge gaps: mean %.3g um, widest %.3g um", mean * 1e6, widest * 1e6);
        QVERIFY(mean < 12e-6);
        QVERIFY(widest < 0.3e-3);
    }

    void aGaitWalksAsFarAtAQuarterOfTheStep() {
        // friction is compliant (friction_creep), so it has one solution, whatever the solver and
        // its step find: an earlier 0.25-Hz gait walked 0.546 m in 10 s at 1 ms / 20 iterations
        // and 0.519 m at 0.25 ms / 40 with rigid friction (5.3%), 0.527 and 0.524 m (0.6%) with
        // it; the trot of configs/quadruped-optimized.xml 0.553 and 0.556 m
        const double coarse = walk10s("quadruped-optimized.xml", 0.001, 20),
                     fine = walk10s("quadruped-optimized.xml", 0.00025, 40);
        qInfo("10 s: %.4g m at 1 ms / 20, %.4g m at 0.25 ms / 40", coarse, fine);
        QVERIFY(fine > 0.3);
        QVERIFY2(std::abs(coarse / fine - 1) < 0.02, qPrintable(QString::number(coarse / fine)));
    }

    void theFastGaitWalksAsFarAtAQuarterOfTheStep() {
        // a 0.89-Hz gait, its legs and thorax near the servos' speed limit, at a new robot's
        // defaults (1 ms / 40, idle joints held by servos) and at a quarter of the step with 4x
        // the iterations, the mean of 4 starts (one run of it is chaotic: 0.773 to 0.819 m at
        // 1 ms / 40 from 8 starts; the means of 8 are 0.796 and 0.816 m)
        const char* file = "data/fast-gait-089hz.xml";
        const double coarse = walk10s(file, 0.001, 40, model::IdleJoints::Servo, 4),
                     fine = walk10s(file, 0.00025, 160, model::IdleJoints::Servo, 4);
        qInfo("10 s: %.4g m at 1 ms / 40, %.4g m at 0.25 ms / 160", coarse, fine);
        QVERIFY(fine > 0.5);
        QVERIFY2(std::abs(coarse / fine - 1) < 0.05, qPrintable(QString::number(coarse / fine)));
    }

    void theQuadrupedFilesSettingsWalkAsFarAtAQuarterOfTheStep() {
        // the quadruped files hold their idle joints rigid (docs/simulation.md): the 0.25-Hz
        // trot walks 0.5549 m in 10 s at 1 ms / 40 and 0.5546 m at 0.25 ms / 160
        const model::SimulationSettings file = loadConfig("quadruped-optimized.xml").simulation;
        QCOMPARE(file.timeStep, 0.001);
        QCOMPARE(file.solverIterations, 40);
        QCOMPARE(file.idleJoints, model::IdleJoints::Rigid);
        const double coarse =
                         walk10s("quadruped-optimized.xml", 0.001, 40, model::IdleJoints::Rigid),
                     fine =
                         walk10s("quadruped-optimized.xml", 0.00025, 160, model::IdleJoints::Rigid);
        qInfo("10 s: %.4f m at 1 ms / 40, %.4f m at 0.25 ms / 160", coarse, fine);
        QVERIFY(fine > 0.3);
        QVERIFY2(std::abs(coarse / fine - 1) < 0.03, qPrintable(QString::number(coarse / fine)));
    }

    void partsOfDifferentModulesDoNotPassThroughEachOther() {
        // a second module's joint driven where one of its cubes would overlap one of the
        // first module's: the parts collide, so the joint stops short and the cubes stay
        // further apart
        const Collision case_ = collidingModules();
        QVERIFY(case_.nearest < 0.1);  // the balls of the two cubes (radius 0.061 m) would overlap
        sim::Simulation s(case_.config);
        double closest = 1e9;
        int most = 0;
        for (int i = 0; i < 300; ++i) {
            s.step();
            closest = std::min(closest, closestCubes(s));
            most = std::max(most, s.lastContactCount());
        }
        QVERIFY2(
            std::abs(s.servos()[size_t(3 + case_.joint)].angle - case_.degrees * M_PI / 180) > 0.05,
            "the joint reached a target where the modules overlap");
        QVERIFY2(closest > case_.nearest + 0.01,
                 qPrintable(QStringLiteral("%1 vs %2").arg(closest).arg(case_.nearest)));
        // one contact where two cubes touch, not one per pair of their parts (four)
        QCOMPARE(most, 1);
    }

    void aProxyPerCubeAndOnlyPairsThatCanMeet() {
        // the quadruped: two cube spheres per module, on the body of the cube's first part;
        // no pair within a module, none across a connection, none held rigidly apart
        const model::RobotConfig c = loadConfig("quadruped.xml");
        const sim::PhysicsModel pm = sim::PhysicsModel::build(c.design);
        sim::ensureOdeThread();
        dWorldID world = dWorldCreate();
        std::vector<dGeomID> parts;
        std::vector<sim::Proxy> proxies;
        std::vector<dBodyID> bodies;
        for (const sim::BodyModel& bm : pm.bodies)
            bodies.push_back(sim::createBody(world, bm, &parts, &proxies));
        QCOMPARE(int(parts.size()), 5 * 4);
        QCOMPARE(int(proxies.size()), 5 * 2);
        const auto fk = model::forwardKinematics(c.design);
        std::set<std::pair<int, int>> cubes;
        for (const sim::Proxy& p : proxies) {
            cubes.insert({p.module, p.cube});
            QVERIFY(dGeomGetBody(p.geom) == bodies[size_t(pm.bodyOf(p.module, 2 * p.cube))]);
            const Eigen::Vector3d centre = model::cubeCentres(fk[size_t(p.module)])[size_t(p.cube)];
            const dReal* at = dGeomGetPosition(p.geom);
            QVERIFY((centre - Eigen::Vector3d(at[0], at[1], at[2])).norm() < 1e-12);
        }
        QCOMPARE(int(cubes.size()), 10);
        const auto pairs = sim::proxyPairs(proxies, pm);
        auto paired = [&](int m1, int c1, int m2, int c2) {
            for (const auto& [a, b] : pairs)
                for (const auto& [p, q] :
                     {std::pair(proxies[a], proxies[b]), std::pair(proxies[b], proxies[a])})
                    if (p.module == m1 && p.cube == c1 && q.module == m2 && q.cube == c2)
                        return true;
            return false;
        };
        for (const auto& [a, b] : pairs) {
            const sim::Proxy &p = proxies[a], &q = proxies[b];
            QVERIFY(p.module != q.module);
            for (int i = 0; i < 2; ++i)
                for (int k = 0; k < 2; ++k)
                    QVERIFY(pm.bodyOf(p.module, 2 * p.cube + i) !=
                            pm.bodyOf(q.module, 2 * q.cube + k));
        }
        // each leg's cube on the body is joined to it; the legs' cubes meet as legs swing
        for (int leg = 1; leg <= 4; ++leg) {
            const model::Connection& joint = *c.design.modules()[size_t(leg)].connection;
            QVERIFY(!paired(0, model::halfOfFace(joint.parentFace), leg,
                            model::halfOfFace(joint.childFace)));
        }
        QVERIFY(paired(1, 1, 2, 0));
        for (const sim::Proxy& p : proxies)
            dGeomDestroy(p.geom);
        for (dGeomID g : parts)
            dGeomDestroy(g);
        dWorldDestroy(world);
    }

    void jointSignsFollowTheKinematics() {
        // each joint driven to +50 degrees in a floating module: the parts end where the
        // kinematics puts them at +50 degrees (relative to P0)
        for (int joint = 0; joint < 3; ++joint) {
            model::RobotConfig c;
            model::RobotDesign d(QStringLiteral("m"));
            model::RootPose pose;
            pose.z = 1;
            d.setRootPose(pose);
            roombots::cpg::NetworkSpec net;
            roombots::cpg::NeuronSpec n;
            n.id = QStringLiteral("n");
            n.module = QStringLiteral("m");
            n.joint = joint;
            n.servoOffset = 50;
            for (const char* p : {"frequency", "amplitude", "offset"})
                n.params[QLatin1String(p)].value = 0.0;
            net.neurons.push_back(n);
            QVERIFY(d.setNetwork(net).ok());
            c.design = d;
            c.simulation.gravity = 0;
            sim::Simulation s(c);
            for (int i = 0; i < 100; ++i)
                s.step();
            QVERIFY(std::abs(s.servos()[size_t(joint)].angle - 50 * M_PI / 180) < 1e-3);
            const auto parts = s.partPoses()[0];
            std::array<double, 3> q{0, 0, 0};
            q[size_t(joint)] = 50 * M_PI / 180;
            const model::PartPoses expected = model::modulePartPoses(0, parts[0], q);
            for (int k = 1; k < 4; ++k)
                QVERIFY2((parts[size_t(k)].matrix() - expected[size_t(k)].matrix()).norm() < 5e-3,
                         qPrintable(QStringLiteral("joint %1 part %2").arg(joint).arg(k)));
        }
    }

    void pidIntegralActsWithoutProportionalGain() {
        // with kp = 0 only the integral term can move the joint: a PID servo reaches its target
        // (and swings about it: with a velocity command, ki alone makes an undamped loop), a P
        // servo with the same kp does not move at all
        auto largestAngle = [](model::ServoController controller) {
            model::RootPose pose;
            pose.z = 1;
            model::RobotConfig c = loneModule(pose);
            roombots::cpg::NetworkSpec net;
            roombots::cpg::NeuronSpec n;
            n.id = QStringLiteral("n");
            n.module = QStringLiteral("m");
            n.joint = 1;
            n.servoOffset = 30;
            for (const char* p : {"frequency", "amplitude", "offset"})
                n.params[QLatin1String(p)].value = 0.0;
            net.neurons.push_back(n);
            c.design.setNetwork(net);
            c.simulation.gravity = 0;
            c.servo.controller = controller;
            c.servo.kp = 0;
            c.servo.ki = 20;
            c.servo.kd = 0.5;
            sim::Simulation s(c);
            double largest = 0;
            for (int i = 0; i < 300; ++i) {
                s.step();
                largest = std::max(largest, std::abs(s.servos()[1].angle));
            }
            return largest;
        };
        QVERIFY(largestAngle(model::ServoController::Pid) > 30 * M_PI / 180);
        QVERIFY(largestAngle(model::ServoController::P) < 1e-6);
    }

    void deterministic() {
        // same config twice, and in parallel threads: bit-identical trajectories
        const model::RobotConfig c = loadConfig("quadruped.xml");
        auto trajectory = [&c] {
            sim::Simulation s(c);
            std::vector<double> xs;
            for (int i = 0; i < 200; ++i) {
                s.step();
                xs.push_back(s.centerOfMass().x());
                xs.push_back(s.servos()[0].angle);
            }
            return xs;
        };
        const std::vector<double> first = trajectory();
        QCOMPARE(trajectory(), first);
        std::vector<double> a, b;
        std::thread ta([&] { a = trajectory(); });
        std::thread tb([&] { b = trajectory(); });
        ta.join();
        tb.join();
        QCOMPARE(a, first);
        QCOMPARE(b, first);
    }
};

QTEST_GUILESS_MAIN(TestSimulation)
#include "test_simulation.moc"
