#pragma once
// RobotConfig: everything one configuration file holds (resources/roombot_config.dtd): the robot
// design with its CPG, the simulation and servo settings, and the optimizer to use.

#include "core/model/robot_design.h"

#include <QString>
#include <QStringList>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

namespace roombots::model {

/// ODE's solver: QuickStep (iterative) or the exact LCP of dWorldStep (slow, for validation).
enum class Solver { QuickStep, Exact };
/// Joints no neuron drives: a hinge whose servo holds the design angle, or no hinge (rigid).
enum class IdleJoints { Servo, Rigid };
/// The servo's controller: P (like Webots) or PID.
enum class ServoController { P, Pid };

/// Where the CPG runs: one network for the whole robot, or one per module that learns the
/// others' states from messages over the module tree (cpg::DistributedNetwork).
enum class CpgMode { Central, Distributed };

/// The physics engine a simulation runs in: ODE (the report's, the default) or MuJoCo.
enum class Engine { Ode, Mujoco };

/// MuJoCo's default physics step [s]: the coarsest at which its contacts catch a module dropped
/// from 30 cm within 2 mm (docs/simulation.md, "Analytic cases").
constexpr double kMujocoTimeStep = 0.001;

/// The names of a closed choice in the configuration file and on the command line; the enums
/// are converted to and from text there only.
template <class E>
struct Choices;
template <>
struct Choices<Solver> {
    static constexpr std::pair<Solver, const char*> table[] = {{Solver::QuickStep, "quickstep"},
                                                               {Solver::Exact, "exact"}};
};
template <>
struct Choices<IdleJoints> {
    static constexpr std::pair<IdleJoints, const char*> table[] = {{IdleJoints::Servo, "servo"},
                                                                   {IdleJoints::Rigid, "rigid"}};
};
template <>
struct Choices<CpgMode> {
    static constexpr std::pair<CpgMode, const char*> table[] = {
        {CpgMode::Central, "central"}, {CpgMode::Distributed, "distributed"}};
};
template <>
struct Choices<Engine> {
    static constexpr std::pair<Engine, const char*> table[] = {{Engine::Ode, "ode"},
                                                               {Engine::Mujoco, "mujoco"}};
};
template <>
struct Choices<ServoController> {
    static constexpr std::pair<ServoController, const char*> table[] = {
        {ServoController::P, "p"}, {ServoController::Pid, "pid"}};
};

/// The file's name of a choice ("quickstep").
template <class E>
QString choiceName(E value) {
    for (const auto& [v, name] : Choices<E>::table)
        if (v == value)
            return QLatin1String(name);
    return QString();
}
/// The choice called name, or nothing.
template <class E>
std::optional<E> choiceFromName(const QString& name) {
    for (const auto& [v, n] : Choices<E>::table)
        if (name == QLatin1String(n))
            return v;
    return std::nullopt;
}
/// Every name of a choice, in declaration order.
template <class E>
QStringList choiceNames() {
    QStringList names;
    for (const auto& entry : Choices<E>::table)
        names << QLatin1String(entry.second);
    return names;
}

/// The most perturbed models of a robust evaluation (SimulationSettings::robustness).
inline constexpr int kMaxRobustness = 64;

/// The default friction creep [m/(s N)] (SimulationSettings::frictionCreep).
inline constexpr double kFrictionCreep = 1e-4;

/// The longest a robot is given to come to rest before its gait starts (settle_time="auto") [s].
inline constexpr double kMaxRestTime = 3.0;

/// Simulation settings. SI units: seconds, metres per second squared.
struct SimulationSettings {
    double duration = 30.0;  ///< simulated time of one evaluation [s]
    /// The engine every simulation of the file runs in (file: engine="ode" or "mujoco").
    Engine engine = Engine::Ode;
    double timeStep = 0.001;                  ///< ODE's physics step [s]
    double mujocoTimeStep = kMujocoTimeStep;  ///< MuJoCo's physics step [s]
    double controlStep = 0.01;  ///< CPG and servo-command period [s]; a multiple of the step
    double settleTime = 0.0;    ///< time before the distance is measured [s]
    /// Distance from rest (file: settle_time="auto", the default of a file that gives none):
    /// the robot first comes to rest on the ground with its servos holding the CPG's
    /// starting targets (at most kMaxRestTime), then the CPG starts and the distance is
    /// measured over duration; settleTime is then 0.
    bool settleAuto = false;
    double gravity = 9.81;  ///< magnitude of gravity, pointing down [m/s^2]
    double friction = 1.0;  ///< Coulomb friction coefficient with the ground and between parts
    Solver solver = Solver::QuickStep;  ///< file: "quickstep" or "exact"
    int solverIterations = 40;          ///< iterations of ODE's QuickStep solver
    /// Joints no neuron drives (file: "servo" or "rigid": its two sides one body).
    IdleJoints idleJoints = IdleJoints::Servo;
    double contactStiffness = 1e5;  ///< ground and part contacts as springs [N/m]
    double contactDamping = 750;    ///< and dampers [N s/m]
    /// How fast a sticking contact creeps per newton of friction it holds [m/(s N)]: friction's
    /// compliance (file: friction_creep). Rigid Coulomb friction on the several contacts of a
    /// part is indeterminate; compliant, it has one solution (docs/simulation.md).
    double frictionCreep = kFrictionCreep;
    /// Every module's mass (and its parts' inertia) as a multiple of the Roombots module's
    /// 1.4 kg (file: mass_scale).
    double massScale = 1.0;
    /// The robust objective (file: robustness, robustness_seed): with robustness N > 0 every
    /// evaluation runs on N models perturbed within the uncertainty of the physical model
    /// (sim::perturbedModel(): friction, contact stiffness, servo gain, module mass, start
    /// heading), drawn from robustnessSeed, and its distance is their mean.
    int robustness = 0;
    int robustnessSeed = 1;
    /// Runs per gait evaluation, from starts turned 360/trials degrees apart about the
    /// vertical; the evaluation's distance is their mean. Many gaits are chaotic (a tiny change
    /// of the start changes the distance of one run a lot); the mean is what converges.
    int trials = 1;
    /// Where the CPG runs (file: "central" or "distributed"); distributed, every module
    /// integrates its own neurons and exchanges their states with its neighbours over a bus
    /// whose hops take busDelay [s] and lose a message with probability busLoss (draws seeded
    /// by busSeed). The file gives the bus_ settings with cpg="distributed" only.
    CpgMode cpg = CpgMode::Central;
    double busDelay = 0.0;
    double busLoss = 0.0;
    int busSeed = 1;

