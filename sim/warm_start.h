#pragma once
// Warm starting for QuickStep's hinges. ODE 0.16 builds QuickStep without its own warm start
// (WARM_STARTING is commented out in quickstep.cpp), so every step's SOR starts from zero
// force, and a chain of servo-held bodies needs many iterations to carry its own weight: the
// 0.25-Hz quadruped gait walked 0.76 m at 1 ms / 10 iterations against 1.81 m at 1 ms / 640.
// HingeWarmStart applies each hinge's constraint force of the step before as an external force,
// so the solver looks only for the change; at convergence the total is the same force, so it
// changes the solver's error, not the physics.
//
// Only the five rows that hold a hinge together are warm started, not its motor: a motor's
// torque limit would no longer bound a torque applied outside the solver. The force is kept in
// the frame of the hinge's first body and applied at the hinge's current anchors, so it stays a
// force the hinge itself could exert (applied in the world frame, as ODE reports it, it drifted
// from such a force as the bodies moved, and the robots blew up, even under the exact solver).

#include <ode/ode.h>

#include <Eigen/Core>

#include <vector>

namespace roombots::sim {

class HingeWarmStart {
public:
    /// Asks ODE for the constraint force of every hinge (dJointSetFeedback). A hinge's first
    /// body must not be null (its second may be: the static world). ODE writes the feedback
    /// into this object: the hinges' world must not step once it is gone.
    explicit HingeWarmStart(const std::vector<dJointID>& hinges);
    HingeWarmStart(const HingeWarmStart&) = delete;
    HingeWarmStart& operator=(const HingeWarmStart&) = delete;

    /// Before a step: adds the hinges' held forces to their bodies.
    void apply();
    /// After the step (ODE cleared the added forces): adds the step's change, which ODE
    /// reported as the hinges' feedback, to the held forces.
    void update();

    /// What apply() adds, to take a step again from the same state (held(), restore()).
    struct Held {
        std::vector<Eigen::Vector3d> force, torque;
    };
    void held(Held& into) const;  // (into's buffers reused)
    void restore(const Held& held);

    /// The force hinge i holds on its first body, in the world [N], and its torque about the
    /// hinge's anchor, perpendicular to the hinge axis [N m]: what the hinge's rows carried
    /// during the last step.
    Eigen::Vector3d force(size_t i) const;
    Eigen::Vector3d torque(size_t i) const;

private:
    struct Hinge {
        dJointID joint = nullptr;
        dJointFeedback feedback{};
        // held force and torque, in body 1's frame
        Eigen::Vector3d force = Eigen::Vector3d::Zero();
        Eigen::Vector3d torque = Eigen::Vector3d::Zero();
        // the step's geometry, as apply() found it: anchor 1 minus body 1's centre of mass,
        // body 1's rotation and the hinge axis, in the world (update() needs them)
        Eigen::Vector3d r1, axis;
        Eigen::Matrix3d rotation1;
    };
    std::vector<Hinge> hinges_;
};

}  // namespace roombots::sim
