// Exporters: every example config as a Webots world (structure, names, placement from the
// kinematics), as URDF (check_urdf accepts it; links, joints, masses) and MJCF (well-formed);
// MuJoCo loading is tested in test_export_mujoco.
#include "core/model/config_xml.h"
#include "core/model/kinematics.h"
#include "core/util/error.h"
#include "sim/export/exporters.h"
#include "sim/part_geometry.h"
#include "sim/simulation.h"

#include <QDir>
#include <QDomDocument>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>
#include <map>
#include <set>

using namespace roombots;

namespace {

QStringList configFiles() {
    QStringList files;
    for (const QString& f : QDir(QStringLiteral(ROOMBOTS_CONFIGS_DIR))
                                .entryList({QStringLiteral("*.xml")}, QDir::Files))
        files << QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + f;
    return files;
}

model::RobotConfig load(const QString& file) {
    const model::ConfigReadResult r = model::readConfigFile(file);
    if (!r.config)
        qFatal("%s", qPrintable(r.errorText()));
    return *r.config;
}

Eigen::Vector3d vec3(const QString& text) {
    const QStringList v = text.split(QLatin1Char(' '), Qt::SkipEmptyParts);
    return v.size() == 3 ? Eigen::Vector3d(v[0].toDouble(), v[1].toDouble(), v[2].toDouble())
                         : Eigen::Vector3d::Constant(std::nan(""));
}

// a Webots world as tokens: words, string literals (with quotes), braces and brackets
QStringList tokenize(const QString& text) {
    QStringList tokens;
    int i = 0;
    const int n = text.size();
    while (i < n) {
        const QChar c = text[i];
        if (c.isSpace() || c == QLatin1Char(',')) {
            ++i;
        } else if (c == QLatin1Char('#')) {
            while (i < n && text[i] != QLatin1Char('\n'))
                ++i;
        } else if (c == QLatin1Char('"')) {
            int k = i + 1;
            while (k < n && text[k] != QLatin1Char('"'))
                k += text[k] == QLatin1Char('\\') ? 2 : 1;
            tokens << text.mid(i, k + 1 - i);
            i = k + 1;
        } else if (QStringLiteral("{}[]").contains(c)) {
            tokens << QString(c);
            ++i;
        } else {
            int k = i;
            while (k < n && !text[k].isSpace() && !QStringLiteral("{}[]\",").contains(text[k]))
                ++k;
            tokens << text.mid(i, k - i);
            i = k;
        }
    }
    return tokens;
}

// what the structural reading of a world finds
struct World {
    bool balanced = true;
    std::map<QString, Eigen::Vector3d> solidPositions;  // name -> world position
    struct Hinge {
        QString motor;
        Eigen::Vector3d anchor, axis;  // world
        double position = 0;
    };
    std::vector<Hinge> hinges;
    int robots = 0;
};

World readWorld(const QString& text) {
    const QStringList t = tokenize(text);
    struct Node {
        QString type;
        Eigen::Vector3d translation = Eigen::Vector3d::Zero();
        QString name;
        World::Hinge hinge;
    };
    std::vector<Node> stack;  // '{' nodes and '[' lists (type "[")
    World w;
    auto solidOffset = [&]() {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (const Node& n : stack)
            if (n.type == QLatin1String("Solid") || n.type == QLatin1String("Robot"))
                p += n.translation;
        return p;
    };
    auto enclosing = [&](const QString& type) -> Node* {
        for (auto it = stack.rbegin(); it != stack.rend(); ++it)
            if (it->type == type)
                return &*it;
        return nullptr;
    };
    for (int i = 0; i < t.size(); ++i) {
        const QString& tok = t[i];
        if (tok == QLatin1String("{") || tok == QLatin1String("[")) {
            Node n;
            n.type = tok == QLatin1String("[") ? tok : t.value(i - 1);
            stack.push_back(n);
        } else if (tok == QLatin1String("}") || tok == QLatin1String("]")) {
            if (stack.empty() ||
                (stack.back().type == QLatin1String("[")) != (tok == QLatin1String("]"))) {
                w.balanced = false;
                return w;
            }
            const Node n = stack.back();
            if (n.type == QLatin1String("Solid") || n.type == QLatin1String("Robot")) {
                w.solidPositions[n.name] = solidOffset();
                w.robots += n.type == QLatin1String("Robot");
            }
            if (n.type == QLatin1String("HingeJoint"))
                w.hinges.push_back(n.hinge);
            stack.pop_back();
        } else if (!stack.empty() && i + 1 < t.size()) {
            Node& top = stack.back();
            const bool solid =
                top.type == QLatin1String("Solid") || top.type == QLatin1String("Robot");
            if (tok == QLatin1String("translation") && solid && i + 3 < t.size())
                top.translation =
                    Eigen::Vector3d(t[i + 1].toDouble(), t[i + 2].toDouble(), t[i + 3].toDouble());
            if (tok == QLatin1String("name") && solid)
                top.name = t[i + 1].mid(1, t[i + 1].size() - 2);
            if (top.type == QLatin1String("HingeJointParameters") && i + 3 < t.size()) {
                Node* hinge = enclosing(QStringLiteral("HingeJoint"));
                if (tok == QLatin1String("anchor"))
                    hinge->hinge.anchor =
                        solidOffset() + Eigen::Vector3d(t[i + 1].toDouble(), t[i + 2].toDouble(),
                                                        t[i + 3].toDouble());
                if (tok == QLatin1String("axis"))
                    hinge->hinge.axis = Eigen::Vector3d(t[i + 1].toDouble(), t[i + 2].toDouble(),
                                                        t[i + 3].toDouble());
                if (tok == QLatin1String("position"))
                    hinge->hinge.position = t[i + 1].toDouble();
            }
            if (top.type == QLatin1String("RotationalMotor") && tok == QLatin1String("name"))
                enclosing(QStringLiteral("HingeJoint"))->hinge.motor =
                    t[i + 1].mid(1, t[i + 1].size() - 2);
        }
    }
    w.balanced = w.balanced && stack.empty();
    return w;
}

}  // namespace

