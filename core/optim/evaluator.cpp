#include "core/optim/evaluator.h"

namespace roombots::optim {

Evaluator::~Evaluator() = default;

void SerialEvaluator::submit(const std::vector<Candidate>& candidates) {
    queue_.insert(queue_.end(), candidates.begin(), candidates.end());
}

std::vector<EvaluationResult> SerialEvaluator::collect(int) {
    // everything queued, in submission order
    std::vector<EvaluationResult> results;
    results.reserve(queue_.size());
    for (const Candidate& c : queue_)
        results.push_back({c.id, evaluateSafely(calculator_, c.x)});
    queue_.clear();
    return results;
}

int SerialEvaluator::cancel() {
    const int n = static_cast<int>(queue_.size());
    queue_.clear();
    return n;
}

}  // namespace roombots::optim
