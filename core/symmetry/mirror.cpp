#include "core/symmetry/mirror.h"

#include "core/symmetry/morphology.h"
#include "core/symmetry/structural_graph.h"

namespace roombots::symmetry {

std::vector<MirrorPlacement> mirrorPlacements(const model::RobotDesign& design, const QString& id,
                                              double toleranceDegrees) {
    std::vector<MirrorPlacement> places;
    const model::Module* m = design.module(id);
    if (!m || !m->connection)
        return places;
    const QString& parent = m->connection->parent;
    const model::Face face = m->connection->parentFace;
    const int p = design.indexOf(parent);
    const std::vector<model::PartPoses> poses = model::forwardKinematics(design);
    auto add = [&](const QString& module, model::Face f, bool exact) {
        if (!design.isFaceFree(module, f))
            return;
        for (const MirrorPlacement& known : places)
            if (known.parent == module && known.face == f)
                return;
        places.push_back({module, f, exact});
    };
    // the parent against its own half turn
    if (pairSymmetry(poses, p, p).distance <= toleranceDegrees)
        add(parent, turnedFace(face), true);
    // modules the robot's symmetry exchanges with the parent
    for (int q = 0; q < design.moduleCount(); ++q) {
        if (q == p)
            continue;
        const PairSymmetry s = pairSymmetry(poses, p, q);
        if (s.distance <= toleranceDegrees)
            add(design.modules()[static_cast<size_t>(q)].id, s.turned ? turnedFace(face) : face,
                true);
    }
    add(parent, turnedFace(face), false);
    return places;
}

model::EditResult mirrorSubtree(model::RobotDesign& design, const QString& id,
                                MirrorPlacement* placement, QStringList* ids) {
    const model::Module* m = design.module(id);
    if (!m)
        return model::EditResult::refused(QStringLiteral("there is no module '%1'").arg(id));
    if (!m->connection)
        return model::EditResult::refused(
            QStringLiteral("the root module has no place to be mirrored to"));
    const model::Subtree copy = model::copySubtree(design, id);
    const std::vector<MirrorPlacement> places = mirrorPlacements(design, id);
    model::EditResult last = model::EditResult::refused(
        QStringLiteral("no symmetric free face for module '%1' (the mirror face %2 of '%3' is "
                       "used)")
            .arg(id, model::faceName(turnedFace(m->connection->parentFace)),
                 m->connection->parent));
    for (const MirrorPlacement& place : places) {
        model::RobotDesign next = design;
        last = model::pasteSubtree(next, copy, place.parent, place.face, ids);
        if (last.ok()) {
            design = std::move(next);
            if (placement)
                *placement = place;
            return last;
        }
    }
    return last;
}

}  // namespace roombots::symmetry
