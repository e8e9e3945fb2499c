#include "widgets/simulation_worker.h"

#include "core/cpg/network.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"

#include <QTimer>
#include <cmath>
#include <limits>

namespace roombots::widgets {

namespace {
// the timer period (about 60 snapshots a second) and the longest a tick may step [ms]
constexpr int kTickMs = 16;
constexpr qint64 kMaxTickWorkMs = 30;

// horizontal distance between two points [m]
double horizontal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::hypot(a.x() - b.x(), a.y() - b.y());
}
}  // namespace

SimulationWorker::SimulationWorker(QObject* parent) : QObject(parent) {
    qRegisterMetaType<SimulationSnapshot>();
    qRegisterMetaType<model::RobotConfig>();
    // a child, so it moves to the worker's thread with it
    timer_ = new QTimer(this);
    timer_->setInterval(kTickMs);
    connect(timer_, &QTimer::timeout, this, &SimulationWorker::tick);
}

SimulationWorker::~SimulationWorker() = default;

void SimulationWorker::load(const model::RobotConfig& config) {
    pause();
    simulation_.reset();
    pending_.clear();
    steps_ = 0;
    try {
        simulation_ = std::make_unique<sim::Simulation>(config);
    } catch (const Error& e) {
        Q_EMIT failed(e.message());
        return;
    } catch (const std::exception& e) {
        Q_EMIT failed(QString::fromLocal8Bit(e.what()));
        return;
    }
    startCom_ = simulation_->centerOfMass();
    duration_ = config.simulation.duration;
    rest_.reset(config.simulation.settleAuto ? new sim::RestDetector : nullptr);
    gaitStart_ = rest_ ? -1.0 : 0.0;
    send(true);
}

bool SimulationWorker::atEnd() const {
    // (within half a control step: the last step may end a rounding error short)
    return simulation_ && simulation_->time() >= duration_ - 0.5 * simulation_->controlStep();
}

void SimulationWorker::play() {
    if (!simulation_ || timer_->isActive() || atEnd())
        return;
    if (simulation_->instability()) {
        Q_EMIT failed(*simulation_->instability());
        return;
    }
    wall_.start();
    wallStartSim_ = simulation_->time();
    timer_->start();
    Q_EMIT playingChanged(true);
}

void SimulationWorker::pause() {
    if (!timer_->isActive())
        return;
    timer_->stop();
    Q_EMIT playingChanged(false);
}

void SimulationWorker::stepOnce() {
    pause();
    if (!simulation_ || simulation_->instability() || atEnd())
        return;
    advance();
    send(true);
    if (atEnd())
        Q_EMIT reachedEnd(simulation_->time());
}

void SimulationWorker::setSpeed(double factor) {
    speed_ = factor;
    // the clock restarts so the new speed counts from now
    if (simulation_) {
        wall_.start();
        wallStartSim_ = simulation_->time();
    }
}

void SimulationWorker::tick() {
    if (!simulation_)
        return;
    // step until the simulated time catches up with the wall clock, within a time slice
    QElapsedTimer slice;
    slice.start();
    const double dt = simulation_->controlStep();
    const double goal = wallStartSim_ + speed_ * static_cast<double>(wall_.elapsed()) / 1000.0;
    while (slice.elapsed() < kMaxTickWorkMs && !simulation_->instability() && !atEnd()) {
        if (speed_ > 0 && simulation_->time() + dt > goal + 1e-12)
            break;
        advance();
    }
    // behind the clock after a full slice: do not try to catch up later
    if (speed_ > 0 && slice.elapsed() >= kMaxTickWorkMs) {
        wall_.start();
        wallStartSim_ = simulation_->time();
    }
    if (simulation_->instability()) {
        send(false);
        pause();
        Q_EMIT failed(*simulation_->instability());
    } else if (atEnd()) {
        // the last steps go out whatever the receiver still holds
        send(true);
        pause();
        Q_EMIT reachedEnd(simulation_->time());
    } else {
        send(false);
    }
}

void SimulationWorker::advance() {
    if (rest_) {
        simulation_->hold();
        if (rest_->update(*simulation_)) {
            // at rest: the gait starts now, for the whole duration
            rest_.reset();
            startCom_ = simulation_->centerOfMass();
            duration_ += simulation_->time();
            gaitStart_ = simulation_->time();
        }
    } else {
        simulation_->step();
    }
    ++steps_;
    // the joint values of this control step
    const sim::Simulation& s = *simulation_;
    TraceSample sample;
    sample.time = s.time();
    sample.distance = rest_ ? 0.0 : horizontal(s.centerOfMass(), startCom_);
    const auto& servos = s.servos();
    sample.targets.reserve(servos.size());
    sample.angles.reserve(servos.size());
    sample.outputs.reserve(servos.size());
    for (size_t j = 0; j < servos.size(); ++j) {
        sample.targets.push_back(servos[j].target);
        sample.angles.push_back(servos[j].angle);
        const int n = s.neuronOfJoint(static_cast<int>(j));
        sample.outputs.push_back(n >= 0 ? s.network().output(n)
                                        : std::numeric_limits<double>::quiet_NaN());
    }
    pending_.push_back(std::move(sample));
}

void SimulationWorker::send(bool force) {
    // one snapshot at a time: a slow receiver gets the samples in bigger batches
    if (!force && (inFlight_.load() > 0 || pending_.empty()))
        return;
    const sim::Simulation& s = *simulation_;
    SimulationSnapshot snap;
    snap.time = s.time();
    snap.partPoses = s.partPoses();
    snap.centerOfMass = s.centerOfMass();
    snap.distance = rest_ ? 0.0 : horizontal(snap.centerOfMass, startCom_);
    snap.steps = steps_;
    snap.gaitStart = gaitStart_;
    snap.samples = std::move(pending_);
    pending_.clear();
    if (s.instability())
        snap.instability = *s.instability();
    ++inFlight_;
    Q_EMIT snapshotReady(snap);
}

}  // namespace roombots::widgets
