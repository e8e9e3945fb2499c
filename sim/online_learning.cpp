#include "sim/online_learning.h"

#include "core/model/parameters.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace roombots::sim {

OnlineEvaluator::OnlineEvaluator(model::RobotConfig config, OnlineSettings settings)
    : config_(std::move(config)), settings_(settings) {
    if (!(settings_.window > 0) || !(settings_.transition >= 0) ||
        !std::isfinite(settings_.window + settings_.transition))
        throw Error(QStringLiteral("online learning: the window must be > 0 s and the "
                                   "transition >= 0 s, got %1 s and %2 s")
                        .arg(settings_.window)
                        .arg(settings_.transition));
    if (settings_.windows < 1)
        throw Error(QStringLiteral("online learning: at least 1 window per candidate, got %1")
                        .arg(settings_.windows));
    space_ = model::parameterSpace(config_);
    if (space_.size() == 0)
        throw Error(QStringLiteral("the configuration has no open parameters to optimize"));
    restart();
}

OnlineEvaluator::~OnlineEvaluator() = default;

double OnlineEvaluator::simulatedTime() const {
    return simulated_ + (sim_ ? sim_->time() : 0.0);
}

void OnlineEvaluator::restart() {
    if (sim_) {
        simulated_ += sim_->time();
        ++restarts_;
    }
    sim_ = std::make_unique<Simulation>(config_);
    comeToRest(*sim_);
}

void OnlineEvaluator::submit(const std::vector<optim::Candidate>& candidates) {
    queue_.insert(queue_.end(), candidates.begin(), candidates.end());
}

int OnlineEvaluator::cancel() {
    const int n = static_cast<int>(queue_.size());
    queue_.clear();
    return n;
}

std::vector<optim::EvaluationResult> OnlineEvaluator::collect(int) {
    std::vector<optim::EvaluationResult> out;
    for (const optim::Candidate& c : queue_) {
        out.push_back({c.id, evaluate(c.x)});
        if (afterEach_)
            afterEach_(simulatedTime(), restarts_);
    }
    queue_.clear();
    return out;
}

optim::Evaluation OnlineEvaluator::evaluate(const Eigen::VectorXd& x) {
    try {
        if (sim_->instability())
            restart();
        sim_->replaceCpg(model::withParameters(config_, x).design.network());
        const double dt = sim_->controlStep();
        const int transition = static_cast<int>(std::lround(settings_.transition / dt));
        const int window = std::max(1, static_cast<int>(std::lround(settings_.window / dt)));
        for (int k = 0; k < transition && !sim_->instability(); ++k)
            sim_->step();
        // the shortest of the windows: a gait must keep its pace, not have one lucky stretch
        double d = std::numeric_limits<double>::infinity();
        for (int w = 0; w < settings_.windows; ++w) {
            const Eigen::Vector3d start = sim_->centerOfMass();
            for (int k = 0; k < window && !sim_->instability(); ++k)
                sim_->step();
            if (sim_->instability())
                return optim::Evaluation::failure(*sim_->instability());
            d = std::min(d, (sim_->centerOfMass() - start).head<2>().norm());
        }
        return optim::Evaluation::success(1.0 / (1.0 + d));
    } catch (const Error& e) {
        return optim::Evaluation::failure(e.message());
    }
}

}  // namespace roombots::sim
