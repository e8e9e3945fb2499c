#include "core/symmetry/analysis.h"

#include <QJsonArray>
#include <algorithm>

namespace roombots::symmetry {

StructureAnalysis analyzeStructure(const model::RobotDesign& design,
                                   const PostureSettings& settings) {
    StructureAnalysis a;
    // graph, root, roles
    a.graph = structuralGraph(design);
    a.tree = rootTree(a.graph, electRoot(a.graph));
    // groups and candidate pairs
    a.labelled = labelledAutomorphisms(a.graph);
    a.plain = plainAutomorphisms(a.graph);
    a.candidates = orbitPairs(a.labelled);
    // the most symmetric posture
    a.posture = optimizePosture(design, a.tree, a.candidates, settings);
    for (const PairSymmetry& s : a.posture.pairs)
        if (s.distance <= settings.tolerance)
            a.symmetricPairs.push_back(s);
    // plain-graph pairs of effectors, measured at that posture
    model::JointAngles angles;
    for (const auto& j : a.posture.joints)
        angles.push_back({j[0] * M_PI / 180, j[1] * M_PI / 180, j[2] * M_PI / 180});
    const auto poses = model::forwardKinematics(design, angles);
    for (const auto& p : orbitPairs(a.plain)) {
        if (p.first == p.second ||
            std::find(a.candidates.begin(), a.candidates.end(), p) != a.candidates.end())
            continue;
        if (a.tree.role[static_cast<size_t>(p.first)] != Role::Effector ||
            a.tree.role[static_cast<size_t>(p.second)] != Role::Effector)
            continue;
        const PairSymmetry s = pairSymmetry(poses, p.first, p.second);
        if (s.distance <= settings.tolerance)
            a.plainSymmetricPairs.push_back(s);
    }
    return a;
}

namespace {

QJsonArray pairsJson(const StructureAnalysis& a, const std::vector<PairSymmetry>& pairs) {
    QJsonArray arr;
    for (const PairSymmetry& s : pairs) {
        QJsonObject o;
        o[QStringLiteral("a")] = a.graph.ids[static_cast<size_t>(s.a)];
        o[QStringLiteral("b")] = a.graph.ids[static_cast<size_t>(s.b)];
        o[QStringLiteral("distance")] = s.distance;
        o[QStringLiteral("turned")] = s.turned;
        arr.append(o);
    }
    return arr;
}

QJsonArray generatorsJson(const StructureAnalysis& a, const AutomorphismGroup& g) {
    QJsonArray gens;
    for (const ModulePermutation& p : g.generators) {
        QJsonArray mapping;
        for (size_t i = 0; i < p.size(); ++i)
            if (p[i] != static_cast<int>(i))
                mapping.append(QJsonArray{a.graph.ids[i], a.graph.ids[static_cast<size_t>(p[i])]});
        gens.append(mapping);
    }
    return gens;
}

}  // namespace

QJsonObject analysisToJson(const StructureAnalysis& a) {
    QJsonObject o;
    const auto& ids = a.graph.ids;
    o[QStringLiteral("root")] = ids[static_cast<size_t>(a.tree.root)];
    o[QStringLiteral("height")] = a.tree.height();
    // modules in design order
    QJsonArray modules;
    for (int i = 0; i < a.graph.moduleCount; ++i) {
        QJsonObject m;
        m[QStringLiteral("id")] = ids[static_cast<size_t>(i)];
        m[QStringLiteral("role")] = roleName(a.tree.role[static_cast<size_t>(i)]);
        m[QStringLiteral("depth")] = a.tree.depth[static_cast<size_t>(i)];
        const int p = a.tree.parent[static_cast<size_t>(i)];
        m[QStringLiteral("parent")] =
            p < 0 ? QJsonValue() : QJsonValue(ids[static_cast<size_t>(p)]);
        modules.append(m);
    }
    o[QStringLiteral("modules")] = modules;
    // groups
    o[QStringLiteral("group_size")] = a.labelled.size;
    o[QStringLiteral("unlabelled_group_size")] = a.plain.size;
    o[QStringLiteral("generators")] = generatorsJson(a, a.labelled);
    o[QStringLiteral("unlabelled_generators")] = generatorsJson(a, a.plain);
    QJsonArray orbits;
    for (const auto& orbit : a.labelled.orbits) {
        if (orbit.size() < 2)
            continue;
        QJsonArray ob;
        for (int m : orbit)
            ob.append(ids[static_cast<size_t>(m)]);
        orbits.append(ob);
    }
    o[QStringLiteral("orbits")] = orbits;
    // pairs and posture
    o[QStringLiteral("candidate_pairs")] = pairsJson(a, a.posture.pairs);
    o[QStringLiteral("symmetric_pairs")] = pairsJson(a, a.symmetricPairs);
    o[QStringLiteral("unlabelled_symmetric_pairs")] = pairsJson(a, a.plainSymmetricPairs);
    QJsonObject posture;
    for (int i = 0; i < a.graph.moduleCount; ++i) {
        const auto& j = a.posture.joints[static_cast<size_t>(i)];
        posture[ids[static_cast<size_t>(i)]] = QJsonArray{j[0], j[1], j[2]};
    }
    o[QStringLiteral("posture")] = posture;
    o[QStringLiteral("posture_objective")] = a.posture.objective;
    o[QStringLiteral("posture_overlap_free")] = a.posture.overlapFree;
    return o;
}

}  // namespace roombots::symmetry
