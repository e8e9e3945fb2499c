#pragma once
// Optimizer: the ask/tell interface every algorithm implements (report 2.3: the optimizer never
// calls the objective; it hands out candidates and is told their values, in any order).
//
// A run goes: ask() -> evaluate the candidates anywhere -> tell(id, evaluation) for each ->
// ask() again ... until finished(). Candidates come in batches (a PSO generation, a CMA-ES
// population, one point of a Powell line search). Results of a batch are kept until the whole
// batch is told, then processed in candidate-id order: told in any order, by 1 or N threads,
// the run is the same.
//
// Failure policy: a failed evaluation (Evaluation::ok false; evaluateSafely() also turns
// exceptions and NaN/infinite values into failures) takes the value OptimizerSettings::penalty
// when that is a finite number; by default (penalty = NaN, "auto") it takes the worst value of
// the successful evaluations so far (this batch included) plus max(1, |worst|), or 1e30 while
// no evaluation has succeeded. Failed evaluations never become the best point and are left
// out of the log's mean and spread; they count as evaluations.

#include "core/optim/evaluation.h"
#include "core/optim/parameter_space.h"
#include "core/optim/random.h"
#include "core/optim/settings.h"

#include <Eigen/Core>
#include <QDataStream>
#include <QString>
#include <limits>
#include <vector>

namespace roombots::optim {

/// Largest max_evaluations and max_iterations.
inline constexpr qint64 kMaxEvaluationsLimit = 2147483647;  // 2^31 - 1

/// Settings shared by all algorithms: when to stop and what failed evaluations are worth.
struct OptimizerSettings {
    /// Stop after this many evaluations, [1, 2^31 - 1]; the last batch is cut to fit exactly.
    qint64 maxEvaluations = 10000;
    /// Stop after this many iterations, [0, 2^31 - 1]; 0 means no limit.
    qint64 maxIterations = 0;
    /// Stop as soon as the best value is <= target (default -inf: never).
    double target = -std::numeric_limits<double>::infinity();
    /// Value given to failed evaluations; NaN means automatic (see the policy above).
    double penalty = std::numeric_limits<double>::quiet_NaN();

    /// Throws roombots::Error naming the first invalid setting.
    void validate() const;
    /// Reads the settings max_evaluations, max_iterations, target, penalty.
    void read(SettingsReader& reader);
    /// All settings as text (the names read() accepts).
    SettingsMap toMap() const;
};

/// One row of the optimization log, written when an iteration completes (and once more when
/// the run stops with evaluations that no row counts yet, e.g. a batch cut by the budget).
struct LogRow {
    qint64 iteration = 0;    ///< 1-based number of the completed iteration
    qint64 evaluations = 0;  ///< evaluations so far, this iteration's included
    double best = 0.0;       ///< best value so far (+inf while none succeeded)
    double mean = 0.0;       ///< mean of this iteration's successful values (NaN if none)
    double spread = 0.0;     ///< standard deviation of them (NaN if none)
    qint64 failures = 0;     ///< failed evaluations in this iteration
    Eigen::VectorXd bestX;   ///< real parameters of the best value so far

    /// Bitwise equality of all fields (NaN equal to NaN), for determinism tests.
    bool operator==(const LogRow& other) const;
    bool operator!=(const LogRow& other) const { return !(*this == other); }
};

/// The ask/tell optimizer. Subclasses implement one algorithm on the normalized cube
/// [0, 1]^n; this class handles ids, batches, budget, failure policy, best point, log and
/// the common part of checkpoints. Not thread-safe: call it from one thread.
class Optimizer {
public:
    /// An optimizer over space, with common settings (validated, throws roombots::Error)
    /// and a generator seeded with seed.
    Optimizer(const ParameterSpace& space, quint64 seed, const OptimizerSettings& settings);
    virtual ~Optimizer();
    Optimizer(const Optimizer&) = delete;
    Optimizer& operator=(const Optimizer&) = delete;

    /// Name of the algorithm as makeOptimizer() knows it: "pso", "cmaes", "powell", "random".
    virtual QString algorithm() const = 0;
    /// The algorithm's own settings as text, complete (every default written out).
    virtual SettingsMap algorithmSettings() const = 0;

    /// Candidates to evaluate now. Empty when finished, or when every candidate of the current
    /// batch has been handed out and the optimizer waits for tell(). After load(), the
    /// candidates that had been asked but not told are handed out again, with their ids.
    std::vector<Candidate> ask();

