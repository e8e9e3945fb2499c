#pragma once
// What the tests share: running the command-line tool, the example configurations, and a
// guard that a loop over test data actually ran (a loop over no files passes vacuously).

#include "core/model/config.h"

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace roombots::testing {

/// How a run of the command-line tool ended and what it printed.
struct CliRun {
    int exitCode = -1;  ///< -1: killed after the time-out, -2: crashed
    QByteArray out;     ///< standard output
    QString err;        ///< standard error
    QString outText() const { return QString::fromUtf8(out); }
};

/// Runs `roombots ARGS...` (the build's) and waits at most timeoutMs for it.
CliRun runCli(const QStringList& args, int timeoutMs = 120000);

/// The path of an example configuration: configs/NAME (".xml" added when NAME has none).
QString examplePath(const QString& name);

/// An example configuration, read; aborts the test with the file's errors when it does not
/// read (every example must).
model::RobotConfig loadExample(const QString& name);

/// The example configurations' file names (configs/*.xml), at least the five the project
/// ships; aborts the test when there are fewer (the folder moved, the glob broke).
QStringList exampleNames();

}  // namespace roombots::testing
