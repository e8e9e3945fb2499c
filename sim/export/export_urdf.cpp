// URDF writer: a link per rigid body, a continuous joint per Roombots joint.
#include "sim/export/exporters.h"

#include <QXmlStreamWriter>

namespace roombots::sim {

namespace {

QString num(double v) {
    return QString::number(v, 'g', 12);
}

QString vec(const Eigen::Vector3d& v) {
    return num(v.x()) + QLatin1Char(' ') + num(v.y()) + QLatin1Char(' ') + num(v.z());
}

}  // namespace

QByteArray exportUrdf(const model::RobotConfig& config) {
    const model::RobotDesign& design = config.design;
    const PhysicsModel pm = PhysicsModel::build(design, {}, config.simulation.massScale);
    const BodyTree tree = bodyTree(pm);
    // a URDF joint turns its child about an axis through the child link's origin: so a link's
    // frame sits on its joint's axis (at the anchor), the root's at its centre of mass
    std::vector<Eigen::Vector3d> origin(pm.bodies.size());
    for (size_t b = 0; b < pm.bodies.size(); ++b)
        origin[b] = tree.joint[b] < 0 ? pm.bodies[b].initialPose.translation()
                                      : pm.joints[static_cast<size_t>(tree.joint[b])].anchor;
    QByteArray bytes;
    QXmlStreamWriter xml(&bytes);
    xml.setAutoFormatting(true);
    xml.setAutoFormattingIndent(2);
    xml.writeStartDocument();
    xml.writeComment(
        QStringLiteral(" Roombots robot '%1' exported by Roombots Studio (format urdf).\n"
                       "     Units: metres, radians, kilograms, seconds. A link per rigid body "
                       "(parts fused across\n"
                       "     connections), its frame on the axis of the joint to its parent (the "
                       "root link's at its\n"
                       "     centre of mass), axes along the world's in the design's posture; the "
                       "root link is\n"
                       "     a centre of the body tree. Every joint is\n"
                       "     continuous; position 0 is the design's posture (each joint's Roombots "
                       "angle at 0\n"
                       "     is in a comment above it). Geometry is mesh-free: each part is "
                       "approximated by the\n"
                       "     ball of radius %2 m around its cube centre (the cube's inscribed "
                       "ball); mass and\n"
                       "     inertia are those of the real parts (truncated half-spheres). ")
            .arg(config.name)
            .arg(kExportPartRadius));
    xml.writeStartElement(QStringLiteral("robot"));
    xml.writeAttribute(QStringLiteral("name"),
                       config.name.isEmpty() ? QStringLiteral("roombots") : config.name);

    // the links, parents first
    for (int b : tree.order) {
        const BodyModel& body = pm.bodies[static_cast<size_t>(b)];
        xml.writeStartElement(QStringLiteral("link"));
        xml.writeAttribute(QStringLiteral("name"), QStringLiteral("body%1").arg(b));
        xml.writeStartElement(QStringLiteral("inertial"));
        xml.writeEmptyElement(QStringLiteral("origin"));
        const Eigen::Vector3d com = body.initialPose.translation() - origin[static_cast<size_t>(b)];
        xml.writeAttribute(QStringLiteral("xyz"), vec(com));
        xml.writeAttribute(QStringLiteral("rpy"), QStringLiteral("0 0 0"));
        xml.writeEmptyElement(QStringLiteral("mass"));
        xml.writeAttribute(QStringLiteral("value"), num(body.mass));
        xml.writeEmptyElement(QStringLiteral("inertia"));
        const Eigen::Matrix3d& i = body.inertia;
        xml.writeAttribute(QStringLiteral("ixx"), num(i(0, 0)));
        xml.writeAttribute(QStringLiteral("ixy"), num(i(0, 1)));
        xml.writeAttribute(QStringLiteral("ixz"), num(i(0, 2)));
        xml.writeAttribute(QStringLiteral("iyy"), num(i(1, 1)));
        xml.writeAttribute(QStringLiteral("iyz"), num(i(1, 2)));
        xml.writeAttribute(QStringLiteral("izz"), num(i(2, 2)));
        xml.writeEndElement();  // inertial
        // one ball per part, for the eye and for collisions
        for (const PartRef& ref : body.parts) {
            const Eigen::Vector3d c =
                body.initialPose * (ref.offset * model::partShape(ref.part).centre) -
                origin[static_cast<size_t>(b)];
            for (const QString& tag : {QStringLiteral("visual"), QStringLiteral("collision")}) {
                xml.writeStartElement(tag);
                xml.writeAttribute(QStringLiteral("name"),
                                   QStringLiteral("%1.P%2")
                                       .arg(design.modules()[static_cast<size_t>(ref.module)].id)
                                       .arg(ref.part));
                xml.writeEmptyElement(QStringLiteral("origin"));
                xml.writeAttribute(QStringLiteral("xyz"), vec(c));
                xml.writeAttribute(QStringLiteral("rpy"), QStringLiteral("0 0 0"));
                xml.writeStartElement(QStringLiteral("geometry"));
                xml.writeEmptyElement(QStringLiteral("sphere"));
                xml.writeAttribute(QStringLiteral("radius"), num(kExportPartRadius));
                xml.writeEndElement();  // geometry
                xml.writeEndElement();  // visual / collision
            }
        }
        xml.writeEndElement();  // link
    }

    // the joints, parent to child along the tree
    for (int b : tree.order) {
        const int j = tree.joint[static_cast<size_t>(b)];
        if (j < 0)
            continue;
        const JointModel& jm = pm.joints[static_cast<size_t>(j)];
        const int parent = tree.parent[static_cast<size_t>(b)];
        xml.writeComment(QStringLiteral(" Roombots angle at position 0: %1 rad%2 ")
                             .arg(num(jm.initialAngle))
                             .arg(tree.reversed[static_cast<size_t>(b)]
                                      ? QStringLiteral("; axis reversed (child on the P0 side)")
                                      : QString()));
        xml.writeStartElement(QStringLiteral("joint"));
        xml.writeAttribute(QStringLiteral("name"), exportJointName(design, jm.module, jm.joint));
        xml.writeAttribute(QStringLiteral("type"), QStringLiteral("continuous"));
        xml.writeEmptyElement(QStringLiteral("parent"));
        xml.writeAttribute(QStringLiteral("link"), QStringLiteral("body%1").arg(parent));
        xml.writeEmptyElement(QStringLiteral("child"));
        xml.writeAttribute(QStringLiteral("link"), QStringLiteral("body%1").arg(b));
        xml.writeEmptyElement(QStringLiteral("origin"));
        xml.writeAttribute(QStringLiteral("xyz"), vec(origin[static_cast<size_t>(b)] -
                                                      origin[static_cast<size_t>(parent)]));
        xml.writeAttribute(QStringLiteral("rpy"), QStringLiteral("0 0 0"));
        xml.writeEmptyElement(QStringLiteral("axis"));
        xml.writeAttribute(QStringLiteral("xyz"), vec(treeJointAxis(pm, tree, j)));
        xml.writeEmptyElement(QStringLiteral("limit"));
        xml.writeAttribute(QStringLiteral("effort"), num(config.servo.maxTorque));
        xml.writeAttribute(QStringLiteral("velocity"), num(config.servo.maxSpeed));
        xml.writeEndElement();  // joint
    }
    xml.writeEndElement();  // robot
    xml.writeEndDocument();
    return bytes;
}

}  // namespace roombots::sim
