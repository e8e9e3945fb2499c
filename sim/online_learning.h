#pragma once
// Online learning, as on a physical robot (report chapter 4: a small search space is "a
// pre-requisite for online learning"): the optimizer's candidates run back to back in one
// continuing simulation that is never reset. Each candidate's parameters go into the running
// CPG (its neurons keep their states, so the amplitude and offset filters of eq. 1.2-1.3
// smooth the switch); after a transition time its fitness is the distance the robot covers in
// the window that follows (the shortest of several windows, when asked), objective
// 1 / (1 + D). The robot starts at rest; when the
// simulation becomes unstable (a real robot would be picked up) the candidate fails and the
// robot starts again from rest. Evaluations are serial and deterministic.

#include "core/model/config.h"
#include "core/optim/evaluator.h"
#include "core/optim/parameter_space.h"

#include <functional>
#include <memory>
#include <vector>

namespace roombots::sim {

class Simulation;

/// The times of one online candidate [s].
struct OnlineSettings {
    /// From the switch to the start of the window: long enough for the robot to leave the
    /// predecessor's stride (4 s found better gaits than 2 s at the same simulated time,
    /// docs/simulation.md).
    double transition = 4.0;
    double window = 4.0;  ///< the distance is measured over it
    /// Windows measured back to back after the transition; the fitness is the shortest
    /// distance of them (1: one window).
    int windows = 1;
};

/// Evaluates candidates (the open parameters of config) online, in one continuing
/// simulation, inside collect() (see the file comment).
class OnlineEvaluator : public optim::Evaluator {
public:
    /// Throws roombots::Error for times that are not > 0 (transition >= 0), no window, a
    /// configuration without open parameters or one whose CPG does not build.
    OnlineEvaluator(model::RobotConfig config, OnlineSettings settings);
    ~OnlineEvaluator() override;

    void submit(const std::vector<optim::Candidate>& candidates) override;
    std::vector<optim::EvaluationResult> collect(int timeoutMs) override;
    int outstanding() const override { return static_cast<int>(queue_.size()); }
    int cancel() override;

    /// Simulated time so far, rests included [s].
    double simulatedTime() const;
    /// Times the robot was put back at rest after an unstable simulation.
    int restarts() const { return restarts_; }
    /// Called after every candidate with simulatedTime() and restarts() (e.g. for a caller
    /// that outlives the evaluator, as the command line does a session's).
    void setAfterEach(std::function<void(double simulated, int restarts)> afterEach) {
        afterEach_ = std::move(afterEach);
    }

private:
    void restart();
    optim::Evaluation evaluate(const Eigen::VectorXd& x);

    model::RobotConfig config_;
    OnlineSettings settings_;
    optim::ParameterSpace space_;
    std::unique_ptr<Simulation> sim_;
    std::vector<optim::Candidate> queue_;
    double simulated_ = 0;  // of the simulations before this one [s]
    int restarts_ = 0;
    std::function<void(double, int)> afterEach_;
};

}  // namespace roombots::sim
