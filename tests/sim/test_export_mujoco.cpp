// MJCF export loaded by MuJoCo: for every example config the hinge count, the total mass and
// the world pose of every body at several joint configurations match our kinematics.
#include "core/model/config_xml.h"
#include "core/model/kinematics.h"
#include "sim/export/exporters.h"
#include "sim/simulation.h"

#include <mujoco/mujoco.h>
#include <QDir>
#include <QTemporaryDir>
#include <QtTest>
#include <random>

using namespace roombots;

namespace {

// MuJoCo's model of an exported config, freed on scope exit
struct Loaded {
    mjModel* m = nullptr;
    QString error;
    ~Loaded() {
        if (m)
            mj_deleteModel(m);
    }
};

void loadMjcf(const QByteArray& xml, Loaded& out) {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("robot.xml"));
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly))
        return;
    f.write(xml);
    f.close();
    char error[1000] = "";
    out.m = mj_loadXML(path.toLocal8Bit().constData(), nullptr, error, sizeof error);
    out.error = QString::fromLocal8Bit(error);
}

// the world pose of every body (frame at its centre of mass, world-aligned in the design's
// posture) from the forward kinematics at joint angles q
std::vector<Eigen::Isometry3d> bodyPoses(const model::RobotDesign& design,
                                         const sim::PhysicsModel& pm, const model::JointAngles& q) {
    const std::vector<model::PartPoses> poses = model::forwardKinematics(design, q);
    std::vector<Eigen::Isometry3d> out;
    for (const sim::BodyModel& b : pm.bodies) {
        const sim::PartRef& ref = b.parts.front();
        out.push_back(poses[static_cast<size_t>(ref.module)][static_cast<size_t>(ref.part)] *
                      ref.offset.inverse(Eigen::Isometry));
    }
    return out;
}

}  // namespace

class TestExportMujoco : public QObject {
    Q_OBJECT

private slots:
    void posesMatchKinematics_data() {
        QTest::addColumn<QString>("file");
        const QStringList files = QDir(QStringLiteral(ROOMBOTS_CONFIGS_DIR))
                                      .entryList({QStringLiteral("*.xml")}, QDir::Files);
        QVERIFY(files.size() >= 5);
        for (const QString& f : files)
            QTest::newRow(qPrintable(f)) << QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + f;
    }
    void posesMatchKinematics() {
        QFETCH(QString, file);
        const model::ConfigReadResult r = model::readConfigFile(file);
        QVERIFY2(r.config, qPrintable(r.errorText()));
        const model::RobotDesign& design = r.config->design;
        const sim::PhysicsModel pm = sim::PhysicsModel::build(design, sim::rigidJoints(*r.config));
        Loaded mj;
        loadMjcf(sim::exportRobot(*r.config, sim::ExportFormat::Mjcf), mj);
        QVERIFY2(mj.m, qPrintable(mj.error));
        const mjModel* m = mj.m;

        // a free root and a hinge per Roombots joint that turns; the robot's mass
        QCOMPARE(m->njnt, pm.hingeCount() + 1);
        QCOMPARE(m->nu, 0);  // the servos are the hinges' dry friction (sim/mujoco_engine.cpp)
        for (int j = 1; j < m->njnt; ++j)
            QCOMPARE(m->dof_frictionloss[m->jnt_dofadr[j]], r.config->servo.maxTorque);
        QCOMPARE(m->nbody, static_cast<int>(pm.bodies.size()) + 1);
        double mass = 0;
        for (int b = 1; b < m->nbody; ++b)
            mass += m->body_mass[b];
        QVERIFY(std::abs(mass - design.moduleCount() * model::kModuleMass) < 1e-9);
        QVERIFY(std::abs(mass - pm.totalMass) < 1e-9);

        // the design's posture, then random ones
        mjData* d = mj_makeData(m);
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> angle(-M_PI, M_PI);
        double worstPosition = 0, worstRotation = 0;
        for (int trial = 0; trial < 5; ++trial) {
            model::JointAngles q = model::designJointAngles(design);
            // (a rigid joint stays at its design angle)
            if (trial > 0)
                for (size_t mi = 0; mi < q.size(); ++mi)
                    for (size_t j = 0; j < q[mi].size(); ++j)
                        if (pm.isHinge(mi * model::kJointCount + j))
                            q[mi][j] = angle(rng);
            const std::vector<Eigen::Isometry3d> want = bodyPoses(design, pm, q);
            // qpos: the root body's pose, then each hinge at its Roombots angle
            const sim::BodyTree tree = sim::bodyTree(pm);
            mj_resetData(m, d);
            for (int b = 1; b < m->nbody; ++b) {
                const int ours = QString::fromLatin1(mj_id2name(m, mjOBJ_BODY, b)).mid(4).toInt();
                const int jnt = m->body_jntadr[b];
                QCOMPARE(m->body_jntnum[b], 1);
                const int adr = m->jnt_qposadr[jnt];
                if (ours == tree.root) {
                    QCOMPARE(m->jnt_type[jnt], static_cast<int>(mjJNT_FREE));
                    const Eigen::Isometry3d& p = want[static_cast<size_t>(ours)];
                    const Eigen::Quaterniond rq(p.linear());
                    for (int k = 0; k < 3; ++k)
                        d->qpos[adr + k] = p.translation()[k];
                    d->qpos[adr + 3] = rq.w();
                    d->qpos[adr + 4] = rq.x();
                    d->qpos[adr + 5] = rq.y();
                    d->qpos[adr + 6] = rq.z();
                    continue;
                }
                QCOMPARE(m->jnt_type[jnt], static_cast<int>(mjJNT_HINGE));
                const QStringList name = QString::fromLatin1(mj_id2name(m, mjOBJ_JOINT, jnt))
                                             .split(QStringLiteral(".J"));
                const int module = design.indexOf(name.value(0));
                QVERIFY(module >= 0);
                d->qpos[adr] =
                    q[static_cast<size_t>(module)][static_cast<size_t>(name.value(1).toInt())];
            }
            mj_kinematics(m, d);
            for (int b = 1; b < m->nbody; ++b) {
                const int ours = QString::fromLatin1(mj_id2name(m, mjOBJ_BODY, b)).mid(4).toInt();
                const Eigen::Isometry3d& p = want[static_cast<size_t>(ours)];
                const Eigen::Vector3d x(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
                Eigen::Matrix3d rotation;
                for (int i = 0; i < 3; ++i)
                    for (int k = 0; k < 3; ++k)
                        rotation(i, k) = d->xmat[9 * b + 3 * i + k];
                worstPosition = std::max(worstPosition, (x - p.translation()).norm());
                worstRotation = std::max(
                    worstRotation, Eigen::AngleAxisd(rotation.transpose() * p.linear()).angle());
            }
        }
        mj_deleteData(d);
        QVERIFY2(worstPosition < 1e-6, qPrintable(QString::number(worstPosition)));
        QVERIFY2(worstRotation < 1e-6, qPrintable(QString::number(worstRotation)));
    }
};

QTEST_GUILESS_MAIN(TestExportMujoco)
#include "test_export_mujoco.moc"
