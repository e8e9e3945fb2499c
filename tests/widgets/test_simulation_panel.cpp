// The live simulation view driven as a user drives it: play the quadruped, watch it move in
// the 3D view and fill the traces, pause, step, reset back to the design, and close the
// window with the simulation running.
#include "core/model/config_xml.h"
#include "sim/convergence.h"
#include "widgets/assembly_view.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/simulation_panel.h"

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

        // the parts moved, the traces hold a point per control step
        QVERIFY(w.assemblyView()->showsLivePoses());
        QVERIFY(largestMove(design, w.assemblyView()->shownPoses()) > 1e-3);
        QVERIFY(sim->angleSeries()->count() >= 200);
        QVERIFY(sim->targetSeries()->count() >= 200);
        QVERIFY(sim->outputSeries()->count() >= 200);
        QVERIFY(sim->distanceSeries()->count() >= 200);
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
        QVERIFY(w.assemblyView()->showsLivePoses());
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
        const QString verdict = expected.section(QLatin1Char('\n'), -1).trimmed();
        QVERIFY(verdict.contains(QStringLiteral("converged")));
        QVERIFY(status->text().endsWith(QLatin1Char('\n') + verdict));
        QCOMPARE(status->text().count(QLatin1Char('\n')), 1);
        QCOMPARE(status->toolTip(), expected);
        // the verdict (with its split into iterations and time step) is wrapped, not a dock
        // as wide as its line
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
