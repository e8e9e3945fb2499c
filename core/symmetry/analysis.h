#pragma once
// The whole structure analysis of report chapter 4 in one call: structural graph, root and
// roles, automorphism groups (labelled and plain), candidate pairs and the most symmetric
// posture with the truly symmetric pairs. What `roombots analyze` prints.

#include "core/symmetry/automorphisms.h"
#include "core/symmetry/morphology.h"
#include "core/symmetry/structural_graph.h"

#include <QJsonObject>

namespace roombots::symmetry {

/// Everything the analysis finds about one robot.
struct StructureAnalysis {
    StructuralGraph graph;
    RootedTree tree;             ///< hanging from the elected root, with roles
    AutomorphismGroup labelled;  ///< group of the labelled graph
    AutomorphismGroup plain;     ///< group of the plain module tree
    /// Candidate pairs: orbit pairs of the labelled group and its modules turned in place.
    std::vector<std::pair<int, int>> candidates;
    PostureResult posture;  ///< the most symmetric posture and the candidates' distances
    /// Candidate pairs whose distance is at most PostureSettings::tolerance, a < b before
    /// (m, m) pairs as in candidates.
    std::vector<PairSymmetry> symmetricPairs;
    /// Pairs of effector modules that are not candidates (the plain graph's orbit pairs) but
    /// are symmetric at the posture too: used for sharing leg parameters, reported apart.
    std::vector<PairSymmetry> plainSymmetricPairs;
};

/// Analyses design. Throws roombots::Error for invalid settings.
StructureAnalysis analyzeStructure(const model::RobotDesign& design,
                                   const PostureSettings& settings = {});

/// The analysis as the JSON object of `roombots analyze --json` (keys in README.md).
QJsonObject analysisToJson(const StructureAnalysis& analysis);

}  // namespace roombots::symmetry
