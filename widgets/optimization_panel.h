#pragma once
// OptimizationPanel: learning a gait from the studio. Choose the algorithm and its settings
// (from optim::defaultSettings), start, stop or resume from a checkpoint; the run
// (optim::runOptimization with a thread pool of sim::GaitCalculator evaluations) goes on in
// a worker thread, and every completed iteration comes back by a queued call: the best and
// mean objective per iteration in a Qt Charts curve, evaluations per second, the ETA and
// the best parameters. "Apply best" and "Watch best gait" hand the best parameters out.

#include "core/model/config.h"
#include "core/optim/optimizer.h"

#include <QElapsedTimer>
#include <QWidget>
#include <atomic>
#include <memory>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QThread;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace roombots::widgets {

class OptimizationPanel : public QWidget {
    Q_OBJECT
public:
    explicit OptimizationPanel(QWidget* parent = nullptr);
    /// Cancels a run and waits for its thread.
    ~OptimizationPanel() override;

    /// The configuration whose open parameters are optimized (taken at the start of a run);
    /// its <optimizer> gives the algorithm, seed, iterations and settings shown.
    void setConfig(const model::RobotConfig& config);

    /// Starts a new run with the settings shown; false (with lastError()) when they are
    /// invalid, the configuration has no open parameters, or a run is going on.
    bool start();
    /// Goes on with the run saved in the checkpoint file shown; false with lastError() when
    /// it cannot be read or was made for other parameters.
    bool resume();
    /// Asks the run to stop (running evaluations finish first); returns at once.
    void stop();
    /// Stops the run and waits for its thread (closing the window).
    void shutDown();
    /// Whether a run's thread is going.
    bool isRunning() const;

    /// The parameter names and the best parameters so far (empty before any iteration).
    const QStringList& parameterNames() const { return names_; }
    const Eigen::VectorXd& bestParameters() const { return bestX_; }
    /// The log rows received so far for the chart.
    const std::vector<optim::LogRow>& rows() const { return rows_; }
    /// Whether the last run ended by stop(); its stop reason.
    bool wasCancelled() const { return cancelled_; }
    const QString& stopReason() const { return stopReason_; }
    const QString& lastError() const { return lastError_; }

    /// The chart series: best and mean objective against the iteration.
    QtCharts::QLineSeries* bestSeries() const { return best_; }
    QtCharts::QLineSeries* meanSeries() const { return mean_; }

    /// The widgets, for tests and keyboard users.
    QComboBox* algorithmBox() const { return algorithm_; }
    QSpinBox* iterationsBox() const { return iterations_; }
    QSpinBox* threadsBox() const { return threads_; }
    QSpinBox* seedBox() const { return seed_; }
    QTableWidget* settingsTable() const { return settings_; }
    QTableWidget* bestTable() const { return bestTable_; }
    QLineEdit* checkpointEdit() const { return checkpoint_; }
    QLabel* progressLabel() const { return progress_; }
    QPushButton* startButton() const { return start_; }
    QPushButton* stopButton() const { return stop_; }
    QPushButton* resumeButton() const { return resume_; }
    QPushButton* applyButton() const { return apply_; }
    QPushButton* watchButton() const { return watch_; }

    /// Sets a setting of the table by name (e.g. "swarm_size"); false when it has none.
    bool setSetting(const QString& name, const QString& value);

Q_SIGNALS:
    /// A completed iteration was shown.
    void iterationShown(const roombots::optim::LogRow& row);
    /// The run ended (cancelled or finished).
    void runFinished(bool cancelled);
    /// The user asked to apply the best parameters (in parameterNames() order) to the design.
    void applyBestRequested(const Eigen::VectorXd& parameters);
    /// The user asked to watch the gait of the best parameters.
    void watchBestRequested(const Eigen::VectorXd& parameters);

private:
    void fillSettings();
    bool launch(std::unique_ptr<optim::Optimizer> optimizer);
    void showRow(const optim::LogRow& row);
    void finish(bool cancelled, const QString& reason, const QString& error);
    void updateButtons();
    void fail(const QString& message);

    model::RobotConfig config_;
    model::RobotConfig runConfig_;
    QThread* thread_ = nullptr;
    std::atomic<bool> cancel_{false};
    QStringList names_;
    Eigen::VectorXd bestX_;
    std::vector<optim::LogRow> rows_;
    qint64 startEvaluations_ = 0;
    qint64 startIterations_ = 0;
    qint64 maxIterations_ = 0;
    QElapsedTimer clock_;
    bool cancelled_ = false;
    QString stopReason_;
    QString lastError_;

    QComboBox* algorithm_ = nullptr;
    QSpinBox* iterations_ = nullptr;
    QSpinBox* threads_ = nullptr;
    QSpinBox* seed_ = nullptr;
    QTableWidget* settings_ = nullptr;
    QTableWidget* bestTable_ = nullptr;
    QLineEdit* checkpoint_ = nullptr;
    QLabel* progress_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* resume_ = nullptr;
    QPushButton* apply_ = nullptr;
    QPushButton* watch_ = nullptr;
    QtCharts::QChartView* chart_ = nullptr;
    QtCharts::QLineSeries* best_ = nullptr;
    QtCharts::QLineSeries* mean_ = nullptr;
    QtCharts::QValueAxis* x_ = nullptr;
    QtCharts::QValueAxis* y_ = nullptr;
};

}  // namespace roombots::widgets
