#include "core/optim/thread_pool_evaluator.h"

#include <chrono>

namespace roombots::optim {

ThreadPoolEvaluator::ThreadPoolEvaluator(OFCalculator& calculator, int threads)
    : calculator_(calculator) {
    if (threads <= 0)
        threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    // one calculator per thread unless the shared one is thread-safe
    std::vector<OFCalculator*> perThread(static_cast<size_t>(threads), &calculator_);
    if (!calculator_.threadSafe() && threads > 1) {
        for (int i = 0; i < threads; ++i) {
            std::unique_ptr<OFCalculator> copy = calculator_.clone();
            if (!copy) {
                clones_.clear();
                perThread.assign(static_cast<size_t>(threads), &calculator_);
                serialize_ = true;
                break;
            }
            perThread[static_cast<size_t>(i)] = copy.get();
            clones_.push_back(std::move(copy));
        }
    }
    for (int i = 0; i < threads; ++i)
        threads_.emplace_back(&ThreadPoolEvaluator::work, this, perThread[static_cast<size_t>(i)]);
}

ThreadPoolEvaluator::~ThreadPoolEvaluator() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        queue_.clear();
    }
    workReady_.notify_all();
    for (std::thread& t : threads_)
        t.join();
}

void ThreadPoolEvaluator::work(OFCalculator* calculator) {
    for (;;) {
        // the next candidate, or the end
        Candidate c;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            workReady_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
            if (stopping_)
                return;
            c = std::move(queue_.front());
            queue_.pop_front();
        }
        // evaluate outside the lock
        Evaluation e;
        if (serialize_) {
            std::lock_guard<std::mutex> serial(serialMutex_);
            e = evaluateSafely(*calculator, c.x);
        } else {
            e = evaluateSafely(*calculator, c.x);
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            results_.push_back({c.id, std::move(e)});
        }
        resultReady_.notify_all();
    }
}

void ThreadPoolEvaluator::submit(const std::vector<Candidate>& candidates) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const Candidate& c : candidates)
            queue_.push_back(c);
        outstanding_ += static_cast<int>(candidates.size());
    }
    workReady_.notify_all();
}

std::vector<EvaluationResult> ThreadPoolEvaluator::collect(int timeoutMs) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (results_.empty() && outstanding_ > 0 && timeoutMs > 0)
        resultReady_.wait_for(lock, std::chrono::milliseconds(timeoutMs),
                              [this] { return !results_.empty(); });
    std::vector<EvaluationResult> out;
    out.swap(results_);
    outstanding_ -= static_cast<int>(out.size());
    return out;
}

int ThreadPoolEvaluator::outstanding() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return outstanding_;
}

int ThreadPoolEvaluator::cancel() {
    std::lock_guard<std::mutex> lock(mutex_);
    const int dropped = static_cast<int>(queue_.size());
    queue_.clear();
    outstanding_ -= dropped;
    return dropped;
}

}  // namespace roombots::optim
