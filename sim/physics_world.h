#pragma once
// PhysicsWorld: one robot's world in a physics engine, instantiated from its PhysicsModel and
// stepped by a Simulation (like MuJoCo's mjData for an mjModel). ODE (the report's engine) and
// MuJoCo implement it; everything above it is the same for both: the CPG and its coupling, the
// servo commands, the objective, trials, traces and the stability checks.

#include "core/model/config.h"
#include "sim/physics_model.h"

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <vector>

namespace roombots::sim {

/// One joint's servo: a P controller like Webots' (velocity = kp * error, clamped to the
/// speed limit, torque limited) or a PID.
struct ServoState {
    double target = 0;     ///< [rad]
    double angle = 0;      ///< measured, unwrapped [rad]
    double integral = 0;   ///< PID integral of the error [rad s]
    double lastError = 0;  ///< [rad]
};

/// The velocity the Roombots servo asks of its joint [rad/s]: kp times the error (with a PID,
/// plus its integral and derivative terms, whose state it updates over dt [s]), clamped to
/// the speed limit. Both engines' servos follow it.
double servoVelocity(ServoState& servo, const model::ServoSettings& settings, double dt);

/// The servo's speed limit is the joint's: a load that drives the joint faster than max_speed
/// meets the servo's gearbox, which holds it at max_speed with up to brake_torque (its motor
/// drives with up to max_torque only). Whether velocity [rad/s] is beyond the limit.
inline bool servoOverrun(const model::ServoSettings& settings, double velocity) {
    return settings.brakeTorque > settings.maxTorque &&
           std::abs(velocity) > settings.maxSpeed * (1 + 1e-9);
}
class PhysicsWorld {
public:
    virtual ~PhysicsWorld() = default;

    /// One physics step: every hinge's servo drives it towards servos[j].target (j = 3 *
    /// module + joint; rigid joints are left alone), the physics advances, and each hinge's
    /// angle is measured into servos[j].angle (unwrapped). Throws roombots::Error when the
    /// engine fails; the world is then over.
    virtual void step(std::vector<ServoState>& servos) = 0;
    /// Contacts touching during the last step.
    virtual int contactCount() const = 0;

    /// Pose of body b (an index of PhysicsModel::bodies): its frame to the world.
    virtual Eigen::Isometry3d bodyPose(size_t b) const = 0;
    /// Velocity of body b's centre of mass [m/s].
    virtual Eigen::Vector3d bodyVelocity(size_t b) const = 0;
    /// Angular velocity of body b [rad/s].
    virtual Eigen::Vector3d bodySpin(size_t b) const = 0;
    /// Adds the velocity v [m/s] to every body.
    virtual void push(const Eigen::Vector3d& v) = 0;
    /// Applies the force f [N] at body b's centre of mass in every step from now on (zero: none).
    virtual void setForce(size_t b, const Eigen::Vector3d& f) = 0;
};

/// The world of model (compiled from config's design) in config's engine. Throws
/// roombots::Error when the engine cannot build it.
std::unique_ptr<PhysicsWorld> createWorld(const PhysicsModel& model,
                                          const model::RobotConfig& config);

/// The two engines (ode_engine.cpp, mujoco_engine.cpp).
std::unique_ptr<PhysicsWorld> createOdeWorld(const PhysicsModel& model,
                                             const model::RobotConfig& config);
std::unique_ptr<PhysicsWorld> createMujocoWorld(const PhysicsModel& model,
                                                const model::RobotConfig& config);

}  // namespace roombots::sim
