// roombots work: a worker of `roombots serve` (core/net, report 2.3). Connects (reconnecting with
// back-off), receives the run's config once, evaluates its jobs on N threads and stops when the
// server announces the end of the run.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/net/worker.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"

#include <QCoreApplication>
#include <QFileInfo>

namespace roombots::cli {

int runWork(const QStringList& args) {
    const QString command = args.value(0);
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("server"),
                                 QStringLiteral("The server, as printed by roombots serve."),
                                 QStringLiteral("HOST:PORT"));
    const QCommandLineOption tokenFile(
        QStringLiteral("token-file"),
        QStringLiteral("File holding the shared secret of the server (never sent). Default: "
                       "this user's token file (ROOMBOTS_TOKEN_FILE, or "
                       "~/.config/roombots/token) when it exists."),
        QStringLiteral("F"));
    const QCommandLineOption threads(QStringLiteral("threads"),
                                     QStringLiteral("Evaluation threads (default: one per core)."),
                                     QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption peerTimeout(
        QStringLiteral("peer-timeout"),
        QStringLiteral("Reconnect when the server is silent for S seconds (default 30)."),
        QStringLiteral("S"), QStringLiteral("30"));
    parser.addOptions({tokenFile, threads, peerTimeout});
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Evaluates the jobs of a 'roombots serve' run until the run is over.\n"
                       "Reconnects with back-off when the server is lost (e.g. restarted with\n"
                       "--resume). Exit code 0 when the run ended, 1 when the server refused\n"
                       "this worker or its config is not usable."));
    if (exit >= 0)
        return exit;

    // HOST:PORT and the options
    const QStringList positional = parser.positionalArguments();
    const QString target = positional.value(0);
    const int colon = target.lastIndexOf(QLatin1Char(':'));
    bool portOk = false;
    const int port = colon > 0 ? target.mid(colon + 1).toInt(&portOk) : 0;
    if (positional.size() != 1 || !portOk || port < 1 || port > 65535) {
        err() << command << ": expected HOST:PORT, e.g. 127.0.0.1:7447\n"
              << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    net::WorkerSettings settings;
    settings.host = target.left(colon);
    if (settings.host.startsWith(QLatin1Char('[')) && settings.host.endsWith(QLatin1Char(']')))
        settings.host = settings.host.mid(1, settings.host.size() - 2);
    settings.port = static_cast<quint16>(port);
    bool ok = true;
    settings.threads = intOption(parser, QStringLiteral("threads"), 0, 1024, &ok);
    settings.peerTimeoutMs = static_cast<int>(
        numberOption(parser, QStringLiteral("peer-timeout"), 0.1, 1e6, &ok) * 1000);
    if (!ok) {
        err() << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    try {
        // the token given, else this user's (the one 'roombots serve' makes) when there is one
        QStringList warnings;
        const QString path =
            parser.isSet(tokenFile) ? parser.value(tokenFile) : net::defaultTokenPath();
        if (parser.isSet(tokenFile) || QFileInfo::exists(path))
            settings.secret = net::readTokenFile(path, &warnings);
        for (const QString& w : warnings)
            err() << command << ": warning: " << w << "\n";
    } catch (const Error& e) {
        err() << command << ": " << e.message() << "\n";
        return 2;
    }

    // the objective of a config: its gait, simulated
    const net::CalculatorFactory factory = [target](const QByteArray& bytes) {
        return sim::makeCalculatorFromConfigBytes(bytes,
                                                  QStringLiteral("config of %1").arg(target));
    };

    // work until the run is over
    net::Worker worker(settings, factory);
    int code = 0;
    QObject::connect(&worker, &net::Worker::connected, [&](const QString& address) {
        err() << command << ": connected to " << address << " (" << worker.threads()
              << (worker.threads() == 1 ? " thread)\n" : " threads)\n");
        err().flush();
    });
    QObject::connect(&worker, &net::Worker::disconnected, [&](const QString& reason, int retry) {
        err() << command << ": " << target << ": " << reason << "; retrying in "
              << QString::number(retry / 1000.0, 'f', 1) << " s\n";
        err().flush();
    });
    QObject::connect(&worker, &net::Worker::finished, [&](const net::RunSummary& summary) {
        err() << command << ": run finished (" << summary.stopReason << ")\n";
        QCoreApplication::exit(0);
    });
    QObject::connect(&worker, &net::Worker::failed, [&](const QString& message) {
        err() << command << ": " << message << "\n";
        code = 1;
        QCoreApplication::exit(1);
    });
    worker.start();
    QCoreApplication::exec();
    out() << "results_sent: " << worker.resultsSent() << "\n";
    out().flush();
    return code;
}

}  // namespace roombots::cli
