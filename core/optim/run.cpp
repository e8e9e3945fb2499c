#include "core/optim/run.h"

#include "core/optim/checkpoint.h"

#include <chrono>
#include <stdexcept>
#include <thread>

namespace roombots::optim {

RunResult runOptimization(Optimizer& optimizer, Evaluator& evaluator, const RunCallbacks& callbacks,
                          const RunOptions& options) {
    RunResult result;
    size_t rowsReported = optimizer.log().size();
    const int poll = std::max(1, options.pollIntervalMs);
    bool pauseReported = false;
    while (!optimizer.finished()) {
        // cancelled: drop the queue, let the running evaluations finish and tell them
        if (callbacks.cancelRequested && callbacks.cancelRequested()) {
            evaluator.cancel();
            while (evaluator.outstanding() > 0)
                for (const EvaluationResult& r : evaluator.collect(poll))
                    optimizer.tell(r.id, r.evaluation);
            result.cancelled = true;
            break;
        }
        // paused: nothing new is handed out; once nothing is outstanding, wait
        const bool paused = callbacks.pauseRequested && callbacks.pauseRequested();
        if (paused && evaluator.outstanding() == 0) {
            if (!pauseReported && callbacks.onPaused)
                callbacks.onPaused();
            pauseReported = true;
            evaluator.collect(0);  // (lets a back-end serve its events)
            std::this_thread::sleep_for(std::chrono::milliseconds(poll));
            continue;
        }
        pauseReported = false;
        // hand out what the optimizer wants evaluated
        if (!paused) {
            const std::vector<Candidate> candidates = optimizer.ask();
            if (!candidates.empty())
                evaluator.submit(candidates);
            else if (evaluator.outstanding() == 0)
                throw std::logic_error("optimizer waits for results that nobody computes");
        }
        // tell the results that came back
        for (const EvaluationResult& r : evaluator.collect(poll)) {
            optimizer.tell(r.id, r.evaluation);
            if (callbacks.onResult)
                callbacks.onResult(r);
        }
        // report and checkpoint each completed iteration
        if (optimizer.log().size() > rowsReported) {
            if (!options.checkpointPath.isEmpty())
                saveCheckpoint(optimizer, options.checkpointPath);
            for (; rowsReported < optimizer.log().size(); ++rowsReported)
                if (callbacks.onIteration)
                    callbacks.onIteration(optimizer.log()[rowsReported]);
        }
    }
    result.stopReason = result.cancelled ? QStringLiteral("cancelled") : optimizer.stopReason();
    result.evaluations = optimizer.evaluations();
    result.bestValue = optimizer.bestValue();
    result.bestParameters = optimizer.bestParameters();
    return result;
}

}  // namespace roombots::optim
