#include "core/model/robot_design.h"

#include "core/model/kinematics.h"

#include <QSet>
#include <cmath>

namespace roombots::model {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

QString describe(const Module& m) {
    return QStringLiteral("module '%1'").arg(m.id);
}

}  // namespace

Eigen::Isometry3d RootPose::toIsometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z);
    t.linear() = (Eigen::AngleAxisd(yaw * kDegToRad, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch * kDegToRad, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll * kDegToRad, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return t;
}

RootPose RootPose::fromIsometry(const Eigen::Isometry3d& t) {
    // R = Rz(yaw) Ry(pitch) Rx(roll)
    const Eigen::Matrix3d r = t.linear();
    RootPose p;
    p.x = t.translation().x();
    p.y = t.translation().y();
    p.z = t.translation().z();
    const double cosPitch = std::hypot(r(0, 0), r(1, 0));
    p.pitch = std::atan2(-r(2, 0), cosPitch) / kDegToRad;
    if (cosPitch > 1e-9) {
        p.roll = std::atan2(r(2, 1), r(2, 2)) / kDegToRad;
        p.yaw = std::atan2(r(1, 0), r(0, 0)) / kDegToRad;
    } else {
        // pitch +-90 degrees: only roll - yaw (or roll + yaw) is defined; yaw 0
        p.roll = std::atan2(-r(1, 2), r(1, 1)) / kDegToRad;
        p.yaw = 0;
    }
    return p;
}

RobotDesign::RobotDesign(const QString& rootId) {
    Module root;
    root.id = rootId;
    modules_.push_back(root);
}

int RobotDesign::indexOf(const QString& id) const {
    for (size_t i = 0; i < modules_.size(); ++i)
        if (modules_[i].id == id)
            return static_cast<int>(i);
    return -1;
}

const Module* RobotDesign::module(const QString& id) const {
    const int i = indexOf(id);
    return i < 0 ? nullptr : &modules_[static_cast<size_t>(i)];
}

int RobotDesign::parentIndex(int i) const {
    const Module& m = modules_.at(static_cast<size_t>(i));
    return m.connection ? indexOf(m.connection->parent) : -1;
}

std::vector<int> RobotDesign::children(int i) const {
    std::vector<int> result;
    const QString& id = modules_.at(static_cast<size_t>(i)).id;
    for (size_t k = 0; k < modules_.size(); ++k)
        if (modules_[k].connection && modules_[k].connection->parent == id)
            result.push_back(static_cast<int>(k));
    return result;
}

std::vector<int> RobotDesign::subtree(int i) const {
    std::vector<int> result{i};
    for (size_t k = 0; k < result.size(); ++k)
        for (int c : children(result[k]))
            result.push_back(c);
    return result;
}

QString RobotDesign::moduleAtFace(const QString& id, Face face) const {
    const Module* m = module(id);
    if (!m)
        return QString();
    if (m->connection && m->connection->childFace == face)
        return m->connection->parent;
    for (const Module& other : modules_)
        if (other.connection && other.connection->parent == id &&
            other.connection->parentFace == face)
            return other.id;
    return QString();
}

bool RobotDesign::isFaceFree(const QString& id, Face face) const {
    return module(id) && moduleAtFace(id, face).isEmpty();
}

QString RobotDesign::uniqueId(const QString& prefix) const {
    for (int n = 0;; ++n) {
        const QString id = prefix + QString::number(n);
        if (indexOf(id) < 0)
            return id;
    }
}

EditResult RobotDesign::addModule(const QString& parent, Face parentFace, const QString& newId,
                                  Face childFace, int rotation, const QString& name) {
    if (indexOf(parent) < 0)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(parent));
    if (newId.isEmpty() || indexOf(newId) >= 0)
        return EditResult::refused(
            QStringLiteral("module id '%1' is empty or already used").arg(newId));
    if (rotation < 0 || rotation > 3)
        return EditResult::refused(QStringLiteral("rotation must be 0, 90, 180 or 270 degrees"));
    const QString occupant = moduleAtFace(parent, parentFace);
    if (!occupant.isEmpty())
        return EditResult::refused(
            QStringLiteral("face %1 of module '%2' is already used by module '%3'")
                .arg(faceName(parentFace), parent, occupant));
    RobotDesign next = *this;
    Module m;
    m.id = newId;
    m.name = name;
    m.connection = Connection{parent, parentFace, childFace, rotation};
    next.modules_.push_back(m);
    const EditResult overlap = next.checkOverlap();
    if (!overlap.ok())
        return overlap;
    *this = std::move(next);
    return EditResult::done();
}

