// roombots: the command-line tool. All logic lives in roombots_cli (app/cli/commands.h).
#include "app/cli/commands.h"

#include <QCoreApplication>

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("roombots"));
    QCoreApplication::setApplicationVersion(QStringLiteral(ROOMBOTS_VERSION));
    return roombots::cli::run(QCoreApplication::arguments());
}
