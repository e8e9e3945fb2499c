// roombots-studio: the desktop application.
#include "widgets/main_window.h"
#include "widgets/simulation_panel.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>

namespace {

// "x1", "x4" or "fast" as a speed of the simulation view
bool parseSpeed(const QString& text, roombots::widgets::SimulationPanel::Speed* speed) {
    using Speed = roombots::widgets::SimulationPanel::Speed;
    if (text == QLatin1String("x1"))
        *speed = Speed::RealTime;
    else if (text == QLatin1String("x4"))
        *speed = Speed::Times4;
    else if (text == QLatin1String("fast"))
        *speed = Speed::Fastest;
    else
        return false;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Roombots Studio"));
    QApplication::setOrganizationName(QStringLiteral("Roombots"));
    QApplication::setApplicationVersion(QStringLiteral(ROOMBOTS_VERSION));

    // arguments
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Roombots Studio: assemble Roombots modular robots, design their CPG, simulate and "
        "optimize their gaits."));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption play(
        QStringLiteral("play"),
        QStringLiteral("Start the simulation of FILE at once: x1 (real time), x4 or fast (as "
                       "fast as possible)."),
        QStringLiteral("SPEED"));
    const QCommandLineOption screenshot(
        QStringLiteral("screenshot"),
        QStringLiteral("Render the main window with FILE loaded into a PNG and exit (with "
                       "--play: after --screenshot-after seconds)."),
        QStringLiteral("OUT.png"));
    const QCommandLineOption after(
        QStringLiteral("screenshot-after"),
        QStringLiteral("With --screenshot and --play: seconds to wait after the simulation "
                       "starts before the picture (wall-clock time; default 3)."),
        QStringLiteral("S"), QStringLiteral("3"));
    parser.addOptions({play, screenshot, after});
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration to open."),
                                 QStringLiteral("[FILE]"));
    parser.process(app);

    // what the options ask for, checked before any window opens
    roombots::widgets::SimulationPanel::Speed speed{};
    if (parser.isSet(play) && !parseSpeed(parser.value(play), &speed)) {
        std::fprintf(stderr, "roombots-studio: --play: expected x1, x4 or fast, got '%s'\n",
                     qPrintable(parser.value(play)));
        return 2;
    }
    bool ok = false;
    const double wait = parser.value(after).toDouble(&ok);
    if (!ok || wait < 0 || wait > 3600) {
        std::fprintf(stderr,
                     "roombots-studio: --screenshot-after: expected seconds in [0, 3600], got "
                     "'%s'\n",
                     qPrintable(parser.value(after)));
        return 2;
    }
    const QStringList files = parser.positionalArguments();
    if (parser.isSet(play) && files.isEmpty()) {
        std::fprintf(stderr, "roombots-studio: --play needs a FILE to simulate\n");
        return 2;
    }

    // the window, with the file when one is given
    roombots::widgets::MainWindow window;
    window.setBatchMode(parser.isSet(screenshot));
    const bool opened = files.isEmpty() || window.openFile(files.first());
    window.show();
    if (parser.isSet(play) && opened)
        window.play(speed);
    if (parser.isSet(screenshot)) {
        if (!opened)
            return 1;
        const int delayMs = parser.isSet(play) ? static_cast<int>(wait * 1000) : 0;
        const QString out = parser.value(screenshot);
        QTimer::singleShot(delayMs, &window, [&window, out] {
            window.saveScreenshot(out, [](bool saved) {
                if (!saved)
                    std::fprintf(stderr, "could not write the screenshot\n");
                QCoreApplication::exit(saved ? 0 : 1);
            });
        });
    }
    return app.exec();
}
