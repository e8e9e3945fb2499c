#pragma once
// OptimizerServer (report 2.3): an optim::Evaluator whose evaluations run on workers connected
// over TCP, and optionally on local threads as well. runOptimization() drives it like the
// thread pool; serveOptimization() also streams progress to observers and announces the end.
//
// Nothing is lost or counted twice: a job lives in the server until its first result comes
// back; a lost worker's jobs, and jobs past their time-out, go back to the front of the queue;
// later results of a job are ignored. The network is served in a thread of the server's own,
// so the thread that drives the optimization never runs a nested event loop.
//
// Workers are verified, not believed: a result is accepted only for a job given to that
// connection (anything else ends it); with verification on (ServerSettings::verifyFraction),
// every result of a new worker, then a random share, is held until the same job has run on
// the local evaluator, and its value must be the same to the bit (evaluations are
// deterministic). A mismatch bans the worker for the run; the checked value is the one used.
// A worker gets one job at first and one more for each result it returns, up to its threads;
// a job that a worker sits on is run again elsewhere once everything else is done.

#include "core/net/connection.h"
#include "core/optim/evaluator.h"
#include "core/optim/run.h"

#include <QHostAddress>
#include <QObject>
#include <atomic>
#include <memory>
#include <set>
#include <vector>

class QThread;

namespace roombots::net {

/// Settings of an OptimizerServer. Times in milliseconds.
struct ServerSettings {
    /// Address to listen on; loopback unless told otherwise.
    QHostAddress bindAddress = QHostAddress::LocalHost;
    /// Port to listen on; 0 picks a free one (see OptimizerServer::port()).
    quint16 port = 0;
    /// Shared secret clients must prove; empty means no secret (only allowed on loopback).
    QByteArray secret;
    /// Largest frame accepted from a client [bytes].
    qint64 maxFrameBytes = kDefaultMaxFrameBytes;
    /// A client must complete the handshake within this time or is dropped.
    int handshakeTimeoutMs = 10000;
    /// Period of the heartbeats sent to clients.
    int heartbeatMs = 2000;
    /// A client silent (no frame, not even a heartbeat answer) for this long is dropped.
    int peerTimeoutMs = 30000;
    /// A job not answered within this time is handed out again to another worker (the first
    /// result wins; the late worker's thread counts as busy until it answers).
    int jobTimeoutMs = 600000;
    /// A remote job running this many times longer than a typical job (and at least
    /// minSpeculationMs) is run again on a free worker or local thread when nothing else is
    /// waiting (the first result wins): a stuck or hoarding worker cannot stall the run.
    double speculationFactor = 4.0;
    int minSpeculationMs = 1000;
    /// Verification: the share of a proven worker's results that are checked by running the
    /// same job on the local evaluator (0: none, every result believed). Needs a local
    /// evaluator (setLocalEvaluator).
    double verifyFraction = 0.0;
    /// A worker's first results that are all checked before it counts as proven.
    int probationResults = 8;
    /// How often time-outs are checked.
    int housekeepingMs = 100;
    /// While local threads are busy, how often the network thread looks at them.
    int localPollMs = 2;
};

/// Counters of what happened on a server, for logs and tests.
struct ServerStats {
    qint64 jobsSent = 0;         ///< jobs handed to remote workers (re-sends included)
    qint64 jobsLocal = 0;        ///< jobs run on the local threads
    qint64 jobsRequeued = 0;     ///< jobs put back in the queue (lost worker or time-out)
    qint64 jobsSpeculated = 0;   ///< slow remote jobs run again elsewhere (first result wins)
    qint64 resultsIgnored = 0;   ///< results for jobs already answered
    qint64 resultsRejected = 0;  ///< results for jobs not given to that connection (it is ended)
    qint64 resultsChecked = 0;   ///< remote results checked on the local evaluator
    qint64 workersBanned = 0;    ///< workers whose result differed from its check
    qint64 clientsRejected = 0;  ///< connections dropped before or at authentication
    qint64 workersLost = 0;      ///< authenticated workers that went away mid-run
    qint64 observersJoined = 0;  ///< observers that were welcomed
};

/// The optimizer server: hands the candidates submitted to it out to connected workers (and
/// local threads), and returns their results from collect().
///
/// Threads: the network (listening, the connections, heartbeats, time-outs, the local
/// evaluator) runs in a thread of the server's own, with its own event loop; nothing there
/// waits for the driver. The driver (submit, collect, outstanding, cancel, publish, finish)
/// calls from one thread at a time; collect() waits on a condition, never in a nested event
/// loop. The signals are emitted in the server object's thread: queued there, and also
/// delivered by collect() when the driver is that thread. The queries (port, workerCount,
/// remoteThreads, stats, isFinished) may be called from any thread.
class OptimizerServer : public QObject, public optim::Evaluator {
    Q_OBJECT
public:
    /// A server for the run of config (bytes sent to every worker, e.g. the XML file).
    /// settings.secret empty is refused unless binding to a loopback address.
    OptimizerServer(QByteArray config, ServerSettings settings, QObject* parent = nullptr);
    /// Closes every connection and stops the network thread.
    ~OptimizerServer() override;

