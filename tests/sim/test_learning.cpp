// Making any robot ready to learn (sim/learning.h): put on the ground, measured from rest,
// its CPG designed with at most 10 open parameters, for random robots as for the examples.
#include "core/cpg/network.h"
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/online_learning.h"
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

    // online: one continuing simulation; the times add up, the history matters, runs repeat
    void onlineCandidatesRunBackToBack() {
        model::RobotConfig config;
        config.design = randomRobot(4, 7);
        const model::RobotConfig ready = sim::learningConfig(config, {});
        const optim::ParameterSpace space = model::parameterSpace(ready);
        std::vector<optim::Candidate> candidates;
        for (int k = 0; k < 4; ++k) {
            Eigen::VectorXd x(space.size());
            for (int i = 0; i < space.size(); ++i)
                x[i] = space.lower()[i] + (space.upper()[i] - space.lower()[i]) * (0.2 + 0.2 * k);
            candidates.push_back({static_cast<quint64>(k), x});
        }
        const sim::OnlineSettings times{1.0, 2.0};
        auto run = [&](const std::vector<optim::Candidate>& order) -> std::vector<double> {
            sim::OnlineEvaluator e(ready, times);
            const double rest = e.simulatedTime();
            e.submit(order);
            if (e.outstanding() != 4)
                qFatal("%d outstanding", e.outstanding());
            std::vector<double> values(4);
            for (const optim::EvaluationResult& r : e.collect(0)) {
                if (!r.evaluation.ok)
                    qFatal("%s", qPrintable(r.evaluation.error));
                values[r.id] = r.evaluation.value;
            }
            // 4 candidates of 1 + 2 s after the rest, no reset in between
            if (std::abs(e.simulatedTime() - rest - 12.0) > 1e-6)
                qFatal("simulated %g s", e.simulatedTime() - rest);
            return values;
        };
        const std::vector<double> a = run(candidates);
        QCOMPARE(run(candidates), a);
        // the same candidates in another order meet the robot in another state
        std::vector<optim::Candidate> reversed(candidates.rbegin(), candidates.rend());
        const std::vector<double> b = run(reversed);
        QVERIFY(a != b);
        QVERIFY_EXCEPTION_THROWN(sim::OnlineEvaluator(ready, {1.0, 0.0}), Error);
    }

    // several windows: the fitness is the shortest window's distance, measured where the
    // windows lie (the second one starts where a transition of one more window would end)
    void severalWindowsTakeTheShortest() {
        model::RobotConfig config;
        config.design = randomRobot(4, 7);
        const model::RobotConfig ready = sim::learningConfig(config, {});
        const optim::ParameterSpace space = model::parameterSpace(ready);
        const Eigen::VectorXd x = 0.3 * space.lower() + 0.7 * space.upper();
        const auto value = [&](const sim::OnlineSettings& times, double* seconds) {
            sim::OnlineEvaluator e(ready, times);
            const double rest = e.simulatedTime();
            e.submit({{0, x}});
            const std::vector<optim::EvaluationResult> r = e.collect(0);
            if (r.size() != 1 || !r[0].evaluation.ok)
                qFatal("the candidate failed");
            *seconds = e.simulatedTime() - rest;
            return r[0].evaluation.value;
        };
        double both = 0, first = 0, second = 0;
        const double v = value({1.0, 2.0, 2}, &both);
        const double v1 = value({1.0, 2.0, 1}, &first);
        const double v2 = value({3.0, 2.0, 1}, &second);
        QCOMPARE(both, 5.0);
        QCOMPARE(first, 3.0);
        QVERIFY(v1 != v2);
        QCOMPARE(v, std::max(v1, v2));  // (objective 1 / (1 + D): the shorter, the larger)
        QVERIFY_EXCEPTION_THROWN(sim::OnlineEvaluator(ready, {1.0, 2.0, 0}), Error);
    }

    // the switch to a candidate's parameters is smooth: the filters move the servo targets,
    // they do not jump
    void theSwitchIsSmooth() {
        const model::RobotConfig config = testing::loadExample(QStringLiteral("quadruped"));
        sim::Simulation s(config);
        for (int k = 0; k < 300; ++k)
            s.step();
        cpg::NetworkSpec next = config.design.network();
        for (cpg::NeuronSpec& n : next.neurons) {
            n.params[QStringLiteral("offset")].value += 30;
            n.params[QStringLiteral("amplitude")].value += 20;
        }
        std::vector<double> before;
        for (const sim::ServoState& servo : s.servos())
            before.push_back(servo.target);
        double largest = 0;
        s.replaceCpg(next);
        for (int k = 0; k < 200; ++k) {
            s.step();
            for (size_t j = 0; j < s.servos().size(); ++j) {
                largest = std::max(largest, std::abs(s.servos()[j].target - before[j]));
                before[j] = s.servos()[j].target;
            }
        }
        // (a 30-degree jump would be 0.52 rad in one step)
        QVERIFY2(largest < 0.1, qPrintable(QString::number(largest)));
        // the neurons went on from where they were
        QVERIFY(s.network().time() > 1.9 && s.network().time() < 2.1);
        cpg::NetworkSpec other = next;
        other.neurons.pop_back();
        QVERIFY_EXCEPTION_THROWN(s.replaceCpg(other), Error);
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
