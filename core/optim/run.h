#pragma once
// The driver loop: ask the optimizer, evaluate on a back-end, tell the results, until the
// optimizer is finished or the caller cancels; the caller may pause it in between. Used by the
// CLI, and by the GUI from a worker thread (its callbacks run in the driver's thread).

#include "core/optim/evaluator.h"
#include "core/optim/optimizer.h"

#include <QString>
#include <functional>

namespace roombots::optim {

/// Hooks into runOptimization(); every one is optional.
struct RunCallbacks {
    /// After each completed iteration, with its log row.
    std::function<void(const LogRow&)> onIteration;
    /// After each result has been told (fine-grained progress, e.g. a progress bar).
    std::function<void(const EvaluationResult&)> onResult;
    /// Polled between steps; returning true stops the run (queued work is dropped, running
    /// evaluations are waited for and told).
    std::function<bool()> cancelRequested;
    /// Polled between steps; while it returns true no new candidates are asked for: the
    /// evaluations handed out already are waited for and told (so the batch in progress
    /// completes, and its iteration is reported when it ends one), then the driver waits,
    /// polling every pollIntervalMs, until it returns false or cancelRequested returns true.
    /// A paused run goes on exactly as if it had not paused.
    std::function<bool()> pauseRequested;
    /// Each time a pause takes hold (nothing is being evaluated any more, the driver waits).
    std::function<void()> onPaused;
};

/// Options of runOptimization().
struct RunOptions {
    /// Write a checkpoint to this file after each completed iteration (empty: none).
    QString checkpointPath;
    /// How long one wait for results lasts before callbacks are polled again [ms], > 0.
    int pollIntervalMs = 50;
};

/// What runOptimization() ended with.
struct RunResult {
    bool cancelled = false;          ///< true when cancelRequested stopped the run
    QString stopReason;              ///< the optimizer's reason, or "cancelled"
    qint64 evaluations = 0;          ///< evaluations processed by the optimizer
    double bestValue = 0.0;          ///< best value found (+inf if none succeeded)
    Eigen::VectorXd bestParameters;  ///< real parameters of the best value
};

/// Runs optimizer with evaluator until the optimizer is finished or cancelled. Throws
/// roombots::Error when a checkpoint cannot be written; other errors of the objective become
/// failed evaluations.
RunResult runOptimization(Optimizer& optimizer, Evaluator& evaluator,
                          const RunCallbacks& callbacks = {}, const RunOptions& options = {});

}  // namespace roombots::optim
