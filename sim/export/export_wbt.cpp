// Webots world writer (the report's worldMaker): a floor and the robot, joints as HingeJoints.
#include "sim/export/exporters.h"

#include <functional>

namespace roombots::sim {

namespace {

QString num(double v) {
    return QString::number(v, 'g', 12);
}

QString vec(const Eigen::Vector3d& v) {
    return num(v.x()) + QLatin1Char(' ') + num(v.y()) + QLatin1Char(' ') + num(v.z());
}

// a VRML string literal
QString str(const QString& s) {
    QString e = s;
    e.replace(QLatin1Char('\\'), QStringLiteral("\\\\"))
        .replace(QLatin1Char('"'), QStringLiteral("\\\""));
    e.replace(QLatin1Char('\n'), QLatin1Char(' '));
    return QLatin1Char('"') + e + QLatin1Char('"');
}

// indented lines
class Lines {
public:
    Lines& operator()(const QString& line) {
        if (line.startsWith(QLatin1Char('}')) || line.startsWith(QLatin1Char(']')))
            --depth_;
        text_ += QString(2 * depth_, QLatin1Char(' ')) + line + QLatin1Char('\n');
        if (line.endsWith(QLatin1Char('{')) || line.endsWith(QLatin1Char('[')))
            ++depth_;
        return *this;
    }
    QByteArray bytes() const { return text_.toUtf8(); }

private:
    QString text_;
    int depth_ = 0;
};

}  // namespace

QByteArray exportWebots(const model::RobotConfig& config) {
    const model::RobotDesign& design = config.design;
    const PhysicsModel pm = PhysicsModel::build(design, {}, config.simulation.massScale);
    const BodyTree tree = bodyTree(pm);
    const Eigen::Vector3d rootCom =
        pm.bodies[static_cast<size_t>(tree.root)].initialPose.translation();
    Lines w;

    // header and world
    w(QStringLiteral("#VRML_SIM R2023b utf8"));
    w(QStringLiteral(
          "# Roombots robot %1 exported by Roombots Studio (format wbt, the worldMaker).")
          .arg(str(config.name)));
    w(
        QStringLiteral("# Units: metres, radians, kilograms. A Solid per rigid body (parts fused "
                       "across connections),"));
    w(QStringLiteral(
        "# its frame at the body's centre of mass, axes along the world's; a HingeJoint with a"));
    w(
        QStringLiteral("# RotationalMotor per Roombots joint, its position the Roombots angle. "
                       "Part geometry: the ball"));
    w(QStringLiteral("# of radius %1 m around each part's cube centre (the cube's inscribed ball); "
                     "mass and inertia")
          .arg(kExportPartRadius));
    w(QStringLiteral("# are those of the real parts. No external PROTO is used."));
    w(QString());
    w(QStringLiteral("WorldInfo {"));
    w(QStringLiteral("info ["));
    w(str(config.description.isEmpty() ? config.name : config.description));
    w(QStringLiteral("]"));
    w(QStringLiteral("title %1").arg(str(config.name)));
    w(QStringLiteral("basicTimeStep %1").arg(num(config.simulation.timeStep * 1000)));
    w(QStringLiteral("gravity %1").arg(num(config.simulation.gravity)));
    w(QStringLiteral("contactProperties ["));
    w(QStringLiteral("ContactProperties {"));
    w(QStringLiteral("coulombFriction ["));
    w(num(config.simulation.friction));
    w(QStringLiteral("]"));
    w(QStringLiteral("}"));
    w(QStringLiteral("]"));
    w(QStringLiteral("}"));
    // a camera behind and above the robot, looking along +x and slightly down
    w(QStringLiteral("Viewpoint {"));
    w(QStringLiteral("orientation 0 1 0 0.35"));
    w(QStringLiteral("position %1").arg(vec(rootCom + Eigen::Vector3d(-1.6, 0, 0.6))));
    w(QStringLiteral("}"));
    w(QStringLiteral("Background {"));
    w(QStringLiteral("skyColor ["));
    w(QStringLiteral("0.4 0.7 1"));
    w(QStringLiteral("]"));
    w(QStringLiteral("}"));
    w(QStringLiteral("DirectionalLight {"));
    w(QStringLiteral("direction -0.5 0.5 -1"));
    w(QStringLiteral("}"));
    w(QStringLiteral("Solid {"));
    w(QStringLiteral("name \"floor\""));
    w(QStringLiteral("children ["));
    w(QStringLiteral("Shape {"));
    w(QStringLiteral("appearance PBRAppearance {"));
    w(QStringLiteral("baseColor 0.8 0.8 0.8"));
    w(QStringLiteral("roughness 1"));
    w(QStringLiteral("metalness 0"));
    w(QStringLiteral("}"));
    w(QStringLiteral("geometry DEF FLOOR Plane {"));
    w(QStringLiteral("size 20 20"));
    w(QStringLiteral("}"));
    w(QStringLiteral("}"));
    w(QStringLiteral("]"));
    w(QStringLiteral("boundingObject USE FLOOR"));
    w(QStringLiteral("locked TRUE"));
    w(QStringLiteral("}"));

    // the fields of a body's Solid after its translation: parts, joints, bounds, physics
    std::function<void(int)> writeSolidFields = [&](int b) {
        const BodyModel& body = pm.bodies[static_cast<size_t>(b)];
        const Eigen::Vector3d com = body.initialPose.translation();
        w(QStringLiteral("name \"body%1\"").arg(b));
        w(QStringLiteral("children ["));
        for (const PartRef& ref : body.parts) {
            const Eigen::Vector3d c = ref.offset * model::partShape(ref.part).centre;
            w(QStringLiteral("Pose {"));
            w(QStringLiteral("translation %1").arg(vec(c)));
            w(QStringLiteral("children ["));
            w(QStringLiteral("Shape {"));
            w(QStringLiteral("appearance PBRAppearance {"));
            w(QStringLiteral("baseColor %1")
                  .arg(ref.part < 2 ? QStringLiteral("0.9 0.5 0.1")
                                    : QStringLiteral("0.2 0.4 0.8")));
            w(QStringLiteral("roughness 0.5"));
            w(QStringLiteral("metalness 0"));
            w(QStringLiteral("}"));
            w(QStringLiteral("geometry Sphere {"));
            w(QStringLiteral("radius %1").arg(num(kExportPartRadius)));
            w(QStringLiteral("subdivision 2"));
            w(QStringLiteral("}"));
            w(QStringLiteral("}"));
            w(QStringLiteral("]"));
            w(QStringLiteral("}"));
        }
        for (int c : tree.children[static_cast<size_t>(b)]) {
            const int j = tree.joint[static_cast<size_t>(c)];
            const JointModel& jm = pm.joints[static_cast<size_t>(j)];
            const QString name = exportJointName(design, jm.module, jm.joint);
            w(QStringLiteral("HingeJoint {"));
            w(QStringLiteral("jointParameters HingeJointParameters {"));
            w(QStringLiteral("position %1").arg(num(jm.initialAngle)));
            w(QStringLiteral("axis %1").arg(vec(treeJointAxis(pm, tree, j))));
            w(QStringLiteral("anchor %1").arg(vec(jm.anchor - com)));
            w(QStringLiteral("}"));
            w(QStringLiteral("device ["));
            w(QStringLiteral("RotationalMotor {"));
            w(QStringLiteral("name %1").arg(str(name)));
            w(QStringLiteral("maxVelocity %1").arg(num(config.servo.maxSpeed)));
            w(QStringLiteral("maxTorque %1").arg(num(config.servo.maxTorque)));
            w(QStringLiteral("}"));
            w(QStringLiteral("PositionSensor {"));
            w(QStringLiteral("name %1").arg(str(name + QStringLiteral(" sensor"))));
            w(QStringLiteral("}"));
            w(QStringLiteral("]"));
            w(QStringLiteral("endPoint Solid {"));
            w(QStringLiteral("translation %1")
                  .arg(vec(pm.bodies[static_cast<size_t>(c)].initialPose.translation() - com)));
            writeSolidFields(c);
            w(QStringLiteral("}"));
            w(QStringLiteral("}"));
        }
        w(QStringLiteral("]"));
        w(QStringLiteral("boundingObject Group {"));
        w(QStringLiteral("children ["));
        for (const PartRef& ref : body.parts) {
            w(QStringLiteral("Pose {"));
            w(QStringLiteral("translation %1")
                  .arg(vec(ref.offset * model::partShape(ref.part).centre)));
            w(QStringLiteral("children ["));
            w(QStringLiteral("Sphere {"));
            w(QStringLiteral("radius %1").arg(num(kExportPartRadius)));
            w(QStringLiteral("}"));
            w(QStringLiteral("]"));
            w(QStringLiteral("}"));
        }
        w(QStringLiteral("]"));
        w(QStringLiteral("}"));
        const Eigen::Matrix3d& i = body.inertia;
        w(QStringLiteral("physics Physics {"));
        w(QStringLiteral("density -1"));
        w(QStringLiteral("mass %1").arg(num(body.mass)));
        w(QStringLiteral("centerOfMass ["));
        w(QStringLiteral("0 0 0"));
        w(QStringLiteral("]"));
        w(QStringLiteral("inertiaMatrix ["));
        w(QStringLiteral("%1 %2 %3").arg(num(i(0, 0)), num(i(1, 1)), num(i(2, 2))));
        w(QStringLiteral("%1 %2 %3").arg(num(i(0, 1)), num(i(0, 2)), num(i(1, 2))));
        w(QStringLiteral("]"));
        w(QStringLiteral("}"));
    };

    // the robot: its root body is the Robot node itself
    w(QStringLiteral("Robot {"));
    w(QStringLiteral("translation %1").arg(vec(rootCom)));
    writeSolidFields(tree.root);
    w(QStringLiteral("controller \"<none>\""));
    w(QStringLiteral("}"));
    return w.bytes();
}

}  // namespace roombots::sim
