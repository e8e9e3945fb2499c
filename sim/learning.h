#pragma once
// Learning to walk, any robot (report chapter 4): an assembled robot made ready for the
// optimizer. It is put on the ground, measured from rest (settle_time="auto"), and given a CPG
// designed from its structure (core/symmetry/cpg_design.h) with few enough open parameters
// for a search (at most 10 by default, the report's runs). `roombots learn` then optimizes
// that CPG as `roombots optimize` does.

#include "core/model/config.h"
#include "core/symmetry/cpg_design.h"

namespace roombots::sim {

/// How a robot is made ready to learn.
struct LearnSettings {
    QString gait = QStringLiteral("auto");  ///< symmetry::cpgGaitNames()
    int maxOpenParameters = 10;             ///< at most this many open (0: no limit)
    double duration = 0;                    ///< of each evaluation [s]; 0: the file's
};

/// The lowest point of design's parts [m] (the ground is z = 0).
double lowestPoint(const model::RobotDesign& design);

/// design moved up or down so that its lowest point is clearance above the ground [m].
model::RobotDesign placedOnGround(const model::RobotDesign& design, double clearance = 0.001);

/// config ready to learn: its CPG designed from its structure (body at the most symmetric
/// posture), the robot then placed on the ground, the distance measured from rest, the
/// evaluation's duration set. design receives what the CPG design found. Throws
/// roombots::Error when no CPG can be designed (no joint qualifies, a gait that does not fit)
/// or a setting is out of range.
model::RobotConfig learningConfig(const model::RobotConfig& config, const LearnSettings& settings,
                                  symmetry::CpgDesign* design = nullptr);

}  // namespace roombots::sim
