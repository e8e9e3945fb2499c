// The analytic physics cases (sim/physics_checks.h) in both engines: what a module at rest, a
// drop, a slide, a rolling car and a loaded servo do can be computed by hand, and ODE and MuJoCo
// must both do it (docs/simulation.md, "Analytic cases").
#include "sim/export/exporters.h"
#include "sim/gait_evaluation.h"
#include "sim/mujoco_model.h"
#include "sim/physics_checks.h"
#include "sim/simulation.h"
#include "tests/support/support.h"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <QtTest>

using namespace roombots;

Q_DECLARE_METATYPE(roombots::model::Engine)

namespace {

void engines() {
    QTest::addColumn<model::Engine>("engine");
    QTest::newRow("ode") << model::Engine::Ode;
    QTest::newRow("mujoco") << model::Engine::Mujoco;
}

QString name(model::Engine e) {
    return model::choiceName(e);
}

// the distance of a short run of the 0.25-Hz quadruped gait in an engine, from one start
double distance(model::RobotConfig c, model::Engine engine) {
    c.simulation.engine = engine;
    c.simulation.duration = 4;
    c.simulation.trials = 1;
    const sim::GaitResult r = sim::evaluateGait(c);
    return r.ok ? r.distance : -1;
}

}  // namespace

class TestPhysicsChecks : public QObject {
    Q_OBJECT
private slots:
    void aModuleAtRestStaysWhereItIs_data() { engines(); }
    void aModuleAtRestStaysWhereItIs() {
        QFETCH(model::Engine, engine);
        const sim::RestCase r = sim::restCase(engine, 30);
        QVERIFY2(
            r.drift < 1e-3,
            qPrintable(
                QStringLiteral("%1: drifted %2 mm in 30 s").arg(name(engine)).arg(r.drift * 1000)));
        QVERIFY2(r.maxSpeed < 1e-3, qPrintable(QString::number(r.maxSpeed)));
    }

    void aFlatDropIsCaughtWithinTwoMillimetresAndComesToRest_data() { engines(); }
    void aFlatDropIsCaughtWithinTwoMillimetresAndComesToRest() {
        QFETCH(model::Engine, engine);
        const sim::DropCase d = sim::dropCase(engine, 0.3);
        QVERIFY(std::abs(d.impactSpeed - 2.426) < 0.01);
        QVERIFY2(
            d.peakPenetration > 0 && d.peakPenetration < 2e-3,
            qPrintable(
                QStringLiteral("%1: sank %2 mm").arg(name(engine)).arg(d.peakPenetration * 1000)));
        QVERIFY2(
            d.restTime >= 0 && d.restTime < 0.1,
            qPrintable(
                QStringLiteral("%1: at rest %2 s after impact").arg(name(engine)).arg(d.restTime)));
        QVERIFY2(std::abs(d.restPenetration) < 1e-3,
                 qPrintable(QString::number(d.restPenetration)));
    }

    void aSlideStopsAtTheCoulombDistanceInEveryDirection_data() { engines(); }
    void aSlideStopsAtTheCoulombDistanceInEveryDirection() {
        QFETCH(model::Engine, engine);
        double lo = 1e9, hi = 0, expected = 0;
        for (int k = 0; k < 8; ++k) {
            const sim::SlideCase s = sim::slideCase(engine, 45.0 * k + 10.0, 0.3, 1.0);
            expected = s.expected;
            lo = std::min(lo, s.distance);
            hi = std::max(hi, s.distance);
            QVERIFY2(std::abs(s.distance - s.expected) < 0.03 * s.expected,
                     qPrintable(QStringLiteral("%1, heading %2: %3 m, Coulomb %4 m")
                                    .arg(name(engine))
                                    .arg(45 * k + 10)
                                    .arg(s.distance)
                                    .arg(s.expected)));
        }
        QVERIFY(std::abs(expected - 1.0 / (2 * 0.3 * 9.81)) < 1e-9);
        QVERIFY2(hi - lo < 0.02 * lo, qPrintable(QStringLiteral("%1 to %2 m").arg(lo).arg(hi)));
    }

    void aStickingContactCreepsAtTheFilesFrictionCreep_data() { engines(); }
    void aStickingContactCreepsAtTheFilesFrictionCreep() {
        QFETCH(model::Engine, engine);
        const sim::CreepCase c = sim::creepCase(engine, 1e-4);
        QVERIFY2(std::abs(c.speed - c.expected) < 0.05 * c.expected,
                 qPrintable(QStringLiteral("%1: %2 mm/s, friction_creep F / 6 = %3 mm/s")
                                .arg(name(engine))
                                .arg(c.speed * 1000)
                                .arg(c.expected * 1000)));
        // the setting is the engine's: three times the creep, three times the speed
        const sim::CreepCase more = sim::creepCase(engine, 3e-4);
        QVERIFY2(std::abs(more.speed - 3 * c.speed) < 0.05 * more.speed,
                 qPrintable(QStringLiteral("%1 against %2").arg(more.speed).arg(c.speed)));
    }

