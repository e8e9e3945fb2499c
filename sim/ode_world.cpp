#include "sim/ode_world.h"

#include "core/model/module.h"
#include "sim/roombot_geom.h"

namespace roombots::sim {

ContactSoftness contactSoftness(const model::SimulationSettings& s) {
    const double hk = s.timeStep * s.contactStiffness;
    return {hk / (hk + s.contactDamping), 1.0 / (hk + s.contactDamping)};
}

void configureWorld(dWorldID world, const model::SimulationSettings& s) {
    dWorldSetGravity(world, 0, 0, -s.gravity);
    dWorldSetERP(world, 0.2);
    dWorldSetCFM(world, 1e-5);
    dWorldSetQuickStepNumIterations(world, s.solverIterations);
    dWorldSetContactSurfaceLayer(world, kContactSurfaceLayer);
    // no cap on the velocity that pushes a contact out: ODE's spring term ERP/h * depth is
    // capped there, and a cap of 1 cm/s (as for rigid contacts) limits a contact's static force
    // to 0.01 * (h k + c), 8.5 N at the defaults; a robot then sank up to 30 mm into the ground
    // (mean depth 3.7 mm against 0.3 mm without the cap)
    dWorldSetContactMaxCorrectingVel(world, dInfinity);
}

Eigen::Matrix3d rotationFromOde(const dReal* r) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            m(i, k) = r[i * 4 + k];
    return m;
}

dBodyID createBody(dWorldID world, const BodyModel& bm, std::vector<dGeomID>* parts,
                   std::vector<Proxy>* proxies) {
    dBodyID b = dBodyCreate(world);
    dMass m;
    dMassSetZero(&m);
    m.mass = bm.mass;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            m.I[i * 4 + k] = bm.inertia(i, k);
    dBodySetMass(b, &m);
    const Eigen::Vector3d p = bm.initialPose.translation();
    dBodySetPosition(b, p.x(), p.y(), p.z());
    for (const PartRef& ref : bm.parts) {
        const Eigen::Isometry3d pose = bm.initialPose * ref.offset;
        dMatrix3 r;
        for (int i = 0; i < 3; ++i) {
            for (int k = 0; k < 3; ++k)
                r[i * 4 + k] = pose.linear()(i, k);
            r[i * 4 + 3] = 0;
        }
        dGeomID g = createRoombotGeom(nullptr, ref.part, ref.module);
        dGeomSetBody(g, b);
        dGeomSetOffsetWorldPosition(g, pose.translation().x(), pose.translation().y(),
                                    pose.translation().z());
        dGeomSetOffsetWorldRotation(g, r);
        parts->push_back(g);
        if (ref.part % 2 != 0)
            continue;
        const Eigen::Vector3d c = pose * model::partShape(ref.part).centre;
        dGeomID sphere = dCreateSphere(nullptr, kProxyRadius);
        dGeomSetBody(sphere, b);
        dGeomSetOffsetWorldPosition(sphere, c.x(), c.y(), c.z());
        proxies->push_back({sphere, ref.module, ref.part / 2});
    }
    return b;
}

std::vector<std::pair<size_t, size_t>> proxyPairs(const std::vector<Proxy>& proxies,
                                                  const PhysicsModel& pm) {
    std::vector<std::pair<int, int>> cubes;
    for (const Proxy& p : proxies)
        cubes.emplace_back(p.module, p.cube);
    return proxyPairs(cubes, pm);
}

dJointID createHinge(dWorldID world, const std::vector<dBodyID>& bodies, const JointModel& jm,
                     double maxTorque) {
    dJointID h = dJointCreateHinge(world, nullptr);
    dJointAttach(h, bodies[static_cast<size_t>(jm.body1)], bodies[static_cast<size_t>(jm.body2)]);
    dJointSetHingeAnchor(h, jm.anchor.x(), jm.anchor.y(), jm.anchor.z());
    // ODE measures (and drives) body1 turning about the axis relative to body2; ours is body2
    // (the P3 side) relative to body1, so ODE gets the reversed axis
    dJointSetHingeAxis(h, -jm.axis.x(), -jm.axis.y(), -jm.axis.z());
    dJointSetHingeParam(h, dParamFMax, maxTorque);
    dJointSetHingeParam(h, dParamVel, 0);
    return h;
}

}  // namespace roombots::sim
