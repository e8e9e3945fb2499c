#include "widgets/face_picker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace roombots::widgets {

namespace {
// faces lie on their part's surface: a face counts as visible when no part is entered
// noticeably before it
constexpr double kSurfaceTolerance = 1e-4;

// clips the interval [t0, t1] by the half-space n.(p - c) <= offset; false when empty
bool clipHalfSpace(const PickRay& ray, const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                   double offset, double* t0, double* t1) {
    const double denom = n.dot(ray.direction);
    const double value = n.dot(ray.origin - c) - offset;  // <= 0 inside
    if (std::abs(denom) < 1e-12)
        return value <= 0;
    const double t = -value / denom;
    if (denom < 0)
        *t0 = std::max(*t0, t);
    else
        *t1 = std::min(*t1, t);
    return *t0 <= *t1;
}
}  // namespace

FacePicker::FacePicker(const model::RobotDesign& design)
    : design_(design), poses_(model::forwardKinematics(design)) {}

std::optional<double> FacePicker::intersectPart(const PickRay& ray, const Eigen::Isometry3d& pose,
                                                int part) {
    // the ray in the module's rest frame
    const Eigen::Isometry3d inv = pose.inverse(Eigen::Isometry);
    PickRay local;
    local.origin = inv * ray.origin;
    local.direction = inv.linear() * ray.direction;
    const model::PartShape& s = model::partShape(part);

    // the ball
    const Eigen::Vector3d oc = local.origin - s.centre;
    const double b = oc.dot(local.direction);
    const double c = oc.squaredNorm() - model::kSphereRadius * model::kSphereRadius;
    const double disc = b * b - c;
    if (disc < 0)
        return std::nullopt;
    double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);

    // the cut half-space and the three face half-spaces
    if (!clipHalfSpace(local, s.centre, -s.cut, 0.0, &t0, &t1))
        return std::nullopt;
    for (const Eigen::Vector3d& n : s.faceNormals)
        if (!clipHalfSpace(local, s.centre, n, model::kHalfEdge, &t0, &t1))
            return std::nullopt;
    if (t1 < 0)
        return std::nullopt;
    return std::max(t0, 0.0);
}

std::optional<double> FacePicker::intersectFaceDisk(const PickRay& ray,
                                                    const Eigen::Isometry3d& facePose) {
    // only the outside of a face can be clicked: the ray must run against its normal
    const Eigen::Vector3d n = facePose.linear().col(2);
    const Eigen::Vector3d c = facePose.translation();
    const double denom = n.dot(ray.direction);
    if (denom >= -1e-12)
        return std::nullopt;
    const double t = n.dot(c - ray.origin) / denom;
    if (t < 0)
        return std::nullopt;
    const Eigen::Vector3d p = ray.origin + t * ray.direction;
    if ((p - c).norm() > model::flatDiskRadius())
        return std::nullopt;
    return t;
}

std::optional<PartHit> FacePicker::pickPart(const PickRay& ray) const {
    std::optional<PartHit> best;
    for (size_t m = 0; m < poses_.size(); ++m)
        for (int k = 0; k < model::kPartCount; ++k) {
            const auto t = intersectPart(ray, poses_[m][static_cast<size_t>(k)], k);
            if (t && (!best || *t < best->distance))
                best = PartHit{static_cast<int>(m), k, *t};
        }
    return best;
}

std::optional<FaceHit> FacePicker::pickFreeFace(const PickRay& ray) const {
    // nearest free face disk
    std::optional<FaceHit> best;
    for (size_t m = 0; m < poses_.size(); ++m) {
        const QString& id = design_.modules()[m].id;
        for (model::Face f : model::allFaces()) {
            if (!design_.isFaceFree(id, f))
                continue;
            const auto t = intersectFaceDisk(ray, model::facePose(poses_[m], f));
            if (t && (!best || *t < best->distance))
                best = FaceHit{static_cast<int>(m), f, *t};
        }
    }
    if (!best)
        return std::nullopt;

    // hidden when the ray enters some part clearly before reaching the face
    const auto part = pickPart(ray);
    if (part && part->distance < best->distance - kSurfaceTolerance)
        return std::nullopt;
    return best;
}

}  // namespace roombots::widgets
