// The MuJoCo engine: the robot's MJCF model (exportMjcf, the same the exporter writes) compiled
// in memory, stepped with the Roombots servo as a position actuator whose setpoint moves toward
// the CPG's command at most the servo's speed limit.
#include "core/util/error.h"
#include "sim/export/exporters.h"
#include "sim/physics_world.h"

#include <mujoco/mujoco.h>

#include <QCryptographicHash>
#include <cstring>
#include <list>
#include <mutex>

namespace roombots::sim {

namespace {

// MuJoCo's warnings go to a log file in the working directory by default; a simulation reports
// what matters itself (MujocoWorld::step)
void ignoreWarning(const char*) {}

struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using SharedModel = std::shared_ptr<const mjModel>;

// The compiled models of the last few robots, by their MJCF text: an optimization simulates
// one robot with many gaits, and the model (without the CPG) is the same for all. mjModel is
// read-only while stepping, so simulations in parallel threads share it.
SharedModel compiledModel(const QByteArray& xml) {
    static std::mutex mutex;
    static std::list<std::pair<QByteArray, SharedModel>> cache;  // most recent first
    constexpr size_t kCached = 8;
    const QByteArray key = QCryptographicHash::hash(xml, QCryptographicHash::Sha256);
    std::lock_guard<std::mutex> lock(mutex);
    static const bool once = [] {
        mju_user_warning = ignoreWarning;
        return true;
    }();
    Q_UNUSED(once);
    for (auto it = cache.begin(); it != cache.end(); ++it)
        if (it->first == key) {
            cache.splice(cache.begin(), cache, it);
            return cache.front().second;
        }
    // compiled from memory: a virtual file system holding the one file
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "roombots.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
        throw Error(QStringLiteral("MuJoCo: cannot hold the robot's model in memory"));
    const int index = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[index], xml.constData(), static_cast<size_t>(xml.size()));
    char error[1000] = "";
    mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (!m)
        throw Error(QStringLiteral("MuJoCo cannot compile the robot's model: %1")
                        .arg(QString::fromLocal8Bit(error)));
    cache.emplace_front(key, SharedModel(m, ModelDeleter()));
    if (cache.size() > kCached)
        cache.pop_back();
    return cache.front().second;
}

class MujocoWorld final : public PhysicsWorld {
public:
    MujocoWorld(const PhysicsModel& model, const model::RobotConfig& config);
    ~MujocoWorld() override { mj_deleteData(d_); }
    MujocoWorld(const MujocoWorld&) = delete;
    MujocoWorld& operator=(const MujocoWorld&) = delete;

    void step(std::vector<ServoState>& servos) override;
    int contactCount() const override { return lastContacts_; }
    Eigen::Isometry3d bodyPose(size_t b) const override;
    Eigen::Vector3d bodyVelocity(size_t b) const override { return velocity(b).tail<3>(); }
    Eigen::Vector3d bodySpin(size_t b) const override { return velocity(b).head<3>(); }
    void push(const Eigen::Vector3d& v) override;

private:
    Eigen::Matrix<double, 6, 1> velocity(size_t b) const;

