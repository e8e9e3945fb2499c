#include "core/model/kinematics.h"

#include <cmath>

namespace roombots::model {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

JointAngles designJointAngles(const RobotDesign& design) {
    JointAngles angles;
    angles.reserve(design.modules().size());
    for (const Module& m : design.modules())
        angles.push_back(
            {m.joints[0] * kDegToRad, m.joints[1] * kDegToRad, m.joints[2] * kDegToRad});
    return angles;
}

PartPoses modulePartPoses(int known, const Eigen::Isometry3d& knownPose,
                          const std::array<double, kJointCount>& angles) {
    PartPoses poses;
    poses[static_cast<size_t>(known)] = knownPose;
    // towards P3: pose(k+1) = pose(k) * joint(k)
    for (int k = known; k < kPartCount - 1; ++k)
        poses[static_cast<size_t>(k + 1)] =
            poses[static_cast<size_t>(k)] * jointTransform(k, angles[static_cast<size_t>(k)]);
    // towards P0: pose(k-1) = pose(k) * joint(k-1)^-1
    for (int k = known; k > 0; --k)
        poses[static_cast<size_t>(k - 1)] =
            poses[static_cast<size_t>(k)] *
            jointTransform(k - 1, angles[static_cast<size_t>(k - 1)]).inverse(Eigen::Isometry);
    return poses;
}

Eigen::Isometry3d connectionTransform(int rotation) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.rotate(Eigen::AngleAxisd(rotation * M_PI / 2, Eigen::Vector3d::UnitZ()));
    t.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    return t;
}

std::vector<PartPoses> forwardKinematics(const RobotDesign& design, const JointAngles& angles) {
    const auto& modules = design.modules();
    std::vector<PartPoses> result(modules.size());
    for (size_t i = 0; i < modules.size(); ++i) {
        const Module& m = modules[i];
        if (!m.connection) {
            result[i] = modulePartPoses(0, design.rootPose().toIsometry(), angles[i]);
            continue;
        }
        // parents come first, so the parent's poses are known
        const Connection& c = *m.connection;
        const int p = design.indexOf(c.parent);
        const Eigen::Isometry3d childFace = facePose(result[static_cast<size_t>(p)], c.parentFace) *
                                            connectionTransform(c.rotation);
        const Eigen::Isometry3d partPose =
            childFace * faceFrame(c.childFace).inverse(Eigen::Isometry);
        result[i] = modulePartPoses(partOfFace(c.childFace), partPose, angles[i]);
    }
    return result;
}

std::vector<PartPoses> forwardKinematics(const RobotDesign& design) {
    return forwardKinematics(design, designJointAngles(design));
}

Eigen::Isometry3d facePose(const PartPoses& poses, Face face) {
    return poses[static_cast<size_t>(partOfFace(face))] * faceFrame(face);
}

std::array<Eigen::Vector3d, 2> cubeCentres(const PartPoses& poses) {
    // P0 carries cube A's centre, P3 carries cube B's (each cube's two parts share it)
    return {poses[0] * halfCentre(0), poses[3] * halfCentre(1)};
}

}  // namespace roombots::model
