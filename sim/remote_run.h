#pragma once
// RemoteRun: a `roombots serve` run seen from a studio: an observer (net::ObserverClient) that
// receives the run's iterations, the earlier ones first, and optionally a worker of this
// process (RemoteWorker) that contributes threads to it. It measures the rate and time left of
// the live part of the run and keeps the state of the contribution as data, so that a view
// only shows what it is told. Use it from the thread that created it (it needs an event loop).

#include "core/model/config.h"
#include "core/net/protocol.h"
#include "core/optim/optimizer.h"

#include <QElapsedTimer>
#include <QObject>
#include <optional>
#include <vector>

namespace roombots::net {
class ObserverClient;
}

namespace roombots::sim {

class RemoteWorker;

/// Splits "host:port" (an IPv6 host in brackets) into its parts; false when text is not one.
bool parseServerAddress(const QString& text, QString* host, quint16* port);

/// What the contributing worker of this process is doing.
enum class ContributionState {
    Off,           ///< not contributing
    Connecting,    ///< started, not yet let in
    Contributing,  ///< authenticated, evaluating the server's jobs
    Retrying,      ///< the connection was lost; the next attempt comes after retryMs
    Ended,         ///< the server's run ended while contributing
    Refused,       ///< a problem retrying cannot fix (a wrong secret, an unusable config)
};

/// The contribution, as a view shows it.
struct Contribution {
    ContributionState state = ContributionState::Off;
    int threads = 0;  ///< evaluation threads of the worker
    QString address;  ///< "host:port" of the server
    QString reason;   ///< Retrying: why the connection was lost; Refused: the message
    int retryMs = 0;  ///< Retrying: the wait before the next attempt [ms]
    qint64 jobs = 0;  ///< jobs this process evaluated for the run since connectToServer()
};

/// One iteration of the watched run.
struct RemoteProgress {
    optim::LogRow row;
    /// Whether the row came live (false: part of the earlier iterations sent at once when the
    /// observer joined); the rate and time left are measured over live rows only.
    bool live = false;
    double evaluationsPerSecond = -1;  ///< negative while unknown
    /// Time to the end of the run [s] (its iteration limit, else its evaluation budget, as
    /// the server announced them), negative while unknown.
    double secondsLeft = -1;
    int plannedIterations = 0;      ///< the run's iteration limit, 0 for none
    qint64 plannedEvaluations = 0;  ///< the run's evaluation budget, 0 for none
};

class RemoteRun : public QObject {
    Q_OBJECT
public:
    explicit RemoteRun(QObject* parent = nullptr);
    /// Closes the connection and waits for the contributing worker's evaluations.
    ~RemoteRun() override;

    /// Opens a connection to the server at host:port proving secret (empty: none), and
    /// contributes `threads` threads of this process when threads > 0. Asynchronous:
    /// connected(), progressed() rows, then finished() or failed(). Forgets an earlier run.
    void connectToServer(const QString& host, quint16 port, const QByteArray& secret,
                         int threads = 0);
    /// Closes the connection and stops contributing (no signal but contributionChanged()).
    void disconnectFromServer();
    /// Closes the connection and waits for the workers of this process to stop (their running
    /// evaluations finish first); no signal.
    void shutDown();
    /// Starts or stops contributing threads to the open connection's run.
    void startContributing(int threads);
    void stopContributing();

    /// Whether a connection is open or being opened.
    bool isOpen() const { return observer_ != nullptr; }
    /// Whether the observer is authenticated and receives the run's rows.
    bool isWatching() const;
    /// Whether a worker of this process is contributing or still stopping.
    bool isContributing() const { return contributing_ != nullptr; }
    /// "host:port" of the server.
    const QString& address() const { return address_; }

    /// The run's configuration as the server sent it, once connected (empty when it cannot
    /// be read here); its open parameters name the rows' best points.
    const std::optional<model::RobotConfig>& config() const { return config_; }
    const QStringList& parameterNames() const { return names_; }
    /// The rows received so far.
    const std::vector<optim::LogRow>& rows() const { return rows_; }
    /// The end of the run as the server announced it (empty before).
    const std::optional<net::RunSummary>& summary() const { return summary_; }
    /// What the contributing worker does.
    const Contribution& contribution() const { return contribution_; }
    /// Why the run's best parameters cannot be set into design (its config cannot be read
    /// here, or it optimizes other open parameters), or nothing when they can.
    std::optional<QString> unusableFor(const model::RobotConfig& design) const;
    /// Whether the run learns a gait for design's robot with a CPG of its own (the same
    /// modules, other open parameters: `roombots learn FILE --serve` of the design's file).
    /// Its best parameters then belong to config(), which replaces the design's CPG whole.
    bool learnsGaitOf(const model::RobotConfig& design) const;

Q_SIGNALS:
    /// The observer was let in; rows follow.
    void connected();
    /// One iteration of the run.
    void progressed(const roombots::sim::RemoteProgress& progress);
    /// The server's run is over; the connection closes.
    void finished(const roombots::net::RunSummary& summary);
    /// The connection ended before the run did: message says where and why ("Lost the server
    /// at ..." once it had been watched, "Cannot watch the run of ..." before).
    void failed(const QString& message);
    /// The contribution changed (state or jobs).
    void contributionChanged(const roombots::sim::Contribution& contribution);

private:
    void onConnected();
    void onRow(const optim::LogRow& row);
    void onFinished(const net::RunSummary& summary);
    void onFailed(const QString& reason);
    void closeObserver();
    void setContribution(ContributionState state, const QString& reason = QString(),
                         int retryMs = 0);
    void updateJobs();

    net::ObserverClient* observer_ = nullptr;
    QString host_;
    quint16 port_ = 0;
    QByteArray secret_;
    QString address_;
    std::optional<model::RobotConfig> config_;
    QStringList names_;
    std::vector<optim::LogRow> rows_;
    std::optional<net::RunSummary> summary_;

    // the rate of the live rows [ms on clock_]
    QElapsedTimer clock_;
    qint64 connectedMs_ = -1;
    std::optional<optim::LogRow> rateReference_;
    qint64 rateReferenceMs_ = 0;
    qint64 lastRowMs_ = 0;

    // this process's workers of the connection (the contributing one and those still
    // stopping) and the jobs of the ones that stopped
    RemoteWorker* contributing_ = nullptr;
    std::vector<RemoteWorker*> workers_;
    qint64 jobsOfStoppedWorkers_ = 0;
    Contribution contribution_;
};

}  // namespace roombots::sim

Q_DECLARE_METATYPE(roombots::sim::RemoteProgress)
Q_DECLARE_METATYPE(roombots::sim::Contribution)
