// The MuJoCo engine: the robot's MJCF model (sim/mujoco_model.h, the one the exporter writes)
// stepped with the Roombots servo as ODE's hinge motor is: each step, the torques that bring
// every hinge to its servo's velocity command within the step, each within the torque limit.
#include "core/util/error.h"
#include "sim/export/exporters.h"
#include "sim/mujoco_model.h"
#include "sim/physics_world.h"

#include <mujoco/mujoco.h>

#include <cmath>

namespace roombots::sim {

namespace {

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
    void setForce(size_t b, const Eigen::Vector3d& f) override {
        for (int k = 0; k < 3; ++k)
            d_->xfrc_applied[6 * bodyId_[b] + k] = f[k];
    }

private:
    Eigen::Matrix<double, 6, 1> velocity(size_t b) const;
    void setServoReferences(std::vector<ServoState>& servos);
    bool holdSpeedLimits();
    double reference(int i, double a) const;

    std::shared_ptr<const mjModel_> model_;
    const mjModel* m_ = nullptr;
    mjData* d_ = nullptr;
    const model::ServoSettings servo_;
    std::vector<int> bodyId_;      // MuJoCo's body per body of the PhysicsModel
    std::vector<int> qposAdr_;     // per joint: its qpos, -1 when rigid
    std::vector<int> jointOfDof_;  // per dof: the joint it turns, -1 for the root's
    int rootDof_ = 0;              // the free joint's first dof
    int lastContacts_ = 0;
};

MujocoWorld::MujocoWorld(const PhysicsModel& model, const model::RobotConfig& config)
    : servo_(config.servo) {
    model_ = mujocoModel(config);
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
    jointOfDof_.assign(static_cast<size_t>(m_->nv), -1);
    for (size_t j = 0; j < model.joints.size(); ++j) {
        if (!model.isHinge(j))
            continue;
        const JointModel& jm = model.joints[j];
        const QString name = exportJointName(config.design, jm.module, jm.joint);
        const int joint = id(mjOBJ_JOINT, name);
        qposAdr_[j] = m_->jnt_qposadr[joint];
        jointOfDof_[static_cast<size_t>(m_->jnt_dofadr[joint])] = static_cast<int>(j);
    }
    d_ = mj_makeData(m_);
    if (!d_)
        throw Error(QStringLiteral("MuJoCo cannot allocate the robot's data"));
    mj_forward(m_, d_);
}

// The reference of servo row i for the acceleration a wanted of its dof. A soft constraint of
// impedance d reaches (1 - d) a0 + d aref, a0 the dof's acceleration without constraints
// (qacc_smooth, known once mj_fwdAcceleration ran): so aref = (a - (1 - d) a0) / d.
double MujocoWorld::reference(int i, double a) const {
    const double d = d_->efc_KBIP[4 * i + 2];
    return (a - (1 - d) * d_->qacc_smooth[d_->efc_id[i]]) / d;
}

// The servos as ODE's hinge motors are: velocity constraints with a torque limit, solved with
// the contacts. Each hinge carries MuJoCo's dry friction (frictionloss = the torque limit), a
// constraint row that holds the dof's acceleration at a reference within the force bound; the
// reference is MuJoCo's own (zero velocity) until mj_step1 has computed it, then this sets it
// to the acceleration that brings the joint to the servo's velocity command u within the step,
// (u - v) / h, and the constraint solver meets it with the contacts.
void MujocoWorld::setServoReferences(std::vector<ServoState>& servos) {
    const double h = m_->opt.timestep;
    for (int i = d_->ne; i < d_->ne + d_->nf; ++i) {
        if (d_->efc_type[i] != mjCNSTR_FRICTION_DOF)
            continue;
        const int dof = d_->efc_id[i];
        const int j = jointOfDof_[static_cast<size_t>(dof)];
        if (j < 0)
            continue;
        const double command = servoVelocity(servos[static_cast<size_t>(j)], servo_, h);
        d_->efc_aref[i] = reference(i, (command - d_->qvel[dof]) / h);
        d_->efc_frictionloss[i] = servo_.maxTorque;
    }
}

// A servo whose joint the solution takes beyond the speed limit (a load overran it) is held at
// the limit by its gearbox: its reference becomes the limit's, its bound the braking torque
// (servoOverrun). Whether any did; the constraints are then solved again.
bool MujocoWorld::holdSpeedLimits() {
    const double h = m_->opt.timestep;
    bool changed = false;
    for (int i = d_->ne; i < d_->ne + d_->nf; ++i) {
        if (d_->efc_type[i] != mjCNSTR_FRICTION_DOF)
            continue;
        const int dof = d_->efc_id[i];
        if (jointOfDof_[static_cast<size_t>(dof)] < 0)
            continue;
        const double next = d_->qvel[dof] + h * d_->qacc[dof];
        if (servoOverrun(servo_, next)) {
            d_->efc_aref[i] =
                reference(i, (std::copysign(servo_.maxSpeed, next) - d_->qvel[dof]) / h);
            d_->efc_frictionloss[i] = servo_.brakeTorque;
            changed = true;
        }
    }
    return changed;
}

void MujocoWorld::step(std::vector<ServoState>& servos) {
    mj_step1(m_, d_);
    // mj_step2's stages, with the servos' speed limits held within the step
    mj_fwdActuation(m_, d_);
    mj_fwdAcceleration(m_, d_);
    setServoReferences(servos);
    mj_fwdConstraint(m_, d_);
    if (holdSpeedLimits())
        mj_fwdConstraint(m_, d_);
    mj_checkAcc(m_, d_);
    mj_Euler(m_, d_);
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
