#pragma once
// OptimizationSession: one optimization from its settings to its result, the same for every
// front end (`roombots optimize`, `roombots serve`, the MPI mode and the studio). It builds the
// optimizer or resumes one from a checkpoint, owns the evaluator, drives ask / evaluate / tell
// (optim::runOptimization, or the driver of a back-end such as the optimizer server), writes
// the log and the checkpoints, pauses and stops on request, measures the evaluation rate and
// the time left without the pauses, writes the best gait into a configuration and checks it
// from K starts at the end.
//
// Threads: run() drives the session in the calling thread (the command line); start() drives
// it in a thread of the session's own (the studio) and returns at once. Either way the session
// reports by signals that carry data (SessionProgress, SessionState, SessionResult), emitted in
// the driving thread: a receiver in another thread gets them queued. pause(), continueRun() and
// stop() may be called from any thread.

#include "core/model/config.h"
#include "core/optim/evaluator.h"
#include "core/optim/optimizer.h"
#include "core/optim/run.h"
#include "core/optim/settings.h"
#include "sim/convergence.h"

#include <QElapsedTimer>
#include <QMetaType>
#include <QObject>
#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

class QThread;

namespace roombots::sim {

/// What is optimized: the search space, the objective and, for a robot's gait, its
/// configuration (then the best point is a gait: written as a file, checked from starts).
struct OptimizationProblem {
    optim::ParameterSpace space;
    std::shared_ptr<optim::OFCalculator> objective;
    std::optional<model::RobotConfig> config;
};

/// The gait of config: its open parameters, objective 1 / (1 + D) (GaitCalculator). Throws
/// roombots::Error when the configuration has no open parameters or they are invalid.
OptimizationProblem gaitProblem(const model::RobotConfig& config);

/// How a session runs. Plain data with defaults.
struct SessionSettings {
    QString algorithm = QStringLiteral("pso");  ///< optim::algorithmNames()
    /// The algorithm's and the common settings by name (optim::makeOptimizer); those not given
    /// take their defaults. max_iterations and max_evaluations come from the two fields below.
    optim::SettingsMap settings;
    quint64 seed = 1;
    /// Iterations (generations) to run; 0 leaves the optimizer's max_iterations as settings has
    /// it (none by default).
    int iterations = 0;
    /// Objective evaluations at most.
    qint64 budget = std::numeric_limits<int>::max();
    /// Threads of the default evaluator and of the final check; 0: one per core.
    int threads = 0;
    /// Go on with the run saved in this checkpoint instead of starting one (algorithm,
    /// settings, seed, iterations and budget then come from the checkpoint). A robot's gait
    /// is resumed only on the objective it was started on (model::objectiveBinding()).
    QString resumePath;
    /// On resume: raise the checkpoint's iteration limit / budget to these (0: keep them); a
    /// run that had stopped at its limit goes on to the new one.
    int resumeIterations = 0;
    qint64 resumeBudget = 0;
    /// Write a checkpoint here after every completed iteration (empty: none).
    QString checkpointPath;
    /// Write one line per iteration here: CSV, or JSON lines for .jsonl (empty: none).
    QString logPath;
    /// A robot's gait: write its configuration with the best parameters here (empty: none).
    QString outputPath;
    /// A robot's gait: once the run is over, simulate the best gait from this many starts
    /// turned 360/K degrees apart (checkFromStarts); 0: no check.
    int checkStarts = 8;
    /// With checkStarts: check the best gait from the same starts in the other engine too
    /// (SessionResult::otherEngine). A gait that walks in both is a better candidate for a
    /// real robot than one that exploits one engine.
    bool checkOtherEngine = false;
};

/// Where a session is.
enum class SessionState {
    Ready,     ///< built, not started
    Running,   ///< evaluating
    Pausing,   ///< a pause was asked for: the evaluations under way finish, nothing new starts
    Paused,    ///< the pause holds: nothing is being evaluated
    Checking,  ///< the run is over; the best gait is being checked from starts
    Finished,  ///< over (see SessionResult)
};

/// Progress after a completed iteration.
struct SessionProgress {
    optim::LogRow row;
    /// Wall time of the session so far, without its pauses [s].
    double seconds = 0;
    /// Evaluations of this session (not those of a resumed checkpoint) per second.
    double evaluationsPerSecond = 0;
    /// Estimated time to the last iteration, or without an iteration limit to the end of the
    /// evaluation budget [s]; negative when unknown (no limit, or nothing completed in this
    /// session yet).
    double secondsLeft = -1;
    /// The iteration the run ends at (the optimizer's max_iterations), 0 when it has none.
    int plannedIterations = 0;
};

/// What a session ended with.
struct SessionResult {
    optim::RunResult run;  ///< the driver's result (cancelled, stop reason, best point)
    /// A robot's gait, not cancelled, with a best point: the check from starts.
    std::optional<StartsCheck> starts;
    /// With SessionSettings::checkOtherEngine: the same check in the other engine.
    std::optional<StartsCheck> otherEngine;
    double wallTime = 0;  ///< the optimization's, without its pauses and the check [s]
    /// Why the run stopped before its end (a checkpoint, log or output file that cannot be
    /// written, an error of the back-end); empty when it ended normally or was stopped.
    QString error;

