// Simulation speed, printed as figures (never asserted):
//   bench_sim            one 30-s quadruped evaluation on one core, side by side with a bare
//                        ODE loop of the same bodies, joints and ground contacts, and with
//                        MuJoCo; what a step costs against the solver iterations; thread
//                        scaling in each engine
//   bench_sim --pso [ode|mujoco|both]
//                        plus a seed-sized PSO run (20 particles x 50 iterations of 30 s) in
//                        MuJoCo, in ODE or in both (the default)
#include "core/model/config_xml.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "sim/gait_evaluation.h"
#include "sim/ode_thread.h"
#include "sim/ode_world.h"
#include "sim/physics_model.h"
#include "sim/simulation.h"

#include <ode/ode.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace roombots;

namespace {

double seconds(const QElapsedTimer& t) {
    return static_cast<double>(t.nsecsElapsed()) * 1e-9;
}

// The servo targets of every joint at every control step of the simulation of config.
std::vector<std::vector<double>> servoTargets(const model::RobotConfig& config) {
    sim::Simulation s(config);
    std::vector<std::vector<double>> targets;
    const int steps = int(std::lround(config.simulation.duration / s.controlStep()));
    for (int i = 0; i < steps; ++i) {
        s.step();
        std::vector<double> t;
        for (const sim::ServoState& servo : s.servos())
            t.push_back(servo.target);
        targets.push_back(std::move(t));
    }
    return targets;
}

// The same bodies (mass, inertia), hinges and ground contacts (the part geometry, the
// contact spring and damper, the solver settings), the motors following the simulation's
// recorded servo targets with a bare P loop, cubes colliding as spheres (the simulation's
// proxies and pairs), and nothing else: no CPG, friction direction or contact weights, no
// stability checks. What ODE costs for this robot and gait, against which the simulation's
// overhead is measured.
double bareOdeLoop(const model::RobotConfig& config,
                   const std::vector<std::vector<double>>& targets, double* contactsOut) {
    sim::ensureOdeThread();
    const model::SimulationSettings& s = config.simulation;
    const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design, sim::rigidJoints(config));
    dWorldID world = dWorldCreate();
    dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading),
                                         threading);
    sim::configureWorld(world, s);
    const double dt = s.timeStep;
    const sim::ContactSoftness soft = sim::contactSoftness(s);
    dJointGroupID contacts = dJointGroupCreate(0);
    dGeomID ground = dCreatePlane(nullptr, 0, 0, 1, 0);
    std::vector<dBodyID> bodies;
    std::vector<dGeomID> geoms;
    std::vector<sim::Proxy> spheres;
    for (const sim::BodyModel& bm : pm.bodies)
        bodies.push_back(sim::createBody(world, bm, &geoms, &spheres));
    const auto spherePairs = sim::proxyPairs(spheres, pm);
    std::vector<dJointID> hinges;  // null for a rigid joint
    for (size_t j = 0; j < pm.joints.size(); ++j)
        hinges.push_back(pm.isHinge(j)
                             ? sim::createHinge(world, bodies, pm.joints[j], config.servo.maxTorque)
                             : nullptr);
    const int perControl = std::max(1, int(std::lround(s.controlStep / dt)));
    const int steps = int(targets.size()) * perControl;
    long long contactSum = 0;
    QElapsedTimer clock;
    clock.start();
    for (int i = 0; i < steps; ++i) {
        const std::vector<double>& target = targets[size_t(i / perControl)];
        for (size_t j = 0; j < hinges.size(); ++j) {
            if (!hinges[j])
                continue;
            const double angle = pm.joints[j].initialAngle + dJointGetHingeAngle(hinges[j]);
            const double v = config.servo.kp * std::remainder(target[j] - angle, 2 * M_PI);
            dJointSetHingeParam(hinges[j], dParamVel,
                                std::clamp(v, -config.servo.maxSpeed, config.servo.maxSpeed));
        }
        dContactGeom found[8];
        for (dGeomID g : geoms) {
            const int n = dCollide(g, ground, 8, found, sizeof(dContactGeom));
            for (int k = 0; k < n; ++k) {
                dContact c{};
                c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
                c.surface.mu = s.friction;
                c.surface.soft_erp = soft.erp;
                c.surface.soft_cfm = soft.cfm;
                c.geom = found[k];
                dJointAttach(dJointCreateContact(world, contacts, &c), dGeomGetBody(g), nullptr);
            }
            contactSum += n;
        }
        for (const auto& [a, b] : spherePairs) {
            dBodyID ba = dGeomGetBody(spheres[a].geom), bb = dGeomGetBody(spheres[b].geom);
            if (!dCollide(spheres[a].geom, spheres[b].geom, 1, found, sizeof(dContactGeom)))
                continue;
            dContact c{};
            c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
            c.surface.mu = s.friction;
            c.surface.soft_erp = soft.erp;
            c.surface.soft_cfm = soft.cfm;
            c.geom = found[0];
            dJointAttach(dJointCreateContact(world, contacts, &c), ba, bb);
            ++contactSum;
        }
        dWorldQuickStep(world, dt);
        dJointGroupEmpty(contacts);
    }
    const double wall = seconds(clock);
    *contactsOut = double(contactSum) / std::max(1, steps);
    for (dGeomID g : geoms)
        dGeomDestroy(g);
    for (const sim::Proxy& p : spheres)
        dGeomDestroy(p.geom);
    dGeomDestroy(ground);
    dJointGroupDestroy(contacts);
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
    return wall;
}

