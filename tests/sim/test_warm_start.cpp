// HingeWarmStart: QuickStep with few iterations holds hinges together as it would with many,
// and the physics (the exact solver's answer) does not change.
#include "sim/ode_thread.h"
#include "sim/warm_start.h"

#include <QtTest>

using namespace roombots;
using namespace roombots::sim;
using Eigen::Vector3d;

namespace {

constexpr double kMass = 0.35;     // [kg], a Roombots part
constexpr double kSpacing = 0.11;  // [m]
constexpr double kStep = 0.001;    // [s]

// A chain of boxes from a hinge on the static world at (0, 0, 2), each hinge about y with a
// motor holding it (torque limit fmax); the chain hangs down, or starts horizontal and swings.
struct Chain {
    dWorldID world = nullptr;
    std::vector<dBodyID> bodies;
    std::vector<dJointID> hinges;

    Chain(int n, bool hanging, double fmax) {
        world = dWorldCreate();
        dWorldSetGravity(world, 0, 0, -9.81);
        dWorldSetERP(world, 0.2);
        dWorldSetCFM(world, 1e-5);
        for (int i = 0; i < n; ++i) {
            const double s = (i + 0.5) * kSpacing;
            dBodyID b = dBodyCreate(world);
            dMass m;
            dMassSetBoxTotal(&m, kMass, 0.1, 0.1, 0.1);
            dBodySetMass(b, &m);
            if (hanging)
                dBodySetPosition(b, 0, 0, 2 - s);
            else
                dBodySetPosition(b, s, 0, 2);
            dJointID h = dJointCreateHinge(world, nullptr);
            dJointAttach(h, b, i ? bodies.back() : nullptr);
            const double a = i * kSpacing;
            if (hanging)
                dJointSetHingeAnchor(h, 0, 0, 2 - a);
            else
                dJointSetHingeAnchor(h, a, 0, 2);
            dJointSetHingeAxis(h, 0, 1, 0);
            dJointSetHingeParam(h, dParamFMax, fmax);
            dJointSetHingeParam(h, dParamVel, 0);
            bodies.push_back(b);
            hinges.push_back(h);
        }
    }
    ~Chain() { dWorldDestroy(world); }

    // largest distance between a hinge's anchors on its two sides [m]
    double largestGap() const {
        double gap = 0;
        for (dJointID h : hinges) {
            dVector3 a1, a2;
            dJointGetHingeAnchor(h, a1);
            dJointGetHingeAnchor2(h, a2);
            gap = std::max(gap,
                           (Vector3d(a1[0], a1[1], a1[2]) - Vector3d(a2[0], a2[1], a2[2])).norm());
        }
        return gap;
    }

    Vector3d position(size_t i) const {
        const dReal* p = dBodyGetPosition(bodies[i]);
        return {p[0], p[1], p[2]};
    }
};

// steps the chain for seconds with QuickStep at iterations (0: the exact solver), warm started
// or not
void run(Chain& c, double seconds, int iterations, bool warm) {
    dWorldSetQuickStepNumIterations(c.world, std::max(1, iterations));
    HingeWarmStart ws(c.hinges);
    const int steps = static_cast<int>(std::lround(seconds / kStep));
    for (int k = 0; k < steps; ++k) {
        if (warm)
            ws.apply();
        if (iterations)
            dWorldQuickStep(c.world, kStep);
        else
            dWorldStep(c.world, kStep);
        if (warm)
            ws.update();
    }
}

}  // namespace

class TestWarmStart : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { ensureOdeThread(); }

    void aHangingChainHoldsTogetherWithFewIterations() {
        constexpr int n = 12;
        Chain cold(n, true, 5), warm(n, true, 5);
        run(cold, 2, 10, false);
        run(warm, 2, 10, true);
        qInfo("10 iterations: largest hinge gap %.3g mm cold, %.3g mm warm started",
              1e3 * cold.largestGap(), 1e3 * warm.largestGap());
        QVERIFY(warm.largestGap() < 0.1 * cold.largestGap());
        QVERIFY(warm.largestGap() < 1e-5);
        // and it hangs where it should: the lowest body at its place within 0.01 mm
        const double z = 2 - (n - 0.5) * kSpacing;
        QVERIFY2(std::abs(warm.position(n - 1).z() - z) < 1e-5,
                 qPrintable(QString::number(warm.position(n - 1).z() - z)));
    }

    void theHeldForceIsWhatTheHingeCarries() {
        constexpr int n = 5;
        Chain c(n, true, 5);
        dWorldSetQuickStepNumIterations(c.world, 10);
        HingeWarmStart ws(c.hinges);
        for (int k = 0; k < 1000; ++k) {
            ws.apply();
            dWorldQuickStep(c.world, kStep);
            ws.update();
        }
        // hinge i holds up the n - i bodies below it
        for (int i = 0; i < n; ++i) {
            const Vector3d f = ws.force(static_cast<size_t>(i));
            QVERIFY2(std::abs(f.z() / ((n - i) * kMass * 9.81) - 1) < 1e-3,
                     qPrintable(QString("hinge %1: %2 N").arg(i).arg(f.z())));
            QVERIFY(std::abs(f.x()) + std::abs(f.y()) < 1e-6);
            QVERIFY(ws.torque(static_cast<size_t>(i)).norm() < 1e-6);
        }
    }

    void theExactSolverFindsTheSameMotion() {
        // the chain falls from horizontal against weak motors, so the hinges' forces change
        // all the time: the warm start must not change what the exact solver finds
        constexpr int n = 4;
        Chain cold(n, false, 0.3), warm(n, false, 0.3);
        run(cold, 1, 0, false);
        run(warm, 1, 0, true);
        double largest = 0;
        for (size_t i = 0; i < n; ++i)
            largest = std::max(largest, (cold.position(i) - warm.position(i)).norm());
        qInfo("exact solver, 1 s: positions differ by %.3g mm", 1e3 * largest);
        QVERIFY(cold.position(n - 1).z() < 1.8);  // it did fall
        QVERIFY(largest < 1e-4);
    }
};

QTEST_GUILESS_MAIN(TestWarmStart)
#include "test_warm_start.moc"
