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
#include <map>
#include <optional>
#include <utility>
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
/// How far the rim of a part's face disk lies inside the face in partHullPoints(), but for the
/// three points the part rests on [m].
constexpr double kMjcfRimRecess = 1e-4;

/// The name of a Roombots joint in exported files: "<module id>.J<joint>".
QString exportJointName(const model::RobotDesign& design, int module, int joint);

// the writers, one file each (export_wbt.cpp, export_urdf.cpp, export_mjcf.cpp)

/// Webots world: WorldInfo, Viewpoint, light, floor, the robot with HingeJoints.
QByteArray exportWebots(const model::RobotConfig& config);
/// URDF robot: a link per body, a continuous joint per Roombots joint.
QByteArray exportUrdf(const model::RobotConfig& config);
/// MJCF model: floor, nested bodies, hinges, torque motors: the model MuJoCo simulates (the
/// joints config holds rigid are no hinges; its mujoco_time_step is the time step), with every
/// contact's solref as the engine maps it (mujocoContactParameters(), sim/mujoco_model.h).
QByteArray exportMjcf(const model::RobotConfig& config);

struct MujocoContact;

/// The MJCF text the MuJoCo engine compiles: exportMjcf() before the contact mapping, every
/// part geom and proxy pair carrying solref "-K -C" (the file's contact_stiffness and
/// contact_damping, not yet divided by the effective mass) and the file's friction_creep as the
/// custom numeric kMjcfFrictionCreep. With `contacts` (by geom name, and "pair:<n>" for the n-th
/// pair: sim/mujoco_model.h), their mapped parameters are written instead.
QByteArray mjcfText(const model::RobotConfig& config,
                    const std::map<QString, MujocoContact>* contacts = nullptr);
/// The name of the MJCF custom numeric that holds the file's friction creep [m/(s N)].
constexpr const char* kMjcfFrictionCreep = "roombots_friction_creep";

/// MuJoCo's integrator and friction cone in the MJCF model: Euler, and the elliptic cone, whose
/// friction is Coulomb's in every direction (the pyramidal cone gives up to sqrt(2) more along
/// its diagonals: a gait's distance depended on its heading and an optimizer used it).
constexpr const char* kMujocoIntegrator = "Euler";
constexpr const char* kMujocoCone = "elliptic";
/// The servo's constraint impedance (solimp "d d ..." of each hinge's dry friction): near 1, so
/// the velocity is held as ODE's motor holds it (the reference makes up for the rest: see
/// mujoco_engine.cpp). At MuJoCo's largest, 0.9999, a servo-held module lying on its rounded
/// parts rocked at 5 cm/s for good; at 0.95 and 0.9 joints outran the speed limit by 5-10%.
constexpr double kMujocoServoImpedance = 0.99;

}  // namespace roombots::sim
