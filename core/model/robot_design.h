#pragma once
// RobotDesign: what the editor and the XML file edit. Modules with ids, the root pose, the
// connections of a tree of modules, joint positions and the CPG network description.
// A value type: copy it to keep an undo snapshot. Angles are in degrees here (file units).

#include "core/cpg/network_spec.h"
#include "core/model/module.h"

#include <QString>
#include <array>
#include <optional>
#include <vector>

namespace roombots::model {

/// How a child module is attached: its face childFace pressed flush against parentFace of the
/// parent, normals opposite, turned by rotation quarter turns about the parent face's normal.
struct Connection {
    QString parent;
    Face parentFace = Face::AmX;
    Face childFace = Face::AmX;
    int rotation = 0;  ///< 0..3 quarter turns (0, 90, 180, 270 degrees)

    friend bool operator==(const Connection& a, const Connection& b) {
        return a.parent == b.parent && a.parentFace == b.parentFace && a.childFace == b.childFace &&
               a.rotation == b.rotation;
    }
};

/// One module of the robot.
struct Module {
    QString id;    ///< unique, stable; used by connections and neurons
    QString name;  ///< free text for people
    std::array<double, kJointCount> joints{{0, 0, 0}};  ///< J0, J1, J2 positions [deg]
    std::optional<Connection> connection;               ///< empty for the root module

    friend bool operator==(const Module& a, const Module& b) {
        return a.id == b.id && a.name == b.name && a.joints == b.joints &&
               a.connection == b.connection;
    }
};

/// Pose of the root module's part P0: position [m] and roll, pitch, yaw [deg]
/// (orientation Rz(yaw) * Ry(pitch) * Rx(roll)).
struct RootPose {
    double x = 0, y = 0, z = 0;
    double roll = 0, pitch = 0, yaw = 0;

    Eigen::Isometry3d toIsometry() const;
    /// The pose of a rigid transform (the inverse of toIsometry(), angles in degrees).
    static RootPose fromIsometry(const Eigen::Isometry3d& t);
    friend bool operator==(const RootPose& a, const RootPose& b) {
        return a.x == b.x && a.y == b.y && a.z == b.z && a.roll == b.roll && a.pitch == b.pitch &&
               a.yaw == b.yaw;
    }
};

/// The outcome of an edit: done, or refused with a reason a user can read.
class EditResult {
public:
    static EditResult done() { return EditResult(QString(), QString()); }
    /// subject: the id of the module or neuron the refusal is about, when there is one.
    static EditResult refused(const QString& reason, const QString& subject = QString()) {
        return EditResult(reason, subject);
    }
    bool ok() const { return reason_.isEmpty(); }
    const QString& reason() const { return reason_; }
    const QString& subject() const { return subject_; }

private:
    EditResult(const QString& reason, const QString& subject)
        : reason_(reason), subject_(subject) {}
    QString reason_;
    QString subject_;
};

/// A robot: a tree of modules. Robots are trees: every edit keeps them so, and the nesting
/// of the file format cannot express a loop, so closing a loop is refused by construction.
/// Modules are kept in an order where a parent always comes before its children.
class RobotDesign {
public:
    /// A design with one root module called id.
    explicit RobotDesign(const QString& rootId = QStringLiteral("m0"));

    const std::vector<Module>& modules() const { return modules_; }
    int moduleCount() const { return static_cast<int>(modules_.size()); }
    /// Index of the module with this id, or -1.
    int indexOf(const QString& id) const;
    const Module* module(const QString& id) const;
    /// Index of the parent of module i, or -1 for the root.
    int parentIndex(int i) const;
    /// Indices of the children of module i, in order.
    std::vector<int> children(int i) const;
    /// Module i and all modules below it.
    std::vector<int> subtree(int i) const;
    /// Id of the module attached at face of module id, or empty when the face is free.
    QString moduleAtFace(const QString& id, Face face) const;
    /// Whether the face of module id carries no connection (to a parent or a child).
    bool isFaceFree(const QString& id, Face face) const;
    /// A fresh module id: prefix followed by the smallest unused number.
    QString uniqueId(const QString& prefix = QStringLiteral("m")) const;

    const RootPose& rootPose() const { return rootPose_; }
    const cpg::NetworkSpec& network() const { return network_; }
    cpg::NetworkSpec& network() { return network_; }

    // editing operations: each checks the result and refuses what would be invalid

    /// Attaches a new module newId at parentFace of parent, by its face childFace.
    EditResult addModule(const QString& parent, Face parentFace, const QString& newId,
                         Face childFace, int rotation, const QString& name = QString());
    /// Removes module id and its subtree, with their neurons and the links to them.
    /// The root cannot be removed.
    EditResult removeModule(const QString& id);
    /// Changes the rotation (0..3 quarter turns) of the connection of module id.
    EditResult setRotation(const QString& id, int rotation);
    /// Sets joint 0..2 of module id to degrees.
    EditResult setJoint(const QString& id, int joint, double degrees);
    /// Sets all three joints of module id.
    EditResult setJoints(const QString& id, const std::array<double, kJointCount>& degrees);
    EditResult setRootPose(const RootPose& pose);
    EditResult renameModule(const QString& id, const QString& name);
    /// Replaces the CPG network description (checked against the modules).
    EditResult setNetwork(const cpg::NetworkSpec& network);

    /// Checks the whole design: unique ids, existing parents, faces used once, valid
    /// rotations, finite joints, no two modules in the same space, neurons on existing
    /// joints. Returns the first problem found.
    EditResult check() const;

    /// The first pair of modules (by index, first < second) whose cubes share space, if any.
    std::optional<std::pair<int, int>> findOverlap() const;

    /// Builds a design from a complete module list (parents first); checks it. On failure
    /// *error is the reason and *subject the id of the module or neuron it is about.
    static std::optional<RobotDesign> fromModules(std::vector<Module> modules, const RootPose& pose,
                                                  const cpg::NetworkSpec& network, QString* error,
                                                  QString* subject = nullptr);

    friend bool operator==(const RobotDesign& a, const RobotDesign& b) {
        return a.modules_ == b.modules_ && a.rootPose_ == b.rootPose_ && a.network_ == b.network_;
    }

private:
    EditResult checkOverlap() const;
    EditResult checkNetwork(const cpg::NetworkSpec& network) const;

    std::vector<Module> modules_;
    RootPose rootPose_;
    cpg::NetworkSpec network_;
};

/// Minimum distance between the centres of two cubes of different modules [m]; closer than
/// this they share space. Cubes of touching modules sit exactly kEdge apart.
constexpr double kOverlapDistance = kEdge * (1 - 1e-6);

}  // namespace roombots::model
