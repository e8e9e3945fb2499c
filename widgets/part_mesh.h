#pragma once
// PartMesh: a triangle mesh of one part's shape (core/model/module.h: a half-ball truncated by
// three cube faces) in the module's rest frame, built once per part and instanced by the
// assembly view. Plain data, so tests can check it without Qt3D.

#include <Eigen/Core>
#include <vector>

namespace roombots::widgets {

/// Triangles: three vertices per triangle, one normal per vertex.
struct TriangleMesh {
    std::vector<Eigen::Vector3f> positions;  ///< [m], rest frame
    std::vector<Eigen::Vector3f> normals;    ///< outward unit normals
};

/// The mesh of part 0..3: a sphere of kSphereRadius sampled at `segments` steps around and
/// half as many from pole to pole, each point pushed onto the part's cut and face planes
/// when it lies beyond them. Smooth-shaded: the flat faces carry their plane's normal, the
/// spherical surface the normal of the sphere.
TriangleMesh buildPartMesh(int part, int segments = 48);

/// A flat disk of radius [m] in the xy plane facing +z, centred at the origin (flat-shaded).
TriangleMesh buildDiskMesh(double radius, int segments = 32);

}  // namespace roombots::widgets
