#pragma once
// RemoteWorker: the studio contributing local threads to an optimizer server's run (report 2.3).
// A net::Worker, with the gait objective of the server's config bytes
// (sim::makeCalculatorFromConfigBytes, as `roombots work` builds it), lives in a thread of its
// own with its event loop, so neither the evaluations nor waiting for them when it stops ever
// block the GUI thread. What it does comes back as signals in the thread of this object.

#include "core/net/worker.h"

#include <QObject>
#include <atomic>

namespace roombots::sim {

class RemoteWorker : public QObject {
    Q_OBJECT
public:
    /// A worker for the server of settings (host, port, secret, threads); start() starts it.
    explicit RemoteWorker(net::WorkerSettings settings, QObject* parent = nullptr);
    /// Stops the worker and waits for its thread, and so for its running evaluations.
    ~RemoteWorker() override;

    /// Starts the worker's thread: it connects, and reconnects with back-off when the server
    /// is lost, until the run ends, a fatal problem stops it, or stop().
    void start();
    /// Asks the worker to disconnect and stop; returns at once (stopped() follows once the
    /// evaluations it was running have finished).
    void stop();
    /// Whether the worker's thread is going.
    bool isRunning() const { return thread_ != nullptr; }

    /// Results sent to the server so far (jobs this worker evaluated).
    qint64 resultsSent() const { return resultsSent_.load(); }
    /// Evaluation threads.
    int threads() const { return settings_.threads; }
    /// "host:port" of the server.
    QString address() const;

Q_SIGNALS:
    /// Authenticated by the server at address.
    void connected(const QString& address);
    /// The connection was lost (reason); the next attempt comes in retryMs.
    void disconnected(const QString& reason, int retryMs);
    /// The server announced the end of the run; the worker stops.
    void finished(const roombots::net::RunSummary& summary);
    /// A problem that retrying cannot fix (refused, unusable config); the worker stops.
    void failed(const QString& message);
    /// resultsSent() changed.
    void resultsSentChanged(qint64 results);
    /// The worker's thread has ended (after finished(), failed() or stop()).
    void stopped();

private:
    class Thread;
    void onThreadFinished();

    net::WorkerSettings settings_;
    Thread* thread_ = nullptr;
    std::atomic<qint64> resultsSent_{0};
};

}  // namespace roombots::sim