    friend bool operator==(const SimulationSettings& a, const SimulationSettings& b) {
        return a.engine == b.engine && a.mujocoTimeStep == b.mujocoTimeStep &&
               a.duration == b.duration && a.timeStep == b.timeStep &&
               a.controlStep == b.controlStep && a.settleTime == b.settleTime &&
               a.settleAuto == b.settleAuto && a.gravity == b.gravity && a.friction == b.friction &&
               a.solver == b.solver && a.solverIterations == b.solverIterations &&
               a.idleJoints == b.idleJoints && a.contactStiffness == b.contactStiffness &&
               a.contactDamping == b.contactDamping && a.frictionCreep == b.frictionCreep &&
               a.massScale == b.massScale && a.robustness == b.robustness &&
               a.robustnessSeed == b.robustnessSeed && a.trials == b.trials && a.cpg == b.cpg &&
               a.busDelay == b.busDelay && a.busLoss == b.busLoss && a.busSeed == b.busSeed;
    }
};

/// Whether controlStep is a whole number (at least 1) of physics steps timeStep [s]: the rule
/// a configuration's <simulation> follows.
inline bool controlStepFits(double controlStep, double timeStep) {
    const double ratio = controlStep / timeStep;
    return ratio >= 1 - 1e-9 && std::abs(ratio - std::round(ratio)) <= 1e-6;
}

/// The physics step of s's engine [s].
inline double engineTimeStep(const SimulationSettings& s) {
    return s.engine == Engine::Mujoco ? s.mujocoTimeStep : s.timeStep;
}

/// What is wrong with s beyond its single values' ranges, as the configuration file's rules
/// say it, one phrase each ("settle_time must be less than duration"); empty when nothing is.
inline QStringList simulationSettingsProblems(const SimulationSettings& s) {
    QStringList problems;
    if (s.settleAuto && s.settleTime != 0)
        problems << QStringLiteral("settle_time is either \"auto\" or a time");
    if (s.settleTime >= s.duration)
        problems << QStringLiteral("settle_time must be less than duration");
    if (!controlStepFits(s.controlStep, s.timeStep))
        problems << QStringLiteral("control_step must be a whole multiple of time_step");
    if (s.engine == Engine::Mujoco && !controlStepFits(s.controlStep, s.mujocoTimeStep))
        problems << QStringLiteral("control_step must be a whole multiple of mujoco_time_step");
    if (s.cpg == CpgMode::Central && (s.busDelay != 0 || s.busLoss != 0 || s.busSeed != 1))
        problems << QStringLiteral(
            "bus_delay, bus_loss and bus_seed apply to cpg=\"distributed\" only");
    return problems;
}

/// The default brake_torque of a servo [N m] (ServoSettings::brakeTorque).
constexpr double kServoBrakeTorque = 30.0;

/// Servo settings, the same for every joint.
struct ServoSettings {
    ServoController controller = ServoController::P;  ///< file: "p" (like Webots) or "pid"
    double kp = 10.0;                  ///< proportional gain [1/s]: velocity command = kp * error
    double ki = 0.0;                   ///< integral gain [1/s^2] (pid only)
    double kd = 0.0;                   ///< derivative gain [1] (pid only)
    double maxSpeed = kServoMaxSpeed;  ///< speed limit [rad/s]
    double maxTorque = 5.0;            ///< torque limit [N m]; not published for Roombots
    /// The most torque with which the servo's gearbox holds its joint at max_speed when a load
    /// drives it faster [N m]: the speed limit is the joint's, not only the motor's (a leg
    /// pushed by the robot's weight does not outrun it). Not published for Roombots; file:
    /// brake_torque (at most max_torque: no such hold).
    double brakeTorque = kServoBrakeTorque;

