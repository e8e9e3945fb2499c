#pragma once
// FacePicker: what a click in the assembly view hits, computed with the core kinematics
// (no Qt3D, no GPU). A part is the convex set of core/model/module.h (ball, cut half-space,
// three face half-spaces); a connector face is the disk of radius flatDiskRadius() at its
// face pose.

#include "core/model/kinematics.h"
#include "widgets/orbit_camera.h"

#include <optional>
#include <vector>

namespace roombots::widgets {

/// A hit on a part of a module.
struct PartHit {
    int module = -1;        ///< module index in the design
    int part = -1;          ///< 0..3
    double distance = 0.0;  ///< along the ray [m]
};

/// A hit on a free connector face of a module.
struct FaceHit {
    int module = -1;                      ///< module index in the design
    model::Face face = model::Face::AmX;  ///< the face hit
    double distance = 0.0;                ///< along the ray [m]
};

/// Ray casting against the modules of one design in one posture.
class FacePicker {
public:
    /// Picks on design at its own joint positions.
    explicit FacePicker(const model::RobotDesign& design);

    /// The nearest part the ray enters, if any.
    std::optional<PartHit> pickPart(const PickRay& ray) const;
    /// The nearest free connector face the ray hits that no part hides, if any.
    std::optional<FaceHit> pickFreeFace(const PickRay& ray) const;

    /// Poses of all parts, by module index (as forwardKinematics gives them).
    const std::vector<model::PartPoses>& poses() const { return poses_; }

    /// Distance along ray at which it enters part (0..3) placed at pose, if it does.
    static std::optional<double> intersectPart(const PickRay& ray, const Eigen::Isometry3d& pose,
                                               int part);
    /// Distance along ray at which it crosses the face disk at facePose (front side only).
    static std::optional<double> intersectFaceDisk(const PickRay& ray,
                                                   const Eigen::Isometry3d& facePose);

private:
    model::RobotDesign design_;
    std::vector<model::PartPoses> poses_;
};

}  // namespace roombots::widgets
