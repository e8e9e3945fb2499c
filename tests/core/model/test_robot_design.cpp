// RobotDesign: editing operations, what they refuse and why.
#include "core/model/robot_design.h"

#include <QtTest>

using namespace roombots::model;
using roombots::cpg::LinkSpec;
using roombots::cpg::NeuronSpec;

namespace {

NeuronSpec neuron(const QString& id, const QString& module, int joint,
                  const QString& from = QString()) {
    NeuronSpec n;
    n.id = id;
    n.module = module;
    n.joint = joint;
    if (!from.isEmpty())
        n.links.push_back(LinkSpec{from, {}});
    return n;
}

}  // namespace

class TestRobotDesign : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void addAtFreeFace() {
        RobotDesign d(QStringLiteral("body"));
        QVERIFY(d.isFaceFree(QStringLiteral("body"), Face::AmY));
        const EditResult r =
            d.addModule(QStringLiteral("body"), Face::AmY, QStringLiteral("leg"), Face::AmX, 1);
        QVERIFY2(r.ok(), qPrintable(r.reason()));
        QCOMPARE(d.moduleCount(), 2);
        QCOMPARE(d.moduleAtFace(QStringLiteral("body"), Face::AmY), QStringLiteral("leg"));
        QCOMPARE(d.moduleAtFace(QStringLiteral("leg"), Face::AmX), QStringLiteral("body"));
        QVERIFY(!d.isFaceFree(QStringLiteral("leg"), Face::AmX));
        QCOMPARE(d.parentIndex(1), 0);
        QCOMPARE(d.children(0), std::vector<int>{1});
    }

    void refusesUsedFaces() {
        RobotDesign d(QStringLiteral("body"));
        QVERIFY(
            d.addModule(QStringLiteral("body"), Face::AmY, QStringLiteral("a"), Face::AmX, 0).ok());
        const RobotDesign before = d;
        EditResult r =
            d.addModule(QStringLiteral("body"), Face::AmY, QStringLiteral("b"), Face::AmX, 0);
        QVERIFY(!r.ok());
        QVERIFY(r.reason().contains(QStringLiteral("already used")));
        // the child's own connecting face is used too
        r = d.addModule(QStringLiteral("a"), Face::AmX, QStringLiteral("b"), Face::AmX, 0);
        QVERIFY(!r.ok());
        QVERIFY(r.reason().contains(QStringLiteral("A-x")));
        QVERIFY(d == before);  // refused edits change nothing
    }

    void refusesBadIdsAndRotations() {
        RobotDesign d(QStringLiteral("body"));
        QVERIFY(!d.addModule(QStringLiteral("nope"), Face::AmY, QStringLiteral("a"), Face::AmX, 0)
                     .ok());
        QVERIFY(
            !d.addModule(QStringLiteral("body"), Face::AmY, QStringLiteral("body"), Face::AmX, 0)
                 .ok());
        QVERIFY(!d.addModule(QStringLiteral("body"), Face::AmY, QStringLiteral("a"), Face::AmX, 4)
                     .ok());
        QVERIFY(!d.addModule(QStringLiteral("body"), Face::AmY, QString(), Face::AmX, 0).ok());
        QCOMPARE(d.moduleCount(), 1);
    }

    void refusesOverlap() {
        // m1 lies beside m0 along +y; a module on m0's B+y would take m1's cube B
        RobotDesign d(QStringLiteral("m0"));
        QVERIFY(
            d.addModule(QStringLiteral("m0"), Face::ApY, QStringLiteral("m1"), Face::AmY, 0).ok());
        QVERIFY(!d.findOverlap());
        const RobotDesign before = d;
        const EditResult r =
            d.addModule(QStringLiteral("m0"), Face::BpY, QStringLiteral("m2"), Face::AmY, 0);
        QVERIFY(!r.ok());
        QVERIFY2(r.reason().contains(QStringLiteral("'m1'")) &&
                     r.reason().contains(QStringLiteral("'m2'")),
                 qPrintable(r.reason()));
        QVERIFY(d == before);
    }

    void refusesJointThatMakesOverlap() {
        // m2 hangs under m0's B-y; turning m0's centre joint by 180 degrees swings it onto m1
        RobotDesign d(QStringLiteral("m0"));
        QVERIFY(
            d.addModule(QStringLiteral("m0"), Face::ApY, QStringLiteral("m1"), Face::AmY, 0).ok());
        QVERIFY(
            d.addModule(QStringLiteral("m0"), Face::BmY, QStringLiteral("m2"), Face::ApY, 0).ok());
        QVERIFY(d.setJoint(QStringLiteral("m0"), 1, 90).ok());
        const EditResult r = d.setJoint(QStringLiteral("m0"), 1, 180);
        QVERIFY(!r.ok());
        QVERIFY(r.reason().contains(QStringLiteral("same space")));
        QCOMPARE(d.module(QStringLiteral("m0"))->joints[1], 90.0);
    }

    void removeTakesTheSubtreeAndItsNeurons() {
        RobotDesign d(QStringLiteral("body"));
        QVERIFY(d.addModule(QStringLiteral("body"), Face::AmY, QStringLiteral("leg"), Face::AmX, 0)
                    .ok());
        QVERIFY(d.addModule(QStringLiteral("leg"), Face::BpX, QStringLiteral("foot"), Face::AmX, 0)
                    .ok());
        QVERIFY(
            d.addModule(QStringLiteral("body"), Face::BpY, QStringLiteral("other"), Face::AmX, 0)
                .ok());
        roombots::cpg::NetworkSpec net;
        net.neurons = {
            neuron(QStringLiteral("n_body"), QStringLiteral("body"), 1),
            neuron(QStringLiteral("n_leg"), QStringLiteral("leg"), 0, QStringLiteral("n_body")),
            neuron(QStringLiteral("n_foot"), QStringLiteral("foot"), 0, QStringLiteral("n_leg")),
            neuron(QStringLiteral("n_other"), QStringLiteral("other"), 0, QStringLiteral("n_leg"))};
        QVERIFY(d.setNetwork(net).ok());
        QVERIFY(!d.removeModule(QStringLiteral("body")).ok());  // the root stays
        QVERIFY(d.removeModule(QStringLiteral("leg")).ok());
        QCOMPARE(d.moduleCount(), 2);
        QVERIFY(!d.module(QStringLiteral("foot")));
        QCOMPARE(d.network().neurons.size(), size_t(2));
        QCOMPARE(d.network().neurons[1].id, QStringLiteral("n_other"));
        QVERIFY(d.network().neurons[1].links.empty());  // its link came from a removed neuron
        QVERIFY(d.check().ok());
    }

    void rotationJointsAndPose() {
        RobotDesign d(QStringLiteral("body"));
        QVERIFY(d.addModule(QStringLiteral("body"), Face::BpX, QStringLiteral("m1"), Face::AmX, 0)
                    .ok());
        QVERIFY(d.setRotation(QStringLiteral("m1"), 3).ok());
        QCOMPARE(d.module(QStringLiteral("m1"))->connection->rotation, 3);
        QVERIFY(!d.setRotation(QStringLiteral("body"), 1).ok());
        QVERIFY(!d.setRotation(QStringLiteral("m1"), -1).ok());
        QVERIFY(d.setJoint(QStringLiteral("m1"), 2, 45).ok());
        QCOMPARE(d.module(QStringLiteral("m1"))->joints[2], 45.0);
        QVERIFY(!d.setJoint(QStringLiteral("m1"), 3, 45).ok());
        QVERIFY(!d.setJoint(QStringLiteral("m1"), 0, std::nan("")).ok());
        RootPose p;
        p.z = 1;
        QVERIFY(d.setRootPose(p).ok());
        p.x = std::numeric_limits<double>::infinity();
        QVERIFY(!d.setRootPose(p).ok());
        QCOMPARE(d.rootPose().z, 1.0);
    }

    void networkChecks() {
        RobotDesign d(QStringLiteral("m"));
        roombots::cpg::NetworkSpec net;
        net.neurons = {neuron(QStringLiteral("a"), QStringLiteral("m"), 0),
                       neuron(QStringLiteral("b"), QStringLiteral("m"), 0)};
        EditResult r = d.setNetwork(net);
        QVERIFY(!r.ok() && r.reason().contains(QStringLiteral("already has a neuron")));
        net.neurons = {neuron(QStringLiteral("a"), QStringLiteral("ghost"), 0)};
        QVERIFY(!d.setNetwork(net).ok());
        net.neurons = {neuron(QStringLiteral("a"), QStringLiteral("m"), 0, QStringLiteral("zz"))};
        r = d.setNetwork(net);
        QVERIFY(!r.ok() && r.reason().contains(QStringLiteral("'zz'")));
        QVERIFY(d.network().neurons.empty());
    }

    void uniqueIds() {
        RobotDesign d(QStringLiteral("m0"));
        QCOMPARE(d.uniqueId(), QStringLiteral("m1"));
        QVERIFY(d.addModule(QStringLiteral("m0"), Face::BpX, d.uniqueId(), Face::AmX, 0).ok());
        QCOMPARE(d.uniqueId(), QStringLiteral("m2"));
    }
};

QTEST_GUILESS_MAIN(TestRobotDesign)
#include "test_robot_design.moc"
