// Forward kinematics of robots built from modules.
#include "core/model/kinematics.h"

#include <QtTest>
#include <random>

using namespace roombots::model;

namespace {

bool near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol = 1e-9) {
    return (a.matrix() - b.matrix()).norm() < tol;
}

Eigen::Isometry3d halfTurnZ() {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
}

// poses of a lone module's parts relative to its P0
PartPoses relative(const std::array<double, 3>& q) {
    return modulePartPoses(0, Eigen::Isometry3d::Identity(), q);
}

bool onLattice(double v) {
    const double steps = v / kHalfEdge;
    return std::abs(steps - std::round(steps)) < 1e-9;
}

}  // namespace

class TestKinematics : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // fromIsometry inverts toIsometry, also at the pitch of +-90 degrees
    void rootPoseFromItsTransform() {
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> angle(-179, 179), place(-1, 1);
        std::vector<RootPose> poses;
        for (int i = 0; i < 200; ++i)
            poses.push_back(
                {place(rng), place(rng), place(rng), angle(rng), angle(rng) / 2, angle(rng)});
        poses.push_back({0, 0, 0, 30, 90, 10});
        poses.push_back({0, 0, 0, -20, -90, 40});
        for (const RootPose& p : poses) {
            const Eigen::Isometry3d t = p.toIsometry();
            const Eigen::Isometry3d back = RootPose::fromIsometry(t).toIsometry();
            QVERIFY2(back.isApprox(t, 1e-9),
                     qPrintable(QStringLiteral("%1 %2 %3").arg(p.roll).arg(p.pitch).arg(p.yaw)));
        }
        const RootPose plain{1, 2, 3, 10, 20, 30};
        const RootPose again = RootPose::fromIsometry(plain.toIsometry());
        QVERIFY(std::abs(again.roll - 10) < 1e-9 && std::abs(again.pitch - 20) < 1e-9 &&
                std::abs(again.yaw - 30) < 1e-9 && again.z == 3);
    }

    void joinedFacesCoincide() {
        // every face pair and rotation: coincident centres, opposite normals
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> angle(-180, 180);
        for (Face pf : allFaces())
            for (Face cf : allFaces())
                for (int rot = 0; rot < 4; ++rot) {
                    RobotDesign d(QStringLiteral("a"));
                    QVERIFY(d.setJoints(QStringLiteral("a"), {angle(rng), angle(rng), angle(rng)})
                                .ok());
                    const auto r =
                        d.addModule(QStringLiteral("a"), pf, QStringLiteral("b"), cf, rot);
                    if (!r.ok())
                        continue;  // some random postures overlap
                    const auto poses = forwardKinematics(d);
                    const Eigen::Isometry3d p = facePose(poses[0], pf);
                    const Eigen::Isometry3d c = facePose(poses[1], cf);
                    QVERIFY((p.translation() - c.translation()).norm() < 1e-9);
                    QVERIFY((p.linear().col(2) + c.linear().col(2)).norm() < 1e-9);
                }
    }

    void fourQuarterTurnsAreTheIdentity() {
        const Eigen::Isometry3d quarter = connectionTransform(1) * connectionTransform(0).inverse();
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        for (int k = 1; k <= 4; ++k) {
            t = quarter * t;
            QVERIFY(near(t * connectionTransform(0), connectionTransform(k % 4)));
        }
        QVERIFY(near(t, Eigen::Isometry3d::Identity()));
        // a quarter turn is a rotation about the parent face normal only
        QVERIFY((quarter.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() <
                1e-12);
        QVERIFY((quarter.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() <
                1e-12);
    }

    void latticeAnglesKeepFacesOnTheLattice() {
        // outer joints at multiples of 120 degrees, centre at multiples of 90: every face of
        // a two-module robot points along a lattice direction from a lattice point
        for (int k0 = 0; k0 < 3; ++k0)
            for (int k1 = 0; k1 < 4; ++k1)
                for (int k2 = 0; k2 < 3; ++k2) {
                    RobotDesign d(QStringLiteral("a"));
                    QVERIFY(
                        d.setJoints(QStringLiteral("a"), {120.0 * k0, 90.0 * k1, 120.0 * k2}).ok());
                    if (!d.addModule(QStringLiteral("a"), Face::BpX, QStringLiteral("b"), Face::AmY,
                                     1)
                             .ok())
                        continue;
                    if (!d.setJoints(QStringLiteral("b"), {120.0 * k2, 90.0 * k1, 120.0 * k0}).ok())
                        continue;
                    const auto poses = forwardKinematics(d);
                    for (const PartPoses& m : poses)
                        for (Face f : allFaces()) {
                            const Eigen::Isometry3d t = facePose(m, f);
                            const Eigen::Vector3d n = t.linear().col(2);
                            QVERIFY2(std::abs(n.cwiseAbs().maxCoeff() - 1) < 1e-9,
                                     qPrintable(faceName(f)));
                            for (int i = 0; i < 3; ++i)
                                QVERIFY(onLattice(t.translation()[i]));
                        }
                }
    }

    void offLatticeAngleLeavesTheLattice() {
        // the opposite check: 60 degrees on an outer joint is not a lattice position
        const PartPoses p = relative({M_PI / 3, 0, 0});
        const Eigen::Vector3d n = facePose(p, Face::ApY).linear().col(2);
        QVERIFY(std::abs(n.cwiseAbs().maxCoeff() - 1) > 0.1);
    }

    void moduleHalfTurnSymmetry() {
        // the module turned by 180 degrees about z with joints (-q2, q1, -q0) is the same
        // set of parts: part k of one is part 3-k of the other
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> angle(-M_PI, M_PI);
        const Eigen::Isometry3d s = halfTurnZ();
        for (int trial = 0; trial < 50; ++trial) {
            const std::array<double, 3> q{angle(rng), angle(rng), angle(rng)};
            const std::array<double, 3> mirrored{-q[2], q[1], -q[0]};
            const PartPoses a = relative(q);
            const PartPoses b = modulePartPoses(3, Eigen::Isometry3d::Identity(), mirrored);
            for (int k = 0; k < kPartCount; ++k)
                QVERIFY(near(s * a[static_cast<size_t>(k)] * s.inverse(),
                             b[static_cast<size_t>(kPartCount - 1 - k)]));
        }
    }

    void jointMovesExactlyThePartsBeyondIt() {
        // a chain root - m1 - m2: turning m1's joints moves only the parts beyond the joint,
        // seen from the root
        RobotDesign d(QStringLiteral("root"));
        QVERIFY(d.addModule(QStringLiteral("root"), Face::BpX, QStringLiteral("m1"), Face::AmX, 0)
                    .ok());
        QVERIFY(
            d.addModule(QStringLiteral("m1"), Face::BpX, QStringLiteral("m2"), Face::AmX, 0).ok());
        const auto before = forwardKinematics(d);
        for (int j = 0; j < kJointCount; ++j) {
            JointAngles q = designJointAngles(d);
            q[1][static_cast<size_t>(j)] = 0.5;
            const auto after = forwardKinematics(d, q);
            for (int k = 0; k < kPartCount; ++k) {
                QVERIFY(near(before[0][static_cast<size_t>(k)], after[0][static_cast<size_t>(k)]));
                // m1 hangs at its P0: parts 0..j stay, parts j+1..3 move
                const bool moved =
                    !near(before[1][static_cast<size_t>(k)], after[1][static_cast<size_t>(k)]);
                QCOMPARE(moved, k > j);
                QVERIFY(!near(before[2][static_cast<size_t>(k)], after[2][static_cast<size_t>(k)]));
            }
        }
        // a module hanging at its P3 moves parts below the joint instead
        RobotDesign e(QStringLiteral("root"));
        QVERIFY(e.addModule(QStringLiteral("root"), Face::AmX, QStringLiteral("m1"), Face::BpX, 0)
                    .ok());
        const auto rest = forwardKinematics(e);
        JointAngles q = designJointAngles(e);
        q[1][2] = 0.5;  // J2 of m1
        const auto turned = forwardKinematics(e, q);
        for (int k = 0; k < kPartCount; ++k)
            QCOMPARE(!near(rest[1][static_cast<size_t>(k)], turned[1][static_cast<size_t>(k)]),
                     k < 3);
    }

    void rootPoseMovesEverything() {
        RobotDesign d(QStringLiteral("root"));
        QVERIFY(d.addModule(QStringLiteral("root"), Face::ApZ, QStringLiteral("m1"), Face::AmZ, 2)
                    .ok());
        const auto before = forwardKinematics(d);
        RootPose pose;
        pose.x = 1;
        pose.z = 0.5;
        pose.yaw = 90;
        QVERIFY(d.setRootPose(pose).ok());
        const auto after = forwardKinematics(d);
        const Eigen::Isometry3d t = pose.toIsometry();
        for (size_t m = 0; m < before.size(); ++m)
            for (int k = 0; k < kPartCount; ++k)
                QVERIFY(
                    near(t * before[m][static_cast<size_t>(k)], after[m][static_cast<size_t>(k)]));
    }
};

QTEST_GUILESS_MAIN(TestKinematics)
#include "test_kinematics.moc"
