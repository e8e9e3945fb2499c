#include "core/util/data_files.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

namespace roombots {

namespace {

// PREFIX/share/roombots-studio for a program in PREFIX/bin, when it exists
QString installedData() {
    if (!QCoreApplication::instance())
        return QString();
    const QDir share(QCoreApplication::applicationDirPath() +
                     QStringLiteral("/../share/roombots-studio"));
    return share.exists() ? share.canonicalPath() : QString();
}

QString firstExisting(const QString& installed, const QString& source, const QString& file) {
    for (const QString& dir : {installed, source})
        if (!dir.isEmpty() && QFileInfo::exists(dir + QLatin1Char('/') + file))
            return QDir(dir).canonicalPath();
    return QString();
}

}  // namespace

QString examplesDirectory() {
    const QString installed = installedData();
    return firstExisting(installed.isEmpty() ? QString() : installed + QStringLiteral("/configs"),
                         QStringLiteral(ROOMBOTS_SOURCE_DIR "/configs"),
                         QStringLiteral("quadruped.xml"));
}

QString formatDirectory() {
    return firstExisting(installedData(), QStringLiteral(ROOMBOTS_SOURCE_DIR "/resources"),
                         QStringLiteral("roombot_config.dtd"));
}

}  // namespace roombots
