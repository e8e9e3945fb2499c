#include "core/model/subtree.h"

#include <QHash>
#include <QSet>

namespace roombots::model {

namespace {

// a fresh id for a copy of id: id_2, id_3, ... not in taken
QString copyId(const QString& id, QSet<QString>& taken) {
    for (int n = 2;; ++n) {
        const QString candidate = QStringLiteral("%1_%2").arg(id).arg(n);
        if (!taken.contains(candidate)) {
            taken.insert(candidate);
            return candidate;
        }
    }
}

}  // namespace

Subtree copySubtree(const RobotDesign& design, const QString& id) {
    Subtree s;
    const int root = design.indexOf(id);
    if (root < 0)
        return s;
    QSet<QString> modules;
    for (int i : design.subtree(root)) {
        s.modules.push_back(design.modules()[static_cast<size_t>(i)]);
        modules.insert(s.modules.back().id);
    }
    QSet<QString> neurons;
    for (const cpg::NeuronSpec& n : design.network().neurons)
        if (modules.contains(n.module))
            neurons.insert(n.id);
    for (const cpg::NeuronSpec& n : design.network().neurons) {
        if (!modules.contains(n.module))
            continue;
        cpg::NeuronSpec copy = n;
        copy.links.clear();
        for (const cpg::LinkSpec& l : n.links)
            if (neurons.contains(l.from))
                copy.links.push_back(l);
        s.neurons.push_back(std::move(copy));
    }
    return s;
}

EditResult pasteSubtree(RobotDesign& design, const Subtree& subtree, const QString& parent,
                        Face parentFace, QStringList* ids) {
    if (subtree.isEmpty() || !subtree.modules.front().connection)
        return EditResult::refused(
            QStringLiteral("nothing to paste: copy a module that is not the "
                           "root"));
    if (!design.module(parent))
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(parent));
    if (!design.isFaceFree(parent, parentFace))
        return EditResult::refused(QStringLiteral("face %1 of module '%2' is already used")
                                       .arg(faceName(parentFace), parent));
    // fresh ids for the modules and the neurons
    QSet<QString> takenModules, takenNeurons;
    for (const Module& m : design.modules())
        takenModules.insert(m.id);
    for (const cpg::NeuronSpec& n : design.network().neurons)
        takenNeurons.insert(n.id);
    QHash<QString, QString> moduleId, neuronId;
    for (const Module& m : subtree.modules)
        moduleId[m.id] = copyId(m.id, takenModules);
    for (const cpg::NeuronSpec& n : subtree.neurons) {
        // "leg_a.j0" of a copy of leg_a: "leg_a_2.j0"
        const QString rest = n.id.startsWith(n.module) ? n.id.mid(n.module.size()) : QString();
        QString id = moduleId.value(n.module) + rest;
        if (rest.isEmpty() || takenNeurons.contains(id))
            id = copyId(n.id, takenNeurons);
        takenNeurons.insert(id);
        neuronId[n.id] = id;
    }

    // the design with the copy: modules parents first, the root at the chosen face
    std::vector<Module> modules = design.modules();
    for (size_t i = 0; i < subtree.modules.size(); ++i) {
        Module m = subtree.modules[i];
        m.id = moduleId.value(m.id);
        // (a name says where a module sits: the copy's is the original's, marked)
        if (!m.name.isEmpty())
            m.name = QStringLiteral("%1 (copy)").arg(m.name);
        if (i == 0) {
            m.connection->parent = parent;
            m.connection->parentFace = parentFace;
        } else {
            m.connection->parent = moduleId.value(m.connection->parent);
        }
        modules.push_back(std::move(m));
    }
    cpg::NetworkSpec network = design.network();
    for (const cpg::NeuronSpec& n : subtree.neurons) {
        cpg::NeuronSpec copy = n;
        copy.id = neuronId.value(n.id);
        copy.module = moduleId.value(n.module);
        copy.params.erase(QStringLiteral("leg"));
        for (cpg::LinkSpec& l : copy.links)
            l.from = neuronId.value(l.from);
        network.neurons.push_back(std::move(copy));
    }
    QString error;
    std::optional<RobotDesign> next =
        RobotDesign::fromModules(std::move(modules), design.rootPose(), network, &error);
    if (!next)
        return EditResult::refused(error);
    design = std::move(*next);
    if (ids) {
        ids->clear();
        for (const Module& m : subtree.modules)
            *ids << moduleId.value(m.id);
    }
    return EditResult::done();
}

}  // namespace roombots::model