    void aCarAtTheServoLimitRollsAtOmegaR_data() { engines(); }
    void aCarAtTheServoLimitRollsAtOmegaR() {
        QFETCH(model::Engine, engine);
        const sim::RollCase r =
            sim::rollCase(testing::loadExample(QStringLiteral("car")), engine, 20);
        QVERIFY(r.expected > 0.1 && r.expected < 0.2);  // 2.618 rad/s on wheels of about 6 cm
        QVERIFY2(std::abs(r.speed - r.expected) < 0.03 * r.expected,
                 qPrintable(QStringLiteral("%1: %2 m/s, omega r %3 m/s")
                                .arg(name(engine))
                                .arg(r.speed)
                                .arg(r.expected)));
        QVERIFY2(r.sideways < 0.02 * r.distance,
                 qPrintable(QStringLiteral("%1: %2 m sideways over %3 m")
                                .arg(name(engine))
                                .arg(r.sideways)
                                .arg(r.distance)));
    }

    // MuJoCo's model holds the same bodies as ODE's: masses, and inertias up to their axes
    void bothEnginesSimulateTheSameMassesAndInertias() {
        model::RobotConfig c = testing::loadExample(QStringLiteral("quadruped"));
        c.simulation.engine = model::Engine::Mujoco;
        const sim::PhysicsModel pm = sim::PhysicsModel::build(c.design, sim::rigidJoints(c));
        const std::shared_ptr<const mjModel> model = sim::mujocoModel(c);
        const mjModel* m = model.get();
        for (size_t b = 0; b < pm.bodies.size(); ++b) {
            const int id = mj_name2id(m, mjOBJ_BODY, qPrintable(QStringLiteral("body%1").arg(b)));
            QVERIFY(id > 0);
            QCOMPARE(m->body_mass[id], pm.bodies[b].mass);
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(pm.bodies[b].inertia);
            Eigen::Vector3d mj(m->body_inertia[3 * id], m->body_inertia[3 * id + 1],
                               m->body_inertia[3 * id + 2]);
            std::sort(mj.data(), mj.data() + 3);
            QVERIFY2((mj - eig.eigenvalues()).norm() < 1e-9 * eig.eigenvalues().norm(),
                     qPrintable(QStringLiteral("body %1").arg(b)));
        }
        // no rotor inertia in either engine (ODE has none to give)
        for (int i = 0; i < m->nv; ++i)
            QCOMPARE(m->dof_armature[i], 0.0);
    }

    // the file's contact spring and damper reach MuJoCo divided by the contact's effective
    // mass, within what its step integrates, and the friction creep sets the impedance
    void mujocoContactsAreTheFilesSpringAndDamperPerEffectiveMass() {
        model::RobotConfig soft = testing::loadExample(QStringLiteral("single"));
        soft.simulation.engine = model::Engine::Mujoco;
        soft.simulation.contactStiffness = 300;
        soft.simulation.contactDamping = 5;
        soft.simulation.frictionCreep = 1e-3;
        const std::shared_ptr<const mjModel> model = sim::mujocoModel(soft);
        const mjModel* m = model.get();
        const sim::MujocoContactMap map = sim::mujocoContactParameters(soft);
        QVERIFY(!map.empty());
        int parts = 0;
        for (int g = 0; g < m->ngeom; ++g) {
            if (m->geom_type[g] != mjGEOM_MESH)
                continue;
            ++parts;
            const double w = m->body_invweight0[2 * m->geom_bodyid[g]];
            const sim::MujocoContact& c = map.at(QString::fromUtf8(mj_id2name(m, mjOBJ_GEOM, g)));
            QVERIFY(std::abs(c.stiffness - 300 * w) < 1e-9 * c.stiffness);
            QVERIFY(std::abs(c.damping - 5 * w) < 1e-9 * c.damping);
            QVERIFY(std::abs(c.impedance - (1 - 1e-3 * 5)) < 1e-12);
            QCOMPARE(-m->geom_solref[2 * g], c.stiffness);
        }
        QCOMPARE(parts, 4);
        // the defaults are stiffer than the step integrates: clipped there, and validate says so
        model::RobotConfig stiff = soft;
        stiff.simulation.contactStiffness = 1e7;
        stiff.simulation.contactDamping = 1e5;
        const double h = stiff.simulation.mujocoTimeStep;
        for (const auto& [geom, c] : sim::mujocoContactParameters(stiff)) {
            QVERIFY2(c.damping <= sim::kMujocoMaxContactDamping / h * (1 + 1e-12),
                     qPrintable(geom));
            QVERIFY(c.stiffness <= sim::kMujocoMaxContactStiffness / (h * h) * (1 + 1e-12));
        }
        const sim::MujocoContactLimits limits = sim::mujocoContactLimits(stiff);
        QVERIFY(limits.damping > 0 && limits.damping < 1e5);
        QVERIFY(limits.body.contains(QLatin1String(".P")));
        // and the export writes the values the engine simulates
        const QByteArray xml = sim::exportMjcf(soft);
        const sim::MujocoContact& first = map.begin()->second;
        QVERIFY2(xml.contains(QStringLiteral("solref=\"%1 %2\"")
                                  .arg(QString::number(-first.stiffness, 'g', 12),
                                       QString::number(-first.damping, 'g', 12))
                                  .toUtf8()),
                 xml.left(400).constData());
    }

