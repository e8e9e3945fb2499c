#include "sim/learning.h"

#include "core/model/kinematics.h"
#include "core/util/error.h"
#include "sim/part_geometry.h"

#include <cmath>
#include <limits>

namespace roombots::sim {

double lowestPoint(const model::RobotDesign& design) {
    // every part against the ground plane, with a margin that reaches it from anywhere: the
    // deepest point of a part is its lowest
    constexpr double kReach = 1e6;  // [m]
    double lowest = std::numeric_limits<double>::infinity();
    for (const model::PartPoses& parts : model::forwardKinematics(design))
        for (int p = 0; p < model::kPartCount; ++p) {
            std::array<PlaneContact, kMaxPlaneContacts> contacts;
            const int n = collidePartWithPlane(p, parts[static_cast<size_t>(p)],
                                               Eigen::Vector3d::UnitZ(), 0.0, contacts, kReach);
            for (int i = 0; i < n; ++i)
                lowest = std::min(lowest, -contacts[static_cast<size_t>(i)].depth);
        }
    return lowest;
}

model::RobotDesign placedOnGround(const model::RobotDesign& design, double clearance) {
    model::RobotDesign placed = design;
    const double lowest = lowestPoint(design);
    if (!std::isfinite(lowest))
        return placed;
    model::RootPose pose = placed.rootPose();
    pose.z += clearance - lowest;
    placed.setRootPose(pose);
    return placed;
}

model::RobotConfig learningConfig(const model::RobotConfig& config, const LearnSettings& settings,
                                  symmetry::CpgDesign* design) {
    if (settings.duration < 0 || !std::isfinite(settings.duration))
        throw Error(QStringLiteral("the duration must be > 0 s, got %1 s").arg(settings.duration));
    symmetry::CpgDesignSettings cpg;
    cpg.gait = settings.gait;
    cpg.maxOpenParameters = settings.maxOpenParameters;
    model::RobotConfig c = symmetry::withDesignedCpg(config, cpg, design);
    // (the designed posture first: it decides where the robot touches the ground)
    c.design = placedOnGround(c.design);
    c.simulation.settleAuto = true;
    c.simulation.settleTime = 0;
    if (settings.duration > 0)
        c.simulation.duration = settings.duration;
    return c;
}

}  // namespace roombots::sim
