#pragma once
// Evaluation on N threads of this process.

#include "core/optim/evaluator.h"

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

namespace roombots::optim {

/// Evaluates candidates on a pool of worker threads. A thread-safe calculator is shared by
/// all threads; otherwise each thread uses its own clone(), and when the calculator cannot be
/// cloned the calls are serialized (correct, but one at a time).
class ThreadPoolEvaluator : public Evaluator {
public:
    /// threads <= 0 means std::thread::hardware_concurrency() (at least 1). calculator must
    /// outlive this evaluator.
    explicit ThreadPoolEvaluator(OFCalculator& calculator, int threads = 0);
    /// Drops the queued work, waits for the running evaluations and joins the threads.
    ~ThreadPoolEvaluator() override;

    void submit(const std::vector<Candidate>& candidates) override;
    std::vector<EvaluationResult> collect(int timeoutMs) override;
    int outstanding() const override;
    int cancel() override;

    /// Number of worker threads.
    int threadCount() const { return static_cast<int>(threads_.size()); }

private:
    void work(OFCalculator* calculator);

    OFCalculator& calculator_;
    std::vector<std::unique_ptr<OFCalculator>> clones_;
    std::vector<std::thread> threads_;
    mutable std::mutex mutex_;
    std::mutex serialMutex_;  // held around calls to a calculator that is not thread-safe
    bool serialize_ = false;
    std::condition_variable workReady_, resultReady_;
    std::deque<Candidate> queue_;
    std::vector<EvaluationResult> results_;
    int outstanding_ = 0;
    bool stopping_ = false;
};

}  // namespace roombots::optim
