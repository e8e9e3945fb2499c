// The optimization session every front end shares: the same settings and seed give the same
// run on 1 or 2 threads, in the caller's thread or the session's own; a pause holds, is left
// out of the rate and ends in the unpaused run; stop cancels; a checkpoint resumes to the
// uninterrupted run; bad settings are refused naming them; a gait session writes the best
// configuration and checks it from starts; a checkpoint that cannot be written ends the run
// with an error.
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/optim/test_functions.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/optimization_session.h"

#include <QElapsedTimer>
#include <QTemporaryDir>
#include <QtTest>
#include <chrono>
#include <thread>

using namespace roombots;
using sim::OptimizationSession;
using sim::SessionSettings;
using sim::SessionState;

namespace {

// the sphere in 4 dimensions, each evaluation taking a few milliseconds
class SlowSphere : public optim::OFCalculator {
public:
    explicit SlowSphere(int sleepMs = 3) : sleepMs_(sleepMs) {}
    optim::Evaluation evaluate(const Eigen::VectorXd& x) override {
        std::this_thread::sleep_for(std::chrono::milliseconds(sleepMs_));
        return sphere_.evaluate(x);
    }
    bool threadSafe() const override { return true; }

private:
    int sleepMs_;
    optim::TestFunction sphere_ = optim::TestFunction::byName(QStringLiteral("sphere"), 4);
};

sim::OptimizationProblem sphereProblem(int sleepMs = 3) {
    sim::OptimizationProblem p;
    p.space = optim::ParameterSpace::box(4, -5.0, 5.0);
    p.objective = std::make_shared<SlowSphere>(sleepMs);
    return p;
}

SessionSettings psoSettings(int iterations, int threads) {
    SessionSettings s;
    s.algorithm = QStringLiteral("pso");
    s.settings[QStringLiteral("swarm_size")] = QStringLiteral("6");
    s.iterations = iterations;
    s.threads = threads;
    s.seed = 7;
    return s;
}

// the log of a session run to its end in this thread
std::vector<optim::LogRow> runToEnd(sim::OptimizationProblem problem, const SessionSettings& s) {
    OptimizationSession session(std::move(problem), s);
    const sim::SessionResult r = session.run();
    if (!r.error.isEmpty())
        qWarning("%s", qPrintable(r.error));
    return session.optimizer().log();
}

// an objective whose every evaluation fails
class AlwaysFails : public optim::OFCalculator {
public:
    optim::Evaluation evaluate(const Eigen::VectorXd&) override {
        return optim::Evaluation::failure(QStringLiteral("the robot fell apart"));
    }
    bool threadSafe() const override { return true; }
};

// the quadruped with evaluations of 0.5 s
model::RobotConfig shortQuadruped() {
    auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    r.config->simulation.duration = 0.5;
    return *r.config;
}

}  // namespace

