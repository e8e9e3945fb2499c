#include "sim/part_geometry.h"

#include <cmath>
#include <mutex>

namespace roombots::sim {

namespace {

using Eigen::Vector3d;
using model::kHalfEdge;
using model::kSphereRadius;

// moments of a region about the cube centre: volume, first moment, second moment r r^T
struct Moments {
    double volume = 0;
    Vector3d first = Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

// the half ball {|r| <= rho, r.m >= 0}: half of the ball's isotropic second moment
Moments halfBall(const Vector3d& m) {
    const double r3 = kSphereRadius * kSphereRadius * kSphereRadius;
    Moments h;
    h.volume = 2 * M_PI * r3 / 3;
    h.first = M_PI * r3 * kSphereRadius / 4 * m;  // centroid 3 rho / 8
    h.second = 2 * M_PI * r3 * kSphereRadius * kSphereRadius / 15 * Eigen::Matrix3d::Identity();
    return h;
}

// the cap {|r| <= rho, r.f >= h}, integrated in slices z = r.f from h to rho
Moments cap(const Vector3d& f) {
    const double p2 = kSphereRadius * kSphereRadius;
    // antiderivatives of the slice integrals at z
    auto area = [p2](double z) { return M_PI * (p2 * z - z * z * z / 3); };  // int pi s^2
    auto along = [p2](double z) {
        return M_PI * (p2 * z * z / 2 - z * z * z * z / 4);
    };  // int z pi s^2
    auto along2 = [p2](double z) { return M_PI * (p2 * z * z * z / 3 - std::pow(z, 5) / 5); };
    auto across = [p2](double z) {  // int pi s^4 / 4
        return M_PI / 4 * (p2 * p2 * z - 2 * p2 * z * z * z / 3 + std::pow(z, 5) / 5);
    };
    const double lo = kHalfEdge, hi = kSphereRadius;
    Moments c;
    c.volume = area(hi) - area(lo);
    c.first = (along(hi) - along(lo)) * f;
    const double a = along2(hi) - along2(lo), b = across(hi) - across(lo);
    c.second = a * f * f.transpose() + b * (Eigen::Matrix3d::Identity() - f * f.transpose());
    return c;
}

// the part is the half ball minus its three caps: the caps lie wholly inside the half ball
// and do not overlap (their disks are disjoint and on the part's side of the cut)
PartMass integrate(int part) {
    const model::PartShape& s = model::partShape(part);
    Moments m = halfBall(s.cut);
    for (const Vector3d& f : s.faceNormals) {
        const Moments c = cap(f);
        m.volume -= c.volume;
        m.first -= c.first;
        m.second -= c.second;
    }
    PartMass pm;
    pm.mass = model::kPartMass;
    pm.volume = m.volume;
    const Vector3d c = m.first / m.volume;  // relative to the cube centre
    pm.centroid = s.centre + c;
    const Eigen::Matrix3d covariance = m.second / m.volume - c * c.transpose();
    pm.inertia = pm.mass * (covariance.trace() * Eigen::Matrix3d::Identity() - covariance);
    return pm;
}

// contacts on a flat disk (centre, unit normal pointing out of the part, radius, and a rim
// axis fixed in the part): the exact deepest rim point, then those of three rim points fixed
// in the part, 120 degrees apart, that penetrate (when the disk lies flat, the deepest point
// is the first of them, and counts for nothing: see contactWeights()). The contact set
// changes continuously with the pose (no point is dropped or added at full depth as the disk
// tilts), so the simulation can make the contact force continuous too (it weights the
// deepest point by how much deeper it is than the fixed ones): a part lying on a face rests
// on three points like a stool, without a deepest point that jumps around the rim. Three,
// not four: three points carry a flat disk statically determinately, and with a fourth the
// iterative solver spreads the load among redundant rows slowly (a gait's distance moved
// by up to half between 40 and 160 iterations; with three it moves by under 5%).
int diskContacts(const Vector3d& centre, const Vector3d& diskNormal, double radius,
                 const Vector3d& axis1, const Vector3d& planeNormal, double offset, double margin,
                 std::array<PlaneContact, kMaxPlaneContacts>& out) {
    const Vector3d axis2 = diskNormal.cross(axis1);
    const double c120 = -0.5, s120 = std::sqrt(3.0) / 2;
    const std::array<Vector3d, kFixedRimPoints> fixedDirs = {axis1, c120 * axis1 + s120 * axis2,
                                                             c120 * axis1 - s120 * axis2};
    std::array<PlaneContact, kFixedRimPoints> fixedPoints;
    double bestFixed = -1e9;
    for (size_t i = 0; i < kFixedRimPoints; ++i) {
        const Vector3d p = centre + radius * fixedDirs[i];
        fixedPoints[i] = {p, offset - planeNormal.dot(p)};
        bestFixed = std::max(bestFixed, fixedPoints[i].depth);
    }
    Vector3d down = -(planeNormal - planeNormal.dot(diskNormal) * diskNormal);
    const bool flat = down.norm() < 1e-12;
    down = flat ? axis1 : down.normalized();
    const Vector3d deepest = centre + radius * down;
    const double deepestDepth = offset - planeNormal.dot(deepest);
    if (deepestDepth <= -margin)
        return 0;
    int n = 0;
    out[static_cast<size_t>(n++)] = {deepest, std::max(deepestDepth, bestFixed)};
    for (size_t i = 0; i < kFixedRimPoints; ++i)
        if (fixedPoints[i].depth > -margin)
            out[static_cast<size_t>(n++)] = fixedPoints[i];
    return n;
}

}  // namespace

void contactWeights(const double* depths, int n, double* weights) {
    for (int i = 0; i < n; ++i)
        weights[i] = 1.0;
    if (n < 2)
        return;
    // a single contact is the sphere's or a lone deepest rim point; with more, the first is
    // the deepest rim point and the others fixed rim points no deeper. A deepest point that
    // does not yet touch (a gap, depth <= 0) carries its whole spring: it is what lands first.
    if (depths[0] <= 0)
        return;
    double deepestFixed = 0;
    for (int i = 1; i < n; ++i)
        deepestFixed = std::max(deepestFixed, depths[i]);
    weights[0] = std::max(0.0, depths[0] - deepestFixed) / depths[0];
}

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
                         double offset, std::array<PlaneContact, kMaxPlaneContacts>& out,
                         double margin) {
    const model::PartShape& s = model::partShape(part);
    const Eigen::Matrix3d& rot = pose.linear();
    const Vector3d c = pose * s.centre;
    // quick reject: the whole ball is clear of the plane
    if (normal.dot(c) - kSphereRadius > offset + margin)
        return 0;
    // the plane normal in the rest frame
    const Vector3d n = rot.transpose() * normal;

    // the cut disk faces the plane
    if (s.cut.dot(-n) < 0) {
        const Vector3d cutNormal = rot * (-s.cut);
        return diskContacts(c, cutNormal, kSphereRadius, rot * s.cut.unitOrthogonal(), normal,
                            offset, margin, out);
    }
    // one face disk faces the plane
    const double diskRadius = model::flatDiskRadius();
    for (const Vector3d& f : s.faceNormals) {
        if (-n.dot(f) * kSphereRadius > kHalfEdge) {
            const Vector3d faceNormal = rot * f;
            return diskContacts(c + kHalfEdge * faceNormal, faceNormal, diskRadius,
                                rot * f.unitOrthogonal(), normal, offset, margin, out);
        }
    }
    // the sphere itself
    const Vector3d p = c - kSphereRadius * normal;
    const double depth = offset - normal.dot(p);
    if (depth < -margin)
        return 0;
    out[0] = {p, depth};
    return 1;
}

}  // namespace roombots::sim
