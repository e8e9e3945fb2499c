// Making any robot ready to learn (sim/learning.h): put on the ground, measured from rest,
// its CPG designed with at most 10 open parameters, for random robots as for the examples.
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/simulation.h"
#include "sim/zoo.h"
#include "tests/support/support.h"

#include <QtTest>
#include <random>

using namespace roombots;

namespace {

// a random tree of n modules (a module that would overlap is drawn again)
model::RobotDesign randomRobot(int n, unsigned seed) {
    std::mt19937 rng(seed);
    model::RobotDesign d(QStringLiteral("m0"));
    for (int tries = 0; d.moduleCount() < n && tries < 100 * n; ++tries) {
        std::uniform_int_distribution<int> parent(0, d.moduleCount() - 1), face(0, 9), rot(0, 3);
        const QString p = d.modules()[static_cast<size_t>(parent(rng))].id;
        const model::Face f = model::allFaces()[static_cast<size_t>(face(rng))];
        if (d.isFaceFree(p, f))
            d.addModule(p, f, QStringLiteral("m%1").arg(d.moduleCount()), model::Face::AmX,
                        rot(rng));
    }
    return d;
}

}  // namespace

class TestLearning : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void placedOnTheGround() {
        model::RobotDesign d = testing::loadExample(QStringLiteral("quadruped")).design;
        model::RootPose high = d.rootPose();
        high.z += 0.5;
        d.setRootPose(high);
        QVERIFY(sim::lowestPoint(d) > 0.4);
        const model::RobotDesign placed = sim::placedOnGround(d, 0.002);
        QVERIFY(std::abs(sim::lowestPoint(placed) - 0.002) < 1e-9);
        // sunk into the ground: raised
        model::RootPose low = d.rootPose();
        low.z = -0.2;
        d.setRootPose(low);
        QVERIFY(std::abs(sim::lowestPoint(sim::placedOnGround(d)) - 0.001) < 1e-9);
    }

    // random robots of 3 to 8 modules: at most 10 open parameters, on the ground, from rest,
    // and their untuned gait runs
    void anyRobotIsMadeReady() {
        int ready = 0;
        for (unsigned seed = 100; seed < 112; ++seed) {
            model::RobotConfig config;
            config.design = randomRobot(3 + static_cast<int>(seed % 6), seed);
            sim::LearnSettings settings;
            settings.duration = 1;
            model::RobotConfig c;
            try {
                c = sim::learningConfig(config, settings);
            } catch (const Error& e) {
                QVERIFY2(e.message().contains(QStringLiteral("qualifies")),
                         qPrintable(e.message()));
                continue;
            }
            ++ready;
            const int open = model::parameterSpace(c).size();
            QVERIFY2(open >= 1 && open <= 10, qPrintable(QString::number(open)));
            QVERIFY(c.simulation.settleAuto);
            QCOMPARE(c.simulation.duration, 1.0);
            QVERIFY(std::abs(sim::lowestPoint(c.design) - 0.001) < 1e-9);
            // a valid file that reads back the same
            const model::ConfigReadResult back =
                model::parseConfig(model::writeConfig(c), QStringLiteral("ready.xml"));
            QVERIFY2(back.config, qPrintable(back.errorText()));
            const sim::GaitResult r = sim::evaluateGait(c);
            QVERIFY2(r.ok, qPrintable(r.error));
            QVERIFY(r.restTime > 0);
        }
        QVERIFY(ready >= 10);
    }

    // zoo robots: as many modules as asked, valid, the same for the same seed, and at rest
    // from their first step
    void zooRobotsLieAtRest() {
        for (quint64 seed : {1ULL, 2ULL, 3ULL, 4ULL}) {
            const int modules = 3 + static_cast<int>(seed);
            const model::RobotConfig a = sim::zooRobot(modules, seed);
            QCOMPARE(a.design.moduleCount(), modules);
            QVERIFY(a.design.check().ok());
            QCOMPARE(model::writeConfig(a), model::writeConfig(sim::zooRobot(modules, seed)));
            QVERIFY(model::writeConfig(a) != model::writeConfig(sim::zooRobot(modules, seed + 10)));
            QVERIFY(std::abs(sim::lowestPoint(a.design) - 0.001) < 1e-9);
            QVERIFY(a.simulation.settleAuto);
            // settled: held still, it hardly moves
            sim::Simulation s(a);
            const Eigen::Vector3d start = s.centerOfMass();
            sim::comeToRest(s);
            QVERIFY2((s.centerOfMass() - start).norm() < 0.005,
                     qPrintable(QString::number((s.centerOfMass() - start).norm())));
        }
        QVERIFY_EXCEPTION_THROWN(sim::zooRobot(0, 1), Error);
    }

    void badSettingsAreRefused() {
        const model::RobotConfig config = testing::loadExample(QStringLiteral("single"));
        sim::LearnSettings trot;
        trot.gait = QStringLiteral("trot");
        QVERIFY_EXCEPTION_THROWN(sim::learningConfig(config, trot), Error);
        sim::LearnSettings nan;
        nan.duration = qQNaN();
        QVERIFY_EXCEPTION_THROWN(sim::learningConfig(config, nan), Error);
    }
};

QTEST_GUILESS_MAIN(TestLearning)
#include "test_learning.moc"
