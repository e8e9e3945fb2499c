// Gait evaluation: distance and objective, failures, open parameters, the OFCalculator.
#include "core/cpg/network.h"
#include "core/model/config_xml.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"

#include "tests/support/support.h"

#include <QtTest>

using namespace roombots;

namespace {

model::RobotConfig loadConfig(const char* name) {
    return testing::loadExample(QLatin1String(name));
}

// the single module rolling, with the CPG of `model`: "phase" as in the file but for m0.j2's
// amplitude of 1e308 deg, which overflows its filter's RK4 sums at the first step (the file
// reader allows 1e9 at most, a design in code anything finite); "hopf" with feedback 5/s, 1-deg
// amplitudes and m0.j1's servo 90 deg off its target, whose feedback rotation is far too fast
// for the 10-ms step (the Hopf guard counts K, not K (theta_m - Theta) / A) and blows up
model::RobotConfig runawayCpg(const QString& model, bool distributed) {
    model::RobotConfig c = loadConfig("single.xml");
    cpg::NetworkSpec net = c.design.network();
    if (model == QLatin1String("hopf")) {
        net.model = model;
        net.globals.clear();
        net.globals[QStringLiteral("feedback_gain")].value = 5;
        for (cpg::NeuronSpec& n : net.neurons) {
            n.params.clear();
            n.params[QStringLiteral("amplitude")].value = 1;
            for (cpg::LinkSpec& l : n.links) {
                l.params.clear();
                l.params[QStringLiteral("k")].value = 1;
            }
        }
        net.neurons[1].servoOffset = 90;
    } else {
        net.neurons[2].params[QStringLiteral("amplitude")] = cpg::ParamSpec{1e308, false, 0, 0, {}};
    }
    if (!c.design.setNetwork(net).ok())
        qFatal("the runaway CPG is not a valid design");
    c.simulation.settleTime = 0;
    c.simulation.settleAuto = false;
    if (distributed)
        c.simulation.cpg = model::CpgMode::Distributed;
    return c;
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

    void idleJointsDeflectionIsMeasured() {
        // the 0.25-Hz quadruped's idle servos (8 joints no neuron drives) give a little under
        // the walking robot's weight (0.022 rad in 5 s); held rigid they cannot, and ODE has
        // one hinge per driven joint only
        model::RobotConfig c = loadConfig("quadruped-optimized.xml");
        c.simulation.idleJoints = model::IdleJoints::Servo;
        const sim::GaitResult servo = sim::evaluateGait(c, 5.0);
        QVERIFY2(servo.ok, qPrintable(servo.error));
        QCOMPARE(servo.joints, 15);
        QVERIFY2(servo.idleDeflectionMax > 1e-3 && servo.idleDeflectionMax < 0.1,
                 qPrintable(QString::number(servo.idleDeflectionMax)));
        c.simulation.idleJoints = model::IdleJoints::Rigid;
        const sim::GaitResult rigid = sim::evaluateGait(c, 5.0);
        QVERIFY2(rigid.ok, qPrintable(rigid.error));
        QCOMPARE(rigid.joints, 7);
        QCOMPARE(rigid.bodies, 8);
        QCOMPARE(rigid.idleDeflectionMax, 0.0);
        // over trials: the largest of any trial
        c.simulation.idleJoints = model::IdleJoints::Servo;
        c.simulation.trials = 2;
        const sim::GaitResult two = sim::evaluateGait(c, 5.0);
        QVERIFY(two.ok);
        QVERIFY(two.idleDeflectionMax >= servo.idleDeflectionMax);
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

    void aRobustEvaluationIsTheMeanOverSeededPerturbedModels() {
        model::RobotConfig c = loadConfig("quadruped-optimized.xml");
        c.simulation.trials = 2;
        c.simulation.robustness = 3;
        c.simulation.robustnessSeed = 7;
        const sim::GaitResult r = sim::evaluateGait(c, 2.0);
        QVERIFY2(r.ok, qPrintable(r.error));
        QCOMPARE(static_cast<int>(r.trialDistances.size()), 6);  // 3 models x 2 trials
        double sum = 0;
        for (int k = 0; k < 3; ++k) {
            const model::RobotConfig p = sim::perturbedModel(c, k);
            // each perturbation within its documented range, the model evaluated plainly
            QCOMPARE(p.simulation.robustness, 0);
            QVERIFY(p.simulation.friction >= 0.7 * c.simulation.friction &&
                    p.simulation.friction <= 1.3 * c.simulation.friction);
            QVERIFY(p.simulation.contactStiffness >= c.simulation.contactStiffness / 3 &&
                    p.simulation.contactStiffness <= c.simulation.contactStiffness * 3);
            QVERIFY(p.servo.kp >= 0.8 * c.servo.kp && p.servo.kp <= 1.2 * c.servo.kp);
            QVERIFY(p.simulation.massScale >= 0.9 && p.simulation.massScale <= 1.1);
            const sim::GaitResult one = sim::evaluateGait(p, 2.0);
            QVERIFY(one.ok);
            sum += one.distance;
        }
        QVERIFY(std::abs(r.distance - sum / 3) < 1e-12);
        // the same seed, the same models and distance; another seed, others
        QCOMPARE(sim::evaluateGait(c, 2.0).distance, r.distance);
        QCOMPARE(sim::perturbationText(c, 1), sim::perturbationText(c, 1));
        model::RobotConfig other = c;
        other.simulation.robustnessSeed = 8;
        QVERIFY(sim::perturbationText(other, 0) != sim::perturbationText(c, 0));
        QVERIFY(sim::evaluateGait(other, 2.0).distance != r.distance);
        // the perturbed mass is the model's: a heavier robot weighs more in both engines
        model::RobotConfig heavy = c;
        heavy.simulation.massScale = 1.1;
        QVERIFY(std::abs(
                    sim::PhysicsModel::build(heavy.design, sim::rigidJoints(heavy), 1.1).totalMass -
                    1.1 * heavy.design.moduleCount() * model::kModuleMass) < 1e-9);
        // the file keeps the setting
        const model::ConfigReadResult back =
            model::parseConfig(model::writeConfig(c), QStringLiteral("robust.xml"));
        QVERIFY2(back.config, qPrintable(back.errorText()));
        QCOMPARE(back.config->simulation.robustness, 3);
        QCOMPARE(back.config->simulation.robustnessSeed, 7);
    }

    void convergenceStudyRunsTurnedStartsPerSetting() {
        // each setting's distances are the runs from starts turned 360/K degrees apart with
        // that time step and solver, whatever the file's trials; the same on 1 or 3 threads
        model::RobotConfig c = loadConfig("snake.xml");
        c.simulation.trials = 4;
        const std::vector<sim::SolverSetting> settings = {{0.002, 10}, {0.001, 20}};
        const std::vector<sim::SettingResult> rows =
            sim::runConvergenceStudy(c, settings, 2, 1, 0.5);
        QCOMPARE(static_cast<int>(rows.size()), 2);
        for (size_t s = 0; s < rows.size(); ++s) {
            QCOMPARE(static_cast<int>(rows[s].distances.size()), 2);
            QCOMPARE(rows[s].failures, 0);
            for (int h = 0; h < 2; ++h) {
                model::RobotConfig one = loadConfig("snake.xml");
                one.simulation.timeStep = settings[s].timeStep;
                one.simulation.solverIterations = settings[s].iterations;
                model::RootPose pose = one.design.rootPose();
                pose.yaw += 180.0 * h;
                QVERIFY(one.design.setRootPose(pose).ok());
                const sim::GaitResult r = sim::evaluateGait(one, 0.5);
                QVERIFY(r.ok);
                QCOMPARE(rows[s].distances[static_cast<size_t>(h)], r.distance);
            }
            const double mean = (rows[s].distances[0] + rows[s].distances[1]) / 2;
            QVERIFY(std::abs(rows[s].mean - mean) < 1e-12);
            // two samples: the standard error is half their difference
            QVERIFY(std::abs(rows[s].standardError -
                             std::abs(rows[s].distances[0] - rows[s].distances[1]) / 2) < 1e-12);
        }
        QCOMPARE(rows[1].relativeError, 0.0);
        QVERIFY(std::abs(rows[0].relativeError -
                         std::abs(rows[0].mean - rows[1].mean) / rows[1].mean) < 1e-12);
        // settings 2 ms / 10 and 1 ms / 20 are different experiments
        QVERIFY(rows[0].distances[0] != rows[1].distances[0]);

        int calls = 0, last = 0;
        const std::vector<sim::SettingResult> threaded =
            sim::runConvergenceStudy(c, settings, 2, 3, 0.5, [&](int done, int total) {
                ++calls;
                last = done;
                QCOMPARE(total, 4);
            });
        QCOMPARE(calls, 4);
        QCOMPARE(last, 4);
        for (size_t s = 0; s < rows.size(); ++s)
            QCOMPARE(threaded[s].distances, rows[s].distances);

        // a failed run is counted and named, and left out of the mean
        model::RobotConfig high = loadConfig("single.xml");
        model::RootPose pose = high.design.rootPose();
        pose.z = 25;
        QVERIFY(high.design.setRootPose(pose).ok());
        const std::vector<sim::SettingResult> failed =
            sim::runConvergenceStudy(high, {{0.002, 10}, {0.001, 10}}, 2, 1, 1.0);
        QCOMPARE(failed[0].failures, 2);
        QVERIFY(std::isnan(failed[0].distances[0]));
        QVERIFY2(failed[0].firstError.contains(QStringLiteral("flew off")),
                 qPrintable(failed[0].firstError));
    }

    void solverSettingsParse() {
        QString error;
        const auto s = sim::parseSolverSetting(QStringLiteral("0.5/160"), &error);
        QVERIFY(s);
        QCOMPARE(s->timeStep, 0.0005);
        QCOMPARE(s->iterations, 160);
        QCOMPARE(s->label(), QStringLiteral("0.5ms/160"));
        const auto exact = sim::parseSolverSetting(QStringLiteral("2/LCP"), &error);
        QVERIFY(exact);
        QCOMPARE(exact->iterations, 0);
        QCOMPARE(exact->label(), QStringLiteral("2ms/LCP"));
        for (const char* bad : {"1", "1/", "x/40", "1/40/2", "0/40", "1/0", "-1/40", "1/4.5"}) {
            QVERIFY2(!sim::parseSolverSetting(QLatin1String(bad), &error), bad);
            QVERIFY2(error.contains(QLatin1String(bad)), qPrintable(error));
        }
        // the default study: the file's setting, its step with 4x iterations, its step halved,
        // quartered with 4x iterations; for the exact solver, the step halved and quartered
        model::SimulationSettings file;
        file.timeStep = 0.002;
        file.solverIterations = 30;
        const std::vector<sim::SolverSetting> d = sim::defaultStudySettings(file);
        QCOMPARE(static_cast<int>(d.size()), 4);
        QVERIFY((d[0] == sim::SolverSetting{0.002, 30}));
        QVERIFY((d[1] == sim::SolverSetting{0.002, 120}));
        QVERIFY((d[2] == sim::SolverSetting{0.001, 30}));
        QVERIFY((d[3] == sim::SolverSetting{0.0005, 120}));
        file.solver = model::Solver::Exact;
        const std::vector<sim::SolverSetting> e = sim::defaultStudySettings(file);
        QCOMPARE(static_cast<int>(e.size()), 3);
        QVERIFY((e[1] == sim::SolverSetting{0.001, 0}));
        QVERIFY((e[2] == sim::SolverSetting{0.0005, 0}));
    }

    void verdictSplitsTheErrorIntoIterationsAndTimeStep() {
        auto row = [](double ms, int iterations, double mean) {
            sim::SettingResult r;
            r.setting = {ms / 1000, iterations};
            r.mean = mean;
            r.distances = {mean, mean};
            return r;
        };
        auto study = [](std::vector<sim::SettingResult> rows) {
            for (sim::SettingResult& r : rows)
                r.relativeError = std::abs(r.mean - rows.back().mean) / rows.back().mean;
            return rows;
        };
        // 1 ms / 40 walks 2.0 m, 1 ms / 160 1.92 m, 0.25 ms / 160 (the reference) 1.6 m
        const auto rows =
            study({row(1, 40, 2.0), row(1, 160, 1.92), row(0.5, 40, 1.8), row(0.25, 160, 1.6)});
        const sim::ConvergenceVerdict v = sim::convergenceVerdict(rows, 5);
        QVERIFY(!v.converged);
        QVERIFY(v.split);
        QVERIFY((v.between == sim::SolverSetting{0.001, 160}));
        QVERIFY(std::abs(v.iterationError - 0.08 / 1.6) < 1e-12);
        QVERIFY(std::abs(v.stepError - 0.32 / 1.6) < 1e-12);
        const QString report = sim::convergenceReport(rows, 5).trimmed();
        const QString verdict = report.section(QLatin1Char('\n'), -1);
        QVERIFY2(verdict.contains(QStringLiteral("not converged")), qPrintable(verdict));
        QVERIFY2(verdict.endsWith(
                     QStringLiteral("iterations 5.0% (to 1ms/160), time step 20.0% (1ms/160 to "
                                    "0.25ms/160)")),
                 qPrintable(verdict));
        // each row with the range of its runs, where they differ
        auto spread = rows;
        spread[0].distances = {1.7, std::nan(""), 3.4};
        const QString first = sim::convergenceReport(spread, 5).section(QLatin1Char('\n'), 0, 0);
        QVERIFY2(first.contains(QStringLiteral("runs 1.700 to 3.400 m")), qPrintable(first));
        QVERIFY2(!report.contains(QStringLiteral("runs ")), qPrintable(report));
        // without a setting at the first one's step and the reference's iterations, no split
        const auto plain = study({row(1, 40, 2.0), row(0.5, 40, 1.8), row(0.25, 160, 1.6)});
        QVERIFY(!sim::convergenceVerdict(plain, 5).split);
        QVERIFY(!sim::convergenceReport(plain, 5).contains(QStringLiteral("time step")));
        // nor when a run failed
        auto failed = rows;
        failed[1].failures = 1;
        QVERIFY(!sim::convergenceVerdict(failed, 5).split);
    }

    void openParametersChangeTheGait() {
        const model::RobotConfig c = loadConfig("quadruped.xml");
        const optim::ParameterSpace space = model::parameterSpace(c);
        QCOMPARE(space.size(), 5);
        Eigen::VectorXd x = (space.lower() + space.upper()) / 2;
        const model::RobotConfig moved = model::withParameters(c, x);
        QVERIFY(!(moved.design == c.design));
        const int leg = space.indexOf(QStringLiteral("leg_amplitude"));
        for (const auto& n : moved.design.network().neurons)
            if (n.module.startsWith(QStringLiteral("leg")))
                QCOMPARE(n.params.at(QStringLiteral("amplitude")).value, x[leg]);
        QVERIFY_EXCEPTION_THROWN(model::withParameters(c, Eigen::VectorXd::Zero(2)),
                                 roombots::Error);
    }

    void calculatorIsDeterministic() {
        model::RobotConfig c = loadConfig("quadruped.xml");
        c.simulation.duration = 2.0;
        sim::GaitCalculator calc(c);
        const optim::ParameterSpace space = model::parameterSpace(c);
        const Eigen::VectorXd x = space.lower() + 0.3 * (space.upper() - space.lower());
        const optim::Evaluation a = calc.evaluate(x);
        const optim::Evaluation b = calc.clone()->evaluate(x);
        QVERIFY(a.ok && b.ok);
        QCOMPARE(a.value, b.value);
        QVERIFY(a.value > 0 && a.value <= 1);
    }

    // settle_time="auto": a module dropped tilted from 30 cm, its CPG still, tumbles before it
    // rests; from rest it has not walked at all
    void fallingIsNotWalking() {
        model::RobotConfig config = loadConfig("single");
        cpg::NetworkSpec still = config.design.network();
        for (cpg::NeuronSpec& n : still.neurons)
            n.params[QStringLiteral("amplitude")].value = 0;
        QVERIFY(config.design.setNetwork(still).ok());
        model::RootPose pose = config.design.rootPose();
        pose.z += 0.3;
        pose.roll += 50;
        pose.pitch += 20;
        config.design.setRootPose(pose);
        config.simulation.duration = 2;
        config.simulation.settleAuto = false;
        const sim::GaitResult fromDrop = sim::evaluateGait(config);
        config.simulation.settleAuto = true;
        const sim::GaitResult fromRest = sim::evaluateGait(config);
        QVERIFY2(fromDrop.ok && fromRest.ok, qPrintable(fromDrop.error + fromRest.error));
        QVERIFY2(fromDrop.distance > 0.01, qPrintable(QString::number(fromDrop.distance)));
        QVERIFY2(fromRest.distance < 0.002, qPrintable(QString::number(fromRest.distance)));
        // it fell and rolled for a while, then rested; the gait ran its whole duration
        QVERIFY(fromRest.restTime > 0.25 && fromRest.restTime <= model::kMaxRestTime);
        QCOMPARE(fromRest.duration, 2.0);
        QCOMPARE(fromDrop.restTime, 0.0);
        // held still, it is at rest when the gait starts
        sim::Simulation s(config);
        sim::comeToRest(s);
        QVERIFY(s.maxBodySpeed() < 0.005);
        QCOMPARE(s.network().time(), 0.0);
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

    // a CPG whose state is no longer a number ends the run at once, naming the neuron and the
    // simulated time: a failure without a distance (it used to drive the servos with NaN
    // targets and report one), for both models, central or distributed
    void aCpgThatIsNoLongerANumberEndsTheRunNamingTheNeuronAndTime_data() {
        QTest::addColumn<QString>("model");
        QTest::addColumn<bool>("distributed");
        QTest::addColumn<QString>("says");
        const QString phase = QStringLiteral(
            "the CPG failed at t = 0.01 s: neuron 'm0.j2': its state is no longer a finite number");
        const QString hopf = QStringLiteral(
            "the CPG failed at t = 0.03 s: neuron 'm0.j1': its state is no longer a finite number");
        QTest::newRow("phase") << "phase" << false << phase;
        QTest::newRow("phase, distributed") << "phase" << true << phase;
        QTest::newRow("hopf") << "hopf" << false << hopf;
        QTest::newRow("hopf, distributed") << "hopf" << true << hopf;
    }
    void aCpgThatIsNoLongerANumberEndsTheRunNamingTheNeuronAndTime() {
        QFETCH(QString, model);
        QFETCH(bool, distributed);
        QFETCH(QString, says);
        const model::RobotConfig c = runawayCpg(model, distributed);
        const sim::GaitResult r = sim::evaluateGait(c, 1.0);
        QVERIFY(!r.ok);
        QVERIFY2(r.error.startsWith(says), qPrintable(r.error));
        QCOMPARE(r.distance, 0.0);
        QVERIFY(r.trialDistances.empty());
        // the simulation stopped there, its servos at their last finite targets
        sim::Simulation s(c);
        QCOMPARE(s.distributedNetwork() != nullptr, distributed);
        for (int k = 0; k < 100 && !s.instability(); ++k)
            s.step();
        QVERIFY(s.instability());
        QCOMPARE(*s.instability(), r.error);
        QCOMPARE(s.unstableNeuron(), says.section(QLatin1Char('\''), 1, 1));
        // (the failed step did not advance the time)
        QVERIFY(says.contains(QStringLiteral("t = %1 s").arg(s.time() + s.controlStep())));
        for (const sim::ServoState& servo : s.servos())
            QVERIFY(std::isfinite(servo.target));
        // what validate runs: at the neuron, not blamed on the physics
        const auto problem = sim::preflight(c);
        QVERIFY(problem);
        QCOMPARE(problem->message, r.error);
        QCOMPARE(problem->subject, s.unstableNeuron());
        QVERIFY(!problem->physical);
    }

    // a neuron too stiff for the control step even in 1000 RK4 sub-steps is refused before
    // the simulation runs, naming it and the largest value that works, which runs
    void aNeuronTooStiffForTheControlStepIsRefusedBeforeItRuns() {
        for (const bool distributed : {false, true}) {
            model::RobotConfig c = loadConfig("single.xml");
            if (distributed)
                c.simulation.cpg = model::CpgMode::Distributed;
            cpg::NetworkSpec net = c.design.network();
            net.neurons[1].params[QStringLiteral("a_r")].value = 1e6;
            QVERIFY(c.design.setNetwork(net).ok());
            try {
                sim::Simulation s(c);
                QFAIL("built");
            } catch (const Error& e) {
                QCOMPARE(e.subject(), QStringLiteral("m0.j1"));
                QVERIFY2(e.message().startsWith(QStringLiteral(
                             "neuron 'm0.j1': a_r 1e+06 is too stiff for the CPG step of 0.01 s")),
                         qPrintable(e.message()));
                QVERIFY2(e.message().endsWith(QStringLiteral("at most 100000")),
                         qPrintable(e.message()));
            }
            const sim::GaitResult refused = sim::evaluateGait(c, 1.0);
            QVERIFY(!refused.ok);
            QVERIFY(refused.trialDistances.empty());
            const auto problem = sim::preflight(c);
            QVERIFY(problem && problem->subject == QLatin1String("m0.j1") && !problem->physical);
            // at most 100000: 1000 sub-steps, and a gait
            net.neurons[1].params[QStringLiteral("a_r")].value = 100000;
            QVERIFY(c.design.setNetwork(net).ok());
            const sim::GaitResult r = sim::evaluateGait(c, 1.0);
            QVERIFY2(r.ok, qPrintable(r.error));
            QVERIFY(std::isfinite(r.distance) && r.distance > 0);
        }
    }
};

QTEST_GUILESS_MAIN(TestGaitEvaluation)
#include "test_gait_evaluation.moc"
