// The live simulation view driven as a user drives it: play the quadruped, watch it move in
// the 3D view and fill the traces, pause, step, reset back to the design, and close the
// window with the simulation running.
#include "core/model/config_xml.h"
#include "sim/convergence.h"
#include "widgets/assembly_view.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/simulation_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QtCharts/QLineSeries>
#include <QtTest>

using namespace roombots;
using widgets::MainWindow;
using widgets::SimulationPanel;

namespace {

// the largest distance between the parts of two sets of poses [m]
double largestMove(const std::vector<model::PartPoses>& a, const std::vector<model::PartPoses>& b) {
    double largest = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i)
        for (size_t k = 0; k < a[i].size(); ++k)
            largest = std::max(largest, (a[i][k].translation() - b[i][k].translation()).norm());
    return largest;
}

// the index in the joint box of a module's joint
int jointIndex(SimulationPanel* panel, const QString& text) {
    return panel->jointBox()->findText(text);
}

}  // namespace

class TestSimulationPanel : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    // playing moves the robot in the view and fills the traces; pausing stops the steps
    void playMovesTheRobotAndFillsTheTraces() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        SimulationPanel* sim = w.simulationPanel();
        const auto design = w.assemblyView()->shownPoses();
        QVERIFY(!w.assemblyView()->showsLivePoses());

        // the body's thorax joint, which a neuron drives
        const int thorax = jointIndex(sim, QStringLiteral("body J1"));
        QVERIFY(thorax >= 0);
        // the joints no neuron drives are marked (their traces are flat)
        int driven = 0;
        for (int i = 0; i < sim->jointBox()->count(); ++i)
            driven += sim->jointBox()->itemText(i).endsWith(QStringLiteral("(no neuron)")) ? 0 : 1;
        QCOMPARE(driven, int(w.document()->design().network().neurons.size()));
        QVERIFY(sim->jointBox()->count() > driven);
        QVERIFY2(sim->stepButton()->toolTip().contains(QStringLiteral("one control step (10 ms")),
                 qPrintable(sim->stepButton()->toolTip()));
        sim->jointBox()->setCurrentIndex(thorax);
        sim->setSpeed(SimulationPanel::Speed::Fastest);
        sim->playButton()->click();
        QTRY_VERIFY2_WITH_TIMEOUT(
            sim->lastSnapshot() && sim->lastSnapshot()->steps >= 200,
            qPrintable(sim->lastError() +
                       QStringLiteral(" steps %1")
                           .arg(sim->lastSnapshot() ? sim->lastSnapshot()->steps : -1)),
            60000);
        QTRY_VERIFY(sim->isPlaying());
        QCOMPARE(sim->playButton()->text(), QStringLiteral("Pause"));

        // the parts moved, the traces hold a point per control step (shown at the next
        // refresh of the view)
        QTRY_VERIFY(w.assemblyView()->showsLivePoses());
        QVERIFY(largestMove(design, w.assemblyView()->shownPoses()) > 1e-3);
        QTRY_VERIFY(sim->angleSeries()->count() >= 200);
        QTRY_VERIFY(sim->targetSeries()->count() >= 200);
        QTRY_VERIFY(sim->outputSeries()->count() >= 200);
        QTRY_VERIFY(sim->distanceSeries()->count() >= 200);
        // the neuron output oscillates: its trace is not flat
        double lo = 1e9, hi = -1e9;
        for (const QPointF& p : sim->outputSeries()->points()) {
            lo = std::min(lo, p.y());
            hi = std::max(hi, p.y());
        }
        QVERIFY(hi - lo > 1.0);
        // time runs along the trace
        const auto points = sim->angleSeries()->points();
        QVERIFY(points.back().x() > points.front().x());

        // pause: no steps after the pause has been acknowledged
        sim->playButton()->click();
        QTRY_VERIFY(!sim->isPlaying());
        QTest::qWait(50);
        const qint64 steps = sim->lastSnapshot()->steps;
        QTest::qWait(200);
        QCOMPARE(sim->lastSnapshot()->steps, steps);

        // one step is one control step
        sim->stepButton()->click();
        QTRY_COMPARE(sim->lastSnapshot()->steps, steps + 1);

        // reset: the design again, time 0, empty traces
        QSignalSpy shown(sim, &SimulationPanel::designShown);
        sim->resetButton()->click();
        QCOMPARE(shown.count(), 1);
        QVERIFY(!w.assemblyView()->showsLivePoses());
        QCOMPARE(largestMove(design, w.assemblyView()->shownPoses()), 0.0);
        QCOMPARE(sim->angleSeries()->count(), 0);
        QTRY_VERIFY(sim->lastSnapshot() && sim->lastSnapshot()->steps == 0);
        QCOMPARE(sim->lastSnapshot()->time, 0.0);
    }

    // measured from rest: the status counts the gait's time, and says how long the rest took
    void runFromRestCountsTheGaitsTime() {
        auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        r.config->simulation.duration = 1.0;
        r.config->simulation.settleAuto = true;
        SimulationPanel sim;
        sim.setConfig(*r.config);
        QSignalSpy ended(&sim, &SimulationPanel::runEnded);
        sim.setSpeed(SimulationPanel::Speed::Fastest);
        sim.play();
        QTRY_COMPARE_WITH_TIMEOUT(ended.count(), 1, 60000);
        const double rest = sim.lastSnapshot()->gaitStart;
        QVERIFY2(rest > 0 && rest <= model::kMaxRestTime, qPrintable(QString::number(rest)));
        QVERIFY(qAbs(sim.lastSnapshot()->time - rest - 1.0) < 1e-6);
        const auto* status = sim.findChild<QLabel*>(QStringLiteral("simulationStatus"));
        QVERIFY2(status->text().startsWith(QStringLiteral("t = 1.00 s of 1 s")) &&
                     status->text().contains(
                         QStringLiteral("after %1 s coming to rest").arg(rest, 0, 'f', 2)),
                 qPrintable(status->text()));
    }

    // as fast as possible the run stops at the file's duration and says so; Play starts it
    // again from the design; with Loop it starts again by itself
    void runStopsAtItsDuration() {
        auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        r.config->simulation.duration = 1.5;
        SimulationPanel sim;
        sim.setConfig(*r.config);
        QSignalSpy ended(&sim, &SimulationPanel::runEnded);
        sim.setSpeed(SimulationPanel::Speed::Fastest);
        sim.play();
        QTRY_COMPARE_WITH_TIMEOUT(ended.count(), 1, 60000);
        QTRY_VERIFY(!sim.isPlaying());
        QVERIFY(sim.isAtEnd());
        // exactly the file's duration: 150 control steps of 10 ms
        QCOMPARE(sim.lastSnapshot()->steps, qint64(150));
        QVERIFY(qAbs(ended.first().at(0).toDouble() - 1.5) < 1e-9);
        QCOMPARE(ended.first().at(1).toDouble(), sim.lastSnapshot()->distance);
        const auto* status = sim.findChild<QLabel*>(QStringLiteral("simulationStatus"));
        QVERIFY2(status->text().contains(QStringLiteral("finished")), qPrintable(status->text()));
        QVERIFY(status->text().contains(QStringLiteral("of 1.5 s")));
        QTest::qWait(100);
        QCOMPARE(sim.lastSnapshot()->steps, qint64(150));
        // the traces end at the end of the run
        QTRY_VERIFY(sim.distanceSeries()->count() > 0);
        QVERIFY(qAbs(sim.distanceSeries()->points().back().x() - 1.5) < 1e-9);
        // a step at the end does nothing
        sim.step();
        QTest::qWait(100);
        QCOMPARE(sim.lastSnapshot()->steps, qint64(150));

        // play: from the start again, to the end again
        sim.play();
        QTRY_COMPARE_WITH_TIMEOUT(ended.count(), 2, 60000);
        QCOMPARE(sim.lastSnapshot()->steps, qint64(150));

        // loop: it starts again by itself
        sim.setLoop(true);
        sim.play();
        QTRY_VERIFY_WITH_TIMEOUT(ended.count() >= 4, 60000);
        QVERIFY(sim.isPlaying() || !sim.isAtEnd());
        sim.setLoop(false);
        sim.pause();
    }

    // the charts take their points in batches at display rate, and a long run keeps them
    // bounded: the GUI thread's work does not grow with the speed or the length of the run
    void chartsAreBatchedAndBounded() {
        auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        r.config->simulation.duration = 30;
        SimulationPanel sim;
        sim.setConfig(*r.config);
        int replaced = 0;
        connect(sim.distanceSeries(), &QtCharts::QLineSeries::pointsReplaced,
                [&replaced] { ++replaced; });
        int added = 0;
        connect(sim.distanceSeries(), &QtCharts::QLineSeries::pointAdded, [&added] { ++added; });
        QSignalSpy ended(&sim, &SimulationPanel::runEnded);
        QElapsedTimer wall;
        wall.start();
        sim.setSpeed(SimulationPanel::Speed::Fastest);
        sim.play();
        QTRY_COMPARE_WITH_TIMEOUT(ended.count(), 1, 120000);
        const qint64 ms = wall.elapsed();
        QCOMPARE(sim.lastSnapshot()->steps, qint64(3000));
        // never a point at a time; at most one batch per 33-ms refresh (and one at the end)
        QCOMPARE(added, 0);
        QVERIFY2(replaced >= 1 && replaced <= ms / 33 + 3,
                 qPrintable(QStringLiteral("%1 batches in %2 ms").arg(replaced).arg(ms)));
        // 3000 control steps drawn with a bounded number of points, from 0 to 30 s
        const auto points = sim.distanceSeries()->points();
        QVERIFY2(points.size() <= 801, qPrintable(QString::number(points.size())));
        QVERIFY(points.size() >= 400);
        QCOMPARE(points.front().x(), 0.01);
        QVERIFY(qAbs(points.back().x() - 30.0) < 1e-9);
        // the joint traces keep their last 20 s
        const auto angles = sim.angleSeries()->points();
        QVERIFY(angles.front().x() >= 10.0 - 1e-9);
        QVERIFY(qAbs(angles.back().x() - 30.0) < 1e-9);
    }

    // at real time the simulation does not run ahead of the wall clock
    void realTimeFollowsTheClock() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        SimulationPanel* sim = w.simulationPanel();
        QElapsedTimer clock;
        clock.start();
        sim->play();
        QTRY_VERIFY_WITH_TIMEOUT(sim->lastSnapshot() && sim->lastSnapshot()->steps > 10, 60000);
        sim->pause();
        QTRY_VERIFY(!sim->isPlaying());
        const double wall = static_cast<double>(clock.elapsed()) / 1000.0;
        // simulated time never exceeds the wall time (plus one control step)
        QVERIFY2(
            sim->lastSnapshot()->time <= wall + 0.011,
            qPrintable(
                QStringLiteral("%1 s simulated in %2 s").arg(sim->lastSnapshot()->time).arg(wall)));
    }

    // an edit of the design goes back to the design and simulates the new one
    void editingTheDesignResetsTheSimulation() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        SimulationPanel* sim = w.simulationPanel();
        sim->setSpeed(SimulationPanel::Speed::Fastest);
        sim->play();
        QTRY_VERIFY_WITH_TIMEOUT(sim->lastSnapshot() && sim->lastSnapshot()->steps > 20, 60000);
        QTRY_VERIFY(w.assemblyView()->showsLivePoses());
        const auto r = w.document()->edit(QStringLiteral("rename"),
                                          [](auto& d) { return d.renameModule("leg_a", "Front"); });
        QVERIFY(r.ok());
        QVERIFY(!w.assemblyView()->showsLivePoses());
        QCOMPARE(sim->config().design, w.document()->design());
        QTRY_VERIFY(!sim->isPlaying());
        QTRY_VERIFY(sim->lastSnapshot() && sim->lastSnapshot()->steps == 0);
    }

    // "Check convergence" runs the study in the background; its report is the one the
    // command line prints for the same study
    void checkConvergenceReportsTheStudy() {
        auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"));
        QVERIFY(r.config);
        r.config->simulation.duration = 0.3;
        SimulationPanel panel;
        panel.setConfig(*r.config);
        QSignalSpy done(&panel, &SimulationPanel::convergenceChecked);
        QCOMPARE(panel.convergenceButton()->text(), QStringLiteral("Check convergence"));
        panel.convergenceButton()->click();
        QVERIFY(panel.isCheckingConvergence());
        QCOMPARE(panel.convergenceButton()->text(), QStringLiteral("Stop check"));
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
        QVERIFY(!panel.isCheckingConvergence());
        QCOMPARE(panel.convergenceButton()->text(), QStringLiteral("Check convergence"));

        const std::vector<sim::SettingResult> rows = sim::runConvergenceStudy(
            *r.config, sim::defaultStudySettings(r.config->simulation), 4, 1);
        const QString expected = QStringLiteral("mean distance over 4 turned starts:\n") +
                                 sim::convergenceReport(rows, 5).trimmed();
        QCOMPARE(done.first().first().toString(), expected);
        QCOMPARE(panel.lastConvergenceReport(), expected);
        QVERIFY(expected.contains(QStringLiteral("0.25ms/160")));
        // the status line shows the verdict only, the whole table is its tooltip
        const auto* status = panel.findChild<QLabel*>(QStringLiteral("simulationStatus"));
        QVERIFY(status);
        QCOMPARE(status->text().count(QLatin1Char('\n')), 1);
        const QString verdict = status->text().section(QLatin1Char('\n'), -1);
        QCOMPARE(status->toolTip(), expected);
        // the verdict in words: the two distances it compares, the gap and its parts
        const sim::ConvergenceVerdict v = sim::convergenceVerdict(rows, 5);
        QVERIFY2(verdict.startsWith(v.converged ? QStringLiteral("Converged: ")
                                                : QStringLiteral("Not converged: ")),
                 qPrintable(verdict));
        QVERIFY2(verdict.contains(QStringLiteral("%1 m at the file's setting (%2)")
                                      .arg(rows.front().mean, 0, 'f', 3)
                                      .arg(rows.front().setting.label())),
                 qPrintable(verdict));
        QVERIFY2(
            verdict.contains(
                QStringLiteral("%1 m at the finest (0.25ms/160)").arg(rows.back().mean, 0, 'f', 3)),
            qPrintable(verdict));
        // (wrapped, not a dock as wide as its line)
        QVERIFY2(verdict.contains(QStringLiteral("time step")), qPrintable(verdict));
        const int lineWidth = status->fontMetrics().horizontalAdvance(verdict);
        QVERIFY2(panel.minimumSizeHint().width() < lineWidth,
                 qPrintable(QStringLiteral("%1 px for a %2 px line")
                                .arg(panel.minimumSizeHint().width())
                                .arg(lineWidth)));
    }

    // the button stops a study (no report), and closing the panel stops one too
    void convergenceCheckStops() {
        auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
        QVERIFY(r.config);
        {
            SimulationPanel panel;
            panel.setConfig(*r.config);
            QSignalSpy done(&panel, &SimulationPanel::convergenceChecked);
            panel.convergenceButton()->click();
            QVERIFY(panel.isCheckingConvergence());
            panel.convergenceButton()->click();
            QVERIFY(!panel.isCheckingConvergence());
            QCOMPARE(done.count(), 1);
            QVERIFY(done.first().first().toString().isEmpty());
            QVERIFY(panel.lastConvergenceReport().isEmpty());
            // a stopped study's late result does not count for the next one
            panel.checkConvergence(1);
            QVERIFY(panel.isCheckingConvergence());
            QTest::qWait(50);
            QCOMPARE(done.count(), 1);
            // a new configuration stops the study of the old one
            panel.setConfig(*r.config);
            QVERIFY(!panel.isCheckingConvergence());
            QCOMPARE(done.count(), 2);
            panel.checkConvergence(1);
        }  // destroyed while the third study runs: it stops, nothing hangs
    }

    // closing the window stops the worker thread, also while it plays
    void closingStopsTheWorker() {
        MainWindow w;
        QVERIFY(w.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")));
        w.show();
        SimulationPanel* sim = w.simulationPanel();
        sim->setSpeed(SimulationPanel::Speed::Fastest);
        sim->play();
        QTRY_VERIFY_WITH_TIMEOUT(sim->isPlaying(), 60000);
        QVERIFY(sim->isWorkerRunning());
        QVERIFY(w.close());
        QVERIFY(!sim->isWorkerRunning());
        QVERIFY(!sim->playButton()->isEnabled());
    }
};

QTEST_MAIN(TestSimulationPanel)
#include "test_simulation_panel.moc"
