// The physics: bodies and joints from a design, resting contacts, servos, determinism.
#include "core/model/config_xml.h"
#include "sim/simulation.h"

#include <QtTest>
#include <thread>

using namespace roombots;

namespace {

model::RobotConfig loadConfig(const char* name) {
    const auto r =
        model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + QLatin1String(name));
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

double run(sim::Simulation& s, double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / s.controlStep()));
    for (int i = 0; i < steps; ++i)
        s.step();
    return s.maxBodySpeed();
}

}  // namespace

class TestSimulation : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void bodiesAndJoints() {
        // the quadruped: each module's 4 parts, fused where modules connect
        sim::Simulation s(loadConfig("quadruped.xml"));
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

    void moduleLyingOnTwoFacesComesToRest() {
        // flat on A-z and B-z, dropped from 1 cm: the seed's oscillating case
        model::RootPose pose;
        pose.z = model::kHalfEdge + 0.01;
        sim::Simulation s(loneModule(pose));
        const double speed = run(s, 2.0);
        QVERIFY2(speed < 1e-3, qPrintable(QString::number(speed)));
        QVERIFY(!s.instability());
        // resting on the faces: the cube centres half an edge above the ground
        QVERIFY(std::abs(s.centerOfMass().z() - model::kHalfEdge) < 0.01);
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
