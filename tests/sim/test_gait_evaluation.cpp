// Gait evaluation: distance and objective, failures, open parameters, the OFCalculator.
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"

#include <QtTest>

using namespace roombots;

namespace {

model::RobotConfig loadConfig(const char* name) {
    const auto r =
        model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + QLatin1String(name));
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return *r.config;
}

}  // namespace

class TestGaitEvaluation : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void distanceAndObjective() {
        const sim::GaitResult r = sim::evaluateGait(loadConfig("snake.xml"), 5.0);
        QVERIFY2(r.ok, qPrintable(r.error));
        QCOMPARE(r.duration, 5.0);
        QVERIFY(r.distance > 0);
        QCOMPARE(r.objective, 1.0 / (1.0 + r.distance));
        QVERIFY(std::abs(r.speed - r.distance / 5.0) < 1e-12);
        QCOMPARE(r.bodies, 5 * 4 - 4);
        QCOMPARE(r.joints, 15);
        QVERIFY(r.contactsMean > 0);
    }

    void measuresTheCentreOfMassPath() {
        // the distance is the horizontal displacement of the centre of mass between the end of
        // the settle time and the end
        model::RobotConfig c = loadConfig("snake.xml");
        c.simulation.settleTime = 1.0;
        Eigen::Vector3d atSettle, atEnd;
        const sim::GaitResult r = sim::evaluateGait(c, 3.0, [&](const sim::Simulation& s) {
            if (std::abs(s.time() - 1.0) < 1e-9)
                atSettle = s.centerOfMass();
            atEnd = s.centerOfMass();
        });
        QVERIFY(r.ok);
        QVERIFY(std::abs(r.distance - (atEnd - atSettle).head<2>().norm()) < 1e-12);
    }

    void trialsAreTheMeanOfTurnedStarts() {
        // trials 3: the same run from starts turned 0, 120 and 240 degrees, and their mean
        model::RobotConfig c = loadConfig("snake.xml");
        c.simulation.trials = 3;
        const sim::GaitResult r = sim::evaluateGait(c, 2.0);
        QVERIFY2(r.ok, qPrintable(r.error));
        QCOMPARE(static_cast<int>(r.trialDistances.size()), 3);
        double sum = 0;
        for (int k = 0; k < 3; ++k) {
            model::RobotConfig one = loadConfig("snake.xml");
            model::RootPose pose = one.design.rootPose();
            pose.yaw += 120.0 * k;
            QVERIFY(one.design.setRootPose(pose).ok());
            const sim::GaitResult single = sim::evaluateGait(one, 2.0);
            QVERIFY(single.ok);
            QCOMPARE(r.trialDistances[static_cast<size_t>(k)], single.distance);
            sum += single.distance;
        }
        QVERIFY(std::abs(r.distance - sum / 3) < 1e-12);
        QCOMPARE(r.objective, 1.0 / (1.0 + r.distance));
        QCOMPARE(r.duration, 2.0);

        // a failed trial fails the evaluation and says which
        model::RobotConfig high = loadConfig("single.xml");
        model::RootPose pose = high.design.rootPose();
        pose.z = 25;
        QVERIFY(high.design.setRootPose(pose).ok());
        high.simulation.trials = 2;
        const sim::GaitResult failed = sim::evaluateGait(high, 1.0);
        QVERIFY(!failed.ok);
        QVERIFY2(failed.error.contains(QStringLiteral("trial 1 of 2")), qPrintable(failed.error));
    }

    void openParametersChangeTheGait() {
        const model::RobotConfig c = loadConfig("quadruped.xml");
        const optim::ParameterSpace space = sim::parameterSpace(c);
        QCOMPARE(space.size(), 5);
        Eigen::VectorXd x = (space.lower() + space.upper()) / 2;
        const model::RobotConfig moved = sim::withParameters(c, x);
        QVERIFY(!(moved.design == c.design));
        const int leg = space.indexOf(QStringLiteral("leg_amplitude"));
        for (const auto& n : moved.design.network().neurons)
            if (n.module.startsWith(QStringLiteral("leg")))
                QCOMPARE(n.params.at(QStringLiteral("amplitude")).value, x[leg]);
        QVERIFY_EXCEPTION_THROWN(sim::withParameters(c, Eigen::VectorXd::Zero(2)), roombots::Error);
    }

    void calculatorIsDeterministic() {
        model::RobotConfig c = loadConfig("quadruped.xml");
        c.simulation.duration = 2.0;
        sim::GaitCalculator calc(c);
        const optim::ParameterSpace space = sim::parameterSpace(c);
        const Eigen::VectorXd x = space.lower() + 0.3 * (space.upper() - space.lower());
        const optim::Evaluation a = calc.evaluate(x);
        const optim::Evaluation b = calc.clone()->evaluate(x);
        QVERIFY(a.ok && b.ok);
        QCOMPARE(a.value, b.value);
        QVERIFY(a.value > 0 && a.value <= 1);
    }

    void invalidCpgIsAFailureNotACrash() {
        model::RobotConfig c = loadConfig("single.xml");
        auto net = c.design.network();
        net.neurons[0].params[QStringLiteral("frequency")].value = -1;
        QVERIFY(c.design.setNetwork(net).ok());  // the design accepts it; the CPG does not
        const sim::GaitResult r = sim::evaluateGait(c, 1.0);
        QVERIFY(!r.ok);
        QVERIFY2(r.error.contains(QStringLiteral("m0.j0")), qPrintable(r.error));
    }

    void instabilityIsAFailure() {
        // a robot dropped from far above the ground leaves the world's bounds: a failed
        // evaluation with its reason, not a crash and not a distance
        model::RobotConfig c = loadConfig("single.xml");
        model::RootPose pose = c.design.rootPose();
        pose.z = 25;
        QVERIFY(c.design.setRootPose(pose).ok());
        const sim::GaitResult r = sim::evaluateGait(c, 1.0);
        QVERIFY(!r.ok);
        QVERIFY2(r.error.contains(QStringLiteral("flew off")), qPrintable(r.error));
        QCOMPARE(r.distance, 0.0);
    }
};

QTEST_GUILESS_MAIN(TestGaitEvaluation)
#include "test_gait_evaluation.moc"
