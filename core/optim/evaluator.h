#pragma once
// Evaluation back-ends: where the candidates of an Optimizer get their values. All share one
// interface, so the driver (run.h) does not care whether evaluations run in the calling
// thread, in a thread pool, or on remote workers that answer in any order (hence ids).

#include "core/optim/evaluation.h"
#include "core/optim/of_calculator.h"

#include <vector>

namespace roombots::optim {

/// Takes candidates and gives back their evaluations, possibly later and in any order.
/// submit() and collect() are called from one thread (the driver's).
class Evaluator {
public:
    virtual ~Evaluator();

    /// Queues candidates for evaluation; returns without waiting when the back-end is
    /// asynchronous.
    virtual void submit(const std::vector<Candidate>& candidates) = 0;

    /// Results that are ready, in any order. Waits up to timeoutMs (0: do not wait) for at
    /// least one when none is ready; returns empty on timeout or when nothing is outstanding.
    virtual std::vector<EvaluationResult> collect(int timeoutMs) = 0;

    /// Candidates submitted whose results have not been collected yet.
    virtual int outstanding() const = 0;

    /// Drops the queued candidates that have not started; results of running ones still come
    /// in through collect(). Returns how many were dropped.
    virtual int cancel() = 0;
};

/// Evaluates in the calling thread, inside collect(), one candidate after the other.
class SerialEvaluator : public Evaluator {
public:
    /// Evaluates with calculator (which must outlive this evaluator).
    explicit SerialEvaluator(OFCalculator& calculator) : calculator_(calculator) {}

    void submit(const std::vector<Candidate>& candidates) override;
    std::vector<EvaluationResult> collect(int timeoutMs) override;
    int outstanding() const override { return static_cast<int>(queue_.size()); }
    int cancel() override;

private:
    OFCalculator& calculator_;
    std::vector<Candidate> queue_;
};

}  // namespace roombots::optim
