// roombots serve: `roombots optimize CONFIG.xml` with the evaluations handed out to workers
// over TCP (core/net, report 2.3 OptimizerServer), and optionally to local threads as well.
// Same options, progress and result as optimize, so a script can swap one for the other; the
// same config and seed give the same result, whatever the workers and their failures.
#include "app/cli/commands.h"
#include "app/cli/optimize_common.h"
#include "core/model/config_xml.h"
#include "core/net/optimizer_server.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "core/util/files.h"

#include <QFile>
#include <cmath>

namespace roombots::cli {

namespace {

// the port `roombots serve` and `roombots work` use unless told otherwise
constexpr int kDefaultPort = 7447;

// seconds as whole milliseconds
int millis(double seconds) {
    return static_cast<int>(std::lround(seconds * 1000.0));
}

}  // namespace

int runServe(const QStringList& args) {
    const QString command = args.value(0);
    QCommandLineParser parser;
    parser.addPositionalArgument(
        QStringLiteral("config"),
        QStringLiteral("Robot configuration whose gait to optimize (as for roombots optimize)."),
        QStringLiteral("CONFIG.xml"));
    const QCommandLineOption port(
        QStringLiteral("port"),
        QStringLiteral("TCP port to listen on (default %1; 0 picks a free one, printed on "
                       "stderr).")
            .arg(kDefaultPort),
        QStringLiteral("P"), QString::number(kDefaultPort));
    const QCommandLineOption bind(
        QStringLiteral("bind"),
        QStringLiteral("Address to listen on (default 127.0.0.1: this machine only; 0.0.0.0 "
                       "for every interface)."),
        QStringLiteral("ADDR"), QStringLiteral("127.0.0.1"));
    const QCommandLineOption tokenFile(
        QStringLiteral("token-file"),
        QStringLiteral("File holding the shared secret workers must prove (never sent). "
                       "Default: this user's token file (ROOMBOTS_TOKEN_FILE, or "
                       "~/.config/roombots/token), made with a random token on first use."),
        QStringLiteral("F"));
    const QCommandLineOption localThreads(
        QStringLiteral("local-threads"),
        QStringLiteral("Also evaluate on N threads of this process (default 0)."),
        QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption iterations(
        QStringLiteral("iterations"),
        QStringLiteral("Iterations (generations) to run (default: the file's)."),
        QStringLiteral("N"));
    const QCommandLineOption output(
        QStringLiteral("output"),
        QStringLiteral("Write the configuration with the best parameters to FILE."),
        QStringLiteral("FILE"));
    const QCommandLineOption jobTimeout(
        QStringLiteral("job-timeout"),
        QStringLiteral("Hand a job to another worker when unanswered after S seconds (default "
                       "600)."),
        QStringLiteral("S"), QStringLiteral("600"));
    const QCommandLineOption peerTimeout(
        QStringLiteral("peer-timeout"),
        QStringLiteral("Drop a worker silent for S seconds and re-queue its jobs (default 30)."),
        QStringLiteral("S"), QStringLiteral("30"));
    const QCommandLineOption handshakeTimeout(
        QStringLiteral("handshake-timeout"),
        QStringLiteral("Drop a client that does not authenticate within S seconds (default "
                       "10)."),
        QStringLiteral("S"), QStringLiteral("10"));
    const QCommandLineOption verify(
        QStringLiteral("verify"),
        QStringLiteral("Check workers: every result of a new worker until 8 have matched, then "
                       "this share of its results (default 0.1), is run again on a thread of "
                       "this process and must match to the bit; a worker that differs is "
                       "banned for the run and the checked value is used. 0: believe workers."),
        QStringLiteral("FRACTION"), QStringLiteral("0.1"));
    parser.addOptions({port, bind, tokenFile, localThreads, iterations, output, jobTimeout,
                       peerTimeout, handshakeTimeout, verify});
    OptimizeParser common;
    common.withThreads = false;
    common.addTo(parser);
    const QString description =
        QStringLiteral(
            "Runs the optimizer of CONFIG.xml like 'roombots optimize CONFIG.xml' and hands its\n"
            "evaluations to workers ('roombots work HOST:PORT') and --local-threads. Prints the\n"
            "same progress and result; the same seed gives the same result, whatever the\n"
            "number of workers and whatever failures happened. Workers that drop out have their\n"
            "jobs re-run elsewhere; with --checkpoint, a restarted server continues with\n"
            "--resume and the workers reconnect by themselves.\n\n") +
        settingsHelp();
    const int exit = parseOrExit(parser, args, description);
    if (exit >= 0)
        return exit;
    if (parser.positionalArguments().size() != 1) {
        err() << command << ": expected one CONFIG.xml\n"
              << "Run '" << command << " --help' for usage.\n";
        return 2;
    }

    // the network settings
    bool ok = true;
    net::ServerSettings settings;
    settings.port = static_cast<quint16>(intOption(parser, QStringLiteral("port"), 0, 65535, &ok));
    if (!settings.bindAddress.setAddress(parser.value(bind))) {
        err() << command << ": --bind: expected an IP address, got '" << parser.value(bind)
              << "'\n";
        ok = false;
    }
    settings.jobTimeoutMs =
        millis(numberOption(parser, QStringLiteral("job-timeout"), 0.001, 1e6, &ok));
    settings.peerTimeoutMs =
        millis(numberOption(parser, QStringLiteral("peer-timeout"), 0.1, 1e6, &ok));
    settings.heartbeatMs = std::max(10, settings.peerTimeoutMs / 4);
    settings.handshakeTimeoutMs =
        millis(numberOption(parser, QStringLiteral("handshake-timeout"), 0.01, 1e6, &ok));
    const int local = intOption(parser, QStringLiteral("local-threads"), 0, 1024, &ok);
    settings.verifyFraction = numberOption(parser, QStringLiteral("verify"), 0, 1, &ok);
    OptimizeOptions options;
    if (!common.read(parser, &options) || !ok) {
        err() << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    // the token given, else this user's, made on first use (never the empty key)
    QString tokenPath = parser.isSet(tokenFile) ? parser.value(tokenFile) : net::defaultTokenPath();
    bool tokenCreated = false;
    try {
        QStringList warnings;
        settings.secret = parser.isSet(tokenFile)
                              ? net::readTokenFile(tokenPath, &warnings)
                              : net::loadOrCreateToken(tokenPath, &tokenCreated, &warnings);
        for (const QString& w : warnings)
            err() << command << ": warning: " << w << "\n";
    } catch (const Error& e) {
        err() << command << ": " << e.message() << "\n";
        return 2;
    }

    // the problem, and the file's bytes for the workers
    const QString path = parser.positionalArguments().first();
    std::optional<Problem> problem = configProblem(path, parser, &options);
    if (!problem)
        return 1;
    QString readError;
    const std::optional<QByteArray> configBytes =
        readRegularFile(path, model::kMaxConfigFileBytes, &readError);
    if (!configBytes) {
        err() << readError << "\n";
        return 1;
    }
    // with --engine the workers get the file as it runs here: in that engine
    const QByteArray config = parser.isSet(QStringLiteral("engine"))
                                  ? model::writeConfig(*problem->config)
                                  : *configBytes;

    // the server as the evaluator, with its messages on stderr
    Backend backend;
    backend.makeEvaluator = [&](sim::OptimizationProblem& p) -> std::unique_ptr<optim::Evaluator> {
        auto server = std::make_unique<net::OptimizerServer>(config, settings);
        if (local > 0)
            server->setLocalEvaluator(
                std::make_unique<optim::ThreadPoolEvaluator>(*p.objective, local), local);
        else if (settings.verifyFraction > 0)
            // a thread of this process for the checks only
            server->setLocalEvaluator(std::make_unique<optim::ThreadPoolEvaluator>(*p.objective, 1),
                                      1, false);
        QObject::connect(server.get(), &net::OptimizerServer::clientJoined,
                         [command](const QString& name, net::Role role, int threads) {
                             if (role == net::Role::Worker)
                                 err() << command << ": worker " << name << " joined (" << threads
                                       << (threads == 1 ? " thread)\n" : " threads)\n");
                             else
                                 err() << command << ": observer " << name << " joined\n";
                             err().flush();
                         });
        const net::OptimizerServer* s = server.get();
        QObject::connect(server.get(), &net::OptimizerServer::clientLeft,
                         [command, s](const QString& name, const QString& reason, int requeued) {
                             if (s->isFinished())
                                 return;  // the run is over: everybody leaves
                             err() << command << ": " << name << " left (" << reason << ")";
                             if (requeued > 0)
                                 err() << "; " << requeued << " job(s) re-queued";
                             err() << "\n";
                             err().flush();
                         });
        QObject::connect(server.get(), &net::OptimizerServer::clientRejected,
                         [command](const QString& address, const QString& reason) {
                             err() << command << ": dropped " << address << ": " << reason << "\n";
                             err().flush();
                         });
        QObject::connect(server.get(), &net::OptimizerServer::workerBanned,
                         [command](const QString& name, const QString& address, quint64 id) {
                             err() << command << ": banned worker " << name << " (" << address
                                   << "): its result for job " << id
                                   << " differs from the check; the checked value is used\n";
                             err().flush();
                         });
        QObject::connect(server.get(), &net::OptimizerServer::jobTimedOut,
                         [command](quint64 id, const QString& worker) {
                             err() << command << ": job " << id << " timed out on " << worker
                                   << "; handed out again\n";
                             err().flush();
                         });
        server->listen();
        err() << command << ": listening on " << settings.bindAddress.toString() << ":"
              << server->port() << " (token " << tokenPath
              << (tokenCreated ? ", made now: copy it to the workers' machines" : "") << ")\n";
        err().flush();
        return server;
    };
    backend.run = [](optim::Optimizer& optimizer, optim::Evaluator& evaluator,
                     const optim::RunCallbacks& callbacks, const optim::RunOptions& runOptions) {
        return net::serveOptimization(optimizer, static_cast<net::OptimizerServer&>(evaluator),
                                      callbacks, runOptions);
    };
    return runProblem(command, options, *problem, parser.value(output), backend);
}

}  // namespace roombots::cli