    // every physical setting of the file changes what each engine simulates: none is ignored
    void everyContactAndServoSettingChangesBothEngines_data() {
        QTest::addColumn<QString>("setting");
        QTest::addColumn<model::Engine>("engine");
        for (const char* s : {"contact_stiffness", "contact_damping", "friction_creep", "friction",
                              "max_torque", "brake_torque", "max_speed"}) {
            QTest::newRow(qPrintable(QStringLiteral("%1 ode").arg(QLatin1String(s))))
                << QString::fromLatin1(s) << model::Engine::Ode;
            QTest::newRow(qPrintable(QStringLiteral("%1 mujoco").arg(QLatin1String(s))))
                << QString::fromLatin1(s) << model::Engine::Mujoco;
        }
    }
    void everyContactAndServoSettingChangesBothEngines() {
        QFETCH(QString, setting);
        QFETCH(model::Engine, engine);
        const model::RobotConfig base = testing::loadExample(QStringLiteral("quadruped-optimized"));
        model::RobotConfig changed = base;
        model::SimulationSettings& s = changed.simulation;
        model::ServoSettings& v = changed.servo;
        if (setting == QLatin1String("contact_stiffness"))
            s.contactStiffness = 3000;
        else if (setting == QLatin1String("contact_damping"))
            s.contactDamping = 20;
        else if (setting == QLatin1String("friction_creep"))
            s.frictionCreep = 1e-2;
        else if (setting == QLatin1String("friction"))
            s.friction = 0.5;
        else if (setting == QLatin1String("max_torque"))
            v.maxTorque = 1.5;
        else if (setting == QLatin1String("brake_torque"))
            v.brakeTorque = v.maxTorque;
        else if (setting == QLatin1String("max_speed"))
            v.maxSpeed = 1.0;
        const double before = distance(base, engine), after = distance(changed, engine);
        QVERIFY(before > 0 && after >= 0);
        QVERIFY2(
            after != before,  // (runs repeat bit for bit: any difference is the setting's)
            qPrintable(
                QStringLiteral("%1 m, %2 m with %3 changed").arg(before).arg(after).arg(setting)));
    }

    void shippedGaitsKeepTheServoSpeedLimit_data() {
        QTest::addColumn<QString>("example");
        QTest::addColumn<model::Engine>("engine");
        for (const char* e :
             {"quadruped-optimized", "quadruped-frequency-optimized", "snake", "hexapod", "car"}) {
            QTest::newRow(qPrintable(QStringLiteral("%1 ode").arg(QLatin1String(e))))
                << QString::fromLatin1(e) << model::Engine::Ode;
            QTest::newRow(qPrintable(QStringLiteral("%1 mujoco").arg(QLatin1String(e))))
                << QString::fromLatin1(e) << model::Engine::Mujoco;
        }
    }
    void shippedGaitsKeepTheServoSpeedLimit() {
        QFETCH(QString, example);
        QFETCH(model::Engine, engine);
        model::RobotConfig c = testing::loadExample(example);
        c.simulation.engine = engine;
        const sim::ServoSpeedCase s = sim::servoSpeedCase(c, 6);
        // within 2% of the limit but for single control steps, where ODE's iterative solver has
        // not quite converged on a motor row (the car: 0.1% of its samples, at most +4.8%)
        QVERIFY2(s.fastest <= 1.05 * s.limit && s.overLimit <= 2e-3,
                 qPrintable(QStringLiteral("%1 rad/s against a limit of %2 (%3% of the samples "
                                           "over)")
                                .arg(s.fastest)
                                .arg(s.limit)
                                .arg(100 * s.overLimit)));
        QVERIFY(s.fastest > 0.2 * s.limit);  // the gait does turn its joints
    }
};

QTEST_GUILESS_MAIN(TestPhysicsChecks)
#include "test_physics_checks.moc"
