#pragma once
// SimulationWorker: a sim::Simulation living in its own thread. It steps the simulation on a
// timer at real time, at a multiple of it, or as fast as possible, up to the configuration's
// duration, and sends what a view needs (part poses, time, servo targets and angles, neuron
// outputs, centre of mass) as snapshots by queued signals, one at a time: while the receiver
// has not taken the last one, the samples of the steps since pile up in the next. The GUI
// never touches the simulation itself. With settle_time="auto" the robot is first held still
// until it has come to rest (as an evaluation does); the distance counts from there.

#include "core/model/config.h"
#include "core/model/kinematics.h"

#include <QElapsedTimer>
#include <QMetaType>
#include <QObject>
#include <atomic>
#include <memory>
#include <vector>

class QTimer;

namespace roombots::sim {
class Simulation;
class RestDetector;
}  // namespace roombots::sim

namespace roombots::widgets {

/// The joint values after one control step. Angles in radians, NaN where undefined.
struct TraceSample {
    double time = 0;              ///< simulated time [s]
    double distance = 0;          ///< horizontal distance of the centre of mass [m]
    std::vector<double> targets;  ///< servo target per joint (3 * module + joint) [rad]
    std::vector<double> angles;   ///< measured servo angle per joint [rad]
    std::vector<double> outputs;  ///< output of the neuron driving each joint, NaN if none
};

/// What the simulation looks like now, with the control steps since the last snapshot.
struct SimulationSnapshot {
    double time = 0;                          ///< simulated time [s]
    std::vector<model::PartPoses> partPoses;  ///< by module index, rest frame to world
    Eigen::Vector3d centerOfMass = Eigen::Vector3d::Zero();  ///< [m]
    double distance = 0;  ///< horizontal distance of the centre of mass from its start [m]
    qint64 steps = 0;     ///< control steps done since the simulation was built
    /// When the gait started [s]: 0, or with settle_time="auto" the time the robot came to
    /// rest; -1 while it is still coming to rest.
    double gaitStart = 0;
    std::vector<TraceSample> samples;  ///< one per control step since the last snapshot
    QString instability;               ///< why the simulation stopped being physical, if it did
};

/// The simulation in its thread; create it, move it to a QThread, then call its slots by
/// queued connections or QMetaObject::invokeMethod.
class SimulationWorker : public QObject {
    Q_OBJECT
public:
    explicit SimulationWorker(QObject* parent = nullptr);
    ~SimulationWorker() override;

    /// Snapshots sent and not yet acknowledged by the receiver (shared with the GUI thread);
    /// while one is in flight the worker keeps collecting samples instead of sending more.
    std::atomic<int>& inFlight() { return inFlight_; }

public Q_SLOTS:
    /// Builds a new simulation of config (paused, time 0) and sends its first snapshot.
    void load(const roombots::model::RobotConfig& config);
    /// Starts stepping on the timer.
    void play();
    /// Stops stepping; the state stays.
    void pause();
    /// One control step (pauses first); nothing at the end of the run.
    void stepOnce();
    /// Simulated seconds per wall second; <= 0 means as fast as possible.
    void setSpeed(double factor);

Q_SIGNALS:
    /// The state after the steps done since the last snapshot.
    void snapshotReady(const roombots::widgets::SimulationSnapshot& snapshot);
    /// Playing (true) or paused (false).
    void playingChanged(bool playing);
    /// The configuration could not be simulated (invalid CPG, instability).
    void failed(const QString& message);
    /// The simulation reached the configuration's duration and paused (its last snapshot
    /// was sent before).
    void reachedEnd(double time);

private:
    void tick();
    void advance();
    void send(bool force);
    bool atEnd() const;

    std::unique_ptr<sim::Simulation> simulation_;
    QTimer* timer_ = nullptr;
    QElapsedTimer wall_;
    double wallStartSim_ = 0;  // simulated time when the wall clock was started [s]
    double speed_ = 1.0;
    double duration_ = 0;  // the run ends at this simulated time [s]
    // settle_time="auto": held still until at rest, then the gait and the distance start
    std::unique_ptr<sim::RestDetector> rest_;
    qint64 steps_ = 0;
    Eigen::Vector3d startCom_ = Eigen::Vector3d::Zero();
    double gaitStart_ = 0;  // see SimulationSnapshot::gaitStart
    std::vector<TraceSample> pending_;
    std::atomic<int> inFlight_{0};
};

}  // namespace roombots::widgets

Q_DECLARE_METATYPE(roombots::widgets::SimulationSnapshot)
Q_DECLARE_METATYPE(roombots::model::RobotConfig)
