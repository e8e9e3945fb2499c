#pragma once
// The worker side of the optimizer server (report 2.3): connects to a server, proves the shared
// secret, receives the run's config once (identified by its hash), turns it into an
// OFCalculator through a factory (so this layer knows nothing of the simulation) and evaluates
// the jobs it is sent on N threads. Reconnects with back-off when the connection is lost.

#include "core/net/connection.h"
#include "core/optim/of_calculator.h"
#include "core/optim/thread_pool_evaluator.h"

#include <QObject>
#include <QTimer>
#include <functional>
#include <map>
#include <memory>

namespace roombots::net {

/// Builds the objective of a run from the config bytes the server sent. Throws roombots::Error
/// when the config is not usable (the worker then stops with failed()).
using CalculatorFactory =
    std::function<std::unique_ptr<optim::OFCalculator>(const QByteArray& config)>;

/// Settings of a Worker. Times in milliseconds.
struct WorkerSettings {
    /// Server address (name or IP) and port.
    QString host = QStringLiteral("127.0.0.1");
    quint16 port = 0;
    /// The shared secret (empty when the server has none).
    QByteArray secret;
    /// Evaluation threads; <= 0 means one per core.
    int threads = 1;
    /// Name in the server's logs; empty means defaultClientName().
    QString name;
    /// Largest frame accepted from the server [bytes].
    qint64 maxFrameBytes = kDefaultMaxFrameBytes;
    /// The server is taken for lost after this long without a frame (it sends heartbeats).
    int peerTimeoutMs = 30000;
    /// A connection attempt (TCP and handshake) is given up after this long.
    int connectTimeoutMs = 10000;
    /// Reconnection delay: starts at reconnectMinMs, doubles up to reconnectMaxMs.
    int reconnectMinMs = 200;
    int reconnectMaxMs = 5000;
    /// How often finished evaluations are collected from the threads.
    int pollMs = 2;
};

/// A worker: evaluates the jobs of a server until the server announces the end of the run
/// (finished()) or a fatal problem stops it (failed(): refused, server without the secret,
/// unusable config). Use it from the thread that created it (it needs an event loop).
class Worker : public QObject {
    Q_OBJECT
public:
    /// A worker for the server of settings, building objectives with factory.
    Worker(WorkerSettings settings, CalculatorFactory factory, QObject* parent = nullptr);
    /// Disconnects; waits for the evaluations running on the threads.
    ~Worker() override;

    /// Connects (and keeps reconnecting until stopped).
    void start();
    /// Disconnects and stops reconnecting.
    void stop();

    /// True while connected and authenticated.
    bool isConnected() const { return state_ == State::Working; }
    /// Results sent to a server so far.
    qint64 resultsSent() const { return resultsSent_; }
    /// Number of evaluation threads (known once a config arrived, else the setting).
    int threads() const;

Q_SIGNALS:
    /// Authenticated by the server at address ("host:port").
    void connected(const QString& address);
    /// The connection was lost (reason); the next attempt comes in retryMs.
    void disconnected(const QString& reason, int retryMs);
    /// The server announced the end of the run; the worker has stopped.
    void finished(const roombots::net::RunSummary& summary);
    /// A problem that retrying cannot fix; the worker has stopped.
    void failed(const QString& message);

private:
    enum class State { Idle, Connecting, AwaitWelcome, Working, Stopped };
    struct InFlight {
        quint64 generation = 0;
        quint64 serverId = 0;
    };

    void connectNow();
    void onMessage(const Message& m);
    void onClosed(const QString& reason);
    void onWelcome(const Message& m);
    void pollResults();
    void watchdog();
    void fail(const QString& message);

    WorkerSettings settings_;
    CalculatorFactory factory_;
    State state_ = State::Idle;
    Connection* connection_ = nullptr;
    quint64 generation_ = 0;  // one per connection: results of older ones are dropped
    QByteArray serverNonce_, clientNonce_;
    QTimer reconnectTimer_, pollTimer_, watchdogTimer_;
    int backoffMs_ = 0;

    // the objective of the cached config and its threads
    QByteArray cachedHash_;
    std::unique_ptr<optim::OFCalculator> calculator_;
    std::unique_ptr<optim::ThreadPoolEvaluator> pool_;
    quint64 nextLocalId_ = 1;
    std::map<quint64, InFlight> inFlight_;  // by local id
    qint64 resultsSent_ = 0;
};

}  // namespace roombots::net
