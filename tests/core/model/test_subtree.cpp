// Subtrees as values: a copy holds the modules below a module and the neurons on them with
// the links among them; a paste attaches it on a free face with fresh ids and refuses what
// the design refuses; a mirrored leg of the quadruped lands exactly where the symmetric leg is.
#include "core/model/config_xml.h"
#include "core/model/kinematics.h"
#include "core/model/subtree.h"
#include "core/symmetry/mirror.h"

#include <QtTest>

using namespace roombots;
using model::Face;

namespace {

model::RobotDesign quadruped() {
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return r.config->design;
}

const cpg::NeuronSpec* neuron(const model::RobotDesign& d, const QString& id) {
    for (const cpg::NeuronSpec& n : d.network().neurons)
        if (n.id == id)
            return &n;
    return nullptr;
}

// the cube centres of module id, in either order (a module and its half turn have the same)
std::array<Eigen::Vector3d, 2> centres(const model::RobotDesign& d, const QString& id) {
    const auto poses = model::forwardKinematics(d);
    return model::cubeCentres(poses[static_cast<size_t>(d.indexOf(id))]);
}
bool sameCubes(const std::array<Eigen::Vector3d, 2>& a, const std::array<Eigen::Vector3d, 2>& b) {
    const double direct = (a[0] - b[0]).norm() + (a[1] - b[1]).norm();
    const double crossed = (a[0] - b[1]).norm() + (a[1] - b[0]).norm();
    return std::min(direct, crossed) < 1e-9;
}

}  // namespace

class TestSubtree : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // a copy: the subtree's modules, their neurons, only the links among them
    void copyHoldsTheSubtreeAndItsNeurons() {
        const model::RobotDesign d = quadruped();
        const model::Subtree leg = model::copySubtree(d, QStringLiteral("leg_a"));
        QCOMPARE(leg.modules.size(), size_t(1));
        QCOMPARE(leg.modules.front().id, QStringLiteral("leg_a"));
        QCOMPARE(leg.neurons.size(), size_t(1));
        QCOMPARE(leg.neurons.front().id, QStringLiteral("leg_a.j0"));
        // its link came from hip_a, outside the subtree
        QVERIFY(leg.neurons.front().links.empty());
        const model::Subtree all = model::copySubtree(d, QStringLiteral("body"));
        QCOMPARE(all.modules.size(), size_t(5));
        QCOMPARE(all.neurons.size(), d.network().neurons.size());
        QVERIFY(model::copySubtree(d, QStringLiteral("nobody")).isEmpty());
    }

    // a paste: fresh ids, the same connection, neurons renamed with their parameters and
    // share groups but without a gait template's leg index
    void pasteAttachesACopyWithFreshIds() {
        model::RobotDesign d = quadruped();
        model::RobotDesign withoutD = d;
        QVERIFY(withoutD.removeModule(QStringLiteral("leg_d")).ok());
        const model::Subtree leg = model::copySubtree(withoutD, QStringLiteral("leg_a"));
        QStringList ids;
        const model::EditResult r =
            model::pasteSubtree(withoutD, leg, QStringLiteral("body"), Face::BpX, &ids);
        QVERIFY2(r.ok(), qPrintable(r.reason()));
        QCOMPARE(ids, QStringList{QStringLiteral("leg_a_2")});
        const model::Module* copy = withoutD.module(QStringLiteral("leg_a_2"));
        QVERIFY(copy);
        QCOMPARE(copy->connection->parent, QStringLiteral("body"));
        QCOMPARE(copy->connection->parentFace, Face::BpX);
        QCOMPARE(copy->connection->childFace, leg.modules.front().connection->childFace);
        QCOMPARE(copy->connection->rotation, leg.modules.front().connection->rotation);
        QCOMPARE(copy->joints, leg.modules.front().joints);
        const cpg::NeuronSpec* n = neuron(withoutD, QStringLiteral("leg_a_2.j0"));
        QVERIFY(n);
        QCOMPARE(n->module, QStringLiteral("leg_a_2"));
        QCOMPARE(n->params.at(QStringLiteral("amplitude")).share, QStringLiteral("leg_amplitude"));
        QVERIFY(!n->params.count(QStringLiteral("leg")));
        QVERIFY(withoutD.check().ok());

        // a second paste gets the next ids; a used face is refused, nothing changes
        const model::RobotDesign before = withoutD;
        const model::EditResult used =
            model::pasteSubtree(withoutD, leg, QStringLiteral("body"), Face::BpX);
        QVERIFY(!used.ok());
        QVERIFY2(used.reason().contains(QStringLiteral("already used")), qPrintable(used.reason()));
        QCOMPARE(withoutD, before);
        QVERIFY(!model::pasteSubtree(withoutD, leg, QStringLiteral("nobody"), Face::AmX).ok());
        QVERIFY(!model::pasteSubtree(withoutD, model::Subtree(), QStringLiteral("body"), Face::AmZ)
                     .ok());
        // a copy that would share space with a module is refused with the design's reason
        bool overlapRefused = false;
        for (Face f : model::allFaces()) {
            if (!withoutD.isFaceFree(QStringLiteral("leg_a"), f))
                continue;
            model::RobotDesign trial = withoutD;
            const model::EditResult p = model::pasteSubtree(
                trial, model::copySubtree(d, QStringLiteral("body")), QStringLiteral("leg_a"), f);
            if (!p.ok()) {
                overlapRefused = true;
                QCOMPARE(trial, withoutD);
            }
        }
        // (the body with all its legs cannot hang from a leg's free face without a collision)
        QVERIFY(overlapRefused);
    }

    // the mirror of leg_a with leg_d removed is leg_d: the parent's half turn maps A-x onto
    // B+x, and the quadruped's body is symmetric under it at its posture
    void mirrorOfALegIsTheSymmetricLeg() {
        const model::RobotDesign full = quadruped();
        model::RobotDesign d = full;
        QVERIFY(d.removeModule(QStringLiteral("leg_d")).ok());
        const std::vector<symmetry::MirrorPlacement> places =
            symmetry::mirrorPlacements(d, QStringLiteral("leg_a"));
        QVERIFY(!places.empty());
        QCOMPARE(places.front().parent, QStringLiteral("body"));
        QCOMPARE(places.front().face, Face::BpX);
        QVERIFY(places.front().exact);
        symmetry::MirrorPlacement placed;
        QStringList ids;
        const model::EditResult r =
            symmetry::mirrorSubtree(d, QStringLiteral("leg_a"), &placed, &ids);
        QVERIFY2(r.ok(), qPrintable(r.reason()));
        QCOMPARE(placed.face, Face::BpX);
        QVERIFY(sameCubes(centres(d, ids.first()), centres(full, QStringLiteral("leg_d"))));

        // every symmetric face taken: refused, saying so
        model::RobotDesign crowded = full;
        const model::EditResult none = symmetry::mirrorSubtree(crowded, QStringLiteral("leg_a"));
        QVERIFY(!none.ok());
        QVERIFY2(none.reason().contains(QStringLiteral("no symmetric free face")),
                 qPrintable(none.reason()));
        QCOMPARE(crowded, full);
        QVERIFY(!symmetry::mirrorSubtree(crowded, QStringLiteral("body")).ok());
    }
};

QTEST_MAIN(TestSubtree)
#include "test_subtree.moc"
