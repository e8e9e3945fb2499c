#pragma once
// Automorphisms of the structural graph with bliss (report section 4.1.1): generators of the
// group, its order, orbits, and the module pairs that are candidates for morphological
// symmetry. Two graphs: the labelled one (connections and their faces and rotations count,
// a module may be turned by its 180-degree symmetry) and the plain module tree.

#include "core/symmetry/structural_graph.h"

#include <utility>
#include <vector>

namespace roombots::symmetry {

/// A permutation of the modules: image[i] is the module index module i is mapped onto.
using ModulePermutation = std::vector<int>;

/// The automorphism group of a graph, seen on the modules.
struct AutomorphismGroup {
    /// Generators as bliss found them, restricted to the module vertices; none is the identity.
    std::vector<ModulePermutation> generators;
    /// Order of the group (exact up to 2^64, an approximation beyond).
    double size = 1;
    /// Orbits of the modules under the group, each ascending, ordered by first module.
    std::vector<std::vector<int>> orbits;
    /// Modules that a generator leaves in place but turns by S (labelled graph only): their
    /// two halves are exchanged, so the module itself should be symmetric. Ascending.
    std::vector<int> turnedInPlace;
};

/// The group of the labelled structural graph: permutations of the modules that map every
/// connection onto a connection made the same way (faces equal up to each module's turn S,
/// same rotation). Encoded for bliss with coloured gadget vertices (README.md).
AutomorphismGroup labelledAutomorphisms(const StructuralGraph& graph);

/// The group of the plain module tree (labels ignored).
AutomorphismGroup plainAutomorphisms(const StructuralGraph& graph);

/// Module pairs to test for morphological symmetry: every pair (a < b) of modules in a common
/// orbit, then the pairs (m, m) of the modules turned in place. A generator that moves more
/// than two modules (a cycle longer than two, or several cycles at once) thus contributes all
/// the pairs its orbits contain, not only its 2-cycles. Sorted.
std::vector<std::pair<int, int>> orbitPairs(const AutomorphismGroup& group);

/// The cycles of a permutation of length > 1, each starting at its smallest element.
std::vector<std::vector<int>> cycles(const ModulePermutation& permutation);

}  // namespace roombots::symmetry
