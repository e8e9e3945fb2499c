#pragma once
// SimulationPanel: the live simulation view. Play, pause, step and reset a SimulationWorker
// running in its own thread at real time, x4 or as fast as possible, up to the file's
// duration (then it says so, or starts again with Loop); plot the chosen joint's neuron
// output, servo target and servo angle against time (the report's Fig. 3.4/3.5) and the
// distance covered by the centre of mass (Qt Charts). Snapshots are taken as they come but
// shown at display rate: the charts get their points in one batch per refresh (bounded,
// decimated series) and the 3D view the latest poses only (posesChanged()), so a simulation
// as fast as possible never holds up the GUI thread. Reset goes back to the design. "Check
// convergence" runs the study of sim/convergence.h in the background (sim::ConvergenceJob;
// progress and result in the status line; the button stops it).

#include "core/model/config.h"
#include "core/model/kinematics.h"
#include "widgets/simulation_worker.h"

#include <QPointer>
#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QThread;
class QTimer;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace roombots::sim {
class ConvergenceJob;
struct SettingResult;
}  // namespace roombots::sim

namespace roombots::widgets {

class SeriesBuffer;

class SimulationPanel : public QWidget {
    Q_OBJECT
public:
    /// Speeds offered, in the order of speedBox(): x1, x4, as fast as possible.
    enum class Speed { RealTime, Times4, Fastest };

    /// A panel with its worker thread started (no configuration loaded yet).
    explicit SimulationPanel(QWidget* parent = nullptr);
    /// Stops the worker and waits for its thread.
    ~SimulationPanel() override;

    /// The configuration to simulate: builds a new simulation (paused, time 0) and goes
    /// back to the design. Stops a convergence study and forgets its report.
    void setConfig(const model::RobotConfig& config);
    /// The configuration simulated.
    const model::RobotConfig& config() const { return config_; }

    /// Plays (from the start again once the run has ended), pauses, does one control step, or
    /// rebuilds the simulation at time 0.
    void play();
    void pause();
    void step();
    void reset();
    /// Sets the speed of play.
    void setSpeed(Speed speed);
    /// Chooses the joint (3 * module + joint) whose traces are plotted; clears the traces.
    void setTraceJoint(int joint);

    /// Starts the convergence study of the configuration: the default settings for its own,
    /// `headings` starts each, on one thread per core. Does nothing while one runs.
    void checkConvergence(int headings = 4);
    /// Stops a running study: no result, no more runs start; the ones running finish in the
    /// background (the panel waits for them only when it shuts down).
    void stopConvergenceCheck();
    bool isCheckingConvergence() const { return study_ != nullptr; }
    /// The report of the last finished study (sim::convergenceReport), or empty.
    const QString& lastConvergenceReport() const { return convergenceReport_; }

    /// Stops the worker and waits for its thread (closing the window); the panel stays
    /// inert afterwards.
    void shutDown();
    /// Whether the worker thread runs.
    bool isWorkerRunning() const;
    /// Whether the simulation plays (as last reported by the worker).
    bool isPlaying() const { return playing_; }
    /// Whether the run reached the file's duration (and stopped there).
    bool isAtEnd() const { return atEnd_; }
    /// With loop on, a run that reaches its duration starts again.
    void setLoop(bool on);
    /// Whether the view should show the simulation (false: the design).
    bool isShowingSimulation() const { return showing_; }
    /// The last snapshot received from the current simulation.
    const std::optional<SimulationSnapshot>& lastSnapshot() const { return last_; }
    /// The last error reported by the worker.
    const QString& lastError() const { return lastError_; }

    /// The trace series: neuron output, servo target and servo angle of the chosen joint
    /// [deg] and the distance covered [m], all against simulated time [s].
    QtCharts::QLineSeries* outputSeries() const { return output_; }
    QtCharts::QLineSeries* targetSeries() const { return target_; }
    QtCharts::QLineSeries* angleSeries() const { return angle_; }
    QtCharts::QLineSeries* distanceSeries() const { return distance_; }

    /// The widgets, for tests and keyboard users.
    QPushButton* playButton() const { return play_; }
    QPushButton* stepButton() const { return step_; }
    QPushButton* resetButton() const { return reset_; }
    QPushButton* convergenceButton() const { return check_; }
    QComboBox* speedBox() const { return speed_; }
    QComboBox* jointBox() const { return joint_; }
    QComboBox* engineBox() const { return engine_; }
    QCheckBox* loopBox() const { return loop_; }

Q_SIGNALS:
    /// New part poses of the simulated robot (by module index) to draw.
    void posesChanged(const std::vector<roombots::model::PartPoses>& poses);
    /// The view should show the design again (after a reset or a new configuration).
    void designShown();
    /// The user chose another engine for the design (the panel's box shows the design's
    /// engine again at the next setConfig()).
    void engineChosen(roombots::model::Engine engine);
    /// The run reached the file's duration (time [s], distance covered [m]).
    void runEnded(double time, double distance);
    /// A convergence study finished (report: sim::convergenceReport) or was stopped (empty).
    void convergenceChecked(const QString& report);

private:
    void receive(const SimulationSnapshot& snapshot);
    void refresh();
    void clearTraces();
    void fillJointBox();
    void updateStatus();
    void convergenceFinished(const std::vector<sim::SettingResult>& rows);
    void dropStoppedStudies();

    model::RobotConfig config_;
    QThread* thread_ = nullptr;
    SimulationWorker* worker_ = nullptr;
    bool playing_ = false;
    bool showing_ = false;
    bool awaitingLoad_ = false;
    bool atEnd_ = false;
    int traceJoint_ = -1;
    std::optional<SimulationSnapshot> last_;
    std::optional<std::vector<model::PartPoses>> pendingPoses_;  // not drawn yet
    QString lastError_;
    std::unique_ptr<sim::ConvergenceJob> study_;                        // the running study
    std::vector<std::unique_ptr<sim::ConvergenceJob>> stoppedStudies_;  // finishing their runs
    QString checkProgress_;
    QString convergenceReport_;
    QString convergenceVerdict_;  // its verdict in words, for the status line

    QPushButton* play_ = nullptr;
    QPushButton* step_ = nullptr;
    QPushButton* reset_ = nullptr;
    QPushButton* check_ = nullptr;
    QComboBox* speed_ = nullptr;
    QComboBox* joint_ = nullptr;
    QComboBox* engine_ = nullptr;
    QCheckBox* loop_ = nullptr;
    QLabel* status_ = nullptr;
    QTimer* refresh_ = nullptr;
    QtCharts::QChartView* traceView_ = nullptr;
    QtCharts::QChartView* distanceView_ = nullptr;
    QtCharts::QLineSeries* output_ = nullptr;
    QtCharts::QLineSeries* target_ = nullptr;
    QtCharts::QLineSeries* angle_ = nullptr;
    QtCharts::QLineSeries* distance_ = nullptr;
    std::unique_ptr<SeriesBuffer> outputPoints_, targetPoints_, anglePoints_, distancePoints_;
    QtCharts::QValueAxis* traceX_ = nullptr;
    QtCharts::QValueAxis* traceY_ = nullptr;
    QtCharts::QValueAxis* distanceX_ = nullptr;
    QtCharts::QValueAxis* distanceY_ = nullptr;
};

}  // namespace roombots::widgets
