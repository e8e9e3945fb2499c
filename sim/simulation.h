#pragma once
// Simulation: one robot configuration running in its own world of its engine (ODE or
// MuJoCo, sim/physics_world.h): the CPG at the control rate drives the servos, the physics
// steps in between. One Simulation per evaluation, so evaluations run in parallel threads.
// step() is the one entry point; everything else reads the state.

#include "core/model/config.h"
#include "sim/physics_model.h"
#include "sim/physics_world.h"

#include <QString>
#include <memory>
#include <optional>
#include <vector>

namespace roombots::cpg {
class Network;
class DistributedNetwork;
}  // namespace roombots::cpg

namespace roombots::sim {

/// The joints (index 3 * module + joint) that config's simulation holds rigid: those no neuron
/// drives, when its settings' idle_joints is "rigid"; none otherwise.
std::vector<bool> rigidJoints(const model::RobotConfig& config);

/// config's CPG split over its modules, with the bus of its simulation settings over the
/// module tree (each module a node, each connection a hop); throws roombots::Error for an
/// invalid CPG or bus.
std::unique_ptr<cpg::DistributedNetwork> distributedCpg(const model::RobotConfig& config);

class Simulation {
public:
    /// Builds the world for config in its engine; throws roombots::Error when the CPG is
    /// invalid or too stiff for the control step (naming the neuron, as the subject too), or
    /// the engine cannot build the world.
    explicit Simulation(const model::RobotConfig& config);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    /// Advances one control step: CPG, servo targets, then the physics steps it holds. A CPG
    /// whose state or servo target is no longer a finite number ends the simulation there
    /// (instability(), naming the neuron and the time; unstableNeuron()).
    void step();
    /// Advances one control step with the CPG paused: the servos keep their targets (the
    /// CPG's starting ones at first), the physics runs. Used to let a robot come to rest.
    void hold();
    /// Goes on with the CPG of spec (new parameters for the same neurons, e.g. the next
    /// candidate of online learning): every neuron keeps its state, so the amplitude and
    /// offset filters (eq. 1.2-1.3) move the outputs smoothly to the new values. Throws
    /// roombots::Error for an invalid spec or one too stiff for the control step, other
    /// neurons, or a distributed CPG.
    void replaceCpg(const cpg::NetworkSpec& spec);

    /// Simulated time [s].
    double time() const { return time_; }
    /// Control period [s] (a whole number of physics steps).
    double controlStep() const { return physicsSteps_ * timeStep_; }
    /// Physics step [s].
    double timeStep() const { return timeStep_; }
    /// The engine the world runs in.
    model::Engine engine() const { return config_.simulation.engine; }

    const PhysicsModel& physicsModel() const { return model_; }
    const model::RobotConfig& config() const { return config_; }
    /// The CPG network driving the servos (with a distributed CPG: every neuron as its own
    /// module has it).
    const cpg::Network& network() const;
    /// The distributed CPG (settings cpg="distributed"), or null for a central one.
    const cpg::DistributedNetwork* distributedNetwork() const { return bus_.get(); }

    /// Centre of mass of the robot [m].
    Eigen::Vector3d centerOfMass() const;
    /// Pose of every body (body frame to world).
    std::vector<Eigen::Isometry3d> bodyPoses() const;
    /// Pose of every part by module index (rest frame to world), as forward kinematics gives
    /// them: what a view draws.
    std::vector<model::PartPoses> partPoses() const;
    /// Servo state of every joint (index 3 * module + joint).
    const std::vector<ServoState>& servos() const { return servos_; }
    /// Index of the neuron driving joint j (3 * module + joint), or -1 when it holds its posture.
    int neuronOfJoint(int j) const { return neuronOfJoint_[static_cast<size_t>(j)]; }
    /// Contacts touching during the last physics step (those found ahead of impact, still
    /// above the ground, are left out).
    int lastContactCount() const { return lastContacts_; }
    /// Mean touching contacts per physics step so far.
    double meanContactCount() const;

    /// Why the simulation is no longer physical (NaN, exploding speeds, parts flying off or
    /// falling through the ground, a CPG state or servo target that is not a number), or
    /// nothing while it is fine. Checked after every step.
    const std::optional<QString>& instability() const { return instability_; }
    /// The body found unstable (an index of physicsModel().bodies), -1 when none or unknown.
    int unstableBody() const { return unstableBody_; }
    /// The id of the neuron whose CPG step failed, empty when none did.
    const QString& unstableNeuron() const { return unstableNeuron_; }

    /// Largest linear speed of any body [m/s].
    double maxBodySpeed() const;
    /// Largest angular speed of any body [rad/s].
    double maxBodySpin() const;

    /// Adds the velocity v [m/s] to every body (a push, for experiments and tests).
    void push(const Eigen::Vector3d& v);

private:
    void advance(bool cpg);
    bool stepCpg(double dt);
    void checkStability();

    model::RobotConfig config_;
    PhysicsModel model_;
    std::unique_ptr<cpg::Network> network_;
    std::unique_ptr<cpg::DistributedNetwork> bus_;  // with cpg="distributed"
    std::vector<int> neuronOfJoint_;                // neuron index per joint, -1 if none

    std::unique_ptr<PhysicsWorld> world_;

    std::vector<ServoState> servos_;
    double timeStep_ = 0.001;
    int physicsSteps_ = 5;
    double time_ = 0;
    int lastContacts_ = 0;
    long long contactSum_ = 0;
    long long physicsStepCount_ = 0;
    std::optional<QString> instability_;
    int unstableBody_ = -1;
    QString unstableNeuron_;
};

}  // namespace roombots::sim
