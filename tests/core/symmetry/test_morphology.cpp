// Morphological symmetry: pair distances against hand-made rigid motions, and the most
// symmetric posture of the report's quadruped (report section 4.1.2).
#include "core/symmetry/analysis.h"
#include "symmetry_test_util.h"

#include <QtTest>
#include <random>

using namespace roombots;
using namespace roombots::symmetry;

namespace {

// two lone modules with all parts at the given poses
std::vector<model::PartPoses> twoModules(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    model::PartPoses pa, pb;
    pa.fill(a);
    pb.fill(b);
    return {pa, pb};
}

Eigen::Isometry3d halfTurnAbout(const Eigen::Vector3d& axis, const Eigen::Vector3d& point) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(point);
    t.rotate(Eigen::AngleAxisd(M_PI, axis.normalized()));
    t.translate(-point);
    return t;
}

model::RobotDesign quadrupedAt(double q0, double q1, double q2, bool* ok = nullptr) {
    model::RobotDesign d = symtest::config("quadruped").design;
    const bool done = d.setJoints(QStringLiteral("body"), {q0, q1, q2}).ok();
    if (ok)
        *ok = done;
    return d;
}

}  // namespace

class TestMorphology : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void halfTurnIsSymmetric() {
        // b is a turned copy of a by a half-turn about any line: T^2 = I
        Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
        a.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
        a.translation() = Eigen::Vector3d(0.3, -0.1, 0.2);
        const auto h = halfTurnAbout({0.2, -1, 0.5}, {0.1, 0.4, -0.3});
        const auto s = pairSymmetry(twoModules(a, h * a), 0, 1);
        QVERIFY(s.distance < 1e-6);
    }

    void quarterTurnIsNot() {
        // a quarter turn about z through the origin: T^2 is a half-turn, R is 90 degrees
        // from a translation, and turning either module by S leaves a quarter turn: 90
        const Eigen::Isometry3d q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
        const auto s = pairSymmetry(twoModules(Eigen::Isometry3d::Identity(), q), 0, 1);
        QVERIFY(std::abs(s.distance - 90.0) < 1e-9);
    }

    void translationIsSymmetric() {
        Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
        b.translation() = Eigen::Vector3d(0.5, 0.2, 0);
        QVERIFY(pairSymmetry(twoModules(Eigen::Isometry3d::Identity(), b), 0, 1).distance < 1e-9);
    }

    void independentOfTheWorldFrame() {
        // moving the whole robot changes no distance
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-1, 1);
        for (int k = 0; k < 20; ++k) {
            const auto random = [&] {
                Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
                t.rotate(Eigen::AngleAxisd(3 * u(rng),
                                           Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
                t.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
                return t;
            };
            const Eigen::Isometry3d a = random(), b = random(), w = random();
            const double d0 = pairSymmetry(twoModules(a, b), 0, 1).distance;
            const double d1 = pairSymmetry(twoModules(w * a, w * b), 0, 1).distance;
            QVERIFY(std::abs(d0 - d1) < 1e-6);
        }
    }

    void moduleAgainstItsTurn() {
        // a lone module is symmetric under S exactly when q2 = -q0 (core/model/README.md)
        for (const auto& q : std::vector<std::array<double, 3>>{
                 {0, 0, 0}, {60, 180, -60}, {30, 45, -30}, {-100, 10, 100}}) {
            const auto p =
                model::modulePartPoses(0, Eigen::Isometry3d::Identity(),
                                       {q[0] * M_PI / 180, q[1] * M_PI / 180, q[2] * M_PI / 180});
            QVERIFY(pairSymmetry({p}, 0, 0).distance < 1e-6);
        }
        const auto p = model::modulePartPoses(0, Eigen::Isometry3d::Identity(),
                                              {40 * M_PI / 180, 0, 10 * M_PI / 180});
        QVERIFY(pairSymmetry({p}, 0, 0).distance > 1);
    }

    void quadrupedKeepsTheReportPosture() {
        // the config's body posture (60, 180, -60) is most symmetric: it is kept
        const auto a = analyzeStructure(symtest::config("quadruped").design);
        QCOMPARE(a.posture.joints[0], (std::array<double, 3>{60, 180, -60}));
        QCOMPARE(int(a.symmetricPairs.size()), 3);  // body with its turn, a-d, b-c
        QVERIFY(a.posture.overlapFree);
        QVERIFY(a.posture.objective < 1e-6);
        for (int leg = 1; leg <= 4; ++leg)
            QCOMPARE(a.posture.joints[size_t(leg)], (std::array<double, 3>{0, 0, 0}));
    }

    void quadrupedRecoversASymmetricPosture() {
        // from asymmetric body postures the search ends on an equivalent one: the body
        // symmetric under its turn (q2 = -q0) and both leg pairs exchanged by a half-turn
        int tried = 0;
        for (const auto& q : std::vector<std::array<double, 3>>{{50, 170, -40},
                                                                {55, 185, -75},
                                                                {20, 90, 10},
                                                                {70, 180, -60},
                                                                {0, 45, 30},
                                                                {-30, 0, 0}}) {
            bool valid = false;
            auto design = quadrupedAt(q[0], q[1], q[2], &valid);
            if (!valid)
                continue;  // some postures make legs overlap
            ++tried;
            const auto a = analyzeStructure(design);
            const auto& j = a.posture.joints[0];
            QVERIFY2(std::abs(j[0] + j[2]) < 0.1,
                     qPrintable(QStringLiteral("%1 %2 %3").arg(j[0]).arg(j[1]).arg(j[2])));
            QCOMPARE(int(a.symmetricPairs.size()), 3);
            for (const auto& s : a.posture.pairs)
                QVERIFY(s.distance < 0.1);
            QVERIFY(a.posture.overlapFree);
            // the design's own posture was not symmetric: distances were large
            const auto poses = model::forwardKinematics(design);
            QVERIFY2(pairSymmetry(poses, 0, 0).distance > 1,
                     qPrintable(QString::number(pairSymmetry(poses, 0, 0).distance)));
        }
        QVERIFY(tried >= 3);
    }

    void effectorsAreZeroedAndOthersKept() {
        auto d = symtest::config("quadruped").design;
        d.setJoints(QStringLiteral("leg_a"), {10, 20, 30});
        const auto a = analyzeStructure(d);
        QCOMPARE(a.posture.joints[1], (std::array<double, 3>{0, 0, 0}));
        // only body joints on a pair's path are variables
        for (const auto& v : a.posture.variables)
            QCOMPARE(v.first, 0);
    }

    void deterministic() {
        const auto d = quadrupedAt(20, 90, 10);
        const auto a = analyzeStructure(d), b = analyzeStructure(d);
        QCOMPARE(a.posture.joints, b.posture.joints);
        QCOMPARE(a.posture.evaluations, b.posture.evaluations);
    }

    void overlapIsMeasured() {
        // two modules in the same place overlap; side by side they only touch
        const auto same = twoModules(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
        QVERIFY(overlapDepth(same) > model::kEdge);
        Eigen::Isometry3d side = Eigen::Isometry3d::Identity();
        side.translation() = Eigen::Vector3d(0, model::kEdge, 0);
        QCOMPARE(overlapDepth(twoModules(Eigen::Isometry3d::Identity(), side)), 0.0);
    }

    void badSettingsThrow() {
        PostureSettings s;
        s.finalStep = 0;
        QVERIFY_EXCEPTION_THROWN(analyzeStructure(symtest::config("quadruped").design, s),
                                 roombots::Error);
    }
};

QTEST_APPLESS_MAIN(TestMorphology)
#include "test_morphology.moc"