EditResult RobotDesign::removeModule(const QString& id) {
    const int i = indexOf(id);
    if (i < 0)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(id));
    if (!modules_[static_cast<size_t>(i)].connection)
        return EditResult::refused(QStringLiteral("the root module cannot be removed"));
    QSet<QString> removed;
    for (int k : subtree(i))
        removed.insert(modules_[static_cast<size_t>(k)].id);
    std::vector<Module> kept;
    for (const Module& m : modules_)
        if (!removed.contains(m.id))
            kept.push_back(m);
    modules_ = std::move(kept);
    // drop the neurons of removed modules and every link from them
    QSet<QString> removedNeurons;
    std::vector<cpg::NeuronSpec> neurons;
    for (const cpg::NeuronSpec& n : network_.neurons) {
        if (removed.contains(n.module))
            removedNeurons.insert(n.id);
        else
            neurons.push_back(n);
    }
    for (cpg::NeuronSpec& n : neurons) {
        std::vector<cpg::LinkSpec> links;
        for (const cpg::LinkSpec& l : n.links)
            if (!removedNeurons.contains(l.from))
                links.push_back(l);
        n.links = std::move(links);
    }
    network_.neurons = std::move(neurons);
    return EditResult::done();
}

EditResult RobotDesign::setRotation(const QString& id, int rotation) {
    const int i = indexOf(id);
    if (i < 0)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(id));
    if (!modules_[static_cast<size_t>(i)].connection)
        return EditResult::refused(QStringLiteral("the root module has no connection to rotate"));
    if (rotation < 0 || rotation > 3)
        return EditResult::refused(QStringLiteral("rotation must be 0, 90, 180 or 270 degrees"));
    RobotDesign next = *this;
    next.modules_[static_cast<size_t>(i)].connection->rotation = rotation;
    const EditResult overlap = next.checkOverlap();
    if (!overlap.ok())
        return overlap;
    *this = std::move(next);
    return EditResult::done();
}

EditResult RobotDesign::setJoint(const QString& id, int joint, double degrees) {
    const Module* m = module(id);
    if (!m)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(id));
    if (joint < 0 || joint >= kJointCount)
        return EditResult::refused(QStringLiteral("joint must be 0, 1 or 2, got %1").arg(joint));
    std::array<double, kJointCount> joints = m->joints;
    joints[static_cast<size_t>(joint)] = degrees;
    return setJoints(id, joints);
}

EditResult RobotDesign::setJoints(const QString& id,
                                  const std::array<double, kJointCount>& degrees) {
    const int i = indexOf(id);
    if (i < 0)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(id));
    for (double d : degrees)
        if (!std::isfinite(d) || std::abs(d) > 1e6)
            return EditResult::refused(
                QStringLiteral("joint positions must be finite numbers of degrees"));
    RobotDesign next = *this;
    next.modules_[static_cast<size_t>(i)].joints = degrees;
    const EditResult overlap = next.checkOverlap();
    if (!overlap.ok())
        return overlap;
    *this = std::move(next);
    return EditResult::done();
}

EditResult RobotDesign::setRootPose(const RootPose& pose) {
    for (double v : {pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw})
        if (!std::isfinite(v) || std::abs(v) > 1e6)
            return EditResult::refused(QStringLiteral("the root pose must be finite"));
    rootPose_ = pose;
    return EditResult::done();
}

EditResult RobotDesign::renameModule(const QString& id, const QString& name) {
    const int i = indexOf(id);
    if (i < 0)
        return EditResult::refused(QStringLiteral("there is no module '%1'").arg(id));
    modules_[static_cast<size_t>(i)].name = name;
    return EditResult::done();
}

EditResult RobotDesign::setNetwork(const cpg::NetworkSpec& network) {
    const EditResult r = checkNetwork(network);
    if (r.ok())
        network_ = network;
    return r;
}

std::optional<std::pair<int, int>> RobotDesign::findOverlap() const {
    const std::vector<PartPoses> poses = forwardKinematics(*this);
    std::vector<std::array<Eigen::Vector3d, 2>> cubes;
    cubes.reserve(poses.size());
    for (const PartPoses& p : poses)
        cubes.push_back(cubeCentres(p));
    for (size_t i = 0; i < cubes.size(); ++i)
        for (size_t j = i + 1; j < cubes.size(); ++j)
            for (const auto& a : cubes[i])
                for (const auto& b : cubes[j])
                    if ((a - b).norm() < kOverlapDistance)
                        return std::make_pair(static_cast<int>(i), static_cast<int>(j));
    return std::nullopt;
}