    /// Whether some evaluation succeeded (the best point is a real one).
    bool hasBest() const;
};

/// One optimization run (see the file comment).
class OptimizationSession : public QObject {
    Q_OBJECT
public:
    /// Makes the evaluator of a run (in the driving thread). May throw roombots::Error.
    using EvaluatorFactory =
        std::function<std::unique_ptr<optim::Evaluator>(OptimizationProblem& problem)>;
    /// Drives optimizer with evaluator to the end (default: optim::runOptimization).
    using Driver =
        std::function<optim::RunResult(optim::Optimizer&, optim::Evaluator&,
                                       const optim::RunCallbacks&, const optim::RunOptions&)>;

    /// A session ready to run: the optimizer of settings, or the one of its checkpoint.
    /// Throws roombots::Error naming what is wrong: an unknown algorithm or setting, a bad
    /// value, a checkpoint that cannot be read or was made for another parameter space.
    OptimizationSession(OptimizationProblem problem, SessionSettings settings,
                        QObject* parent = nullptr);
    /// Stops a run going on in the session's thread and waits for it.
    ~OptimizationSession() override;

    /// Where evaluations run (default: this thread for threads == 1, else a thread pool).
    void setEvaluatorFactory(EvaluatorFactory factory) { makeEvaluator_ = std::move(factory); }
    /// How the run is driven (default: optim::runOptimization).
    void setDriver(Driver driver) { driver_ = std::move(driver); }

    /// Runs the session in the calling thread to its end and returns the result (also
    /// emitted as finished()). Once only.
    SessionResult run();
    /// Runs the session in a thread of its own; returns at once. Once only.
    void start();
    /// Waits for a session started by start() to end.
    void wait();

    /// Asks for a pause: the evaluations handed out finish and are told, then nothing new is
    /// evaluated until continueRun(). The run then ends exactly as it would have unpaused.
    void pause();
    /// Goes on with a paused run.
    void continueRun();
    /// Asks the run to stop: queued work is dropped, running evaluations finish and are told;
    /// the check from starts is skipped or stopped.
    void stop();

    SessionState state() const { return state_.load(); }
    /// Whether run() or start() is going on (state() is neither Ready nor Finished).
    bool isActive() const;

    /// The problem and the settings as given.
    const OptimizationProblem& problem() const { return problem_; }
    const SessionSettings& settings() const { return settings_; }
    /// The optimizer (its log holds a resumed checkpoint's rows before the run). Read it
    /// only while the session is not active, or from this object's signals in the driving
    /// thread.
    const optim::Optimizer& optimizer() const { return *optimizer_; }
    /// The iteration the run ends at, 0 when there is no limit.
    int plannedIterations() const;
    /// The result, once finished.
    const std::optional<SessionResult>& result() const { return result_; }

Q_SIGNALS:
    /// An iteration completed.
    void iterationCompleted(const roombots::sim::SessionProgress& progress);
    /// The state changed.
    void stateChanged(roombots::sim::SessionState state);
    /// The session is over.
    void finished(const roombots::sim::SessionResult& result);

private:
    void setState(SessionState state);
    double activeSeconds() const;
    SessionProgress progressOf(const optim::LogRow& row) const;
    std::unique_ptr<optim::Evaluator> makeEvaluator();
    int checkThreads() const;

    OptimizationProblem problem_;
    SessionSettings settings_;
    std::unique_ptr<optim::Optimizer> optimizer_;
    EvaluatorFactory makeEvaluator_;
    Driver driver_;
    QThread* thread_ = nullptr;
    std::atomic<SessionState> state_{SessionState::Ready};
    std::atomic<bool> stopRequested_{false};
    std::atomic<bool> pauseRequested_{false};
    std::optional<SessionResult> result_;

    // the clock of the run and its pauses [ms]
    QElapsedTimer clock_;
    mutable std::mutex pauseMutex_;
    qint64 pausedMs_ = 0;
    qint64 pausedSinceMs_ = -1;
    qint64 evaluationsBefore_ = 0;
    int iterationsBefore_ = 0;
};

/// The session states' names, for messages ("running", "paused", ...).
QString sessionStateName(SessionState state);

}  // namespace roombots::sim

Q_DECLARE_METATYPE(roombots::sim::SessionProgress)
Q_DECLARE_METATYPE(roombots::sim::SessionState)
Q_DECLARE_METATYPE(roombots::sim::SessionResult)
