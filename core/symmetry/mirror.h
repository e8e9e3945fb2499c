#pragma once
// Mirror subtree: a copy of a module's subtree (a leg, say) at the place a symmetry of the
// robot maps it to. A module is symmetric under its own half turn S (face F onto turnedFace(F),
// part k onto part 3-k), and two modules can be exchanged by an involution of the robot
// (pairSymmetry). The copy is the exact image of the subtree when the parent module, or the
// pair, is symmetric at the current posture.

#include "core/model/subtree.h"

namespace roombots::symmetry {

/// Where a mirrored copy goes.
struct MirrorPlacement {
    QString parent;
    model::Face face = model::Face::AmX;
    bool exact = false;  ///< the copy is the subtree's image under a symmetry at this posture
};

/// The places for a mirror of module id's subtree, best first: the parent's own turned face
/// when the parent is symmetric under its half turn, then the matching face of each module
/// symmetric to the parent (pairSymmetry within toleranceDegrees), and last the parent's
/// turned face without that symmetry (exact false). Only free faces; empty for the root.
std::vector<MirrorPlacement> mirrorPlacements(const model::RobotDesign& design, const QString& id,
                                              double toleranceDegrees = 1.0);

/// Pastes a copy of module id's subtree at the first of mirrorPlacements() where it fits;
/// *placement says where, *ids the new modules. Refuses with the reason of the last place
/// tried (or that there is none).
model::EditResult mirrorSubtree(model::RobotDesign& design, const QString& id,
                                MirrorPlacement* placement = nullptr, QStringList* ids = nullptr);

}  // namespace roombots::symmetry
