// roombots-studio: the desktop application.
#include "widgets/main_window.h"

#include <QApplication>
#include <QCommandLineParser>

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Roombots Studio"));
    QApplication::setOrganizationName(QStringLiteral("Roombots"));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Roombots Studio: assemble Roombots modular robots, design their CPG, simulate and "
        "optimize their gaits."));
    parser.addHelpOption();
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration to open."),
                                 QStringLiteral("[FILE]"));
    parser.process(app);

    roombots::widgets::MainWindow window;
    window.show();
    return app.exec();
}