class TestExport : public QObject {
    Q_OBJECT

private slots:
    void formatNames() {
        QCOMPARE(sim::exportFormatNames(), QStringList({"wbt", "urdf", "mjcf"}));
        for (const QString& name : sim::exportFormatNames())
            QVERIFY(sim::exportFormatFromName(name).has_value());
        QVERIFY(!sim::exportFormatFromName(QStringLiteral("sdf")));
        const model::RobotConfig config = load(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"));
        bool thrown = false;
        try {
            sim::exportRobot(config, QStringLiteral("sdf"));
        } catch (const Error& e) {
            thrown = e.message().contains(QLatin1String("sdf")) &&
                     e.message().contains(QLatin1String("mjcf"));
        }
        QVERIFY(thrown);
        QCOMPARE(sim::exportRobot(config, QStringLiteral("urdf")), sim::exportUrdf(config));
    }

    // the tree covers every body once and every joint once, and its root is a centre
    void bodyTreeIsSpanning_data() { configData(); }
    void bodyTreeIsSpanning() {
        QFETCH(QString, file);
        const model::RobotConfig config = load(file);
        const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design);
        const sim::BodyTree tree = sim::bodyTree(pm);
        QCOMPARE(tree.order.size(), pm.bodies.size());
        QCOMPARE(std::set<int>(tree.order.begin(), tree.order.end()).size(), pm.bodies.size());
        std::set<int> joints;
        for (size_t b = 0; b < pm.bodies.size(); ++b) {
            if (static_cast<int>(b) == tree.root) {
                QCOMPARE(tree.parent[b], -1);
                continue;
            }
            const sim::JointModel& jm = pm.joints[static_cast<size_t>(tree.joint[b])];
            // the joint links the body to its parent, body1 on the child side exactly when reversed
            QVERIFY((jm.body1 == tree.parent[b] && jm.body2 == static_cast<int>(b)) ||
                    (jm.body2 == tree.parent[b] && jm.body1 == static_cast<int>(b)));
            QCOMPARE(static_cast<bool>(tree.reversed[b]), jm.body1 == static_cast<int>(b));
            joints.insert(tree.joint[b]);
        }
        QCOMPARE(joints.size(), pm.joints.size());
    }