    friend bool operator==(const ServoSettings& a, const ServoSettings& b) {
        return a.controller == b.controller && a.kp == b.kp && a.ki == b.ki && a.kd == b.kd &&
               a.maxSpeed == b.maxSpeed && a.maxTorque == b.maxTorque &&
               a.brakeTorque == b.brakeTorque;
    }
};

/// The optimizer a configuration asks for; the settings are interpreted by the algorithm.
struct OptimizerSpec {
    QString algorithm = QStringLiteral("pso");  ///< "pso", "cmaes", "powell" or "random"
    quint64 seed = 1;
    int iterations = 50;
    std::map<QString, QString> settings;  ///< algorithm settings by name (e.g. "particles")

    friend bool operator==(const OptimizerSpec& a, const OptimizerSpec& b) {
        return a.algorithm == b.algorithm && a.seed == b.seed && a.iterations == b.iterations &&
               a.settings == b.settings;
    }
};

/// A whole configuration file.
struct RobotConfig {
    QString name;  ///< short name of the robot
    QString
        description;  ///< the comment at the top of the file: what it is (whitespace-normalized)
    RobotDesign design;
    SimulationSettings simulation;
    ServoSettings servo;
    OptimizerSpec optimizer;

    friend bool operator==(const RobotConfig& a, const RobotConfig& b) {
        return a.name == b.name && a.description == b.description && a.design == b.design &&
               a.simulation == b.simulation && a.servo == b.servo && a.optimizer == b.optimizer;
    }
};

/// Number of Roombots joints of a design (3 per module).
inline int jointCount(const RobotDesign& d) {
    return d.moduleCount() * kJointCount;
}

}  // namespace roombots::model
