// MJCF writer: floor, nested bodies with hinges, position actuators for the servos.
#include "sim/export/exporters.h"

#include <QXmlStreamWriter>
#include <functional>
#include <set>

namespace roombots::sim {

namespace {

QString num(double v) {
    return QString::number(v, 'g', 12);
}

QString vec(const Eigen::Vector3d& v) {
    return num(v.x()) + QLatin1Char(' ') + num(v.y()) + QLatin1Char(' ') + num(v.z());
}

QString quat(const Eigen::Matrix3d& r) {
    const Eigen::Quaterniond q(r);
    return num(q.w()) + QLatin1Char(' ') + num(q.x()) + QLatin1Char(' ') + num(q.y()) +
           QLatin1Char(' ') + num(q.z());
}

}  // namespace

QByteArray exportMjcf(const model::RobotConfig& config) {
    const model::RobotDesign& design = config.design;
    const model::ServoSettings& servo = config.servo;
    const PhysicsModel pm = PhysicsModel::build(design);
    const BodyTree tree = bodyTree(pm);
    // the P velocity servo (v = kp e, |v| <= vmax, torque <= T) as a stiff velocity loop:
    // torque = kv (kp e - qdot) with kv = T / vmax, i.e. a position actuator of gain kp kv
    // clamped to T plus joint damping kv
    const double kv = servo.maxTorque / servo.maxSpeed;

    QByteArray bytes;
    QXmlStreamWriter xml(&bytes);
    xml.setAutoFormatting(true);
    xml.setAutoFormattingIndent(2);
    xml.writeStartDocument();
    xml.writeComment(
        QStringLiteral(
            " Roombots robot '%1' exported by Roombots Studio (format mjcf).\n"
            "     Units: metres, radians, kilograms, seconds. A body per rigid body of the "
            "simulation\n"
            "     (parts fused across connections), its frame at its centre of mass with axes "
            "along\n"
            "     the world's in the design's posture; the root body (a centre of the body tree) "
            "is\n"
            "     free. Hinge qpos is the Roombots joint angle (ref = the design's angle). Part\n"
            "     geometry: the convex hull of points sampled on each part's surface (the part is\n"
            "     convex); mass and inertia are the exact ones of the parts.\n"
            "     Servos: the Roombots P servo (velocity = kp (target - angle), at most "
            "max_speed,\n"
            "     torque at most max_torque) becomes torque = kv (kp (target - angle) - "
            "velocity),\n"
            "     kv = max_torque / max_speed = %2 N m s/rad: a position actuator with gain kp kv "
            "and\n"
            "     forcerange +-max_torque, and joint damping kv. MJCF cannot express the speed "
            "limit\n"
            "     itself (the damping only makes max_speed the speed at which the actuator\n"
            "     saturates), the integral and derivative terms of a PID servo, nor a torque "
            "limit\n"
            "     that covers the damping too. Contact softness is MuJoCo's default, not the\n"
            "     configuration's spring and damper. ")
            .arg(config.name)
            .arg(num(kv)));
    xml.writeStartElement(QStringLiteral("mujoco"));
    xml.writeAttribute(QStringLiteral("model"),
                       config.name.isEmpty() ? QStringLiteral("roombots") : config.name);
    xml.writeEmptyElement(QStringLiteral("compiler"));
    xml.writeAttribute(QStringLiteral("angle"), QStringLiteral("radian"));
    xml.writeEmptyElement(QStringLiteral("option"));
    xml.writeAttribute(QStringLiteral("timestep"), num(config.simulation.timeStep));
    xml.writeAttribute(QStringLiteral("gravity"),
                       QStringLiteral("0 0 ") + num(-config.simulation.gravity));
    xml.writeStartElement(QStringLiteral("default"));
    xml.writeEmptyElement(QStringLiteral("geom"));
    xml.writeAttribute(QStringLiteral("friction"),
                       num(config.simulation.friction) + QStringLiteral(" 0.005 0.0001"));
    xml.writeEndElement();  // default

    // one convex mesh per part kind, in the module's rest frame
    xml.writeStartElement(QStringLiteral("asset"));
    for (int k = 0; k < model::kPartCount; ++k) {
        QStringList coords;
        for (const Eigen::Vector3d& p : partHullPoints(k))
            coords << vec(p);
        xml.writeEmptyElement(QStringLiteral("mesh"));
        xml.writeAttribute(QStringLiteral("name"), QStringLiteral("part%1").arg(k));
        xml.writeAttribute(QStringLiteral("vertex"), coords.join(QLatin1Char(' ')));
    }
    xml.writeEndElement();  // asset

    xml.writeStartElement(QStringLiteral("worldbody"));
    xml.writeEmptyElement(QStringLiteral("light"));
    xml.writeAttribute(QStringLiteral("pos"), QStringLiteral("0 0 3"));
    xml.writeAttribute(QStringLiteral("dir"), QStringLiteral("0 0 -1"));
    xml.writeAttribute(QStringLiteral("directional"), QStringLiteral("true"));
    xml.writeEmptyElement(QStringLiteral("geom"));
    xml.writeAttribute(QStringLiteral("name"), QStringLiteral("floor"));
    xml.writeAttribute(QStringLiteral("type"), QStringLiteral("plane"));
    xml.writeAttribute(QStringLiteral("size"), QStringLiteral("0 0 0.05"));
    xml.writeAttribute(QStringLiteral("rgba"), QStringLiteral("0.8 0.8 0.8 1"));

    // the bodies, nested along the tree
    std::function<void(int)> writeBody = [&](int b) {
        const BodyModel& body = pm.bodies[static_cast<size_t>(b)];
        const int parent = tree.parent[static_cast<size_t>(b)];
        const Eigen::Vector3d com = body.initialPose.translation();
        xml.writeStartElement(QStringLiteral("body"));
        xml.writeAttribute(QStringLiteral("name"), QStringLiteral("body%1").arg(b));
        xml.writeAttribute(
            QStringLiteral("pos"),
            vec(parent < 0
                    ? com
                    : Eigen::Vector3d(
                          com - pm.bodies[static_cast<size_t>(parent)].initialPose.translation())));
        if (parent < 0) {
            xml.writeEmptyElement(QStringLiteral("freejoint"));
            xml.writeAttribute(QStringLiteral("name"), QStringLiteral("root"));
        } else {
            const int j = tree.joint[static_cast<size_t>(b)];
            const JointModel& jm = pm.joints[static_cast<size_t>(j)];
            xml.writeEmptyElement(QStringLiteral("joint"));
            xml.writeAttribute(QStringLiteral("name"),
                               exportJointName(design, jm.module, jm.joint));
            xml.writeAttribute(QStringLiteral("type"), QStringLiteral("hinge"));
            xml.writeAttribute(QStringLiteral("pos"), vec(jm.anchor - com));
            xml.writeAttribute(QStringLiteral("axis"), vec(treeJointAxis(pm, tree, j)));
            xml.writeAttribute(QStringLiteral("ref"), num(jm.initialAngle));
            xml.writeAttribute(QStringLiteral("damping"), num(kv));
        }
        xml.writeEmptyElement(QStringLiteral("inertial"));
        xml.writeAttribute(QStringLiteral("pos"), QStringLiteral("0 0 0"));
        xml.writeAttribute(QStringLiteral("mass"), num(body.mass));
        const Eigen::Matrix3d& i = body.inertia;
        xml.writeAttribute(QStringLiteral("fullinertia"),
                           QStringLiteral("%1 %2 %3 %4 %5 %6")
                               .arg(num(i(0, 0)), num(i(1, 1)), num(i(2, 2)), num(i(0, 1)),
                                    num(i(0, 2)), num(i(1, 2))));
        for (const PartRef& ref : body.parts) {
            xml.writeEmptyElement(QStringLiteral("geom"));
            xml.writeAttribute(QStringLiteral("name"),
                               QStringLiteral("%1.P%2")
                                   .arg(design.modules()[static_cast<size_t>(ref.module)].id)
                                   .arg(ref.part));
            xml.writeAttribute(QStringLiteral("type"), QStringLiteral("mesh"));
            xml.writeAttribute(QStringLiteral("mesh"), QStringLiteral("part%1").arg(ref.part));
            xml.writeAttribute(QStringLiteral("pos"), vec(ref.offset.translation()));
            xml.writeAttribute(QStringLiteral("quat"), quat(ref.offset.linear()));
            xml.writeAttribute(QStringLiteral("rgba"), ref.part < 2
                                                           ? QStringLiteral("0.9 0.5 0.1 1")
                                                           : QStringLiteral("0.2 0.4 0.8 1"));
        }
        for (int c : tree.children[static_cast<size_t>(b)])
            writeBody(c);
        xml.writeEndElement();  // body
    };
    writeBody(tree.root);
    xml.writeEndElement();  // worldbody

    // parts of one module never collide (as in the simulation); parent-child pairs are
    // already excluded by MuJoCo
    std::set<std::pair<int, int>> excluded;
    for (const BodyModel& a : pm.bodies)
        for (const PartRef& ra : a.parts)
            for (int k = 0; k < model::kPartCount; ++k) {
                const int x = pm.bodyOf(ra.module, ra.part), y = pm.bodyOf(ra.module, k);
                if (x != y && tree.parent[static_cast<size_t>(x)] != y &&
                    tree.parent[static_cast<size_t>(y)] != x)
                    excluded.insert({std::min(x, y), std::max(x, y)});
            }
    if (!excluded.empty()) {
        xml.writeStartElement(QStringLiteral("contact"));
        for (const auto& [x, y] : excluded) {
            xml.writeEmptyElement(QStringLiteral("exclude"));
            xml.writeAttribute(QStringLiteral("body1"), QStringLiteral("body%1").arg(x));
            xml.writeAttribute(QStringLiteral("body2"), QStringLiteral("body%1").arg(y));
        }
        xml.writeEndElement();  // contact
    }

    // a position servo per Roombots joint, in joint order (3 * module + joint)
    xml.writeStartElement(QStringLiteral("actuator"));
    for (const JointModel& jm : pm.joints) {
        xml.writeEmptyElement(QStringLiteral("position"));
        const QString name = exportJointName(design, jm.module, jm.joint);
        xml.writeAttribute(QStringLiteral("name"), name);
        xml.writeAttribute(QStringLiteral("joint"), name);
        xml.writeAttribute(QStringLiteral("kp"), num(servo.kp * kv));
        xml.writeAttribute(QStringLiteral("forcelimited"), QStringLiteral("true"));
        xml.writeAttribute(QStringLiteral("forcerange"),
                           num(-servo.maxTorque) + QLatin1Char(' ') + num(servo.maxTorque));
    }
    xml.writeEndElement();  // actuator
    xml.writeEndElement();  // mujoco
    xml.writeEndDocument();
    return bytes;
}

}  // namespace roombots::sim
