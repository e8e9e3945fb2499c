#pragma once
// How well a phase-oscillator network holds the phase relations it declares: for each link,
// phi_parent - phi_child - phase_bias (eq. 1.1 drives it to zero once locked). A link weighs
// its parent's amplitude, so a link from a still parent couples nothing, and a still child
// has no phase to keep: those links are left out.

#include "core/cpg/network.h"

#include <vector>

namespace roombots::cpg {

/// The phase error of one effective link.
struct LinkPhaseError {
    int child = -1;
    int parent = -1;
    double radians = 0;  ///< phi_parent - phi_child - bias, wrapped into [-pi, pi)
};

/// The effective links' phase errors of net now; empty when net is not of the phase model.
std::vector<LinkPhaseError> linkPhaseErrors(const Network& net);

}  // namespace roombots::cpg
