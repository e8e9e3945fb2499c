#pragma once
// The networked back-end shared by `roombots serve` and `roombots learn --serve`: its
// command-line options (port, address, token, time-outs, verification, local threads) and the
// OptimizerServer that hands a session's evaluations to workers, its events on stderr.

#include "app/cli/optimize_common.h"
#include "core/net/optimizer_server.h"

#include <QByteArray>
#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>

namespace roombots::cli {

/// The port `roombots serve` and `roombots work` use unless told otherwise.
constexpr int kDefaultPort = 7447;

/// What the network options say: the server's settings (with the secret), the local threads,
/// and where the token came from.
struct ServerSetup {
    net::ServerSettings settings;
    int localThreads = 0;
    QString tokenPath;
    bool tokenCreated = false;  ///< made now: the user must copy it to the workers
};

/// The network options, with their help.
struct ServerOptions {
    ServerOptions();
    QCommandLineOption port, bind, tokenFile, localThreads, jobTimeout, peerTimeout,
        handshakeTimeout, verify;

    void addTo(QCommandLineParser& parser) const;
    /// The name of the first of these options parser was given, or an empty string.
    QString firstGiven(const QCommandLineParser& parser) const;
    /// Reads the options and the token (this user's, made on first use, unless --token-file);
    /// prints what is wrong as "<command>: ..." and returns false.
    bool read(const QString& command, const QCommandLineParser& parser, ServerSetup* out) const;
};

/// A session back-end that serves config (a configuration file's text, sent to every worker)
/// with setup: it listens when the session starts, says so on stderr with the token's path,
/// and reports workers joining, leaving, banned and timed out.
Backend serverBackend(const QString& command, const QByteArray& config, const ServerSetup& setup);

}  // namespace roombots::cli
