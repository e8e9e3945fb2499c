#pragma once
// Helpers shared by the optimizer tests: building each algorithm, running an optimizer by hand
// with results told in a chosen order, and comparing logs.

#include "core/optim/factory.h"
#include "core/optim/optimizer.h"
#include "core/optim/random.h"
#include "core/optim/test_functions.h"

#include <QString>
#include <QStringList>
#include <algorithm>
#include <memory>
#include <vector>

namespace optim_test {

using namespace roombots::optim;

/// How the results of one ask() are told back.
enum class Order { AsAsked, Reversed, Shuffled };

/// An optimizer of algorithm on f's domain with the given budget and extra settings.
inline std::unique_ptr<Optimizer> make(const QString& algorithm, const TestFunction& f,
                                       quint64 seed, qint64 budget, SettingsMap extra = {}) {
    extra[QStringLiteral("max_evaluations")] = QString::number(budget);
    return makeOptimizer(algorithm, f.domain(), extra, seed);
}

/// Asks and tells until finished, or until the optimizer has `iterations` log rows
/// (0: no such limit). Results of each ask are told in order.
inline void drive(Optimizer& optimizer, OFCalculator& f, Order order = Order::AsAsked,
                  qint64 iterations = 0) {
    Random shuffle(12345);
    while (!optimizer.finished() && (iterations == 0 || optimizer.iteration() < iterations)) {
        std::vector<Candidate> batch = optimizer.ask();
        if (batch.empty())
            break;
        if (order == Order::Reversed)
            std::reverse(batch.begin(), batch.end());
        if (order == Order::Shuffled)
            for (size_t i = batch.size(); i > 1; --i)
                std::swap(batch[i - 1], batch[static_cast<size_t>(shuffle.below(i))]);
        for (const Candidate& c : batch)
            optimizer.tell(c.id, evaluateSafely(f, c.x));
    }
}

/// Index of the first differing row, or -1 when both logs are identical.
inline int firstDifference(const std::vector<LogRow>& a, const std::vector<LogRow>& b) {
    const size_t n = std::min(a.size(), b.size());
    for (size_t i = 0; i < n; ++i)
        if (a[i] != b[i])
            return static_cast<int>(i);
    return a.size() == b.size() ? -1 : static_cast<int>(n);
}

}  // namespace optim_test