    SharedModel model_;
    const mjModel* m_ = nullptr;
    mjData* d_ = nullptr;
    const model::ServoSettings servo_;
    double gain_ = 1;
    std::vector<int> bodyId_;    // MuJoCo's body per body of the PhysicsModel
    std::vector<int> qposAdr_;   // per joint: its qpos, -1 when rigid
    std::vector<int> actuator_;  // per joint: its actuator, -1 when rigid
    int rootDof_ = 0;            // the free joint's first dof
    int lastContacts_ = 0;
};

MujocoWorld::MujocoWorld(const PhysicsModel& model, const model::RobotConfig& config)
    : servo_(config.servo), gain_(mujocoServoGain(config.servo)) {
    model_ = compiledModel(exportMjcf(config));
    m_ = model_.get();
    // (the names first: a constructor that throws runs no destructor)
    auto id = [this](mjtObj type, const QString& name) {
        const int i = mj_name2id(m_, type, name.toUtf8().constData());
        if (i < 0)
            throw Error(QStringLiteral("MuJoCo's model lacks '%1'").arg(name));
        return i;
    };
    for (size_t b = 0; b < model.bodies.size(); ++b)
        bodyId_.push_back(id(mjOBJ_BODY, QStringLiteral("body%1").arg(b)));
    rootDof_ = m_->jnt_dofadr[id(mjOBJ_JOINT, QStringLiteral("root"))];
    qposAdr_.assign(model.joints.size(), -1);
    actuator_.assign(model.joints.size(), -1);
    for (size_t j = 0; j < model.joints.size(); ++j) {
        if (!model.isHinge(j))
            continue;
        const JointModel& jm = model.joints[j];
        const QString name = exportJointName(config.design, jm.module, jm.joint);
        qposAdr_[j] = m_->jnt_qposadr[id(mjOBJ_JOINT, name)];
        actuator_[j] = id(mjOBJ_ACTUATOR, name);
    }
    d_ = mj_makeData(m_);
    if (!d_)
        throw Error(QStringLiteral("MuJoCo cannot allocate the robot's data"));
    mj_forward(m_, d_);
}

void MujocoWorld::step(std::vector<ServoState>& servos) {
    const double h = m_->opt.timestep;
    // the setpoint: where the servo's velocity command takes the joint in 1 / gain seconds,
    // so it moves toward the CPG's command at most the speed limit
    for (size_t j = 0; j < servos.size(); ++j)
        if (actuator_[j] >= 0)
            d_->ctrl[actuator_[j]] =
                d_->qpos[qposAdr_[j]] + servoVelocity(servos[j], servo_, h) / gain_;
    mj_step(m_, d_);
    // MuJoCo resets a simulation whose accelerations turn bad, and drops contacts beyond
    // its buffers: either ends this one
    if (d_->warning[mjWARN_BADQACC].number > 0)
        throw Error(
            QStringLiteral("MuJoCo: the accelerations became unstable at t = %1 s").arg(d_->time));
    if (d_->warning[mjWARN_CONTACTFULL].number > 0 || d_->warning[mjWARN_CNSTRFULL].number > 0)
        throw Error(QStringLiteral("MuJoCo: more contacts than the model has room for"));
    for (size_t j = 0; j < servos.size(); ++j)
        if (qposAdr_[j] >= 0)
            servos[j].angle = d_->qpos[qposAdr_[j]];
    int touching = 0;
    for (int i = 0; i < d_->ncon; ++i)
        if (d_->contact[i].dist <= 0)
            ++touching;
    lastContacts_ = touching;
}

Eigen::Isometry3d MujocoWorld::bodyPose(size_t b) const {
    const int i = bodyId_[b];
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            t.linear()(r, c) = d_->xmat[9 * i + 3 * r + c];
    t.translation() = Eigen::Vector3d(d_->xpos[3 * i], d_->xpos[3 * i + 1], d_->xpos[3 * i + 2]);
    return t;
}

Eigen::Matrix<double, 6, 1> MujocoWorld::velocity(size_t b) const {
    mjtNum v[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, bodyId_[b], v, 0);
    Eigen::Matrix<double, 6, 1> out;
    for (int k = 0; k < 6; ++k)
        out[k] = v[k];
    return out;
}

void MujocoWorld::push(const Eigen::Vector3d& v) {
    // the free joint's linear velocity is the world's: the whole robot gets v
    for (int k = 0; k < 3; ++k)
        d_->qvel[rootDof_ + k] += v[k];
    mj_forward(m_, d_);
}

}  // namespace

std::unique_ptr<PhysicsWorld> createMujocoWorld(const PhysicsModel& model,
                                                const model::RobotConfig& config) {
    return std::make_unique<MujocoWorld>(model, config);
}

}  // namespace roombots::sim
