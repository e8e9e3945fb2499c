#pragma once
// Morphological symmetry (report section 4.2.2): how far a pair of modules is from being
// exchanged by an involution (R^2 = I, R the rotation from one module's frame to the other's),
// and the body posture that makes the candidate pairs most symmetric, effector joints at zero.
// Angles in degrees (configuration units) unless a name says otherwise.

#include "core/model/kinematics.h"
#include "core/symmetry/structural_graph.h"

#include <array>
#include <utility>
#include <vector>

namespace roombots::symmetry {

/// How symmetric one pair of modules is.
struct PairSymmetry {
    int a = 0, b = 0;     ///< module indices (a == b: the module against its own turn)
    double distance = 0;  ///< size of T^2 [deg] (see pairSymmetry); 0 = exact involution
    bool turned = false;  ///< true when b matches a turned by S (part k onto part 3-k)
};

/// The distance of a pair at the given part poses (forwardKinematics order). A module has two
/// end frames, its part P0 and its part P3 turned by S (equal when its joints are at zero).
/// For a != b the distance is the smaller of "ends matched in order" (P0 with P0) and "turned"
/// (P0 with P3); for a == b only "turned" counts (the module against itself turned). Each is
/// the mean over the two ends of the size of T^2, T = end(b) * end(a)^-1 the rigid motion
/// from one module to the other (the log map of T^2): the rotation angle of R^2 plus the
/// length of T^2's translation in units of the edge a (1 rad per 0.110 m). T^2 = I when T
/// is an involution (a half-turn about a line exchanging the two modules). A pure translation
/// (R = I: a module repeated further along, like the legs on one side of a hexapod) counts as
/// symmetric too: the distance is then the smaller of that size and the angle of R.
PairSymmetry pairSymmetry(const std::vector<model::PartPoses>& poses, int a, int b);

/// Settings of the posture optimization (a deterministic compass search with restarts).
struct PostureSettings {
    double tolerance = 1.0;         ///< a pair is truly symmetric below this distance [deg]
    double initialStep = 30.0;      ///< first step of the compass search [deg]
    double finalStep = 0.01;        ///< the search stops below this step [deg]
    int maxEvaluations = 20000;     ///< objective evaluations, all starts together (> 0)
    int gridLimit = 1296;           ///< try the 60-degree grid of starts when it has at most
                                    ///< this many points (6^4), otherwise only design and zero
    double overlapWeight = 1000.0;  ///< penalty per metre of cube interpenetration [rad/m]
};

/// The most symmetric posture found.
struct PostureResult {
    /// Joint positions of every module by index [deg], in (-180, 180]; effectors at zero.
    std::vector<std::array<double, model::kJointCount>> joints;
    std::vector<PairSymmetry> pairs;  ///< the candidate pairs at that posture, in input order
    double objective = 0;             ///< sum of the pair distances [rad] plus the overlap penalty
    bool overlapFree = true;          ///< no two modules share space at the posture
    int evaluations = 0;              ///< objective evaluations spent
    /// The (module, joint) positions that were optimized: body joints on a pair's path.
    std::vector<std::pair<int, int>> variables;
};

/// Optimizes the body joints (tree.role Body) that lie on the path between the modules of a
/// candidate pair (the others cannot change a pair's relative pose and keep the design's
/// value); effector joints are set to zero. Starts: the design's body posture, all zero, and
/// (for few variables) the best points of the grid of multiples of 60 degrees. Deterministic.
PostureResult optimizePosture(const model::RobotDesign& design, const RootedTree& tree,
                              const std::vector<std::pair<int, int>>& pairs,
                              const PostureSettings& settings = {});

/// Sum over all cube pairs of different modules of how far they interpenetrate [m].
double overlapDepth(const std::vector<model::PartPoses>& poses);

}  // namespace roombots::symmetry
