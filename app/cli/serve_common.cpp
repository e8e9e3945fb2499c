#include "app/cli/serve_common.h"

#include "core/net/protocol.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"

#include <cmath>

namespace roombots::cli {

namespace {

// seconds as whole milliseconds
int millis(double seconds) {
    return static_cast<int>(std::lround(seconds * 1000.0));
}

}  // namespace

ServerOptions::ServerOptions()
    : port(QStringLiteral("port"),
           QStringLiteral("TCP port to listen on (default %1; 0 picks a free one, printed on "
                          "stderr).")
               .arg(kDefaultPort),
           QStringLiteral("P"), QString::number(kDefaultPort)),
      bind(QStringLiteral("bind"),
           QStringLiteral("Address to listen on (default 127.0.0.1: this machine only; 0.0.0.0 "
                          "for every interface)."),
           QStringLiteral("ADDR"), QStringLiteral("127.0.0.1")),
      tokenFile(QStringLiteral("token-file"),
                QStringLiteral("File holding the shared secret workers must prove (never sent). "
                               "Default: this user's token file (ROOMBOTS_TOKEN_FILE, or "
                               "~/.config/roombots/token), made with a random token on first use."),
                QStringLiteral("F")),
      localThreads(QStringLiteral("local-threads"),
                   QStringLiteral("Also evaluate on N threads of this process (default 0)."),
                   QStringLiteral("N"), QStringLiteral("0")),
      jobTimeout(
          QStringLiteral("job-timeout"),
          QStringLiteral("Hand a job to another worker when unanswered after S seconds (default "
                         "600)."),
          QStringLiteral("S"), QStringLiteral("600")),
      peerTimeout(
          QStringLiteral("peer-timeout"),
          QStringLiteral("Drop a worker silent for S seconds and re-queue its jobs (default 30)."),
          QStringLiteral("S"), QStringLiteral("30")),
      handshakeTimeout(
          QStringLiteral("handshake-timeout"),
          QStringLiteral("Drop a client that does not authenticate within S seconds (default "
                         "10)."),
          QStringLiteral("S"), QStringLiteral("10")),
      verify(
          QStringLiteral("verify"),
          QStringLiteral("Check workers: every result of a new worker until 8 have matched, then "
                         "this share of its results (default 0.1), is run again on a thread of "
                         "this process and must match to the bit; a worker that differs is "
                         "banned for the run and the checked value is used. 0: believe workers."),
          QStringLiteral("FRACTION"), QStringLiteral("0.1")) {}

void ServerOptions::addTo(QCommandLineParser& parser) const {
    parser.addOptions(
        {port, bind, tokenFile, localThreads, jobTimeout, peerTimeout, handshakeTimeout, verify});
}

QString ServerOptions::firstGiven(const QCommandLineParser& parser) const {
    for (const QCommandLineOption* o : {&port, &bind, &tokenFile, &localThreads, &jobTimeout,
                                        &peerTimeout, &handshakeTimeout, &verify})
        if (parser.isSet(*o))
            return o->names().first();
    return QString();
}

bool ServerOptions::read(const QString& command, const QCommandLineParser& parser,
                         ServerSetup* out) const {
    bool ok = true;
    net::ServerSettings& settings = out->settings;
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
    out->localThreads = intOption(parser, QStringLiteral("local-threads"), 0, 1024, &ok);
    settings.verifyFraction = numberOption(parser, QStringLiteral("verify"), 0, 1, &ok);
    if (!ok)
        return false;
    // the token given, else this user's, made on first use (never the empty key)
    out->tokenPath = parser.isSet(tokenFile) ? parser.value(tokenFile) : net::defaultTokenPath();
    try {
        QStringList warnings;
        settings.secret =
            parser.isSet(tokenFile)
                ? net::readTokenFile(out->tokenPath, &warnings)
                : net::loadOrCreateToken(out->tokenPath, &out->tokenCreated, &warnings);
        for (const QString& w : warnings)
            err() << command << ": warning: " << w << "\n";
    } catch (const Error& e) {
        err() << command << ": " << e.message() << "\n";
        return false;
    }
    return true;
}

Backend serverBackend(const QString& command, const QByteArray& config, const ServerSetup& setup) {
    const net::ServerSettings settings = setup.settings;
    const int local = setup.localThreads;
    const QString tokenPath = setup.tokenPath;
    const bool tokenCreated = setup.tokenCreated;
    Backend backend;
    backend.makeEvaluator = [=](sim::OptimizationProblem& p) -> std::unique_ptr<optim::Evaluator> {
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
    return backend;
}

}  // namespace roombots::cli
