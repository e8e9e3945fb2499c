#include "tests/support/support.h"

#include "core/model/config_xml.h"

#include <QDir>
#include <QProcess>
#include <QtGlobal>

namespace roombots::testing {

CliRun runCli(const QStringList& args, int timeoutMs) {
    QProcess p;
    p.start(QStringLiteral(ROOMBOTS_CLI), args);
    CliRun r;
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        return r;
    }
    r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -2;
    r.out = p.readAllStandardOutput();
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

QString examplePath(const QString& name) {
    const QString file = name.endsWith(QLatin1String(".xml")) ? name : name + QLatin1String(".xml");
    return QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + file;
}

model::RobotConfig loadExample(const QString& name) {
    const model::ConfigReadResult r = model::readConfigFile(examplePath(name));
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return *r.config;
}

QStringList exampleNames() {
    const QStringList names =
        QDir(QStringLiteral(ROOMBOTS_CONFIGS_DIR)).entryList({QStringLiteral("*.xml")});
    if (names.size() < 5)
        qFatal("only %d example configurations in " ROOMBOTS_CONFIGS_DIR, int(names.size()));
    return names;
}

}  // namespace roombots::testing
