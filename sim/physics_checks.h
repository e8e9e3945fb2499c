#pragma once
// The analytic physics cases: experiments whose outcome can be computed by hand (a module at
// rest, a flat drop, a Coulomb slide, a car rolling at the servo's speed limit, a servo's
// speed under load), run in any engine through PhysicsWorld. Tests assert them for both
// engines; tests/bench/bench_physics prints them side by side (docs/simulation.md, "Analytic
// cases"). Each case builds its own world and is deterministic. SI units throughout.

#include "core/model/config.h"

#include <vector>

namespace roombots::sim {

/// A lone module lying on its faces, its servos holding its joints, for `seconds`.
struct RestCase {
    double drift = 0;     ///< how far its centre of mass moved after the first 0.5 s [m]
    double maxSpeed = 0;  ///< fastest body over the last second [m/s]
};
RestCase restCase(model::Engine engine, double seconds = 30);

/// A lone module lying on its faces dropped from `height` (its lowest point that high).
struct DropCase {
    double impactSpeed = 0;      ///< sqrt(2 g height) [m/s]
    double peakPenetration = 0;  ///< deepest its centre of mass sank below its rest height [m]
    double restPenetration = 0;  ///< how far below its rest height it lies 1 s later [m]
    double restTime = -1;        ///< from first contact to the last time a body was faster than
                                 ///< 1 cm/s [s]; -1 if it never came to rest
};
DropCase dropCase(model::Engine engine, double height = 0.3);

/// A lone module lying on its faces pushed at `speed` along `headingDegrees` with Coulomb
/// friction `mu`: it slides speed^2 / (2 mu g).
struct SlideCase {
    double distance = 0;  ///< [m]
    double expected = 0;  ///< speed^2 / (2 mu g) [m]
};
SlideCase slideCase(model::Engine engine, double headingDegrees, double mu = 0.3,
                    double speed = 1.0);

/// A lone module lying on its faces (its joints rigid: one body) pulled sideways by `share` of
/// the force that would make it slide: its contacts stick and creep, all at one speed v, each
/// holding a share of the pull F, so v = friction_creep F / 6 on its two faces' three rim
/// points each.
struct CreepCase {
    double speed = 0;     ///< how fast it creeps, from 1 s to 3 s after the pull starts [m/s]
    double expected = 0;  ///< friction_creep F / 6 [m/s]
    int contacts = 0;     ///< the contacts the engine reports touching
};
CreepCase creepCase(model::Engine engine, double creep = model::kFrictionCreep, double share = 0.5);

/// The car (configs/car.xml's design, given) with every wheel joint driven at the servo's
/// speed limit for `seconds` after a second's start: it rolls at omega r, r the height of the
/// wheels' axes above the ground.
struct RollCase {
    double speed = 0;     ///< mean speed of the centre of mass along its path's chord [m/s]
    double expected = 0;  ///< max_speed times the mean height of the wheel axes [m/s]
    double distance = 0;  ///< chord of the path [m]
    double sideways = 0;  ///< the path's largest distance from the line it started along [m]
};
RollCase rollCase(const model::RobotConfig& car, model::Engine engine, double seconds = 20);

/// config's gait (from rest, as an evaluation runs it) for `seconds`, read every control step:
/// the fastest any driven joint turned, against the servo's speed limit.
struct ServoSpeedCase {
    double fastest = 0;    ///< [rad/s]
    double overLimit = 0;  ///< share of a driven joint's samples faster than 1.02 max_speed
    double limit = 0;      ///< max_speed [rad/s]
};
ServoSpeedCase servoSpeedCase(const model::RobotConfig& config, double seconds = 10);

}  // namespace roombots::sim