EditResult RobotDesign::checkOverlap() const {
    if (const auto pair = findOverlap())
        return EditResult::refused(
            QStringLiteral("modules '%1' and '%2' would occupy the same space")
                .arg(modules_[static_cast<size_t>(pair->first)].id,
                     modules_[static_cast<size_t>(pair->second)].id),
            modules_[static_cast<size_t>(pair->second)].id);
    return EditResult::done();
}

EditResult RobotDesign::checkNetwork(const cpg::NetworkSpec& network) const {
    QSet<QString> ids;
    QSet<QPair<QString, int>> joints;
    for (const cpg::NeuronSpec& n : network.neurons) {
        if (n.id.isEmpty() || ids.contains(n.id))
            return EditResult::refused(
                QStringLiteral("neuron id '%1' is empty or used twice").arg(n.id), n.id);
        ids.insert(n.id);
        if (indexOf(n.module) < 0)
            return EditResult::refused(
                QStringLiteral("neuron '%1' drives a joint of unknown module '%2'")
                    .arg(n.id, n.module),
                n.id);
        if (n.joint < 0 || n.joint >= kJointCount)
            return EditResult::refused(
                QStringLiteral("neuron '%1': joint must be 0, 1 or 2").arg(n.id), n.id);
        if (joints.contains({n.module, n.joint}))
            return EditResult::refused(
                QStringLiteral("neuron '%1': joint %2 of module '%3' already has a neuron")
                    .arg(n.id)
                    .arg(n.joint)
                    .arg(n.module),
                n.id);
        joints.insert({n.module, n.joint});
    }
    for (const cpg::NeuronSpec& n : network.neurons)
        for (const cpg::LinkSpec& l : n.links)
            if (!ids.contains(l.from))
                return EditResult::refused(
                    QStringLiteral("neuron '%1' has a link from unknown neuron '%2'")
                        .arg(n.id, l.from),
                    n.id);
    return EditResult::done();
}

EditResult RobotDesign::check() const {
    QSet<QString> seen;
    QSet<QPair<QString, int>> usedFaces;
    for (size_t i = 0; i < modules_.size(); ++i) {
        const Module& m = modules_[i];
        if (m.id.isEmpty() || seen.contains(m.id))
            return EditResult::refused(
                QStringLiteral("module id '%1' is empty or used twice").arg(m.id), m.id);
        for (double d : m.joints)
            if (!std::isfinite(d) || std::abs(d) > 1e6)
                return EditResult::refused(
                    describe(m) + QStringLiteral(": joint positions must be finite"), m.id);
        if (i == 0 && m.connection)
            return EditResult::refused(
                describe(m) + QStringLiteral(": the first module must be the root"), m.id);
        if (i > 0) {
            if (!m.connection)
                return EditResult::refused(
                    describe(m) + QStringLiteral(": only the root has no connection"), m.id);
            const Connection& c = *m.connection;
            if (!seen.contains(c.parent))
                return EditResult::refused(
                    describe(m) +
                        QStringLiteral(": parent '%1' is unknown or comes later").arg(c.parent),
                    m.id);
            if (c.rotation < 0 || c.rotation > 3)
                return EditResult::refused(
                    describe(m) + QStringLiteral(": rotation must be 0, 90, 180 or 270"), m.id);
            const QPair<QString, int> parentFace{c.parent, static_cast<int>(c.parentFace)};
            if (usedFaces.contains(parentFace))
                return EditResult::refused(
                    describe(m) + QStringLiteral(": face %1 of module '%2' is already used")
                                      .arg(faceName(c.parentFace), c.parent),
                    m.id);
            usedFaces.insert(parentFace);
            usedFaces.insert({m.id, static_cast<int>(c.childFace)});
        }
        seen.insert(m.id);
    }
    const EditResult overlap = checkOverlap();
    if (!overlap.ok())
        return overlap;
    return checkNetwork(network_);
}

std::optional<RobotDesign> RobotDesign::fromModules(std::vector<Module> modules,
                                                    const RootPose& pose,
                                                    const cpg::NetworkSpec& network, QString* error,
                                                    QString* subject) {
    RobotDesign d;
    d.modules_ = std::move(modules);
    d.rootPose_ = pose;
    d.network_ = network;
    if (d.modules_.empty()) {
        if (error)
            *error = QStringLiteral("a robot needs at least one module");
        return std::nullopt;
    }
    const EditResult r = d.check();
    if (!r.ok()) {
        if (error)
            *error = r.reason();
        if (subject)
            *subject = r.subject();
        return std::nullopt;
    }
    return d;
}

}  // namespace roombots::model
