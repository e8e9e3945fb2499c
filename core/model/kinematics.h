#pragma once
// Forward kinematics: from the root pose and all joint angles, the pose of every part and
// every connector face. A part's pose maps the module's rest-frame coordinates of the
// points of that part to world coordinates (at all joints zero, the four poses are equal).

#include "core/model/robot_design.h"

#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace roombots::model {

using PartPoses = std::array<Eigen::Isometry3d, kPartCount>;
/// Joint angles of every module, by module index [rad].
using JointAngles = std::vector<std::array<double, kJointCount>>;

/// Joint angles of the design itself, converted to radians.
JointAngles designJointAngles(const RobotDesign& design);

/// Poses of the four parts of a module whose part `known` has pose `knownPose`.
PartPoses modulePartPoses(int known, const Eigen::Isometry3d& knownPose,
                          const std::array<double, kJointCount>& angles);

/// The transform from a parent face frame to the frame of the child face pressed against
/// it: a quarter turns about the normal, then a half turn about x so the normals oppose.
Eigen::Isometry3d connectionTransform(int rotation);

/// Poses of all parts of all modules (by module index) for the given joint angles.
std::vector<PartPoses> forwardKinematics(const RobotDesign& design, const JointAngles& angles);
/// Same, at the design's own joint positions.
std::vector<PartPoses> forwardKinematics(const RobotDesign& design);

/// World frame of a face of a module (z = outward normal) given its part poses.
Eigen::Isometry3d facePose(const PartPoses& poses, Face face);

/// World centres of the two cubes (half-modules A and B) of a module.
std::array<Eigen::Vector3d, 2> cubeCentres(const PartPoses& poses);

}  // namespace roombots::model