    /// Starts listening. Throws roombots::Error when the address cannot be bound, or when
    /// there is no secret on a non-loopback address.
    void listen();
    /// The port listened on (after listen()).
    quint16 port() const { return port_; }
    /// The settings.
    const ServerSettings& settings() const { return settings_; }

    /// Also evaluates on local, at most maxJobs jobs at a time (e.g. a ThreadPoolEvaluator of
    /// maxJobs threads): the checks of verification first, then jobs unless runsJobs is false
    /// (a local evaluator for checks only). Call before the run. From then on local is used
    /// from the network thread only; a SerialEvaluator would evaluate there and hold up the
    /// network meanwhile, so give a thread pool.
    void setLocalEvaluator(std::unique_ptr<optim::Evaluator> local, int maxJobs,
                           bool runsJobs = true);

    // optim::Evaluator
    void submit(const std::vector<optim::Candidate>& candidates) override;
    std::vector<optim::EvaluationResult> collect(int timeoutMs) override;
    int outstanding() const override;
    int cancel() override;

    /// How long the run goes, told to every client that joins from now on (serveOptimization()
    /// sets the optimizer's).
    void setRunLimits(const RunLimits& limits);
    /// Sends row to the observers (and keeps it for observers that join later).
    void publish(const optim::LogRow& row);
    /// Announces the end of the run to every client, flushes (waiting up to flushMs) and
    /// closes the connections; workers then stop.
    void finish(const RunSummary& summary, int flushMs = 2000);

    /// True once finish() was called.
    bool isFinished() const { return finished_; }
    /// Authenticated workers connected now.
    int workerCount() const;
    /// Threads of the authenticated workers connected now.
    int remoteThreads() const;
    /// Counters so far.
    ServerStats stats() const;

Q_SIGNALS:
    /// A worker or observer authenticated (name as the client gave it, role, threads).
    void clientJoined(const QString& name, roombots::net::Role role, int threads);
    /// An authenticated client went away; requeued counts the jobs put back.
    void clientLeft(const QString& name, const QString& reason, int requeued);
    /// A connection was dropped before or at authentication (address, reason).
    void clientRejected(const QString& address, const QString& reason);
    /// A job passed its time-out and was handed out again.
    void jobTimedOut(quint64 id, const QString& worker);
    /// A worker's result differed from the local check of the same job: it is banned for the
    /// run (name, address, the job).
    void workerBanned(const QString& name, const QString& address, quint64 id);

private:
    class Hub;
    struct Mailbox;

    // runs f in the network thread and waits for it (at once when called from there)
    template <typename F>
    void onNetwork(F&& f) const;
    // delivers the signals queued for this object (the driver in this object's thread)
    void deliverSignals();

    ServerSettings settings_;
    std::unique_ptr<Mailbox> mailbox_;
    QThread* network_ = nullptr;
    Hub* hub_ = nullptr;         // lives in network_
    std::set<quint64> pending_;  // ids submitted and not collected yet (driver only)
    quint16 port_ = 0;
    std::atomic<bool> finished_{false};
};

/// runOptimization() on server, publishing each log row to the observers and announcing the
/// end (server.finish()) when the run is over.
optim::RunResult serveOptimization(optim::Optimizer& optimizer, OptimizerServer& server,
                                   const optim::RunCallbacks& callbacks = {},
                                   const optim::RunOptions& options = {});

}  // namespace roombots::net
