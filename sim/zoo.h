#pragma once
// A robot zoo: random valid Roombots robots for experiments and tests. Each is a random tree
// of modules (any face of a parent to any face of the child, any quarter turn; a module that
// would overlap another is drawn again), with a CPG designed from its structure when a joint
// qualifies, and a settled pose: put on the ground, let come to rest with its joints held,
// and written in the pose it rests in (so its first simulation starts at rest).

#include "core/model/config.h"

namespace roombots::sim {

/// One robot of the zoo: modules modules (>= 1), all drawn from seed (the same seed, the same
/// robot).
model::RobotConfig zooRobot(int modules, quint64 seed);

/// config in the pose it comes to rest in on the ground (its joints held at their angles), 1 mm
/// above the ground. Throws roombots::Error when the simulation becomes unstable.
model::RobotConfig settled(const model::RobotConfig& config);

}  // namespace roombots::sim
