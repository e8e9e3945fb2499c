#pragma once
// OptimizationPanel: the view of a gait optimization, local or on an optimizer server. It runs
// nothing itself: a local run is a sim::OptimizationSession (the one `roombots optimize` uses),
// a server's run a sim::RemoteRun; the panel turns its fields into their settings, starts,
// pauses and stops them, and shows what their signals carry.
//
// Local: the algorithm and its settings (from optim::defaultSettings), iterations, threads,
// seed and a checkpoint file; Start, Pause / Continue (the run ends exactly as it would have
// unpaused), Stop, Resume from the checkpoint. After the run the session's check of the best
// gait from 8 starts is shown.
//
// Server: a `roombots serve` run (host:port, token file or token text) watched as an observer,
// its earlier iterations first, optionally with threads of this studio contributing to it.
//
// Either way: the best and mean objective per iteration (Qt Charts), evaluations per second,
// the time left and the best parameters. "Apply best" and "Watch best gait" hand the best
// parameters out (a server's only when its config has the design's open parameters). A
// server's run that learns a gait for the design's robot with a CPG of its own (`roombots
// learn FILE --serve`) hands out its robot with the best gait instead, as a learning run does.

#include "core/model/config.h"
#include "core/net/protocol.h"
#include "core/optim/optimizer.h"
#include "widgets/objective_view.h"
#include "widgets/optimization_forms.h"

#include <QWidget>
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
class QTimer;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace roombots::sim {
class OptimizationSession;
class RemoteRun;
struct Contribution;
struct RemoteProgress;
struct SessionProgress;
struct SessionResult;
enum class SessionState;
}  // namespace roombots::sim

namespace roombots::widgets {

/// Evaluations of a Learn to walk run (as `roombots learn`'s default budget).
inline constexpr int kLearnBudget = 300;

class OptimizationPanel : public QWidget {
    Q_OBJECT
public:
    explicit OptimizationPanel(QWidget* parent = nullptr);
    /// Cancels a run, closes a server connection and waits for their threads.
    ~OptimizationPanel() override;

    /// The configuration whose open parameters are optimized (taken at the start of a run);
    /// its <optimizer> gives the algorithm, seed, iterations and settings shown. The last
    /// local run's results stay; its best applies only while config has its open parameters.
    void setConfig(const model::RobotConfig& config);
    /// Clears the last local run's results (another document); nothing while a run goes on,
    /// nor for a server's run (its best applies to the server's file once opened).
    void forgetResults();

    // ---- a local run

    /// Starts a new run with the settings shown; false (with lastError()) when they are
    /// invalid, the configuration has no open parameters, or a run or connection is going on.
    bool start();
    /// Learns a gait for prepared (a robot made ready to learn: sim::learningConfig()) with
    /// the settings shown but at most budget evaluations and no checkpoint; when it ends
    /// normally with a best gait, learned() carries prepared with it. False (with
    /// lastError()) when a run or connection is going on or prepared has no open parameters.
    bool startLearning(const model::RobotConfig& prepared, qint64 budget);
    /// Whether the local run is a learning run (startLearning()).
    bool isLearning() const { return learning_.has_value(); }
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
    bool isPauseRequested() const;
    bool isPaused() const;
    /// The local run (also after it ended), or null.
    const sim::OptimizationSession* session() const { return session_.get(); }

    // ---- a server's run

    /// Connects to the server shown as an observer, and also as a worker on the threads shown
    /// when "Contribute" is checked. Returns false (with lastError()) when the address or the
    /// token cannot be used, or a local run is going on; otherwise the connection goes on
    /// asynchronously (remoteConnected(), rows, remoteFinished() or remoteFailed()).
    bool connectToServer();
    /// Closes the connection to the server and stops contributing; the curve stays.
    void disconnectFromServer();
    /// Whether a server connection is open or being opened.
    bool isRemote() const;
    /// Whether the observer is authenticated and receives the server's rows.
    bool isWatching() const;
    /// Whether a worker of this studio is contributing threads (connected or reconnecting).
    bool isContributing() const;
    /// Jobs this studio evaluated for the server since the last connectToServer().
    qint64 jobsContributed() const;
    /// The end of the server's run as the server announced it (empty before).
    const std::optional<net::RunSummary>& remoteSummary() const;
    /// The server's run as a model (its rows, config, contribution).
    const sim::RemoteRun* remoteRun() const { return remote_; }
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
    QtCharts::QLineSeries* bestSeries() const { return results_->bestSeries(); }
    QtCharts::QLineSeries* meanSeries() const { return results_->meanSeries(); }

