// roombots-studio: the desktop application.
#include "widgets/main_window.h"

#include <QApplication>
#include <QCommandLineParser>
#include <cstdio>

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Roombots Studio"));
    QApplication::setOrganizationName(QStringLiteral("Roombots"));

    // arguments
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Roombots Studio: assemble Roombots modular robots, design their CPG, simulate and "
        "optimize their gaits."));
    parser.addHelpOption();
    const QCommandLineOption screenshot(
        QStringLiteral("screenshot"),
        QStringLiteral("Render the main window with FILE loaded into a PNG and exit."),
        QStringLiteral("OUT.png"));
    parser.addOption(screenshot);
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration to open."),
                                 QStringLiteral("[FILE]"));
    parser.process(app);

    // the window, with the file when one is given
    roombots::widgets::MainWindow window;
    window.setBatchMode(parser.isSet(screenshot));
    const QStringList files = parser.positionalArguments();
    const bool opened = files.isEmpty() || window.openFile(files.first());
    window.show();
    if (parser.isSet(screenshot)) {
        if (!opened)
            return 1;
        window.saveScreenshot(parser.value(screenshot), [](bool ok) {
            if (!ok)
                std::fprintf(stderr, "could not write the screenshot\n");
            QCoreApplication::exit(ok ? 0 : 1);
        });
    }
    return app.exec();
}
