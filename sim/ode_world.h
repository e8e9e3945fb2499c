#pragma once
// The ODE pieces of a robot's world, built from its PhysicsModel: world settings, contact
// softness, bodies with their geometries, hinges. Simulation builds its world with them, and
// the bare-loop benchmark too, so that both step the same world.

#include "core/model/config.h"
#include "sim/physics_model.h"

#include <ode/ode.h>

#include <vector>

namespace roombots::sim {

/// Depth a contact may reach before its spring pushes (ODE's contact surface layer) [m].
constexpr double kContactSurfaceLayer = 1e-4;

/// The contact spring (contactStiffness k) and damper (contactDamping c) of s as ODE's soft
/// ERP and CFM at its time step h: erp = h k / (h k + c), cfm = 1 / (h k + c).
struct ContactSoftness {
    double erp = 0;
    double cfm = 0;
};
ContactSoftness contactSoftness(const model::SimulationSettings& s);

/// Gravity, joint ERP and CFM, QuickStep iterations and contact layer of s for world.
void configureWorld(dWorldID world, const model::SimulationSettings& s);

/// The ODE sphere of a cube's collision proxy (CubeProxy, sim/physics_model.h).
struct Proxy {
    dGeomID geom = nullptr;
    int module = 0;  ///< module index in the design
    int cube = 0;    ///< 0 (parts 0-1) or 1 (parts 2-3)
};

/// ODE's vector v (dBodyGetPosition, dJointGetHingeAnchor, ...) as an Eigen one.
inline Eigen::Vector3d vectorFromOde(const dReal* v) {
    return {v[0], v[1], v[2]};
}

/// ODE's rotation r (3x4, row major, as dBodyGetRotation gives it) as a matrix.
Eigen::Matrix3d rotationFromOde(const dReal* r);

/// The body of bm at its initial pose, with bm's part geometries (dRoombotShape, appended to
/// parts in bm.parts order) and the proxies of the cubes whose first part it holds (appended
/// to proxies).
dBodyID createBody(dWorldID world, const BodyModel& bm, std::vector<dGeomID>* parts,
                   std::vector<Proxy>* proxies);

/// The pairs of proxies (indices into proxies) that may collide (proxyPairs of their cubes).
std::vector<std::pair<size_t, size_t>> proxyPairs(const std::vector<Proxy>& proxies,
                                                  const PhysicsModel& pm);

/// The hinge of jm between its bodies, its motor at rest and limited to maxTorque [N m].
/// ODE's angle is body2 (the P3 side) turning relative to body1, as ours.
dJointID createHinge(dWorldID world, const std::vector<dBodyID>& bodies, const JointModel& jm,
                     double maxTorque);

}  // namespace roombots::sim
