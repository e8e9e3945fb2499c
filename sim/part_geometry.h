#pragma once
// Geometry of one Roombots part for the physics, ODE-free so it can be tested on its own:
// its mass properties (exact, from the half ball minus its three face caps) and its
// exact contact with a plane (report section 2.2.2, with the flat-face case done right).
//
// The part (core/model/module.h, PartShape) is the ball of radius rho around the cube centre,
// on one side of the diagonal cut, with three small caps cut off by the cube's face planes.
// Its boundary: the spherical surface, the cut disk (radius rho, never clipped by the face
// planes) and three face disks (radius sqrt(rho^2 - (a/2)^2)), all disjoint. The deepest
// point towards a plane is therefore on exactly one of: the sphere, the cut disk, one face
// disk.

#include "core/model/module.h"

#include <Eigen/Geometry>
#include <array>

namespace roombots::sim {

/// Mass properties of a part of mass model::kPartMass, in the module's rest frame.
struct PartMass {
    double mass = 0;           ///< [kg]
    double volume = 0;         ///< of the real shape [m^3]
    Eigen::Vector3d centroid;  ///< centre of mass [m]
    Eigen::Matrix3d inertia;   ///< about the centroid, rest-frame axes [kg m^2]
};

/// Mass properties of part 0..3 (uniform density); computed on first use, then cached.
const PartMass& partMass(int part);

/// One contact point of a part with a plane.
struct PlaneContact {
    Eigen::Vector3d position;  ///< on the part's surface [m]
    double depth = 0;          ///< penetration along the plane normal [m]; < 0: a gap
};

/// Rim points fixed in a part on each flat disk (120 degrees apart).
constexpr size_t kFixedRimPoints = 3;

/// Most contacts of a part with a plane: a flat disk's deepest rim point and its fixed ones.
constexpr int kMaxPlaneContacts = 1 + static_cast<int>(kFixedRimPoints);

/// Contacts of `part` at pose (rest frame to world) with the solid half-space
/// {p : normal.p <= offset} (normal of unit length, pointing out of the solid).
/// One contact on the sphere; on a flat disk the exact deepest rim point first, then those of
/// three rim points fixed in the part, 120 degrees apart, that penetrate (a part lying on a
/// face rests on three points, like a stool). Every depth is exact. Returns the number written.
/// With margin > 0 [m], points up to margin above the plane count too, with their gap as a
/// negative depth: contacts found before impact (a simulation passes the distance a part can
/// travel in one step, see Simulation). See contactWeights() for the forces.
int collidePartWithPlane(int part, const Eigen::Isometry3d& pose, const Eigen::Vector3d& normal,
                         double offset, std::array<PlaneContact, kMaxPlaneContacts>& out,
                         double margin = 0);

/// The share of the contact stiffness each of the n contacts of one collidePartWithPlane()
/// call carries (depths[i]: their depths), so that the force is continuous in the pose: 1 for
/// each, except a deepest rim point that comes with fixed rim points, which carries only its
/// depth beyond the deepest of them (d0 - max di) / d0 — it and the nearest fixed point then
/// push like one spring at the deepest depth, and nothing jumps when the disk tilts (lying
/// flat, the deepest point carries nothing: the three fixed points hold the part). A deepest
/// point above the plane (depth <= 0, see margin) carries its whole spring.
void contactWeights(const double* depths, int n, double* weights);

}  // namespace roombots::sim
