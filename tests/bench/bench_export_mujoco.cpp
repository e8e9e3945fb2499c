// The same 30-s quadruped gait in MuJoCo (from the exported MJCF) and in our ODE simulation:
// wall time per evaluation and distance covered by the centre of mass, side by side.
// Both are driven by a cpg::Network built from the config, stepped at its control step; in
// MuJoCo the servo targets go to the position actuators, either as they are (what MJCF
// expresses) or rate-limited by the driver to the servo's speed limit (what it cannot).
//
//   ./build/tests/bench/bench_export_mujoco [CONFIG.xml] [--repeat N]
#include "core/cpg/network.h"
#include "core/model/config_xml.h"
#include "sim/export/exporters.h"
#include "sim/gait_evaluation.h"

#include <mujoco/mujoco.h>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>
#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace roombots;

namespace {

struct Figures {
    double wall = 0;      // [s] per evaluation
    double distance = 0;  // [m]
    QString note;
};

// horizontal centre of mass of the robot (bodies 1..) after mj_kinematics
Eigen::Vector2d centerOfMass(const mjModel* m, const mjData* d) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    double mass = 0;
    for (int b = 1; b < m->nbody; ++b) {
        c += m->body_mass[b] * Eigen::Vector2d(d->xipos[3 * b], d->xipos[3 * b + 1]);
        mass += m->body_mass[b];
    }
    return c / mass;
}

Figures runMujoco(const mjModel* m, const model::RobotConfig& config, bool rateLimit) {
    const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design);
    const model::SimulationSettings& s = config.simulation;
    const model::ServoSettings& servo = config.servo;
    const int physicsSteps = std::max(1, static_cast<int>(std::lround(s.controlStep / s.timeStep)));
    const int controlSteps =
        static_cast<int>(std::lround(s.duration / (physicsSteps * s.timeStep)));
    QElapsedTimer timer;
    timer.start();
    mjData* d = mj_makeData(m);
    cpg::Network net(config.design.network());
    // actuator i drives joint i (3 * module + joint); its neuron, or the posture it holds
    const int nu = m->nu;
    std::vector<int> neuron(static_cast<size_t>(nu)), qadr(static_cast<size_t>(nu));
    std::vector<double> target(static_cast<size_t>(nu));
    for (int i = 0; i < nu; ++i) {
        const sim::JointModel& jm = pm.joints[static_cast<size_t>(i)];
        neuron[static_cast<size_t>(i)] =
            net.indexOf(config.design.modules()[static_cast<size_t>(jm.module)].id, jm.joint);
        qadr[static_cast<size_t>(i)] = m->jnt_qposadr[m->actuator_trnid[2 * i]];
        target[static_cast<size_t>(i)] = jm.initialAngle;
    }
    mj_forward(m, d);
    const Eigen::Vector2d start = centerOfMass(m, d);
    Figures f;
    for (int step = 0; step < controlSteps; ++step) {
        // the CPG, fed with the measured angles, sets the targets
        for (int i = 0; i < nu; ++i)
            if (neuron[static_cast<size_t>(i)] >= 0)
                net.setMeasuredServoAngle(neuron[static_cast<size_t>(i)],
                                          d->qpos[qadr[static_cast<size_t>(i)]]);
        net.step(physicsSteps * s.timeStep);
        for (int i = 0; i < nu; ++i)
            if (neuron[static_cast<size_t>(i)] >= 0)
                target[static_cast<size_t>(i)] = net.servoTarget(neuron[static_cast<size_t>(i)]);
        for (int k = 0; k < physicsSteps; ++k) {
            for (int i = 0; i < nu; ++i) {
                const double q = d->qpos[qadr[static_cast<size_t>(i)]];
                const double e = target[static_cast<size_t>(i)] - q;
                // rate limit: the control that makes the actuator ask for at most max_speed
                d->ctrl[i] =
                    rateLimit
                        ? q + std::clamp(servo.kp * e, -servo.maxSpeed, servo.maxSpeed) / servo.kp
                        : target[static_cast<size_t>(i)];
            }
            mj_step(m, d);
        }
        if (!std::isfinite(d->qpos[0] + d->qpos[1] + d->qpos[2])) {
            f.note = QStringLiteral("unstable at t = %1 s").arg(d->time);
            break;
        }
    }
    mj_kinematics(m, d);
    f.distance = (centerOfMass(m, d) - start).norm();
    mj_deleteData(d);
    f.wall = timer.nsecsElapsed() * 1e-9;
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QString file = QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml");
    int repeat = 3;
    const QStringList args = app.arguments();
    for (int i = 1; i < args.size(); ++i) {
        if (args[i] == QLatin1String("--repeat") && i + 1 < args.size())
            repeat = std::max(1, args[++i].toInt());
        else
            file = args[i];
    }
    const model::ConfigReadResult r = model::readConfigFile(file);
    if (!r.config) {
        std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
        return 1;
    }
    const model::RobotConfig& config = *r.config;

    // MuJoCo's model from the exported MJCF
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("robot.xml"));
    QFile out(path);
    if (!out.open(QIODevice::WriteOnly))
        return 1;
    out.write(sim::exportRobot(config, sim::ExportFormat::Mjcf));
    out.close();
    char error[1000] = "";
    mjModel* m = mj_loadXML(path.toLocal8Bit().constData(), nullptr, error, sizeof error);
    if (!m) {
        std::fprintf(stderr, "MuJoCo: %s\n", error);
        return 1;
    }

    // each engine `repeat` times; the mean wall time, the distance of the last run
    auto average = [repeat](auto run) {
        Figures sum;
        for (int i = 0; i < repeat; ++i) {
            const Figures f = run();
            sum.wall += f.wall / repeat;
            sum.distance = f.distance;
            sum.note = f.note;
        }
        return sum;
    };
    const Figures ode = average([&] {
        const sim::GaitResult g = sim::evaluateGait(config);
        return Figures{g.wallTime, g.distance, g.ok ? QString() : g.error};
    });
    const Figures mjPlain = average([&] { return runMujoco(m, config, false); });
    const Figures mjLimited = average([&] { return runMujoco(m, config, true); });
    mj_deleteModel(m);

    std::printf("%s: %.0f s gait, time step %g s, control step %g s, %d evaluations each\n\n",
                qPrintable(QFileInfo(file).fileName()), config.simulation.duration,
                config.simulation.timeStep, config.simulation.controlStep, repeat);
    std::printf("%-40s %14s %12s %12s  %s\n", "engine", "wall/eval [s]", "real time x",
                "distance [m]", "");
    auto row = [&](const char* name, const Figures& f) {
        std::printf("%-40s %14.4f %12.0f %12.4f  %s\n", name, f.wall,
                    config.simulation.duration / f.wall, f.distance, qPrintable(f.note));
    };
    row("ODE (sim::evaluateGait)", ode);
    row("MuJoCo 2.2.2, MJCF targets as they are", mjPlain);
    row("MuJoCo 2.2.2, targets rate-limited", mjLimited);
    std::printf("\nspeed ratio MuJoCo / ODE (wall time): %.2f\n", mjPlain.wall / ode.wall);
    return 0;
}