    /// The widgets, for tests and keyboard users.
    QTabWidget* modeTabs() const { return mode_; }
    QComboBox* algorithmBox() const { return local_->algorithmBox(); }
    QComboBox* engineBox() const { return engine_; }
    QSpinBox* iterationsBox() const { return local_->iterationsBox(); }
    QSpinBox* threadsBox() const { return local_->threadsBox(); }
    QSpinBox* seedBox() const { return local_->seedBox(); }
    QTableWidget* settingsTable() const { return local_->settingsTable(); }
    QTableWidget* bestTable() const { return results_->bestTable(); }
    QLineEdit* checkpointEdit() const { return local_->checkpointEdit(); }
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
    QLineEdit* serverEdit() const { return server_->serverEdit(); }
    /// "Token file:" (index 0) or "Token:" (index 1): how tokenEdit() is read.
    QComboBox* tokenKindBox() const { return server_->tokenKindBox(); }
    QLineEdit* tokenEdit() const { return server_->tokenEdit(); }
    QCheckBox* contributeBox() const { return server_->contributeBox(); }
    QSpinBox* contributeThreadsBox() const { return server_->contributeThreadsBox(); }
    QPushButton* connectButton() const { return connect_; }
    QPushButton* disconnectButton() const { return disconnect_; }
    QLabel* contributionLabel() const { return server_->contributionLabel(); }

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
    /// The user asked to watch a server's learned robot (the design's robot with the server's
    /// CPG and best gait).
    void watchRobotRequested(const roombots::model::RobotConfig& config);
    /// The user asked to let the design learn to walk (Learn to walk).
    void learnRequested();
    /// The user chose another engine for the design.
    void engineChosen(roombots::model::Engine engine);
    /// A learning run ended with a best gait: the prepared robot with it. Also "Apply best"
    /// of a server's run that learns a gait for the design's robot.
    void learned(const roombots::model::RobotConfig& config);

private:
    bool launch(std::unique_ptr<sim::OptimizationSession> session);
    void clearCurve();
    void showRow(const optim::LogRow& row);
    void flushCurve();
    void showLocalProgress(const sim::SessionProgress& progress);
    void showRemoteProgress(const sim::RemoteProgress& progress);
    void showSessionState(sim::SessionState state);
    void showResult(const sim::SessionResult& result);
    void showStartsCheck(const QString& text);
    /// The server's robot with its best gait, when the server's run learns one for the
    /// design's robot (RemoteRun::learnsGaitOf()).
    std::optional<model::RobotConfig> serversLearnedRobot();
    bool bestFitsDesign();
    /// Whether the design has the open parameters of the rows shown.
    bool designHasRunsParameters() const;
    void updateButtons();
    void fail(const QString& message);
    /// No run going on and no server watched; otherwise says so and returns false.
    bool canRunLocally();
    void showProgress(const QString& text);

    model::RobotConfig config_;
    std::optional<model::RobotConfig> learning_;  // the prepared robot of a learning run
    QStringList names_;
    Eigen::VectorXd bestX_;
    std::vector<optim::LogRow> rows_;
    QString lastError_;
    bool remoteRows_ = false;
    bool resultsFit_ = true;  // a local run's best applies to the design
    bool cancelled_ = false;
    QString stopReason_;
    std::unique_ptr<sim::OptimizationSession> session_;  // the local run (kept once over)
    sim::RemoteRun* remote_ = nullptr;

    QTabWidget* mode_ = nullptr;
    LocalRunForm* local_ = nullptr;
    ServerForm* server_ = nullptr;
    QStackedWidget* runButtons_ = nullptr;
    QStackedWidget* startPause_ = nullptr;
    ObjectiveView* results_ = nullptr;
    QLabel* progress_ = nullptr;
    QLabel* starts_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* pause_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* resume_ = nullptr;
    QComboBox* engine_ = nullptr;
    QPushButton* learn_ = nullptr;
    QPushButton* apply_ = nullptr;
    QPushButton* watch_ = nullptr;
    QPushButton* connect_ = nullptr;
    QPushButton* disconnect_ = nullptr;
    QTimer* refresh_ = nullptr;  // the curve's points go to the chart at display rate
    bool curveDirty_ = false;
};

}  // namespace roombots::widgets
