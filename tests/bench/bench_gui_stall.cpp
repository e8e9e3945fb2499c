// How long the studio's GUI thread is held up while work runs, printed as figures (never
// asserted). A 10-ms QTimer of the GUI thread is started in the studio's main window and the
// lateness of each of its ticks (time since the previous tick minus 10 ms) is recorded while:
//   idle          the window shows configs/quadruped.xml, nothing runs
//   simulation    the simulation plays as fast as possible (looping at its end)
//   optimization  a local PSO (8 particles, 3-s evaluations) runs on every core
// For each: the ticks seen, the median, the 99th percentile and the largest lateness [ms].
// The studio's goal: median <= 50 ms and never above 250 ms on a 2-core machine.
//
//   bench_gui_stall [SECONDS]   seconds per phase (default 10)
// Runs on the platform Qt picks (QT_QPA_PLATFORM=offscreen works; under Xvfb the 3D view
// draws too).
#include "core/model/config_xml.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/optimization_panel.h"
#include "widgets/simulation_panel.h"

#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QSpinBox>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <vector>

using namespace roombots;

namespace {

struct Lateness {
    int ticks = 0;
    double median = 0, p99 = 0, max = 0;  // [ms]
};

// the lateness of a 10-ms timer's ticks over seconds of the event loop
Lateness measure(double seconds) {
    std::vector<double> late;
    QElapsedTimer clock, total;
    QTimer timer;
    timer.setTimerType(Qt::PreciseTimer);
    timer.setInterval(10);
    QObject::connect(&timer, &QTimer::timeout, [&] {
        late.push_back(std::max(0.0, static_cast<double>(clock.nsecsElapsed()) * 1e-6 - 10.0));
        clock.restart();
    });
    clock.start();
    total.start();
    timer.start();
    while (total.elapsed() < static_cast<qint64>(seconds * 1000))
        QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
    timer.stop();
    Lateness r;
    r.ticks = static_cast<int>(late.size());
    if (late.empty())
        return r;
    std::sort(late.begin(), late.end());
    r.median = late[late.size() / 2];
    r.p99 = late[std::min(late.size() - 1, late.size() * 99 / 100)];
    r.max = late.back();
    return r;
}

void print(const char* phase, const Lateness& l, double seconds) {
    std::printf("%-14s %6d ticks of %5d   median %7.1f ms   p99 %7.1f ms   max %7.1f ms\n", phase,
                l.ticks, static_cast<int>(seconds * 100), l.median, l.p99, l.max);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("bench_gui_stall"));
    const double seconds = argc > 1 ? std::max(1.0, std::atof(argv[1])) : 10.0;

    widgets::MainWindow window;
    window.setBatchMode(true);
    if (!window.openFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml")))
        return 1;
    window.resize(1280, 800);
    window.show();
    measure(1.0);  // (the window settles)
    std::printf("GUI-thread lateness of a 10-ms timer, %.0f s per phase, platform %s\n", seconds,
                qPrintable(QGuiApplication::platformName()));

    print("idle", measure(seconds), seconds);

    // the simulation as fast as possible, looping
    widgets::SimulationPanel* sim = window.simulationPanel();
    sim->setSpeed(widgets::SimulationPanel::Speed::Fastest);
    sim->setLoop(true);
    sim->play();
    print("simulation", measure(seconds), seconds);
    sim->setLoop(false);
    sim->pause();
    measure(0.5);

    // a local optimization on every core
    model::RobotConfig config = window.document()->config();
    config.simulation.duration = 3;
    window.document()->reset(config, QString());
    widgets::OptimizationPanel* opt = window.optimizationPanel();
    opt->algorithmBox()->setCurrentText(QStringLiteral("pso"));
    opt->setSetting(QStringLiteral("swarm_size"), QStringLiteral("8"));
    opt->iterationsBox()->setValue(1000);
    if (!opt->start()) {
        std::fprintf(stderr, "%s\n", qPrintable(opt->lastError()));
        return 1;
    }
    print("optimization", measure(seconds), seconds);
    opt->stop();
    opt->shutDown();
    return 0;
}
