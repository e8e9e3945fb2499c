#pragma once
// OptimizationPanel: learning a gait from the studio, locally or with an optimizer server.
//
// Local: choose the algorithm and its settings (from optim::defaultSettings), start, pause,
// continue, stop, or resume from a checkpoint; the run (optim::runOptimization with a thread
// pool of sim::GaitCalculator evaluations) goes on in a worker thread, and every completed
// iteration comes back by a queued call. A pause lets the batch in progress finish and hands
// out nothing new until continued; the run then ends exactly as it would have unpaused.
//
// Server: connect to a `roombots serve` run (host:port, token file or token text) as an
// observer (net::ObserverClient) to watch it, earlier iterations first, and optionally
// contribute local threads to it (RemoteWorker, the gait objective of the server's config).
//
// Either way: the best and mean objective per iteration in a Qt Charts curve, evaluations per
// second, the ETA and the best parameters. "Apply best" and "Watch best gait" hand the best
// parameters out (a server's only when its config has the design's open parameters).

#include "core/model/config.h"
#include "core/net/protocol.h"
#include "core/optim/optimizer.h"

#include <QElapsedTimer>
#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QStackedWidget;
class QTabWidget;
class QTableWidget;
class QThread;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace roombots::net {
class ObserverClient;
}

namespace roombots::widgets {

class RemoteWorker;

class OptimizationPanel : public QWidget {
    Q_OBJECT
public:
    explicit OptimizationPanel(QWidget* parent = nullptr);
    /// Cancels a run, closes a server connection and waits for their threads.
    ~OptimizationPanel() override;

    /// The configuration whose open parameters are optimized (taken at the start of a run);
    /// its <optimizer> gives the algorithm, seed, iterations and settings shown.
    void setConfig(const model::RobotConfig& config);

    // ---- a local run

    /// Starts a new run with the settings shown; false (with lastError()) when they are
    /// invalid, the configuration has no open parameters, or a run or connection is going on.
    bool start();
    /// Goes on with the run saved in the checkpoint file shown; false with lastError() when
    /// it cannot be read or was made for other parameters.
    bool resume();
    /// Asks the run to stop (running evaluations finish first); returns at once.
    void stop();
    /// Pauses the run: the evaluations of the batch in progress finish and are told, then
    /// nothing new is handed out until continueRun(). Returns at once; isPaused() once it
    /// holds.
    void pause();
    /// Goes on with a paused run, to the same result as if it had never paused.
    void continueRun();
    /// Stops the run and the server connection and waits for their threads (closing the
    /// window).
    void shutDown();
    /// Whether a local run's thread is going.
    bool isRunning() const;
    /// Whether a pause was asked for, and whether it holds (the run waits, nothing running).
    bool isPauseRequested() const { return isRunning() && pauseRequested_.load(); }
    bool isPaused() const { return isRunning() && pausedNow_; }

    // ---- a server's run

    /// Connects to the server shown as an observer, and also as a worker on the threads shown
    /// when "Contribute" is checked. Returns false (with lastError()) when the address or the
    /// token cannot be used, or a local run is going on; otherwise the connection goes on
    /// asynchronously (remoteConnected(), rows, remoteFinished() or remoteFailed()).
    bool connectToServer();
    /// Closes the connection to the server and stops contributing; the curve stays.
    void disconnectFromServer();
    /// Whether a server connection is open or being opened.
    bool isRemote() const { return observer_ != nullptr; }
    /// Whether the observer is authenticated and receives the server's rows.
    bool isWatching() const;
    /// Whether a worker of this studio is contributing threads (connected or reconnecting).
    bool isContributing() const { return contributing_ != nullptr; }
    /// Jobs this studio evaluated for the server since the last connectToServer().
    qint64 jobsContributed() const;
    /// The end of the server's run as the server announced it (empty before).
    const std::optional<net::RunSummary>& remoteSummary() const { return remoteSummary_; }
    /// Whether the rows shown come from a server (else from a local run).
    bool showsRemoteRun() const { return remoteRows_; }

    /// The parameter names and the best parameters so far (empty before any iteration).
    const QStringList& parameterNames() const { return names_; }
    const Eigen::VectorXd& bestParameters() const { return bestX_; }
    /// The log rows received so far for the chart.
    const std::vector<optim::LogRow>& rows() const { return rows_; }
    /// Whether the last local run ended by stop(); its stop reason.
    bool wasCancelled() const { return cancelled_; }
    const QString& stopReason() const { return stopReason_; }
    const QString& lastError() const { return lastError_; }

    /// The chart series: best and mean objective against the iteration.
    QtCharts::QLineSeries* bestSeries() const { return best_; }
    QtCharts::QLineSeries* meanSeries() const { return mean_; }

    /// The widgets, for tests and keyboard users.
    QTabWidget* modeTabs() const { return mode_; }
    QComboBox* algorithmBox() const { return algorithm_; }
    QSpinBox* iterationsBox() const { return iterations_; }
    QSpinBox* threadsBox() const { return threads_; }
    QSpinBox* seedBox() const { return seed_; }
    QTableWidget* settingsTable() const { return settings_; }
    QTableWidget* bestTable() const { return bestTable_; }
    QLineEdit* checkpointEdit() const { return checkpoint_; }
    QLabel* progressLabel() const { return progress_; }
    /// After a local run: the best gait from 8 starts turned 45 degrees apart (its mean
    /// distance and range), and whether its distance depends on the start.
    QLabel* startsLabel() const { return starts_; }
    QPushButton* startButton() const { return start_; }
    /// Pause (checked: Continue) takes the place of Start while a run goes on.
    QPushButton* pauseButton() const { return pause_; }
    QPushButton* stopButton() const { return stop_; }
    QPushButton* resumeButton() const { return resume_; }
    QPushButton* applyButton() const { return apply_; }
    QPushButton* watchButton() const { return watch_; }
    QLineEdit* serverEdit() const { return server_; }
    /// "Token file:" (index 0) or "Token:" (index 1): how tokenEdit() is read.
    QComboBox* tokenKindBox() const { return tokenKind_; }
    QLineEdit* tokenEdit() const { return token_; }
    QCheckBox* contributeBox() const { return contribute_; }
    QSpinBox* contributeThreadsBox() const { return contributeThreads_; }
    QPushButton* connectButton() const { return connect_; }
    QPushButton* disconnectButton() const { return disconnect_; }
    QLabel* contributionLabel() const { return contribution_; }

