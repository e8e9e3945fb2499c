// The optimization view driven as a user drives it: a short PSO run (5 particles) on the quadruped
// with 1-s evaluations fills the chart while the event loop keeps running; Stop stops it; a
// paused run stops growing and, continued, ends as an unpaused one; a run stopped with a
// checkpoint resumes where it stopped; "Apply best" is one undoable edit and "Watch best gait"
// plays the best parameters in the simulation view.
#include "core/model/config_xml.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/optimization_panel.h"
#include "widgets/simulation_panel.h"

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtCharts/QLineSeries>
#include <QtTest>

using namespace roombots;
using widgets::MainWindow;
using widgets::OptimizationPanel;

namespace {

// generous safety net for runs on a loaded machine [ms]
constexpr int kRunTimeout = 240000;

// opens the quadruped with evaluations of 1 s and sets up a small PSO run
void setUp(MainWindow& w, int iterations) {
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    QVERIFY(r.config);
    model::RobotConfig config = *r.config;
    config.simulation.duration = 1.0;
    w.document()->reset(config, QString());
    OptimizationPanel* opt = w.optimizationPanel();
    opt->algorithmBox()->setCurrentText(QStringLiteral("pso"));
    QVERIFY(opt->setSetting(QStringLiteral("swarm_size"), QStringLiteral("5")));
    opt->iterationsBox()->setValue(iterations);
    opt->threadsBox()->setValue(2);
}

}  // namespace

