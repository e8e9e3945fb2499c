#pragma once
// dRoombotShape: an ODE geometry class (dCreateGeomClass) for one Roombots part, colliding
// exactly with planes (sim/part_geometry.h). Collisions between parts of different bodies
// use separate proxy spheres (see Simulation), so this class answers planes only.

#include <Eigen/Core>

struct dxGeom;
struct dxSpace;

namespace roombots::sim {

/// The class number of the part geometry, registered with ODE on first use (thread-safe).
int roombotGeomClass();

/// Creates a part geometry for part 0..3 of module `module` (a design index) in space (may
/// be null). Its position and rotation are the part's pose (rest frame to world).
dxGeom* createRoombotGeom(dxSpace* space, int part, int module);

/// The part index and module of a part geometry.
int roombotGeomPart(dxGeom* geom);
int roombotGeomModule(dxGeom* geom);

/// The world position of the centre of the part's ball (radius model::kSphereRadius), which
/// bounds the part [m].
Eigen::Vector3d roombotGeomBallCentre(dxGeom* geom);

/// Points of the part up to margin [m] (default 0) above a plane are contacts too, with their
/// gap as a negative depth (collidePartWithPlane()).
void setRoombotGeomMargin(dxGeom* geom, double margin);

}  // namespace roombots::sim
