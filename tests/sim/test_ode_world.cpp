// OdeWorld: free fall follows z0 - g t^2 / 2 and a sphere comes to rest on the ground.
#include "sim/ode_world.h"

#include <ode/ode.h>

#include <QtTest>

using roombots::sim::OdeWorld;

class TestOdeWorld : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void freeFallMatchesAnalysis() {
        OdeWorld w;
        dBodyID body = dBodyCreate(w.world());
        dMass m;
        dMassSetSphereTotal(&m, 1.0, 0.05);
        dBodySetMass(body, &m);
        dBodySetPosition(body, 0, 0, 10);
        const double dt = 0.001;
        const int steps = 500;  // 0.5 s: falls 1.226 m, far from the ground
        for (int i = 0; i < steps; ++i)
            w.step(dt);
        const double t = steps * dt;
        const double expected = 10 - 0.5 * 9.81 * t * t;
        // semi-implicit Euler: error O(g t dt)
        QVERIFY(std::abs(dBodyGetPosition(body)[2] - expected) < 9.81 * t * dt);
    }

    void sphereRestsOnGround() {
        OdeWorld w;
        dBodyID body = dBodyCreate(w.world());
        dMass m;
        dMassSetSphereTotal(&m, 1.0, 0.05);
        dBodySetMass(body, &m);
        dGeomID g = dCreateSphere(w.space(), 0.05);
        dGeomSetBody(g, body);
        dBodySetPosition(body, 0, 0, 0.3);
        int contacts = 0;
        for (int i = 0; i < 2000; ++i)
            contacts = w.step(0.001);
        QVERIFY(contacts > 0);
        QVERIFY(std::abs(dBodyGetPosition(body)[2] - 0.05) < 2e-3);
        const dReal* v = dBodyGetLinearVel(body);
        QVERIFY(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) < 1e-3);
    }
};

QTEST_GUILESS_MAIN(TestOdeWorld)
#include "test_ode_world.moc"
