// The MuJoCo engine behind the same Simulation as ODE: every example runs in it, a dropped
// module comes to rest on its real shape, the servo keeps its speed limit, idle joints held
// rigid are no hinges, and the results repeat on any number of threads.
#include "core/model/config_xml.h"
#include "sim/convergence.h"
#include "sim/export/exporters.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/simulation.h"
#include "tests/support/support.h"

#include <QDomDocument>
#include <QtTest>

using namespace roombots;

namespace {

model::RobotConfig inMujoco(model::RobotConfig c) {
    c.simulation.engine = model::Engine::Mujoco;
    return c;
}

// one module, nothing driving it, its root at pose
model::RobotConfig loneModule(const model::RootPose& pose) {
    model::RobotConfig c;
    c.design = model::RobotDesign(QStringLiteral("m"));
    c.design.setRootPose(pose);
    return inMujoco(c);
}

double lowestPartPoint(const sim::Simulation& s) {
    double low = 1e9;
    for (const model::PartPoses& module : s.partPoses())
        for (int p = 0; p < model::kPartCount; ++p)
            for (const Eigen::Vector3d& v : sim::partHullPoints(p))
                low = std::min(low, (module[static_cast<size_t>(p)] * v).z());
    return low;
}

}  // namespace

class TestMujocoEngine : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void everyExampleRuns_data() {
        QTest::addColumn<QString>("name");
        for (const QString& name : testing::exampleNames())
            QTest::newRow(qPrintable(name)) << name;
    }
    // 3 s of every example: no instability, on the ground, moving, in MuJoCo
    void everyExampleRuns() {
        QFETCH(QString, name);
        const model::RobotConfig c = inMujoco(testing::loadExample(name));
        sim::Simulation s(c);
        QCOMPARE(s.engine(), model::Engine::Mujoco);
        QCOMPARE(s.timeStep(), model::kMujocoTimeStep);
        const Eigen::Vector3d start = s.centerOfMass();
        while (s.time() < 3.0 && !s.instability())
            s.step();
        QVERIFY2(!s.instability(), qPrintable(s.instability().value_or(QString())));
        const double low = lowestPartPoint(s);
        QVERIFY2(low > -0.01 && low < 0.05, qPrintable(QString::number(low)));
        QVERIFY(s.meanContactCount() > 0.5);
        QVERIFY((s.centerOfMass() - start).norm() > 1e-3);
    }

    // a module dropped tilted from 30 cm comes to rest on its parts' real shape: its lowest
    // point at the ground (within the contacts' softness), at rest
    void droppedModuleRestsOnItsShape() {
        model::RootPose pose;
        pose.z = 0.3;
        pose.roll = 25;
        pose.pitch = 15;
        sim::Simulation s(loneModule(pose));
        while (s.time() < 3.0)
            s.step();
        QVERIFY(!s.instability());
        const double low = lowestPartPoint(s);
        QVERIFY2(std::abs(low) < 0.004, qPrintable(QString::number(low)));
        QVERIFY2(s.maxBodySpeed() < 0.01, qPrintable(QString::number(s.maxBodySpeed())));
        QVERIFY(s.centerOfMass().z() > 0.04 && s.centerOfMass().z() < 0.2);
    }

    // a servo asked to turn far moves no faster than the speed limit, and gets there
    void servoKeepsItsSpeedLimit() {
        model::RobotConfig c = testing::loadExample(QStringLiteral("single"));
        c = inMujoco(c);
        sim::Simulation s(c);
        // hold the CPG's starting posture, then read how fast the driven joints turn
        double fastest = 0;
        std::vector<double> last;
        for (const sim::ServoState& sv : s.servos())
            last.push_back(sv.angle);
        while (s.time() < 5.0) {
            s.step();
            for (size_t j = 0; j < s.servos().size(); ++j) {
                fastest =
                    std::max(fastest, std::abs(s.servos()[j].angle - last[j]) / s.controlStep());
                last[j] = s.servos()[j].angle;
            }
        }
        QVERIFY(!s.instability());
        QVERIFY2(fastest < c.servo.maxSpeed * 1.05, qPrintable(QString::number(fastest)));
        QVERIFY2(fastest > c.servo.maxSpeed * 0.3, qPrintable(QString::number(fastest)));
    }

    // idle joints held rigid are no hinges of MuJoCo's model, and no servos
    void rigidIdleJointsAreNoHinges() {
        const model::RobotConfig c = inMujoco(testing::loadExample(QStringLiteral("quadruped")));
        QCOMPARE(c.simulation.idleJoints, model::IdleJoints::Rigid);
        const sim::PhysicsModel pm = sim::PhysicsModel::build(c.design, sim::rigidJoints(c));
        QDomDocument doc;
        QVERIFY(doc.setContent(sim::exportMjcf(c)));
        const QDomNodeList joints = doc.elementsByTagName(QStringLiteral("joint"));
        QCOMPARE(joints.size(), pm.hingeCount());
        for (int i = 0; i < joints.size(); ++i)  // each with its servo
            QVERIFY(joints.at(i).toElement().hasAttribute(QStringLiteral("frictionloss")));
        QVERIFY(pm.hingeCount() < model::jointCount(c.design));
        sim::Simulation s(c);
        s.step();
        QVERIFY(!s.instability());
    }

    // the same config gives the same result, run after run and on 1 or 2 threads
    void deterministic() {
        model::RobotConfig c =
            inMujoco(testing::loadExample(QStringLiteral("quadruped-optimized")));
        c.simulation.duration = 4;
        const sim::GaitResult a = sim::evaluateGait(c), b = sim::evaluateGait(c);
        QVERIFY2(a.ok, qPrintable(a.error));
        QCOMPARE(a.distance, b.distance);
        const std::optional<sim::StartsCheck> one = sim::checkFromStarts(c, 4, 1);
        const std::optional<sim::StartsCheck> two = sim::checkFromStarts(c, 4, 2);
        QVERIFY(one && two);
        QCOMPARE(one->runs.distances, two->runs.distances);
        QCOMPARE(one->runs.distances.front(), a.distance);
        // and not by accident: another engine, another result
        model::RobotConfig ode = c;
        ode.simulation.engine = model::Engine::Ode;
        QVERIFY(sim::evaluateGait(ode).distance != a.distance);
    }

    // a robot measured from rest comes to rest in MuJoCo too
    void comesToRest() {
        model::RobotConfig c = inMujoco(testing::loadExample(QStringLiteral("quadruped")));
        c.simulation.settleAuto = true;
        c.simulation.duration = 2;
        const sim::GaitResult r = sim::evaluateGait(c);
        QVERIFY2(r.ok, qPrintable(r.error));
        QVERIFY(r.restTime > 0 && r.restTime < model::kMaxRestTime);
    }

    // the file keeps the engine and MuJoCo's step; ODE files do not mention them; bad values
    // are refused naming the file and what is wrong
    void theFileKeepsTheEngine() {
        model::RobotConfig c = inMujoco(testing::loadExample(QStringLiteral("single")));
        c.simulation.mujocoTimeStep = 0.001;
        const QByteArray text = model::writeConfig(c);
        QVERIFY(text.contains("engine=\"mujoco\""));
        const model::ConfigReadResult back = model::parseConfig(text, QStringLiteral("mj.xml"));
        QVERIFY2(back.config, qPrintable(back.errorText()));
        QVERIFY(back.config->simulation == c.simulation);
        QVERIFY(!model::writeConfig(testing::loadExample(QStringLiteral("single")))
                     .contains("engine="));

        QByteArray bad = text;
        bad.replace("engine=\"mujoco\"", "engine=\"bullet\"");
        const model::ConfigReadResult unknown = model::parseConfig(bad, QStringLiteral("mj.xml"));
        QVERIFY(!unknown.config);
        QVERIFY2(unknown.errorText().startsWith(QStringLiteral("mj.xml:")) &&
                     unknown.errorText().contains(QStringLiteral("ode, mujoco")),
                 qPrintable(unknown.errorText()));
        QByteArray step = text;
        step.replace("mujoco_time_step=\"0.001\"", "mujoco_time_step=\"0.003\"");
        const model::ConfigReadResult misfit = model::parseConfig(step, QStringLiteral("mj.xml"));
        QVERIFY(!misfit.config);
        QVERIFY2(misfit.errorText().contains(QStringLiteral("multiple of mujoco_time_step")),
                 qPrintable(misfit.errorText()));
    }

    // the study's settings of a MuJoCo file, and MuJoCo settings on the command line
    void studySettings() {
        model::SimulationSettings s;
        s.engine = model::Engine::Mujoco;
        const std::vector<sim::SolverSetting> d = sim::defaultStudySettings(s);
        QCOMPARE(d.size(), size_t(4));
        QVERIFY((d[0] == sim::SolverSetting{0.001, 0, model::Engine::Mujoco}));
        QVERIFY((d[3] == sim::SolverSetting{0.000125, 0, model::Engine::Mujoco}));
        QCOMPARE(d[0].label(), QStringLiteral("1ms/MuJoCo"));
        QString error;
        const auto parsed = sim::parseSolverSetting(QStringLiteral("0.5/mujoco"), &error);
        QVERIFY2(parsed, qPrintable(error));
        QVERIFY((*parsed == sim::SolverSetting{0.0005, 0, model::Engine::Mujoco}));
        model::SimulationSettings applied;
        sim::applySetting(*parsed, &applied);
        QCOMPARE(applied.engine, model::Engine::Mujoco);
        QCOMPARE(applied.mujocoTimeStep, 0.0005);
        QCOMPARE(applied.timeStep, model::SimulationSettings().timeStep);
        QVERIFY((sim::settingOf(applied) == *parsed));
        QVERIFY(!sim::parseSolverSetting(QStringLiteral("2/mujocoo"), &error));
    }
};

QTEST_GUILESS_MAIN(TestMujocoEngine)
#include "test_mujoco_engine.moc"
