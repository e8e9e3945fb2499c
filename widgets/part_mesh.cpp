#include "widgets/part_mesh.h"

#include "core/model/module.h"

#include <algorithm>
#include <cmath>

namespace roombots::widgets {

namespace {
// projects p (relative to the cube centre) onto the part by alternating projections onto the
// planes it lies beyond; the planes bound a convex set, so this converges to its boundary
Eigen::Vector3d clampToPart(Eigen::Vector3d p, const model::PartShape& s) {
    for (int iter = 0; iter < 8; ++iter) {
        bool moved = false;
        const double cutDepth = p.dot(s.cut);
        if (cutDepth < 0) {
            p -= cutDepth * s.cut;
            moved = true;
        }
        for (const Eigen::Vector3d& n : s.faceNormals) {
            const double beyond = p.dot(n) - model::kHalfEdge;
            if (beyond > 0) {
                p -= beyond * n;
                moved = true;
            }
        }
        if (!moved)
            break;
    }
    return p;
}

void addTriangle(TriangleMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const Eigen::Vector3d& c, const Eigen::Vector3d& inside) {
    // drop collapsed triangles; orient outward (the shape is convex)
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double area2 = n.norm();
    if (area2 < 1e-12)
        return;
    n /= area2;
    const bool flip = n.dot((a + b + c) / 3.0 - inside) < 0;
    if (flip)
        n = -n;
    const Eigen::Vector3d& second = flip ? c : b;
    const Eigen::Vector3d& third = flip ? b : c;
    for (const Eigen::Vector3d* v : {&a, &second, &third}) {
        mesh.positions.push_back(v->cast<float>());
        mesh.normals.push_back(n.cast<float>());
    }
}
}  // namespace

TriangleMesh buildPartMesh(int part, int segments) {
    const model::PartShape& s = model::partShape(part);
    const int rings = std::max(2, segments / 2);
    // a UV sphere around the cube centre, every point clamped onto the part
    std::vector<Eigen::Vector3d> grid;
    grid.reserve(static_cast<size_t>((rings + 1) * (segments + 1)));
    for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j <= segments; ++j) {
            const double phi = 2 * M_PI * j / segments;
            const Eigen::Vector3d d(std::sin(theta) * std::cos(phi),
                                    std::sin(theta) * std::sin(phi), std::cos(theta));
            grid.push_back(clampToPart(model::kSphereRadius * d, s));
        }
    }
    // a point inside the part, to orient the triangles
    const Eigen::Vector3d inside = 0.02 * s.cut;
    TriangleMesh mesh;
    auto at = [&](int i, int j) -> const Eigen::Vector3d& {
        return grid[static_cast<size_t>(i * (segments + 1) + j)];
    };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            addTriangle(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1), inside);
            addTriangle(mesh, at(i, j), at(i + 1, j + 1), at(i, j + 1), inside);
        }
    // smooth shading: a triangle lying in one of the part's planes keeps that plane's normal,
    // every other vertex gets the sphere's (radial) normal
    std::vector<Eigen::Vector3d> planes = {-s.cut};
    for (const Eigen::Vector3d& n : s.faceNormals)
        planes.push_back(n);
    for (size_t t = 0; t + 2 < mesh.positions.size(); t += 3) {
        const Eigen::Vector3d flat = mesh.normals[t].cast<double>();
        const auto plane =
            std::find_if(planes.begin(), planes.end(),
                         [&](const Eigen::Vector3d& n) { return flat.dot(n) > 0.9999; });
        for (size_t v = t; v < t + 3; ++v)
            mesh.normals[v] =
                plane != planes.end() ? plane->cast<float>() : mesh.positions[v].normalized();
    }
    // the mesh is relative to the cube centre: move it into the rest frame
    const Eigen::Vector3f centre = s.centre.cast<float>();
    for (Eigen::Vector3f& p : mesh.positions)
        p += centre;
    return mesh;
}

TriangleMesh buildDiskMesh(double radius, int segments) {
    TriangleMesh mesh;
    const Eigen::Vector3d inside(0, 0, -1);
    for (int j = 0; j < segments; ++j) {
        const double a0 = 2 * M_PI * j / segments, a1 = 2 * M_PI * (j + 1) / segments;
        addTriangle(mesh, Eigen::Vector3d::Zero(),
                    Eigen::Vector3d(radius * std::cos(a0), radius * std::sin(a0), 0),
                    Eigen::Vector3d(radius * std::cos(a1), radius * std::sin(a1), 0), inside);
    }
    return mesh;
}

}  // namespace roombots::widgets
