// MJCF writer: the model the MuJoCo engine simulates (floor, nested bodies with hinges, part
// meshes and cube proxies, position actuators for the servos).
#include "sim/export/exporters.h"
#include "sim/mujoco_model.h"
#include "sim/simulation.h"

#include <QXmlStreamWriter>
#include <algorithm>
#include <functional>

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
    const MujocoContactMap contacts = mujocoContactParameters(config);
    return mjcfText(config, &contacts);
}

QByteArray mjcfText(const model::RobotConfig& config,
                    const std::map<QString, MujocoContact>* contacts) {
    const model::RobotDesign& design = config.design;
    const model::ServoSettings& servo = config.servo;
    const model::SimulationSettings& sim = config.simulation;
    const PhysicsModel pm = PhysicsModel::build(design, rigidJoints(config), sim.massScale);
    const BodyTree tree = bodyTree(pm);
    // a contact's solref and solimp: the mapped ones, or the file's spring and damper (direct
    // form) before the mapping
    auto contactOf = [&](const QString& name) {
        MujocoContact c{sim.contactStiffness, sim.contactDamping, kMujocoMaxImpedance};
        if (contacts) {
            const auto it = contacts->find(name);
            if (it != contacts->end())
                c = it->second;
        }
        return c;
    };
    auto solref = [](const MujocoContact& c) {
        return QStringLiteral("%1 %2").arg(num(-c.stiffness), num(-c.damping));
    };
    auto solimp = [](double d) { return QStringLiteral("%1 %1 0.001 0.5 2").arg(num(d)); };

    QByteArray bytes;
    QXmlStreamWriter xml(&bytes);
    xml.setAutoFormatting(true);
    xml.setAutoFormattingIndent(2);
    xml.writeStartDocument();
    xml.writeComment(
        QStringLiteral(
            " Roombots robot '%1' exported by Roombots Studio (format mjcf): the model its\n"
            "     MuJoCo engine simulates. Units: metres, radians, kilograms, seconds.\n"
            "     A body per rigid body of the simulation (parts fused across connections and,\n"
            "     with idle_joints=\"rigid\", across the joints no neuron drives), its frame at "
            "its\n"
            "     centre of mass with axes along the world's in the design's posture; the root "
            "body\n"
            "     (a centre of the body tree) is free. Hinge qpos is the Roombots joint angle\n"
            "     (ref = the design's angle). Parts collide with the floor by their shape (the\n"
            "     convex hull of points on each part's surface; the part is convex) and cubes of\n"
            "     different modules with each other through proxy spheres (the explicit pairs);\n"
            "     mass and inertia are the exact ones of the parts.\n"
            "     Contacts: an elliptic (Coulomb) cone; solref in MuJoCo's direct form, the\n"
            "     file's spring and damper per contact divided by the contact's effective mass\n"
            "     (MuJoCo's body_invweight0), at most what the time step integrates; solimp's\n"
            "     impedance such that a sticking contact creeps as the file's friction_creep.\n"
            "     Servos: each hinge's dry friction (frictionloss = max_torque) is its servo, a\n"
            "     velocity constraint within the torque limit as ODE's hinge motor is: Roombots\n"
            "     Studio sets the constraint's reference every step (between mj_step1 and\n"
            "     mj_step2, efc_aref) to the acceleration that brings the joint to the servo's\n"
            "     velocity command (kp (target - angle), at most max_speed; %2) within the step.\n"
            "     Without it the joints hold still up to max_torque. ")
            .arg(config.name,
                 servo.controller == model::ServoController::Pid
                     ? QStringLiteral("a PID here")
                     : QStringLiteral("kp = ") + num(servo.kp) + QStringLiteral(" /s")));
    xml.writeStartElement(QStringLiteral("mujoco"));
    xml.writeAttribute(QStringLiteral("model"),
                       config.name.isEmpty() ? QStringLiteral("roombots") : config.name);
    xml.writeEmptyElement(QStringLiteral("compiler"));
    xml.writeAttribute(QStringLiteral("angle"), QStringLiteral("radian"));
    xml.writeAttribute(QStringLiteral("inertiafromgeom"), QStringLiteral("false"));
    xml.writeEmptyElement(QStringLiteral("option"));
    xml.writeAttribute(QStringLiteral("timestep"), num(sim.mujocoTimeStep));
    xml.writeAttribute(QStringLiteral("gravity"), QStringLiteral("0 0 ") + num(-sim.gravity));
    xml.writeAttribute(QStringLiteral("integrator"), QLatin1String(kMujocoIntegrator));
    xml.writeAttribute(QStringLiteral("cone"), QLatin1String(kMujocoCone));
    xml.writeEmptyElement(QStringLiteral("size"));
    // room for every part on the ground and every cube against another
    const int nconmax = 64 + 8 * 4 * design.moduleCount(), njmax = 4 * nconmax;
    xml.writeAttribute(QStringLiteral("nconmax"), QString::number(nconmax));
    xml.writeAttribute(QStringLiteral("njmax"), QString::number(njmax));
    // the solver's scratch space: twenty times the constraint rows by the degrees of freedom (the
    // default, 4 million numbers for a quadruped, cost a fifth of an evaluation to clear)
    const int nv = 6 + pm.hingeCount();
    xml.writeAttribute(QStringLiteral("nstack"),
                       QString::number(std::max(200000, 20 * njmax * nv)));
    xml.writeStartElement(QStringLiteral("default"));
    xml.writeEmptyElement(QStringLiteral("geom"));
    xml.writeAttribute(QStringLiteral("friction"), num(sim.friction) + QStringLiteral(" 0 0"));
    xml.writeAttribute(QStringLiteral("condim"), QStringLiteral("3"));
    xml.writeEndElement();  // default
    // the file's friction creep, for the contact mapping (sim/mujoco_model.h)
    xml.writeStartElement(QStringLiteral("custom"));
    xml.writeEmptyElement(QStringLiteral("numeric"));
    xml.writeAttribute(QStringLiteral("name"), QLatin1String(kMjcfFrictionCreep));
    xml.writeAttribute(QStringLiteral("data"), num(sim.frictionCreep));
    xml.writeEndElement();  // custom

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
    // the floor touches the parts (contype 1 against their conaffinity 1), nothing else
    xml.writeEmptyElement(QStringLiteral("geom"));
    xml.writeAttribute(QStringLiteral("name"), QStringLiteral("floor"));
    xml.writeAttribute(QStringLiteral("type"), QStringLiteral("plane"));
    xml.writeAttribute(QStringLiteral("size"), QStringLiteral("0 0 0.05"));
    xml.writeAttribute(QStringLiteral("contype"), QStringLiteral("1"));
    xml.writeAttribute(QStringLiteral("conaffinity"), QStringLiteral("0"));
    xml.writeAttribute(QStringLiteral("rgba"), QStringLiteral("0.8 0.8 0.8 1"));

    // the cube proxies of each body, and their names
    const std::vector<CubeProxy> proxies = cubeProxies(pm);
    auto proxyName = [&](const CubeProxy& p) {
        return QStringLiteral("%1.C%2")
            .arg(design.modules()[static_cast<size_t>(p.module)].id)
            .arg(p.cube);
    };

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
            // the servo: a velocity constraint within the torque limit (the comment above)
            xml.writeAttribute(QStringLiteral("frictionloss"), num(servo.maxTorque));
            xml.writeAttribute(QStringLiteral("solimpfriction"), solimp(kMujocoServoImpedance));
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
            xml.writeAttribute(QStringLiteral("contype"), QStringLiteral("0"));
            xml.writeAttribute(QStringLiteral("conaffinity"), QStringLiteral("1"));
            // the part's contact parameters, not the floor's
            xml.writeAttribute(QStringLiteral("priority"), QStringLiteral("1"));
            const MujocoContact c =
                contactOf(QStringLiteral("%1.P%2")
                              .arg(design.modules()[static_cast<size_t>(ref.module)].id)
                              .arg(ref.part));
            xml.writeAttribute(QStringLiteral("solref"), solref(c));
            xml.writeAttribute(QStringLiteral("solimp"), solimp(c.impedance));
            xml.writeAttribute(QStringLiteral("rgba"), ref.part < 2
                                                           ? QStringLiteral("0.9 0.5 0.1 1")
                                                           : QStringLiteral("0.2 0.4 0.8 1"));
        }
        for (const CubeProxy& p : proxies) {
            if (p.body != b)
                continue;
            xml.writeEmptyElement(QStringLiteral("geom"));
            xml.writeAttribute(QStringLiteral("name"), proxyName(p));
            xml.writeAttribute(QStringLiteral("type"), QStringLiteral("sphere"));
            xml.writeAttribute(QStringLiteral("size"), num(kProxyRadius));
            xml.writeAttribute(QStringLiteral("pos"), vec(p.centre));
            xml.writeAttribute(QStringLiteral("contype"), QStringLiteral("0"));
            xml.writeAttribute(QStringLiteral("conaffinity"), QStringLiteral("0"));
            xml.writeAttribute(QStringLiteral("group"), QStringLiteral("3"));
            xml.writeAttribute(QStringLiteral("rgba"), QStringLiteral("0.5 0.5 0.5 0.2"));
        }
        for (int c : tree.children[static_cast<size_t>(b)])
            writeBody(c);
        xml.writeEndElement();  // body
    };
    writeBody(tree.root);
    xml.writeEndElement();  // worldbody

    // cubes of different modules, not held rigidly apart, against each other
    std::vector<std::pair<int, int>> cubes;
    for (const CubeProxy& p : proxies)
        cubes.emplace_back(p.module, p.cube);
    const std::vector<std::pair<size_t, size_t>> pairs = proxyPairs(cubes, pm);
    if (!pairs.empty()) {
        xml.writeStartElement(QStringLiteral("contact"));
        int n = 0;
        for (const auto& [x, y] : pairs) {
            xml.writeEmptyElement(QStringLiteral("pair"));
            xml.writeAttribute(QStringLiteral("geom1"), proxyName(proxies[x]));
            xml.writeAttribute(QStringLiteral("geom2"), proxyName(proxies[y]));
            xml.writeAttribute(QStringLiteral("condim"), QStringLiteral("3"));
            xml.writeAttribute(QStringLiteral("friction"), num(sim.friction) + QLatin1Char(' ') +
                                                               num(sim.friction) +
                                                               QStringLiteral(" 0 0 0"));
            const MujocoContact c = contactOf(QStringLiteral("pair:%1").arg(n++));
            xml.writeAttribute(QStringLiteral("solref"), solref(c));
            xml.writeAttribute(QStringLiteral("solimp"), solimp(c.impedance));
        }
        xml.writeEndElement();  // contact
    }

    xml.writeEndElement();  // mujoco
    xml.writeEndDocument();
    return bytes;
}

}  // namespace roombots::sim