    // the hull points lie on the part's boundary and span its extent
    void hullPointsOnPart() {
        for (int k = 0; k < model::kPartCount; ++k) {
            const model::PartShape& s = model::partShape(k);
            const std::vector<Eigen::Vector3d> pts = sim::partHullPoints(k);
            QVERIFY(pts.size() > 100);
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d& p : pts) {
                const Eigen::Vector3d d = p - s.centre;
                QVERIFY(d.norm() <= model::kSphereRadius + 1e-12);
                QVERIFY(d.dot(s.cut) >= -1e-12);
                for (const Eigen::Vector3d& f : s.faceNormals)
                    QVERIFY(d.dot(f) <= model::kHalfEdge + 1e-12);
                mean += p;
            }
            // the points sit on the part's side of the cut, like its centroid
            mean /= static_cast<double>(pts.size());
            QVERIFY((mean - s.centre).dot(s.cut) > 0.01);
            QVERIFY((sim::partMass(k).centroid - s.centre).dot(s.cut) > 0.01);
        }
    }

    void webots_data() { configData(); }
    void webots() {
        QFETCH(QString, file);
        const model::RobotConfig config = load(file);
        const QString text = QString::fromUtf8(sim::exportRobot(config, sim::ExportFormat::Webots));
        QVERIFY(text.startsWith(QLatin1String("#VRML_SIM R2023b utf8\n")));
        QVERIFY(!text.contains(QLatin1String("EXTERNPROTO")));
        for (const char* node : {"WorldInfo {", "Viewpoint {", "name \"floor\"", "Robot {"})
            QVERIFY2(text.contains(QLatin1String(node)), node);
        const World w = readWorld(text);
        QVERIFY(w.balanced);
        QCOMPARE(w.robots, 1);
        const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design);
        // one HingeJoint per Roombots joint, motors named after them
        QCOMPARE(static_cast<int>(w.hinges.size()), model::jointCount(config.design));
        std::map<QString, const World::Hinge*> byName;
        for (const World::Hinge& h : w.hinges)
            byName[h.motor] = &h;
        QCOMPARE(static_cast<int>(byName.size()), model::jointCount(config.design));
        // every body where the kinematics puts its centre of mass
        const std::vector<model::PartPoses> poses = model::forwardKinematics(config.design);
        for (size_t b = 0; b < pm.bodies.size(); ++b) {
            const auto it = w.solidPositions.find(QStringLiteral("body%1").arg(b));
            QVERIFY(it != w.solidPositions.end());
            Eigen::Vector3d com = Eigen::Vector3d::Zero();
            double mass = 0;
            for (const sim::PartRef& ref : pm.bodies[b].parts) {
                const sim::PartMass& m = sim::partMass(ref.part);
                com += m.mass *
                       (poses[static_cast<size_t>(ref.module)][static_cast<size_t>(ref.part)] *
                        m.centroid);
                mass += m.mass;
            }
            QVERIFY((it->second - com / mass).norm() < 1e-9);
        }
        // every hinge on its joint's axis, at the design's angle
        for (int i = 0; i < config.design.moduleCount(); ++i)
            for (int j = 0; j < model::kJointCount; ++j) {
                const QString name = QStringLiteral("%1.J%2")
                                         .arg(config.design.modules()[static_cast<size_t>(i)].id)
                                         .arg(j);
                QVERIFY2(byName.count(name), qPrintable(name));
                const World::Hinge& h = *byName[name];
                const Eigen::Isometry3d& side =
                    poses[static_cast<size_t>(i)][static_cast<size_t>(j)];
                const Eigen::Vector3d axis = side.linear() * model::jointAxis(j).direction;
                const Eigen::Vector3d point = side * model::jointAxis(j).point;
                QVERIFY(std::abs(std::abs(h.axis.dot(axis)) - 1) < 1e-9);
                QVERIFY((h.anchor - point).cross(axis).norm() < 1e-9);
                QVERIFY(std::abs(h.position - config.design.modules()[static_cast<size_t>(i)]
                                                      .joints[static_cast<size_t>(j)] *
                                                  M_PI / 180) < 1e-9);
            }
    }

    void urdf_data() { configData(); }
    void urdf() {
        QFETCH(QString, file);
        const model::RobotConfig config = load(file);
        const QByteArray bytes = sim::exportRobot(config, sim::ExportFormat::Urdf);
        QDomDocument doc;
        QVERIFY(doc.setContent(bytes));
        const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design);
        const QDomNodeList links = doc.elementsByTagName(QStringLiteral("link"));
        QCOMPARE(static_cast<size_t>(links.size()), pm.bodies.size());
        double mass = 0;
        for (int i = 0; i < links.size(); ++i) {
            const QDomElement l = links.at(i).toElement();
            mass += l.firstChildElement(QStringLiteral("inertial"))
                        .firstChildElement(QStringLiteral("mass"))
                        .attribute(QStringLiteral("value"))
                        .toDouble();
            QCOMPARE(l.elementsByTagName(QStringLiteral("collision")).size(),
                     l.elementsByTagName(QStringLiteral("visual")).size());
        }
        QVERIFY(std::abs(mass - config.design.moduleCount() * model::kModuleMass) < 1e-9);
        const QDomNodeList joints = doc.elementsByTagName(QStringLiteral("joint"));
        QCOMPARE(joints.size(), model::jointCount(config.design));
        for (int i = 0; i < joints.size(); ++i) {
            const QDomElement j = joints.at(i).toElement();
            QCOMPARE(j.attribute(QStringLiteral("type")), QStringLiteral("continuous"));
            const QDomElement limit = j.firstChildElement(QStringLiteral("limit"));
            QCOMPARE(limit.attribute(QStringLiteral("velocity")).toDouble(), config.servo.maxSpeed);
            QCOMPARE(limit.attribute(QStringLiteral("effort")).toDouble(), config.servo.maxTorque);
            QVERIFY(std::abs(vec3(j.firstChildElement(QStringLiteral("axis"))
                                      .attribute(QStringLiteral("xyz")))
                                 .norm() -
                             1) < 1e-9);
        }
        // links placed by the joint origins: each child frame on its joint's axis, each
        // centre of mass where the kinematics puts it
        std::map<QString, Eigen::Vector3d> origin;
        const sim::BodyTree tree = sim::bodyTree(pm);
        origin[QStringLiteral("body%1").arg(tree.root)] =
            pm.bodies[static_cast<size_t>(tree.root)].initialPose.translation();
        for (int i = 0; i < joints.size(); ++i) {  // parents come first
            const QDomElement j = joints.at(i).toElement();
            const QString parent =
                j.firstChildElement(QStringLiteral("parent")).attribute(QStringLiteral("link"));
            const QString child =
                j.firstChildElement(QStringLiteral("child")).attribute(QStringLiteral("link"));
            QVERIFY(origin.count(parent));
            origin[child] =
                origin[parent] +
                vec3(
                    j.firstChildElement(QStringLiteral("origin")).attribute(QStringLiteral("xyz")));
            const QStringList name =
                j.attribute(QStringLiteral("name")).split(QStringLiteral(".J"));
            const sim::JointModel& jm = pm.joints[static_cast<size_t>(
                3 * config.design.indexOf(name.value(0)) + name.value(1).toInt())];
            QVERIFY((origin[child] - jm.anchor).cross(jm.axis).norm() < 1e-9);
        }
        const std::vector<model::PartPoses> poses = model::forwardKinematics(config.design);
        for (int i = 0; i < links.size(); ++i) {
            const QDomElement l = links.at(i).toElement();
            const int b = l.attribute(QStringLiteral("name")).mid(4).toInt();
            Eigen::Vector3d com = Eigen::Vector3d::Zero();
            for (const sim::PartRef& ref : pm.bodies[static_cast<size_t>(b)].parts)
                com += poses[static_cast<size_t>(ref.module)][static_cast<size_t>(ref.part)] *
                       sim::partMass(ref.part).centroid;
            com /= static_cast<double>(pm.bodies[static_cast<size_t>(b)].parts.size());
            const Eigen::Vector3d got = origin[l.attribute(QStringLiteral("name"))] +
                                        vec3(l.firstChildElement(QStringLiteral("inertial"))
                                                 .firstChildElement(QStringLiteral("origin"))
                                                 .attribute(QStringLiteral("xyz")));
            QVERIFY((got - com).norm() < 1e-9);
        }
        // the reference parser accepts it
        const QString checker = QStandardPaths::findExecutable(QStringLiteral("check_urdf"));
        if (checker.isEmpty())
            QSKIP("check_urdf not installed (apt-get install liburdfdom-tools)");
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("robot.urdf"));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(bytes);
        f.close();
        QProcess p;
        p.start(checker, {path});
        QVERIFY(p.waitForFinished(60000));
        const QString output =
            QString::fromUtf8(p.readAllStandardOutput() + p.readAllStandardError());
        QVERIFY2(p.exitCode() == 0, qPrintable(output));
        QVERIFY2(output.contains(QLatin1String("Successfully Parsed XML")), qPrintable(output));
    }

    void mjcf_data() { configData(); }
    void mjcf() {
        QFETCH(QString, file);
        const model::RobotConfig config = load(file);
        // the model MuJoCo simulates: the joints held rigid are no hinges
        const sim::PhysicsModel pm =
            sim::PhysicsModel::build(config.design, sim::rigidJoints(config));
        QDomDocument doc;
        QVERIFY(doc.setContent(sim::exportRobot(config, sim::ExportFormat::Mjcf)));
        QCOMPARE(doc.elementsByTagName(QStringLiteral("joint")).size(), pm.hingeCount());
        // every hinge's servo is its dry friction, a velocity constraint within max_torque
        const QDomNodeList joints = doc.elementsByTagName(QStringLiteral("joint"));
        for (int i = 0; i < joints.size(); ++i)
            QCOMPARE(joints.at(i).toElement().attribute(QStringLiteral("frictionloss")).toDouble(),
                     config.servo.maxTorque);
        QCOMPARE(doc.elementsByTagName(QStringLiteral("actuator")).size(), 0);
        QCOMPARE(doc.elementsByTagName(QStringLiteral("freejoint")).size(), 1);
        // the default geom, the floor, one per part and a proxy per cube
        QCOMPARE(doc.elementsByTagName(QStringLiteral("geom")).size(),
                 2 + 6 * config.design.moduleCount());
        // a pair per pair of cubes that may collide, as in ODE
        std::vector<std::pair<int, int>> cubes;
        for (const sim::CubeProxy& p : sim::cubeProxies(pm))
            cubes.emplace_back(p.module, p.cube);
        QCOMPARE(doc.elementsByTagName(QStringLiteral("pair")).size(),
                 static_cast<int>(sim::proxyPairs(cubes, pm).size()));
    }

private:
    void configData() {
        QTest::addColumn<QString>("file");
        const QStringList files = configFiles();
        QVERIFY(files.size() >= 5);
        for (const QString& f : files)
            QTest::newRow(qPrintable(QFileInfo(f).fileName())) << f;
    }
};

QTEST_GUILESS_MAIN(TestExport)
#include "test_export.moc"