// The wall time of one evaluation of config at time step h and each of iterations, fitted as
// fixed + perIteration * iterations by least squares; both printed per physics step [us], with
// the real-time factor the fixed part alone would allow (no solver iterations at all).
void stepCost(const model::RobotConfig& config, double h, const std::vector<int>& iterations) {
    std::vector<double> wall;
    for (int it : iterations) {
        model::RobotConfig c = config;
        c.simulation.timeStep = h;
        c.simulation.solverIterations = it;
        double best = 1e9;
        for (int rep = 0; rep < 2; ++rep) {
            QElapsedTimer clock;
            clock.start();
            sim::evaluateGait(c);
            best = std::min(best, seconds(clock));
        }
        wall.push_back(best);
    }
    const double n = double(iterations.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < wall.size(); ++i) {
        sx += iterations[i];
        sy += wall[i];
        sxx += double(iterations[i]) * iterations[i];
        sxy += iterations[i] * wall[i];
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double fixed = (sy - slope * sx) / n;
    const double steps = config.simulation.duration / h;
    std::printf("time step %g ms:", h * 1e3);
    for (size_t i = 0; i < wall.size(); ++i)
        std::printf("  %d iterations %.3f s", iterations[i], wall[i]);
    std::printf(
        "\n  per step %.2f us + %.3f us per iteration; without any iterations %.0fx real time\n",
        fixed / steps * 1e6, slope / steps * 1e6, config.simulation.duration / fixed);
}

// evaluations per second of n evaluations on a pool of threads
double evaluationsPerSecond(const model::RobotConfig& config, int threads, int n) {
    sim::GaitCalculator calc(config);
    const optim::ParameterSpace space = model::parameterSpace(config);
    optim::ThreadPoolEvaluator pool(calc, threads);
    std::vector<optim::Candidate> batch;
    for (int i = 0; i < n; ++i)
        batch.push_back(
            {quint64(i), space.lower() + (0.2 + 0.6 * i / n) * (space.upper() - space.lower())});
    QElapsedTimer clock;
    clock.start();
    pool.submit(batch);
    int got = 0;
    while (got < n)
        got += int(pool.collect(1000).size());
    return n / seconds(clock);
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const auto r = model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    if (!r.config) {
        std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
        return 1;
    }
    const model::RobotConfig& config = *r.config;
    const double duration = config.simulation.duration;
    const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design, sim::rigidJoints(config));
    std::printf(
        "quadruped: %d bodies, %d hinges (idle joints %s), time step %g s, %d solver "
        "iterations, %g s simulated\n\n",
        int(pm.bodies.size()), pm.hingeCount(),
        qPrintable(model::choiceName(config.simulation.idleJoints)), config.simulation.timeStep,
        config.simulation.solverIterations, duration);

    // the same robot and gait at a new robot's defaults: 1 ms, 40 iterations, idle joints held
    // by their servos
    model::RobotConfig defaults = config;
    defaults.simulation.timeStep = model::SimulationSettings().timeStep;
    defaults.simulation.solverIterations = model::SimulationSettings().solverIterations;
    defaults.simulation.idleJoints = model::SimulationSettings().idleJoints;

    // the file's robot and gait in MuJoCo at its default step
    model::RobotConfig mujoco = config;
    mujoco.simulation.engine = model::Engine::Mujoco;

    // one evaluation vs the bare loop (and at the defaults, and in MuJoCo), alternated, best of
    // three each
    double ours = 1e9, bare = 1e9, slow = 1e9, mj = 1e9;
    double bareContacts = 0, ourContacts = 0, slowContacts = 0, mjContacts = 0;
    const std::vector<std::vector<double>> targets = servoTargets(config);
    for (int rep = 0; rep < 3; ++rep) {
        QElapsedTimer clock;
        clock.start();
        const sim::GaitResult g = sim::evaluateGait(config);
        ours = std::min(ours, seconds(clock));
        ourContacts = g.contactsMean;
        bare = std::min(bare, bareOdeLoop(config, targets, &bareContacts));
        clock.restart();
        const sim::GaitResult d = sim::evaluateGait(defaults);
        slow = std::min(slow, seconds(clock));
        slowContacts = d.contactsMean;
        clock.restart();
        const sim::GaitResult m = sim::evaluateGait(mujoco);
        mj = std::min(mj, seconds(clock));
        mjContacts = m.contactsMean;
    }
    std::printf("%-44s %10s %14s %10s\n", "one 30-s evaluation, one core", "wall [s]",
                "real-time x", "contacts");
    std::printf("%-44s %10.3f %14.0f %10.1f\n", "Roombots Studio simulation", ours, duration / ours,
                ourContacts);
    std::printf("%-44s %10.3f %14.0f %10.1f\n", "bare ODE loop (same world, P loop)", bare,
                duration / bare, bareContacts);
    std::printf("%-44s %10.3f %14.0f %10.1f\n", "simulation at 1 ms / 40, idle joints servo", slow,
                duration / slow, slowContacts);
    const QString mjLabel =
        QStringLiteral("MuJoCo at its default step (%1 ms)").arg(model::kMujocoTimeStep * 1e3);
    std::printf("%-44s %10.3f %14.0f %10.1f\n", qPrintable(mjLabel), mj, duration / mj, mjContacts);
    std::printf("speed-up of the file's settings over those defaults: %.2f\n", slow / ours);
    std::printf("speed-up of MuJoCo over ODE at the file's settings: %.2f\n", ours / mj);
    std::printf("overhead ratio: %.2f\n\n", ours / bare);

    // what a step costs: the solver's iterations, and all the rest (ODE's other stages,
    // collisions, servos, the CPG), which no iteration count removes
    std::printf("one 30-s evaluation against the solver iterations (best of two each)\n");
    stepCost(config, config.simulation.timeStep, {10, 20, 40, 80});
    stepCost(config, 2 * config.simulation.timeStep, {10, 20, 40, 80});
    std::printf("\n");

    // thread scaling, in each engine
    for (const model::RobotConfig* c : {&config, static_cast<const model::RobotConfig*>(&mujoco)}) {
        const int n = c == &config ? 8 : 16;
        const double one = evaluationsPerSecond(*c, 1, n);
        const double two = evaluationsPerSecond(*c, 2, n);
        std::printf(
            "%-6s thread pool, %d evaluations: 1 thread %.2f eval/s, 2 threads %.2f "
            "eval/s, speed-up %.2f\n",
            c == &config ? "ODE" : "MuJoCo", n, one, two, two / one);
    }

    // a seed-sized PSO run: --pso [ode|mujoco|both] (both by default)
    const QByteArray which = argc > 2 ? QByteArray(argv[2]) : QByteArray("both");
    for (const model::RobotConfig* c : {static_cast<const model::RobotConfig*>(&mujoco), &config}) {
        if (argc < 2 || QByteArray(argv[1]) != "--pso")
            break;
        const bool isMujoco = c == &mujoco;
        if (which != "both" && (which == "mujoco") != isMujoco)
            continue;
        sim::GaitCalculator calc(*c);
        const optim::ParameterSpace space = model::parameterSpace(*c);
        optim::SettingsMap settings;
        settings[QStringLiteral("swarm_size")] = QStringLiteral("20");
        settings[QStringLiteral("max_iterations")] = QStringLiteral("50");
        auto pso = optim::makeOptimizer(QStringLiteral("pso"), space, settings, 1);
        optim::ThreadPoolEvaluator pool(calc, 2);
        QElapsedTimer clock;
        clock.start();
        const optim::RunResult res = optim::runOptimization(*pso, pool, {}, {});
        std::printf(
            "%-6s PSO 20 particles x 50 iterations of %g s on 2 threads: %.1f s wall, %lld "
            "evaluations, best distance %.3f m\n",
            isMujoco ? "MuJoCo" : "ODE", duration, seconds(clock), (long long)res.evaluations,
            1 / res.bestValue - 1);
    }
    return 0;
}