    /// Sets a setting of the table by name (e.g. "swarm_size"); false when it has none.
    bool setSetting(const QString& name, const QString& value);

Q_SIGNALS:
    /// A completed iteration was shown (of the local run or the server's).
    void iterationShown(const roombots::optim::LogRow& row);
    /// The local run ended (cancelled or finished).
    void runFinished(bool cancelled);
    /// The local run holds its pause (nothing is evaluated until continued).
    void runPaused();
    /// The observer was let in by the server; its rows follow.
    void remoteConnected();
    /// The server's run is over.
    void remoteFinished(const roombots::net::RunSummary& summary);
    /// The connection to the server ended before the run did (message as shown).
    void remoteFailed(const QString& message);
    /// The user asked to apply the best parameters (in parameterNames() order) to the design.
    void applyBestRequested(const Eigen::VectorXd& parameters);
    /// The user asked to watch the gait of the best parameters.
    void watchBestRequested(const Eigen::VectorXd& parameters);

private:
    void fillSettings();
    bool launch(std::unique_ptr<optim::Optimizer> optimizer);
    void clearCurve();
    void showRow(const optim::LogRow& row);
    void showLocalProgress(const optim::LogRow& row);
    void showRemoteProgress(const optim::LogRow& row);
    void showPaused();
    void finish(bool cancelled, const QString& reason, const QString& error,
                const QString& startsCheck);
    void showStartsCheck(const QString& text);
    void onRemoteConnected();
    void onRemoteFinished(const net::RunSummary& summary);
    void onRemoteFailed(const QString& reason);
    void closeRemote();
    void startContributing();
    void stopContributing();
    void updateContribution();
    bool bestFitsDesign();
    void updateButtons();
    void fail(const QString& message);
    /// No run going on and no server watched; otherwise says so and returns false.
    bool canRunLocally();
    void showProgress(const QString& text);
    double activeSeconds() const;

    model::RobotConfig config_;
    model::RobotConfig runConfig_;
    QStringList names_;
    Eigen::VectorXd bestX_;
    std::vector<optim::LogRow> rows_;
    QString lastError_;

    // the local run
    QThread* thread_ = nullptr;
    std::atomic<bool> cancel_{false};
    std::atomic<bool> pauseRequested_{false};
    bool pausedNow_ = false;
    qint64 startEvaluations_ = 0;
    qint64 startIterations_ = 0;
    qint64 maxIterations_ = 0;
    QElapsedTimer clock_;
    QElapsedTimer pausedClock_;
    qint64 pausedMs_ = 0;
    bool cancelled_ = false;
    QString stopReason_;

    // the server's run
    net::ObserverClient* observer_ = nullptr;
    QString remoteHost_;
    quint16 remotePort_ = 0;
    QString remoteAddress_;
    QByteArray remoteSecret_;
    std::optional<model::RobotConfig> remoteConfig_;
    std::optional<net::RunSummary> remoteSummary_;
    bool remoteRows_ = false;
    QElapsedTimer remoteClock_;
    qint64 connectedMs_ = -1;
    std::optional<optim::LogRow> rateReference_;
    qint64 rateReferenceMs_ = 0;
    qint64 lastRowMs_ = 0;
    // this studio's workers of the current connection (the contributing one and any that are
    // still stopping), and the jobs of those that stopped
    RemoteWorker* contributing_ = nullptr;
    std::vector<RemoteWorker*> workers_;
    qint64 jobsOfStoppedWorkers_ = 0;
    QString contributionState_;

    QTabWidget* mode_ = nullptr;
    QStackedWidget* runButtons_ = nullptr;
    QStackedWidget* startPause_ = nullptr;
    QComboBox* algorithm_ = nullptr;
    QSpinBox* iterations_ = nullptr;
    QSpinBox* threads_ = nullptr;
    QSpinBox* seed_ = nullptr;
    QTableWidget* settings_ = nullptr;
    QTableWidget* bestTable_ = nullptr;
    QLineEdit* checkpoint_ = nullptr;
    QLabel* progress_ = nullptr;
    QLabel* starts_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* pause_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* resume_ = nullptr;
    QPushButton* apply_ = nullptr;
    QPushButton* watch_ = nullptr;
    QLineEdit* server_ = nullptr;
    QComboBox* tokenKind_ = nullptr;
    QLineEdit* token_ = nullptr;
    QPushButton* browseToken_ = nullptr;
    QCheckBox* contribute_ = nullptr;
    QSpinBox* contributeThreads_ = nullptr;
    QPushButton* connect_ = nullptr;
    QPushButton* disconnect_ = nullptr;
    QLabel* contribution_ = nullptr;
    QtCharts::QChartView* chart_ = nullptr;
    QtCharts::QLineSeries* best_ = nullptr;
    QtCharts::QLineSeries* mean_ = nullptr;
    QtCharts::QValueAxis* x_ = nullptr;
    QtCharts::QValueAxis* y_ = nullptr;
};

}  // namespace roombots::widgets
