#pragma once
// Gait evaluation (report section 3.1.2): simulate a configuration for T seconds and measure the
// horizontal distance D covered by the centre of mass (after an optional settle time);
// objective 1 / (1 + D), minimized. GaitCalculator makes that an OFCalculator over the
// configuration's open parameters (core/model/parameters.h), for every optimizer and
// evaluation back-end.

#include "core/model/config.h"
#include "core/model/parameters.h"
#include "core/optim/of_calculator.h"

#include <functional>
#include <optional>
#include <vector>

namespace roombots::sim {

class Simulation;

/// What one evaluation measured (with several trials: their mean). SI units.
struct GaitResult {
    bool ok = false;
    QString error;         ///< why it failed (invalid CPG, instability), when !ok
    double distance = 0;   ///< horizontal distance of the centre of mass [m]
    double speed = 0;      ///< distance / measured time [m/s]
    double objective = 1;  ///< 1 / (1 + distance)
    double duration = 0;   ///< simulated time of one trial's gait [s]
    /// With settle_time="auto": the time the robot took to come to rest before its gait
    /// (of the first trial) [s]; 0 otherwise.
    double restTime = 0;
    double wallTime = 0;          ///< of all trials [s]
    double realTimeFactor = 0;    ///< simulated time of all trials / wall time
    double timeStep = 0;          ///< physics step [s]
    int bodies = 0;               ///< ODE bodies
    int joints = 0;               ///< ODE hinge joints
    double contactsMean = 0;      ///< mean touching contacts per physics step
    double trackingErrorRms = 0;  ///< RMS of servo target - servo angle over driven joints [rad]
    /// Largest turn of a joint no neuron drives away from its design angle, over the run (over
    /// all trials), while its servo holds it [rad]; 0 when such joints are rigid. Where it stays
    /// small, idle_joints="rigid" simulates the same robot faster.
    double idleDeflectionMax = 0;
    /// How well the CPG held the phase relations it declares over the second half of the
    /// run: the RMS of its effective links' phase errors (cpg/phase_locking.h) [deg]; -1 when
    /// not measured (not the phase model, or no effective link).
    double phaseErrorRms = -1;
    std::vector<double> trialDistances;  ///< the distance of each trial [m] (those that ran)
};

/// Called after every control step (for traces and live views).
using StepObserver = std::function<void(const Simulation&)>;

/// Tells when a robot held still (Simulation::hold()) has come to rest: every body slower
/// than 5 mm/s and 0.05 rad/s for 0.1 s, or model::kMaxRestTime at the latest (a robot that
/// keeps rocking starts its gait anyway).
class RestDetector {
public:
    /// After each held step: true once the robot is at rest (and from then on).
    bool update(const Simulation& sim);
    bool atRest() const { return atRest_; }

private:
    int quietSteps_ = 0;
    bool atRest_ = false;
};

/// Holds sim still until it has come to rest (RestDetector); observer sees every step.
/// Returns the time it took [s].
double comeToRest(Simulation& sim, const StepObserver& observer = {});

/// config with its start turned by degrees about the vertical (the yaw of its root pose): as
/// the ground is isotropic, the same experiment.
model::RobotConfig turnedStart(const model::RobotConfig& config, double degrees);

/// The k-th perturbed model (k >= 0) of config's robust objective: the physical model's settings
/// drawn within their uncertainty from its robustness_seed and k, the same on every machine:
/// friction times U(0.7, 1.3), contact stiffness times 3^U(-1, 1), the servo's gain kp times
/// U(0.8, 1.2), the modules' mass times U(0.9, 1.1), the start turned by U(0, 360) degrees.
/// Its robustness is 0 (a perturbed model is evaluated plainly).
model::RobotConfig perturbedModel(const model::RobotConfig& config, int k);
/// What perturbedModel(config, k) changed, in words ("friction x1.12, contact stiffness
/// x0.61, kp x0.93, mass x1.04, turned 212 deg").
QString perturbationText(const model::RobotConfig& config, int k);

/// Simulates config for duration seconds (<= 0: the config's own duration), as many times as
/// its simulation settings' trials, each start turned 360/trials degrees further about the
/// vertical; the distance is the mean. With robustness N > 0, all that on each of its N
/// perturbed models (perturbedModel()), the distance their mean (trialDistances every run's).
/// observer sees the first trial. Never throws: problems become a failed result (naming the
/// trial and the perturbed model).
GaitResult evaluateGait(const model::RobotConfig& config, double duration = 0,
                        const StepObserver& observer = {});

/// A problem the simulation meets at once.
struct PreflightProblem {
    QString message;  ///< what (naming the neuron when it is about one)
    QString subject;  ///< the id of the module or neuron where it shows, empty when none
    /// The physics went wrong (what parts that start inside each other or the ground do), as
    /// opposed to the simulation refusing the design (e.g. a neuron too stiff for the control
    /// step) or its CPG failing (a state that is no longer a number).
    bool physical = false;
};

/// Runs config's simulation for its first `seconds` (the same world and CPG as an
/// evaluation) and returns the first problem: a design the simulation refuses, a CPG that
/// fails, or one that starts interpenetrating or explodes (what every evaluation would fail
/// at). Nothing when it runs. Never throws.
std::optional<PreflightProblem> preflight(const model::RobotConfig& config, double seconds = 0.1);

/// Objective 1 / (1 + D) of a configuration's open parameters. Thread-safe: every call builds
/// its own world.
class GaitCalculator : public optim::OFCalculator {
public:
    explicit GaitCalculator(model::RobotConfig config);
    optim::Evaluation evaluate(const Eigen::VectorXd& x) override;
    bool threadSafe() const override { return true; }
    std::unique_ptr<optim::OFCalculator> clone() const override;

    const model::RobotConfig& config() const { return config_; }

private:
    model::RobotConfig config_;
};

/// The objective of a run from the bytes of its configuration file (what an optimizer server
/// sends its workers): a GaitCalculator of the parsed config. origin names the bytes in error
/// messages (e.g. "config of 127.0.0.1:7447"). Throws roombots::Error with the file's
/// problems when it does not parse or check.
std::unique_ptr<optim::OFCalculator> makeCalculatorFromConfigBytes(const QByteArray& config,
                                                                   const QString& origin);

}  // namespace roombots::sim