class TestOptimizationSession : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // the same settings and seed: the same log on 1 and 2 threads
    void oneThreadOrTwoSameLog() {
        const auto one = runToEnd(sphereProblem(), psoSettings(5, 1));
        const auto two = runToEnd(sphereProblem(), psoSettings(5, 2));
        QCOMPARE(one.size(), size_t(5));
        QCOMPARE(two.size(), one.size());
        for (size_t i = 0; i < one.size(); ++i)
            QVERIFY2(one[i] == two[i], qPrintable(QString::number(i)));
        QVERIFY(one.back().best <= one.front().best);
    }

    // start(): the run goes on in the session's thread while this thread's event loop runs,
    // its signals arrive here, and the run is the one run() gives
    void startRunsInItsThreadToTheSameLog() {
        const auto expected = runToEnd(sphereProblem(), psoSettings(8, 2));
        OptimizationSession session(sphereProblem(), psoSettings(8, 2));
        // (receivers in this thread: the signals come queued)
        int rows = 0, finished = 0, ticks = 0, ticksAtFirstRow = -1;
        bool otherThread = false;
        QList<SessionState> states;
        QTimer timer;
        connect(&timer, &QTimer::timeout, [&ticks] { ++ticks; });
        timer.start(2);
        connect(&session, &OptimizationSession::iterationCompleted, this, [&] {
            if (ticksAtFirstRow < 0)
                ticksAtFirstRow = ticks;
            ++rows;
            otherThread = otherThread || QThread::currentThread() != qApp->thread();
        });
        connect(&session, &OptimizationSession::stateChanged, this,
                [&states](SessionState s) { states << s; });
        connect(&session, &OptimizationSession::finished, this, [&finished] { ++finished; });
        session.start();
        QVERIFY(session.isActive());
        QCOMPARE(session.state(), SessionState::Running);
        QTRY_COMPARE_WITH_TIMEOUT(finished, 1, 60000);
        QVERIFY(!session.isActive());
        QCOMPARE(session.state(), SessionState::Finished);
        QCOMPARE(rows, 8);
        QVERIFY(!otherThread);
        QVERIFY(ticks > ticksAtFirstRow);
        const auto& log = session.optimizer().log();
        QCOMPARE(log.size(), expected.size());
        for (size_t i = 0; i < log.size(); ++i)
            QVERIFY(log[i] == expected[i]);
        // a function has no gait to check: running, then finished
        QCOMPARE(states, (QList<SessionState>{SessionState::Running, SessionState::Finished}));
        QCOMPARE(session.result()->run.stopReason, QStringLiteral("iterations"));
    }

    // progress: the rate of this session's evaluations and the time left to the last iteration
    void progressHasTheRateAndTimeLeft() {
        OptimizationSession session(sphereProblem(), psoSettings(4, 1));
        std::vector<sim::SessionProgress> seen;
        connect(&session, &OptimizationSession::iterationCompleted,
                [&seen](const sim::SessionProgress& p) { seen.push_back(p); });
        session.run();
        QCOMPARE(seen.size(), size_t(4));
        for (const sim::SessionProgress& p : seen) {
            QCOMPARE(p.plannedIterations, 4);
            QVERIFY(p.evaluationsPerSecond > 0);
            QVERIFY(p.seconds > 0);
            QVERIFY(p.secondsLeft >= 0);
        }
        // the rate is the evaluations over the seconds; nothing is left at the end
        const sim::SessionProgress& last = seen.back();
        QCOMPARE(last.secondsLeft, 0.0);
        QVERIFY(qAbs(last.evaluationsPerSecond * last.seconds - 24) < 1e-6);
        QVERIFY(seen.front().secondsLeft > 0);
    }

    // without an iteration limit the evaluation budget tells the time left
    void aBudgetGivesTheTimeLeft() {
        SessionSettings s = psoSettings(0, 1);
        s.budget = 24;
        OptimizationSession session(sphereProblem(), s);
        std::vector<sim::SessionProgress> seen;
        connect(&session, &OptimizationSession::iterationCompleted,
                [&seen](const sim::SessionProgress& p) { seen.push_back(p); });
        session.run();
        QCOMPARE(seen.size(), size_t(4));
        QCOMPARE(seen.front().plannedIterations, 0);
        QVERIFY(seen.front().secondsLeft > 0);
        // 18 evaluations left after the first 6, at the rate so far
        QVERIFY(qAbs(seen.front().secondsLeft * seen.front().evaluationsPerSecond - 18) < 1e-6);
        QCOMPARE(seen.back().secondsLeft, 0.0);
    }

    // a pause holds (no iteration while it does), is left out of the session's time, and the
    // continued run ends as the unpaused one
    void pauseHoldsAndContinuesToTheSameRun() {
        const auto expected = runToEnd(sphereProblem(), psoSettings(12, 2));
        OptimizationSession session(sphereProblem(), psoSettings(12, 2));
        int finished = 0, rows = 0;
        bool held = false;
        connect(&session, &OptimizationSession::finished, this, [&finished] { ++finished; });
        connect(&session, &OptimizationSession::iterationCompleted, this, [&rows] { ++rows; });
        connect(&session, &OptimizationSession::stateChanged, this, [&held](SessionState s) {
            if (s == SessionState::Paused)
                held = true;
        });
        connect(&session, &OptimizationSession::iterationCompleted,
                [&session](const sim::SessionProgress& p) {
                    if (p.row.iteration == 2)
                        session.pause();
                });
        QElapsedTimer wall;
        wall.start();
        session.start();
        QTRY_VERIFY_WITH_TIMEOUT(held, 60000);
        QCOMPARE(session.state(), SessionState::Paused);
        QElapsedTimer paused;
        paused.start();
        const int rowsAtPause = rows;
        QVERIFY(rowsAtPause >= 2 && rowsAtPause < 12);
        QTest::qWait(600);
        QCOMPARE(rows, rowsAtPause);
        const double pausedSeconds = static_cast<double>(paused.elapsed()) / 1000.0;
        session.continueRun();
        QCOMPARE(session.state(), SessionState::Running);
        QTRY_COMPARE_WITH_TIMEOUT(finished, 1, 60000);
        const auto& log = session.optimizer().log();
        QCOMPARE(log.size(), expected.size());
        for (size_t i = 0; i < log.size(); ++i)
            QVERIFY(log[i] == expected[i]);
        // the session's time does not count the pause (it held at least as long as seen here)
        const double total = static_cast<double>(wall.elapsed()) / 1000.0;
        QVERIFY2(session.result()->wallTime <= total - pausedSeconds + 1e-3,
                 qPrintable(QStringLiteral("%1 s of %2 s, paused %3 s")
                                .arg(session.result()->wallTime)
                                .arg(total)
                                .arg(pausedSeconds)));
    }

    // stop: the run ends cancelled, early, with no error
    void stopCancelsTheRun() {
        OptimizationSession session(sphereProblem(), psoSettings(100000, 2));
        std::optional<sim::SessionResult> result;
        connect(&session, &OptimizationSession::finished, this,
                [&result](const sim::SessionResult& r) { result = r; });
        connect(&session, &OptimizationSession::iterationCompleted,
                [&session](const sim::SessionProgress& p) {
                    if (p.row.iteration == 3)
                        session.stop();
                });
        session.start();
        QTRY_VERIFY_WITH_TIMEOUT(result.has_value(), 60000);
        const sim::SessionResult r = *result;
        QVERIFY(r.run.cancelled);
        QCOMPARE(r.run.stopReason, QStringLiteral("cancelled"));
        QVERIFY(r.error.isEmpty());
        QVERIFY(session.optimizer().iteration() < 100000);
        QVERIFY(r.hasBest());
    }

    // a run stopped with a checkpoint resumes to the run that was never interrupted
    void checkpointResumesToTheUninterruptedRun() {
        QTemporaryDir dir;
        const QString checkpoint = dir.filePath(QStringLiteral("run.ckpt"));
        const auto expected = runToEnd(sphereProblem(), psoSettings(7, 2));
        {
            SessionSettings s = psoSettings(7, 2);
            s.checkpointPath = checkpoint;
            OptimizationSession first(sphereProblem(), s);
            connect(&first, &OptimizationSession::iterationCompleted,
                    [&first](const sim::SessionProgress& p) {
                        if (p.row.iteration == 3)
                            first.stop();
                    });
            QVERIFY(first.run().run.cancelled);
        }
        SessionSettings s;
        s.resumePath = checkpoint;
        s.threads = 1;
        OptimizationSession resumed(sphereProblem(), s);
        // the earlier rows are there before the run
        QVERIFY(resumed.optimizer().log().size() >= 3);
        const sim::SessionResult r = resumed.run();
        QVERIFY(!r.run.cancelled);
        const auto& log = resumed.optimizer().log();
        QCOMPARE(log.size(), expected.size());
        for (size_t i = 0; i < log.size(); ++i)
            QVERIFY2(log[i] == expected[i], qPrintable(QString::number(i)));
    }

    // bad settings and checkpoints are refused at once, naming what is wrong
    void badSettingsAreRefusedNamingThem() {
        auto refused = [](const SessionSettings& s, const QString& expected) {
            try {
                OptimizationSession session(sphereProblem(), s);
            } catch (const Error& e) {
                return e.message().contains(expected);
            }
            return false;
        };
        SessionSettings s = psoSettings(3, 1);
        s.algorithm = QStringLiteral("annealing");
        QVERIFY(refused(s, QStringLiteral("annealing")));
        s = psoSettings(3, 1);
        s.settings[QStringLiteral("swarm_size")] = QStringLiteral("many");
        QVERIFY(refused(s, QStringLiteral("swarm_size")));
        s = psoSettings(3, 1);
        s.resumePath = QStringLiteral("/nonexistent/run.ckpt");
        QVERIFY(refused(s, QStringLiteral("/nonexistent/run.ckpt")));

        // a checkpoint of another space
        QTemporaryDir dir;
        SessionSettings other = psoSettings(1, 1);
        other.checkpointPath = dir.filePath(QStringLiteral("other.ckpt"));
        sim::OptimizationProblem three = sphereProblem();
        three.space = optim::ParameterSpace::box(3, -5.0, 5.0);
        three.objective = std::make_shared<optim::TestFunction>(
            optim::TestFunction::byName(QStringLiteral("sphere"), 3));
        OptimizationSession(three, other).run();
        s = psoSettings(3, 1);
        s.resumePath = other.checkpointPath;
        QVERIFY(refused(s, QStringLiteral("another parameter space")));
    }

    // a run without one successful evaluation has no best: an error naming why, not a best
    // made of the lower bounds
    void everyEvaluationFailedIsAnError() {
        sim::OptimizationProblem p = sphereProblem();
        p.objective = std::make_shared<AlwaysFails>();
        OptimizationSession session(p, psoSettings(2, 1));
        const sim::SessionResult r = session.run();
        QVERIFY(!r.hasBest());
        QVERIFY2(r.error.contains(QStringLiteral("every evaluation failed (12 evaluations)")),
                 qPrintable(r.error));
        QVERIFY2(r.error.contains(QStringLiteral("the robot fell apart")), qPrintable(r.error));
        QVERIFY(!r.starts);
    }

    // a gait's checkpoint resumes only on the objective it was made for; --iterations on
    // resume extends the run to the uninterrupted longer run
    void aCheckpointIsBoundToItsObjective() {
        QTemporaryDir dir;
        const QString checkpoint = dir.filePath(QStringLiteral("gait.ckpt"));
        model::RobotConfig config = shortQuadruped();
        config.simulation.duration = 0.2;
        SessionSettings s;
        s.settings[QStringLiteral("swarm_size")] = QStringLiteral("6");
        s.iterations = 1;
        s.threads = 2;
        s.checkStarts = 0;
        s.checkpointPath = checkpoint;
        QVERIFY(OptimizationSession(sim::gaitProblem(config), s).run().error.isEmpty());
        // another duration, another servo gain: refused, naming both
        model::RobotConfig other = config;
        other.simulation.duration = 0.3;
        other.servo.kp = 20;
        SessionSettings resume;
        resume.resumePath = checkpoint;
        resume.threads = 2;
        resume.checkStarts = 0;
        try {
            OptimizationSession refused(sim::gaitProblem(other), resume);
            QFAIL("resumed on another objective");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(QStringLiteral("duration 0.2 -> 0.3")),
                     qPrintable(e.message()));
            QVERIFY2(e.message().contains(QStringLiteral("servo_kp 10 -> 20")),
                     qPrintable(e.message()));
            // (the file's hash changes with them: the same design is not said to differ)
            QVERIFY2(!e.message().contains(QStringLiteral("the design")), qPrintable(e.message()));
        }
        // another robot (a servo offset) with the same settings and space: another design
        model::RobotConfig moved = config;
        cpg::NetworkSpec network = moved.design.network();
        network.neurons.front().servoOffset += 5;
        QVERIFY(moved.design.setNetwork(network).ok());
        try {
            OptimizationSession refused(sim::gaitProblem(moved), resume);
            QFAIL("resumed on another design");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(QStringLiteral("the design")), qPrintable(e.message()));
        }
        // the open parameters' current values are not the objective: accepted
        const model::RobotConfig tuned =
            model::withParameters(config, model::parameterSpace(config).upper());
        OptimizationSession same(sim::gaitProblem(tuned), resume);
        QCOMPARE(same.optimizer().iteration(), qint64(1));
        // the finished run goes on to 2 iterations, as a 2-iteration run would
        resume.resumeIterations = 2;
        OptimizationSession extended(sim::gaitProblem(config), resume);
        QVERIFY(extended.run().error.isEmpty());
        QCOMPARE(extended.optimizer().iteration(), qint64(2));
        SessionSettings two = s;
        two.iterations = 2;
        two.checkpointPath.clear();
        OptimizationSession straight(sim::gaitProblem(config), two);
        QVERIFY(straight.run().error.isEmpty());
        QVERIFY(straight.optimizer().log() == extended.optimizer().log());
        // fewer iterations than done: refused
        resume.resumeIterations = 1;
        resume.resumePath = checkpoint;
        SessionSettings ck = s;
        ck.iterations = 2;
        OptimizationSession(sim::gaitProblem(config), ck).run();
        try {
            OptimizationSession refused(sim::gaitProblem(config), resume);
            QFAIL("went back to fewer iterations");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(QStringLiteral("below the 2 iterations")),
                     qPrintable(e.message()));
        }
    }

    // a checkpoint that cannot be written ends the run with the reason, and nothing else
    void unwritableCheckpointEndsWithAnError() {
        SessionSettings s = psoSettings(5, 1);
        s.checkpointPath = QStringLiteral("/nonexistent/folder/run.ckpt");
        OptimizationSession session(sphereProblem(), s);
        const sim::SessionResult r = session.run();
        QVERIFY2(r.error.contains(QStringLiteral("/nonexistent/folder/run.ckpt")),
                 qPrintable(r.error));
        QCOMPARE(session.state(), SessionState::Finished);
        QVERIFY(session.optimizer().iteration() <= 1);
    }

    // a gait: the best written as a valid configuration and checked from K starts, the first
    // of which is the optimizer's own run
    void gaitSessionWritesAndChecksTheBest() {
        QTemporaryDir dir;
        const model::RobotConfig config = shortQuadruped();
        SessionSettings s;
        s.settings[QStringLiteral("swarm_size")] = QStringLiteral("5");
        s.iterations = 2;
        s.threads = 2;
        s.checkStarts = 2;
        s.outputPath = dir.filePath(QStringLiteral("best.xml"));
        OptimizationSession session(sim::gaitProblem(config), s);
        QList<SessionState> states;
        connect(&session, &OptimizationSession::stateChanged,
                [&states](SessionState st) { states << st; });
        const sim::SessionResult r = session.run();
        QVERIFY2(r.error.isEmpty(), qPrintable(r.error));
        QCOMPARE(states, (QList<SessionState>{SessionState::Running, SessionState::Checking,
                                              SessionState::Finished}));
        QVERIFY(r.hasBest());
        QVERIFY(r.starts.has_value());
        QCOMPARE(r.starts->runs.distances.size(), size_t(2));
        QVERIFY(qAbs(r.starts->runs.distances.front() - (1.0 / r.run.bestValue - 1.0)) < 1e-9);

        // the file: the configuration with the best parameters
        const auto written = model::readConfigFile(s.outputPath);
        QVERIFY2(written.config, qPrintable(written.errorText()));
        QCOMPARE(written.config->design,
                 model::withParameters(config, r.run.bestParameters).design);

        // no check when asked for none, and none for a design without open parameters
        s.checkStarts = 0;
        s.outputPath.clear();
        OptimizationSession unchecked(sim::gaitProblem(config), s);
        QVERIFY(!unchecked.run().starts.has_value());
        const auto single =
            model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"));
        QVERIFY(single.config);
        model::RobotConfig closed = *single.config;
        closed.design.network() = cpg::NetworkSpec();
        QVERIFY_EXCEPTION_THROWN(sim::gaitProblem(closed), Error);
    }
};

QTEST_MAIN(TestOptimizationSession)
#include "test_optimization_session.moc"
