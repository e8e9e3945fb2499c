#pragma once
// Exporters: a robot configuration as a Webots world (the report's worldMaker, section 2.4), a
// URDF robot or a MuJoCo MJCF model, so a design can be taken on to other simulators.
// All three follow the rigid-body grouping of the simulation (PhysicsModel): one body (link,
// Solid) per group of fused parts, one hinge per Roombots joint, arranged as a tree rooted at
// one body. Body frames are those of PhysicsModel: origin at the body's centre of mass, axes
// parallel to the world's in the design's posture. Lengths in metres, angles in radians,
// masses in kilograms.

#include "core/model/config.h"
#include "sim/physics_model.h"

#include <Eigen/Geometry>
#include <QByteArray>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

namespace roombots::sim {

/// The file formats a robot can be exported to.
enum class ExportFormat {
    Webots,  ///< Webots R2023b world (.wbt), no external PROTO
    Urdf,    ///< URDF robot description (.urdf)
    Mjcf,    ///< MuJoCo model (.xml)
};

/// Names of the formats as the command line and the GUI show them: "wbt", "urdf", "mjcf".
QStringList exportFormatNames();
/// The usual file name suffix of a format, without the dot: "wbt", "urdf", "xml".
QString exportFileSuffix(ExportFormat format);
/// The format called name (one of exportFormatNames()), or nothing.
std::optional<ExportFormat> exportFormatFromName(const QString& name);

/// The configuration's robot in format, as the text of a file (UTF-8). Throws roombots::Error
/// when the design cannot be exported (it fails RobotDesign::check()).
QByteArray exportRobot(const model::RobotConfig& config, ExportFormat format);
/// Same, with the format by name; throws roombots::Error naming the known formats when name
/// is none of them.
QByteArray exportRobot(const model::RobotConfig& config, const QString& format);

/// The body graph of a PhysicsModel as a tree: the order every exporter writes bodies in.
struct BodyTree {
    int root = 0;                ///< the root body: a centre of the tree (least depth)
    std::vector<int> parent;     ///< parent body of each body, -1 for the root
    std::vector<int> joint;      ///< joint (index into PhysicsModel::joints) to the parent
    std::vector<bool> reversed;  ///< whether that joint's body1 is the child (axis flipped)
    std::vector<int> order;      ///< bodies, every parent before its children
    std::vector<std::vector<int>> children;  ///< children of each body, by joint index
};

/// Builds the tree of the bodies of model. Throws roombots::Error if the bodies do not form
/// a tree (which a valid design never does).
BodyTree bodyTree(const PhysicsModel& model);

/// The axis of joint j pointing the way a positive Roombots angle turns the tree child
/// relative to the tree parent: the joint's axis, negated when the tree runs body2 -> body1
/// (world direction in the design's posture, unit length).
Eigen::Vector3d treeJointAxis(const PhysicsModel& model, const BodyTree& tree, int j);

/// Radius of the ball every exported format except MJCF uses for a part [m]: the cube's
/// inscribed ball (a = 0.110 m across), around the part's cube centre, so a module resting on
/// a flat face stands at its true height.
constexpr double kExportPartRadius = model::kHalfEdge;

/// Points of the surface of part 0..3 (rest-frame coordinates [m]) whose convex hull is the
/// part (it is convex) up to the sampling: MJCF's mesh-free part geometry.
std::vector<Eigen::Vector3d> partHullPoints(int part);

/// The name of a Roombots joint in exported files: "<module id>.J<joint>".
QString exportJointName(const model::RobotDesign& design, int module, int joint);

// the writers, one file each (export_wbt.cpp, export_urdf.cpp, export_mjcf.cpp)

/// Webots world: WorldInfo, Viewpoint, light, floor, the robot with HingeJoints.
QByteArray exportWebots(const model::RobotConfig& config);
/// URDF robot: a link per body, a continuous joint per Roombots joint.
QByteArray exportUrdf(const model::RobotConfig& config);
/// MJCF model: floor, nested bodies, hinges, position actuators: the model MuJoCo simulates
/// (the joints config holds rigid are no hinges; its mujoco_time_step is the time step).
QByteArray exportMjcf(const model::RobotConfig& config);

/// MuJoCo's integrator, friction cone and contact softness (solref) in the MJCF model,
/// chosen by the engines' convergence study (docs/simulation.md, "Engines").
constexpr const char* kMujocoIntegrator = "Euler";
constexpr const char* kMujocoCone = "pyramidal";
constexpr const char* kMujocoContactSolref = "0.02 1";
/// The MuJoCo servo's velocity gain kv as a multiple of max_torque / max_speed (the gain at
/// which a command of max_speed to a free joint saturates the torque). ODE's motor holds its
/// velocity exactly up to the torque limit (a constraint); MuJoCo integrates the gain's term
/// explicitly, which the armature below keeps stable (docs/simulation.md, "Engines").
constexpr double kMujocoServoStiffness = 3.0;
/// The inertia of a servo's motor and gearbox as its joint feels it (MuJoCo's armature)
/// [kg m^2]: a rotor of about 1e-7 kg m^2 behind a gear ratio of about 300 (not published for
/// Roombots). Without it a hinge between two light parts (about 3e-4 kg m^2) makes any stiff
/// servo too stiff for the step; with it the servo reaches its speed limit in about 5 ms.
constexpr double kMujocoServoArmature = 0.01;
/// The MuJoCo servo: a position actuator with a velocity term, torque = gain kv (control -
/// angle) - kv velocity, all of it within the torque limit, kv = mujocoServoDamping() [N m
/// s/rad], gain = mujocoServoGain() [1/s]; the simulation sets its control to angle + v / gain
/// for the servo's velocity command v.
double mujocoServoGain(const model::ServoSettings& servo);
double mujocoServoDamping(const model::ServoSettings& servo);

}  // namespace roombots::sim