class TestOptimizationPanel : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    // the settings table holds the algorithm's settings, without the ones the panel sets
    void settingsComeFromTheAlgorithm() {
        MainWindow w;
        setUp(w, 2);
        OptimizationPanel* opt = w.optimizationPanel();
        opt->algorithmBox()->setCurrentText(QStringLiteral("cmaes"));
        QStringList names;
        for (int row = 0; row < opt->settingsTable()->rowCount(); ++row)
            names << opt->settingsTable()->item(row, 0)->text();
        QVERIFY(!names.contains(QStringLiteral("swarm_size")));
        QVERIFY(!names.contains(QStringLiteral("max_iterations")));
        opt->algorithmBox()->setCurrentText(QStringLiteral("pso"));
        QVERIFY(opt->setSetting(QStringLiteral("swarm_size"), QStringLiteral("5")));
        // an invalid value is refused with a message naming it
        QVERIFY(opt->setSetting(QStringLiteral("swarm_size"), QStringLiteral("many")));
        QVERIFY(!opt->start());
        QVERIFY(!opt->isRunning());
        QVERIFY2(opt->lastError().contains(QStringLiteral("swarm_size")),
                 qPrintable(opt->lastError()));
    }

    // a short run fills the chart while the event loop runs; apply best is undoable
    void shortRunFillsTheChartAndAppliesTheBest() {
        MainWindow w;
        setUp(w, 3);
        OptimizationPanel* opt = w.optimizationPanel();
        QSignalSpy rows(opt, &OptimizationPanel::iterationShown);
        QSignalSpy finished(opt, &OptimizationPanel::runFinished);
        // a timer of the GUI thread counts its ticks during the run; rows shown while the
        // run goes on are live updates
        int ticks = 0;
        QTimer timer;
        connect(&timer, &QTimer::timeout, [&ticks] { ++ticks; });
        timer.start(5);
        int liveRows = 0;
        connect(opt, &OptimizationPanel::iterationShown, [&liveRows, opt] {
            if (opt->isRunning())
                ++liveRows;
        });

        opt->startButton()->click();
        QVERIFY(opt->isRunning());
        QVERIFY(!opt->startButton()->isEnabled());
        QVERIFY(opt->stopButton()->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(opt->bestSeries()->count() >= 1, kRunTimeout);
        const int ticksAtFirstRow = ticks;
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout);
        QVERIFY(!opt->isRunning());
        QVERIFY(!opt->wasCancelled());
        QCOMPARE(opt->stopReason(), QStringLiteral("iterations"));

        // one point per iteration, the best never worse, the loop ran meanwhile
        QCOMPARE(rows.count(), 3);
        QCOMPARE(opt->bestSeries()->count(), 3);
        QCOMPARE(opt->meanSeries()->count(), 3);
        for (int i = 0; i < 3; ++i)
            QCOMPARE(opt->bestSeries()->at(i).x(), double(i + 1));
        QVERIFY(opt->bestSeries()->at(2).y() <= opt->bestSeries()->at(0).y());
        QVERIFY(ticksAtFirstRow > 0);
        QCOMPARE(liveRows, 3);
        QVERIFY(opt->progressLabel()->text().contains(QStringLiteral("evaluations/s")));
        // the last row's evaluations, and its best as the distance it stands for
        const optim::LogRow& last = opt->rows().back();
        const QString text = opt->progressLabel()->text();
        QVERIFY2(text.contains(QStringLiteral("(%1 evaluations)").arg(last.evaluations)),
                 qPrintable(text));
        QVERIFY2(text.contains(QStringLiteral("(%1 m)").arg(1.0 / last.best - 1.0, 0, 'f', 3)),
                 qPrintable(text));

        // the best gait checked from 8 starts, as `roombots optimize` does: the same runs
        const model::RobotConfig bestConfig =
            model::withParameters(w.document()->config(), opt->bestParameters());
        const auto check = sim::checkFromStarts(bestConfig, 8, 1);
        QVERIFY(check);
        QVERIFY(opt->startsLabel()->isVisibleTo(opt));
        QVERIFY2(opt->startsLabel()->text().contains(check->summary()),
                 qPrintable(opt->startsLabel()->text()));
        QCOMPARE(opt->startsLabel()->text().contains(QStringLiteral("depends on its start")),
                 check->dependsOnStart);
        // and in the other engine, from the same starts
        const auto other = sim::checkFromStarts(sim::otherEngine(bestConfig), 8, 1);
        QVERIFY(other && other->runs.failures == 0);
        QVERIFY2(opt->startsLabel()->text().startsWith(QStringLiteral("Best gait in ODE")) &&
                     opt->startsLabel()->text().contains(
                         QStringLiteral("; in MuJoCo %1 m").arg(other->runs.mean, 0, 'f', 3)),
                 qPrintable(opt->startsLabel()->text()));

        // the best parameters in the table
        const int n = model::parameterSpace(w.document()->config()).size();
        QCOMPARE(opt->bestTable()->rowCount(), n);
        QCOMPARE(opt->bestTable()->item(0, 0)->text(), opt->parameterNames().first());
        QCOMPARE(opt->bestParameters().size(), n);

        // apply best: the design takes the parameters, and undo brings it back
        const model::RobotDesign before = w.document()->design();
        QVERIFY(opt->applyButton()->isEnabled());
        opt->applyButton()->click();
        QVERIFY(!(w.document()->design() == before));
        const model::RobotConfig expected =
            model::withParameters(w.document()->config(), opt->bestParameters());
        QCOMPARE(w.document()->design(), expected.design);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        w.document()->undoStack()->undo();
        QCOMPARE(w.document()->design(), before);
        w.document()->undoStack()->redo();
        QCOMPARE(w.document()->design(), expected.design);
    }

    // stop ends the run early and the workers with it
    void stopStopsTheRun() {
        MainWindow w;
        setUp(w, 1000);
        OptimizationPanel* opt = w.optimizationPanel();
        QSignalSpy finished(opt, &OptimizationPanel::runFinished);
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(opt->bestSeries()->count() >= 1, kRunTimeout);
        opt->stopButton()->click();
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout);
        QVERIFY(!opt->isRunning());
        QVERIFY(opt->wasCancelled());
        QVERIFY(opt->rows().size() < 1000);
        const int points = opt->bestSeries()->count();
        QTest::qWait(300);
        QCOMPARE(opt->bestSeries()->count(), points);
        QVERIFY(opt->startButton()->isEnabled());
    }

    // a learning run stopped half way leaves the design as it was, and its best (of the CPG it
    // designed) is not offered to the design
    void aStoppedLearningRunOffersNothing() {
        MainWindow w;
        setUp(w, 1000);
        OptimizationPanel* opt = w.optimizationPanel();
        const model::RobotConfig prepared =
            sim::learningConfig(w.document()->config(), sim::LearnSettings{});
        QVERIFY(model::parameterSpace(prepared).names() !=
                model::parameterSpace(w.document()->config()).names());
        QSignalSpy finished(opt, &OptimizationPanel::runFinished);
        QSignalSpy learned(opt, &OptimizationPanel::learned);
        QVERIFY2(opt->startLearning(prepared, 1000), qPrintable(opt->lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(opt->rows().size() >= 1, kRunTimeout);
        opt->stop();
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout);
        QCOMPARE(learned.count(), 0);
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QVERIFY(opt->bestParameters().size() > 0);
        QVERIFY(!opt->applyButton()->isEnabled());
        QVERIFY(!opt->watchButton()->isEnabled());
    }

    // a paused run evaluates nothing while the event loop runs, and continued, it ends with
    // exactly the rows of a run that never paused; Stop ends a paused run
    void pauseHoldsAndContinuesToTheSameRun() {
        MainWindow w;
        setUp(w, 30);
        OptimizationPanel* opt = w.optimizationPanel();
        QSignalSpy finished(opt, &OptimizationPanel::runFinished);
        QVERIFY(!opt->pauseButton()->isEnabled());
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout);
        const std::vector<optim::LogRow> unpaused = opt->rows();
        QCOMPARE(unpaused.size(), size_t(30));

        // the same run, paused as soon as its second iteration shows
        QSignalSpy paused(opt, &OptimizationPanel::runPaused);
        auto once = connect(opt, &OptimizationPanel::iterationShown, [opt](const optim::LogRow& r) {
            if (r.iteration == 2)
                opt->pauseButton()->click();
        });
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        QTRY_COMPARE_WITH_TIMEOUT(paused.count(), 1, kRunTimeout);
        disconnect(once);
        QVERIFY(opt->isPaused());
        QVERIFY(opt->isRunning());
        QCOMPARE(opt->pauseButton()->text(), QStringLiteral("Continue"));
        QVERIFY(opt->progressLabel()->text().startsWith(QStringLiteral("Paused after iteration")));
        const size_t rows = opt->rows().size();
        QVERIFY(rows >= 2 && rows < 30);
        QTest::qWait(1000);
        QCOMPARE(opt->rows().size(), rows);
        QCOMPARE(finished.count(), 1);
        opt->pauseButton()->click();
        QVERIFY(!opt->isPaused());
        QCOMPARE(opt->pauseButton()->text(), QStringLiteral("Pause"));
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, kRunTimeout);
        QVERIFY(!opt->wasCancelled());
        QCOMPARE(opt->rows().size(), unpaused.size());
        for (size_t i = 0; i < unpaused.size(); ++i)
            QVERIFY2(opt->rows()[i] == unpaused[i], qPrintable(QString::number(i)));
        QCOMPARE(opt->bestParameters(), unpaused.back().bestX);

        // stop while paused
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        opt->pause();
        QTRY_COMPARE_WITH_TIMEOUT(paused.count(), 2, kRunTimeout);
        opt->stopButton()->click();
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 3, kRunTimeout);
        QVERIFY(opt->wasCancelled());
        QVERIFY(!opt->isPaused());
        QVERIFY(!opt->pauseButton()->isEnabled());
    }

    // a stopped run with a checkpoint goes on from it to its last iteration
    void resumeFromCheckpoint() {
        QTemporaryDir dir;
        MainWindow w;
        setUp(w, 3);
        OptimizationPanel* opt = w.optimizationPanel();
        QSignalSpy finished(opt, &OptimizationPanel::runFinished);
        opt->checkpointEdit()->setText(dir.filePath(QStringLiteral("run.ckpt")));
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(opt->rows().size() >= 1, kRunTimeout);
        opt->stop();
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout);
        QVERIFY(QFile::exists(dir.filePath(QStringLiteral("run.ckpt"))));
        const size_t done = opt->rows().size();

        // resuming shows the saved curve and completes the run
        QVERIFY(opt->resume());
        QVERIFY(opt->bestSeries()->count() >= 1);
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, kRunTimeout);
        QVERIFY(!opt->wasCancelled());
        QCOMPARE(opt->rows().size(), size_t(3));
        QVERIFY(done <= 3);
        for (int i = 0; i < 3; ++i)
            QCOMPARE(opt->rows()[size_t(i)].iteration, qint64(i + 1));

        // a missing checkpoint is an error, not a run
        opt->checkpointEdit()->setText(dir.filePath(QStringLiteral("missing.ckpt")));
        QVERIFY(!opt->resume());
        QVERIFY(!opt->isRunning());
        QVERIFY(!opt->lastError().isEmpty());
    }

    // watch best gait: the simulation view plays the best parameters
    void watchBestPlaysTheBestGait() {
        MainWindow w;
        setUp(w, 1);
        OptimizationPanel* opt = w.optimizationPanel();
        QSignalSpy finished(opt, &OptimizationPanel::runFinished);
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kRunTimeout);
        opt->watchButton()->click();
        const model::RobotConfig best =
            model::withParameters(w.document()->config(), opt->bestParameters());
        QCOMPARE(w.simulationPanel()->config(), best);
        QTRY_VERIFY_WITH_TIMEOUT(
            w.simulationPanel()->lastSnapshot() && w.simulationPanel()->lastSnapshot()->steps > 0,
            kRunTimeout);
        // the design itself is unchanged, and the gait plays at its own pace
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QCOMPARE(w.simulationPanel()->speedBox()->currentIndex(),
                 int(widgets::SimulationPanel::Speed::RealTime));

        // another document: the results go
        const auto single =
            model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"));
        QVERIFY(single.config);
        w.document()->reset(*single.config, QString());
        QVERIFY(opt->rows().empty());
        QCOMPARE(opt->bestSeries()->count(), 0);
        QVERIFY(!opt->applyButton()->isEnabled());
        QVERIFY(opt->progressLabel()->text().isEmpty());
    }

    // closing the window during a run stops it
    void closingStopsTheRun() {
        MainWindow w;
        setUp(w, 1000);
        w.show();
        OptimizationPanel* opt = w.optimizationPanel();
        QVERIFY2(opt->start(), qPrintable(opt->lastError()));
        QVERIFY(opt->isRunning());
        QVERIFY(w.close());
        QVERIFY(!opt->isRunning());
    }
};

QTEST_MAIN(TestOptimizationPanel)
#include "test_optimization_panel.moc"
