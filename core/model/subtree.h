#pragma once
// Subtrees of a design as values: copied (a module, everything below it, and the CPG neurons
// on them with the links among them) and pasted onto a free face, with fresh ids. What the
// studio's Copy, Paste and Mirror subtree edit.

#include "core/model/robot_design.h"

#include <QStringList>

namespace roombots::model {

/// A copied subtree. modules[0] is its root: its connection's parent is not used, its child
/// face and rotation are; the others come parents first, connected within the subtree.
struct Subtree {
    std::vector<Module> modules;
    /// The neurons on those modules; their links come only from neurons of the subtree.
    std::vector<cpg::NeuronSpec> neurons;

    bool isEmpty() const { return modules.empty(); }
};

/// The subtree of module id (empty when there is no such module).
Subtree copySubtree(const RobotDesign& design, const QString& id);

/// Attaches a copy of subtree at parentFace of parent, turned as the copy was (the child face
/// and rotation of its root). Modules and neurons get fresh ids (the old id with "_2", "_3", ...)
/// and names marked "(copy)";
/// neurons keep their parameters and share groups, so a copied leg optimizes with its
/// original, but lose a gait template's "leg" index. Refuses a used face, an unknown parent and
/// a copy that would share space with a module. *ids receives the new modules' ids, root first.
EditResult pasteSubtree(RobotDesign& design, const Subtree& subtree, const QString& parent,
                        Face parentFace, QStringList* ids = nullptr);

}  // namespace roombots::model
