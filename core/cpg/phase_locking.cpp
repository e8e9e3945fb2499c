#include "core/cpg/phase_locking.h"

#include "core/cpg/phase_oscillator.h"

#include <cmath>

namespace roombots::cpg {

std::vector<LinkPhaseError> linkPhaseErrors(const Network& net) {
    using Phase = PhaseOscillatorModel;
    std::vector<LinkPhaseError> out;
    if (net.model().name() != QLatin1String("phase"))
        return out;
    constexpr double kStill = 1e-6;  // [rad] an amplitude below this does not oscillate
    for (int i = 0; i < net.neuronCount(); ++i) {
        const State child = net.state(i);
        if (std::abs(child.values[Phase::kR]) < kStill)
            continue;
        for (const Link& link : net.neuron(i).links) {
            const State parent = net.state(link.from);
            if (std::abs(parent.values[Phase::kR]) < kStill || link.values[Phase::kWeight] == 0.0)
                continue;
            const double lag = parent.values[Phase::kPhi] - child.values[Phase::kPhi] -
                               link.values[Phase::kPhaseBias];
            out.push_back({i, link.from, std::remainder(lag, 2 * kPi)});
        }
    }
    return out;
}

}  // namespace roombots::cpg