    /// The result for candidate id. Returns false (and ignores it) when id is not awaited:
    /// unknown, already told, or from an older batch (e.g. a re-queued job told twice).
    /// After load(), results for the restored candidates are accepted whether or not they
    /// have been asked again (e.g. from a worker that kept running across a restart).
    bool tell(quint64 id, const Evaluation& evaluation);

    /// True when a stop criterion holds; ask() then returns nothing.
    bool finished() const { return finished_; }
    /// Why the run stopped ("budget", "iterations", "target", or the algorithm's reason).
    QString stopReason() const { return stopReason_; }

    /// Candidates of the current batch not told yet (handed out or still to be handed out).
    std::vector<Candidate> pending() const;

    /// Evaluations processed so far (batches are processed when complete).
    qint64 evaluations() const { return evaluations_; }
    /// Completed iterations.
    qint64 iteration() const { return static_cast<qint64>(log_.size()); }
    /// Best value so far; +inf while no evaluation has succeeded.
    double bestValue() const { return bestValue_; }
    /// Real parameters of the best value (the space's lower bounds while none succeeded).
    Eigen::VectorXd bestParameters() const;
    /// Why the last failed evaluation of this process failed (empty when none failed; not
    /// kept in checkpoints).
    const QString& lastFailure() const { return lastFailure_; }
    /// All log rows so far, one per completed iteration.
    const std::vector<LogRow>& log() const { return log_; }

    /// The space searched.
    const ParameterSpace& space() const { return space_; }
    /// The seed the run started from.
    quint64 seed() const { return seed_; }
    /// The common settings.
    const OptimizerSettings& settings() const { return settings_; }

    /// What the run is bound to (e.g. a hash of its objective and its settings by name), kept
    /// in checkpoints so that a run is resumed only on what it was started on; empty: nothing.
    const SettingsMap& binding() const { return binding_; }
    void setBinding(const SettingsMap& binding) { binding_ = binding; }

    /// Raises the run's limits (0 keeps one): a run that stopped at its budget or its
    /// iteration limit goes on to the new one. Throws roombots::Error when a limit is below
    /// what the run has done already or out of its range.
    void extendLimits(qint64 maxEvaluations, qint64 maxIterations);

    /// Writes the whole state (generator, batch in progress, log, algorithm state).
    void save(QDataStream& out) const;
    /// Restores a state written by save() of an optimizer of the same algorithm, space and
    /// settings; sets in's status to ReadCorruptData on a mismatch or bad data.
    void load(QDataStream& in);

protected:
    /// The next batch: points of [0, 1]^n (at least one).
    virtual std::vector<Eigen::VectorXd> propose() = 0;
    /// The values of the last proposed batch, in batch order (failures already penalized).
    /// Returns true when this completes an iteration (a log row is then written).
    virtual bool absorb(const std::vector<double>& values) = 0;
    /// A reason to stop that the algorithm found itself (empty: none), checked after absorb().
    virtual QString converged() const { return QString(); }
    /// Writes / reads the algorithm's state.
    virtual void saveState(QDataStream& out) const = 0;
    virtual void loadState(QDataStream& in) = 0;

    /// The run's generator; use it for every random decision.
    Random& random() { return random_; }
    /// Evaluations still allowed by the budget.
    qint64 remainingEvaluations() const { return settings_.maxEvaluations - evaluations_; }

private:
    void processBatch();
    void appendLogRow();
    void checkStop();

    ParameterSpace space_;
    quint64 seed_;
    OptimizerSettings settings_;
    Random random_;

    // the batch in progress
    std::vector<Candidate> batch_;
    std::vector<Evaluation> results_;
    std::vector<bool> told_;
    std::vector<bool> handedOut_;
    qint64 proposedSize_ = 0;
    quint64 nextId_ = 1;

    // progress
    qint64 evaluations_ = 0;
    double bestValue_ = std::numeric_limits<double>::infinity();
    Eigen::VectorXd bestX_;
    double worstValue_ = -std::numeric_limits<double>::infinity();
    std::vector<double> iterationValues_;
    qint64 iterationFailures_ = 0;
    QString lastFailure_;
    SettingsMap binding_;
    qint64 iterationEvaluations_ = 0;
    std::vector<LogRow> log_;
    bool finished_ = false;
    QString stopReason_;
};

/// QDataStream helpers for Eigen vectors and matrices (used by the algorithms' states).
QDataStream& operator<<(QDataStream& out, const Eigen::VectorXd& v);
QDataStream& operator>>(QDataStream& in, Eigen::VectorXd& v);
QDataStream& operator<<(QDataStream& out, const Eigen::MatrixXd& m);
QDataStream& operator>>(QDataStream& in, Eigen::MatrixXd& m);

}  // namespace roombots::optim
