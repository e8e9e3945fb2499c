#include "sim/part_geometry.h"

#include <cmath>
#include <mutex>

namespace roombots::sim {

namespace {

using Eigen::Vector3d;
using model::kHalfEdge;
using model::kSphereRadius;

// whether a point relative to the cube centre is inside the part
bool inside(const model::PartShape& s, const Vector3d& r) {
    if (r.squaredNorm() > kSphereRadius * kSphereRadius || s.cut.dot(r) < 0)
        return false;
    for (const Vector3d& n : s.faceNormals)
        if (n.dot(r) > kHalfEdge)
            return false;
    return true;
}

// midpoint-rule integration over a grid of the bounding cube
PartMass integrate(int part) {
    const model::PartShape& s = model::partShape(part);
    constexpr int kCells = 120;
    const double h = 2 * kSphereRadius / kCells;
    double volume = 0;
    Vector3d first = Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of r r^T
    for (int i = 0; i < kCells; ++i)
        for (int j = 0; j < kCells; ++j)
            for (int k = 0; k < kCells; ++k) {
                const Vector3d r(-kSphereRadius + (i + 0.5) * h, -kSphereRadius + (j + 0.5) * h,
                                 -kSphereRadius + (k + 0.5) * h);
                if (!inside(s, r))
                    continue;
                volume += 1;
                first += r;
                second += r * r.transpose();
            }
    const double cell = h * h * h;
    PartMass m;
    m.mass = model::kPartMass;
    m.volume = volume * cell;
    const Vector3d c = first / volume;  // relative to the cube centre
    m.centroid = s.centre + c;
    // inertia about the centroid: mass/volume * integral(|r|^2 I - r r^T) - parallel axis
    const Eigen::Matrix3d covariance = second / volume - c * c.transpose();
    m.inertia = m.mass * (covariance.trace() * Eigen::Matrix3d::Identity() - covariance);
    return m;
}

// contacts on a flat disk (centre, unit normal pointing out of the part, radius, and a rim
// axis fixed in the part): the exact deepest rim point, plus those of four rim points fixed
// in the part that penetrate too, away from it. When the disk lies so nearly flat that a
// fixed point is within kFlatTolerance of the deepest depth, the fixed points alone are the
// contacts: a part lying on a face then rests like a box on its corners, instead of
// wobbling on a deepest point that jumps around the rim.
constexpr double kFlatTolerance = 1e-5;  // [m]

int diskContacts(const Vector3d& centre, const Vector3d& diskNormal, double radius,
                 const Vector3d& axis1, const Vector3d& planeNormal, double offset,
                 std::array<PlaneContact, 4>& out) {
    const Vector3d axis2 = diskNormal.cross(axis1);
    const std::array<Vector3d, 4> fixedDirs = {axis1, axis2, -axis1, -axis2};
    std::array<PlaneContact, 4> fixedPoints;
    double bestFixed = -1e9;
    for (size_t i = 0; i < 4; ++i) {
        const Vector3d p = centre + radius * fixedDirs[i];
        fixedPoints[i] = {p, offset - planeNormal.dot(p)};
        bestFixed = std::max(bestFixed, fixedPoints[i].depth);
    }
    Vector3d down = -(planeNormal - planeNormal.dot(diskNormal) * diskNormal);
    const bool flat = down.norm() < 1e-12;
    down = flat ? axis1 : down.normalized();
    const Vector3d deepest = centre + radius * down;
    const double deepestDepth = offset - planeNormal.dot(deepest);
    if (deepestDepth <= 0)
        return 0;
    int n = 0;
    const bool nearlyFlat = deepestDepth - bestFixed < kFlatTolerance;
    if (!nearlyFlat)
        out[static_cast<size_t>(n++)] = {deepest, deepestDepth};
    for (size_t i = 0; i < 4; ++i) {
        if (!nearlyFlat && fixedDirs[i].dot(down) > std::cos(M_PI / 4) - 1e-9)
            continue;  // the deepest point stands in for that fixed one
        if (fixedPoints[i].depth > 0 && n < 4)
            out[static_cast<size_t>(n++)] = fixedPoints[i];
    }
    return n;
}

}  // namespace

const PartMass& partMass(int part) {
    static std::once_flag once;
    static std::array<PartMass, model::kPartCount> masses;
    std::call_once(once, [] {
        for (int k = 0; k < model::kPartCount; ++k)
            masses[static_cast<size_t>(k)] = integrate(k);
    });
    return masses[static_cast<size_t>(part)];
}

int collidePartWithPlane(int part, const Eigen::Isometry3d& pose, const Vector3d& normal,
                         double offset, std::array<PlaneContact, 4>& out) {
    const model::PartShape& s = model::partShape(part);
    const Eigen::Matrix3d& rot = pose.linear();
    const Vector3d c = pose * s.centre;
    // quick reject: the whole ball is clear of the plane
    if (normal.dot(c) - kSphereRadius > offset)
        return 0;
    // the plane normal in the rest frame
    const Vector3d n = rot.transpose() * normal;

    // the cut disk faces the plane
    if (s.cut.dot(-n) < 0) {
        const Vector3d cutNormal = rot * (-s.cut);
        return diskContacts(c, cutNormal, kSphereRadius, rot * s.cut.unitOrthogonal(), normal,
                            offset, out);
    }
    // one face disk faces the plane
    const double diskRadius = model::flatDiskRadius();
    for (const Vector3d& f : s.faceNormals) {
        if (-n.dot(f) * kSphereRadius > kHalfEdge) {
            const Vector3d faceNormal = rot * f;
            return diskContacts(c + kHalfEdge * faceNormal, faceNormal, diskRadius,
                                rot * f.unitOrthogonal(), normal, offset, out);
        }
    }
    // the sphere itself
    const Vector3d p = c - kSphereRadius * normal;
    const double depth = offset - normal.dot(p);
    if (depth < 0)
        return 0;
    out[0] = {p, depth};
    return 1;
}

}  // namespace roombots::sim
