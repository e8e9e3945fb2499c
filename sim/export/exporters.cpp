#include "sim/export/exporters.h"

#include "core/util/error.h"

#include <cmath>
#include <limits>

namespace roombots::sim {

QStringList exportFormatNames() {
    return {QStringLiteral("wbt"), QStringLiteral("urdf"), QStringLiteral("mjcf")};
}

QString exportFileSuffix(ExportFormat format) {
    switch (format) {
        case ExportFormat::Webots:
            return QStringLiteral("wbt");
        case ExportFormat::Urdf:
            return QStringLiteral("urdf");
        case ExportFormat::Mjcf:
            break;
    }
    return QStringLiteral("xml");
}

std::optional<ExportFormat> exportFormatFromName(const QString& name) {
    if (name == QLatin1String("wbt"))
        return ExportFormat::Webots;
    if (name == QLatin1String("urdf"))
        return ExportFormat::Urdf;
    if (name == QLatin1String("mjcf"))
        return ExportFormat::Mjcf;
    return std::nullopt;
}

QByteArray exportRobot(const model::RobotConfig& config, ExportFormat format) {
    // only a valid design has a well-defined body grouping
    const model::EditResult check = config.design.check();
    if (!check.ok())
        throw Error(QStringLiteral("cannot export: %1").arg(check.reason()));
    switch (format) {
        case ExportFormat::Webots:
            return exportWebots(config);
        case ExportFormat::Urdf:
            return exportUrdf(config);
        case ExportFormat::Mjcf:
            break;
    }
    return exportMjcf(config);
}

QByteArray exportRobot(const model::RobotConfig& config, const QString& format) {
    const std::optional<ExportFormat> f = exportFormatFromName(format);
    if (!f)
        throw Error(QStringLiteral("unknown export format '%1' (known: %2)")
                        .arg(format, exportFormatNames().join(QStringLiteral(", "))));
    return exportRobot(config, *f);
}

BodyTree bodyTree(const PhysicsModel& model) {
    const int n = static_cast<int>(model.bodies.size());
    // adjacency: the joints touching each body
    std::vector<std::vector<int>> touching(static_cast<size_t>(n));
    for (size_t j = 0; j < model.joints.size(); ++j) {
        if (!model.isHinge(j))
            continue;  // rigid: its sides are one body
        const JointModel& jm = model.joints[j];
        touching[static_cast<size_t>(jm.body1)].push_back(static_cast<int>(j));
        touching[static_cast<size_t>(jm.body2)].push_back(static_cast<int>(j));
    }
    // breadth-first search from a root; returns the depth of the tree or -1 if not a tree
    auto grow = [&](int root, BodyTree& t) {
        t = BodyTree();
        t.root = root;
        t.parent.assign(static_cast<size_t>(n), -1);
        t.joint.assign(static_cast<size_t>(n), -1);
        t.reversed.assign(static_cast<size_t>(n), false);
        t.children.assign(static_cast<size_t>(n), {});
        std::vector<int> depth(static_cast<size_t>(n), -1);
        depth[static_cast<size_t>(root)] = 0;
        t.order.push_back(root);
        int deepest = 0;
        for (size_t q = 0; q < t.order.size(); ++q) {
            const int b = t.order[q];
            for (int j : touching[static_cast<size_t>(b)]) {
                if (j == t.joint[static_cast<size_t>(b)])
                    continue;
                const JointModel& jm = model.joints[static_cast<size_t>(j)];
                const int other = jm.body1 == b ? jm.body2 : jm.body1;
                if (other == b || depth[static_cast<size_t>(other)] >= 0)
                    return -1;  // a loop
                depth[static_cast<size_t>(other)] = depth[static_cast<size_t>(b)] + 1;
                deepest = std::max(deepest, depth[static_cast<size_t>(other)]);
                t.parent[static_cast<size_t>(other)] = b;
                t.joint[static_cast<size_t>(other)] = j;
                t.reversed[static_cast<size_t>(other)] = jm.body1 == other;
                t.children[static_cast<size_t>(b)].push_back(other);
                t.order.push_back(other);
            }
        }
        return static_cast<int>(t.order.size()) == n ? deepest : -1;
    };
    // the root of least depth, the first one on a tie
    BodyTree best, trial;
    int bestDepth = std::numeric_limits<int>::max();
    for (int r = 0; r < n; ++r) {
        const int d = grow(r, trial);
        if (d < 0)
            throw Error(
                QStringLiteral("cannot export: the bodies of the robot do not form a tree"));
        if (d < bestDepth) {
            bestDepth = d;
            best = trial;
        }
    }
    if (n == 0)
        throw Error(QStringLiteral("cannot export: the robot has no bodies"));
    return best;
}

Eigen::Vector3d treeJointAxis(const PhysicsModel& model, const BodyTree& tree, int j) {
    const JointModel& jm = model.joints[static_cast<size_t>(j)];
    // body2 turns about +axis relative to body1, so body1 about -axis relative to body2
    const bool reversed = tree.joint[static_cast<size_t>(jm.body1)] == j;
    return reversed ? Eigen::Vector3d(-jm.axis) : Eigen::Vector3d(jm.axis);
}

std::vector<Eigen::Vector3d> partHullPoints(int part) {
    const model::PartShape& s = model::partShape(part);
    const double rho = model::kSphereRadius, h = model::kHalfEdge;
    auto inside = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d d = p - s.centre;
        if (d.dot(s.cut) < -1e-12)
            return false;
        for (const Eigen::Vector3d& f : s.faceNormals)
            if (d.dot(f) > h + 1e-12)
                return false;
        return true;
    };
    std::vector<Eigen::Vector3d> points;
    // the spherical surface: a Fibonacci lattice of directions
    const int n = 400;
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
        const Eigen::Vector3d d(r * std::cos(golden * i), r * std::sin(golden * i), z);
        const Eigen::Vector3d p = s.centre + rho * d;
        if (inside(p))
            points.push_back(p);
    }
    // a circle of m points around centre c in the plane normal to axis
    auto circle = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& axis, double radius,
                      double recess) {
        const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
        const int m = 72;
        for (int i = 0; i < m; ++i) {
            const double t = 2 * M_PI * i / m;
            Eigen::Vector3d p = c + radius * (std::cos(t) * e1 + std::sin(t) * e2);
            if (i % (m / 3) != 0)
                p -= recess * axis;
            if (inside(p))
                points.push_back(p);
        }
    };
    // the rim of the cut disk and of the three face disks: the edges of the shape. A face disk
    // rests on the three rim points ODE's part geometry rests it on (120 degrees apart, from the
    // face normal's unitOrthogonal(); sim/part_geometry.cpp): the rest of its rim lies
    // kMjcfRimRecess inside the face, so that MuJoCo's plane-mesh collision, which takes the
    // deepest vertex and its neighbours below the plane, finds those three (a flat face of many
    // coplanar vertices gave it three arbitrary ones, at times all near one edge).
    circle(s.centre, s.cut, rho, 0);
    for (const Eigen::Vector3d& f : s.faceNormals)
        circle(s.centre + h * f, f, std::sqrt(rho * rho - h * h), kMjcfRimRecess);
    return points;
}

QString exportJointName(const model::RobotDesign& design, int module, int joint) {
    return QStringLiteral("%1.J%2")
        .arg(design.modules()[static_cast<size_t>(module)].id)
        .arg(joint);
}

}  // namespace roombots::sim
