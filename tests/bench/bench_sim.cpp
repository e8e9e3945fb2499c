// Simulation speed, printed as figures (never asserted):
//   bench_sim            one 30-s quadruped evaluation on one core, side by side with a bare
//                        ODE loop of the same bodies, joints and ground contacts; thread scaling
//   bench_sim --pso      plus a seed-sized PSO run (20 particles x 50 iterations of 30 s)
#include "core/model/config_xml.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "sim/gait_evaluation.h"
#include "sim/ode_thread.h"
#include "sim/physics_model.h"

#include <ode/ode.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <cstdio>

using namespace roombots;

namespace {

double seconds(const QElapsedTimer& t) {
    return static_cast<double>(t.nsecsElapsed()) * 1e-9;
}

// the same bodies, hinges and ground contacts with ODE's own spheres, a sine on every motor,
// and nothing else: what the simulation costs without our geometry, CPG and servos
double bareOdeLoop(const model::RobotConfig& config, double duration, int* contactsOut) {
    sim::ensureOdeThread();
    const sim::PhysicsModel pm = sim::PhysicsModel::build(config.design);
    dWorldID world = dWorldCreate();
    dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading),
                                         threading);
    dWorldSetGravity(world, 0, 0, -config.simulation.gravity);
    dWorldSetQuickStepNumIterations(world, config.simulation.solverIterations);
    dJointGroupID contacts = dJointGroupCreate(0);
    dGeomID ground = dCreatePlane(nullptr, 0, 0, 1, 0);
    std::vector<dBodyID> bodies;
    std::vector<dGeomID> geoms;
    for (const sim::BodyModel& bm : pm.bodies) {
        dBodyID b = dBodyCreate(world);
        dMass m;
        dMassSetSphereTotal(&m, bm.mass, 0.05);
        dBodySetMass(b, &m);
        const Eigen::Vector3d p = bm.initialPose.translation();
        dBodySetPosition(b, p.x(), p.y(), p.z());
        for (const sim::PartRef& ref : bm.parts) {
            const Eigen::Vector3d c =
                bm.initialPose * ref.offset * model::partShape(ref.part).centre;
            dGeomID g = dCreateSphere(nullptr, model::kSphereRadius);
            dGeomSetBody(g, b);
            dGeomSetOffsetWorldPosition(g, c.x(), c.y(), c.z());
            geoms.push_back(g);
        }
        bodies.push_back(b);
    }
    std::vector<dJointID> hinges;
    for (const sim::JointModel& jm : pm.joints) {
        dJointID h = dJointCreateHinge(world, nullptr);
        dJointAttach(h, bodies[size_t(jm.body1)], bodies[size_t(jm.body2)]);
        dJointSetHingeAnchor(h, jm.anchor.x(), jm.anchor.y(), jm.anchor.z());
        dJointSetHingeAxis(h, jm.axis.x(), jm.axis.y(), jm.axis.z());
        dJointSetHingeParam(h, dParamFMax, config.servo.maxTorque);
        hinges.push_back(h);
    }
    const double dt = config.simulation.timeStep;
    const int steps = int(std::lround(duration / dt));
    long long contactSum = 0;
    QElapsedTimer clock;
    clock.start();
    for (int i = 0; i < steps; ++i) {
        for (size_t j = 0; j < hinges.size(); ++j)
            dJointSetHingeParam(hinges[j], dParamVel,
                                std::sin(i * dt * 2 * M_PI * 0.25 + double(j)));
        dContactGeom found[8];
        for (dGeomID g : geoms) {
            const int n = dCollide(g, ground, 8, found, sizeof(dContactGeom));
            for (int k = 0; k < n; ++k) {
                dContact c{};
                c.surface.mode = dContactApprox1;
                c.surface.mu = config.simulation.friction;
                c.geom = found[k];
                dJointAttach(dJointCreateContact(world, contacts, &c), dGeomGetBody(g), nullptr);
            }
            contactSum += n;
        }
        dWorldQuickStep(world, dt);
        dJointGroupEmpty(contacts);
    }
    const double wall = seconds(clock);
    *contactsOut = int(contactSum / std::max(1, steps));
    for (dGeomID g : geoms)
        dGeomDestroy(g);
    dGeomDestroy(ground);
    dJointGroupDestroy(contacts);
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
    return wall;
}

// evaluations per second of n evaluations on a pool of threads
double evaluationsPerSecond(const model::RobotConfig& config, int threads, int n) {
    sim::GaitCalculator calc(config);
    const optim::ParameterSpace space = sim::parameterSpace(config);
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
    std::printf(
        "quadruped: %d bodies, %d joints, time step %g s, %d solver iterations, %g s simulated\n\n",
        int(sim::PhysicsModel::build(config.design).bodies.size()), 15, config.simulation.timeStep,
        config.simulation.solverIterations, duration);

    // one evaluation vs the bare loop, alternated, best of three each
    double ours = 1e9, bare = 1e9;
    int bareContacts = 0;
    double ourContacts = 0;
    for (int rep = 0; rep < 3; ++rep) {
        QElapsedTimer clock;
        clock.start();
        const sim::GaitResult g = sim::evaluateGait(config);
        ours = std::min(ours, seconds(clock));
        ourContacts = g.contactsMean;
        bare = std::min(bare, bareOdeLoop(config, duration, &bareContacts));
    }
    std::printf("%-34s %10s %14s %10s\n", "one 30-s evaluation, one core", "wall [s]",
                "real-time x", "contacts");
    std::printf("%-34s %10.3f %14.0f %10.1f\n", "Roombots Studio simulation", ours, duration / ours,
                ourContacts);
    std::printf("%-34s %10.3f %14.0f %10d\n", "bare ODE loop (spheres, sine)", bare,
                duration / bare, bareContacts);
    std::printf("overhead ratio: %.2f\n\n", ours / bare);

    // thread scaling
    const int n = 8;
    const double one = evaluationsPerSecond(config, 1, n);
    const double two = evaluationsPerSecond(config, 2, n);
    std::printf(
        "thread pool, %d evaluations: 1 thread %.2f eval/s, 2 threads %.2f eval/s, speed-up %.2f\n",
        n, one, two, two / one);

    // a seed-sized PSO run
    if (argc > 1 && QByteArray(argv[1]) == "--pso") {
        sim::GaitCalculator calc(config);
        const optim::ParameterSpace space = sim::parameterSpace(config);
        optim::SettingsMap settings;
        settings[QStringLiteral("swarm_size")] = QStringLiteral("20");
        settings[QStringLiteral("max_iterations")] = QStringLiteral("50");
        auto pso = optim::makeOptimizer(QStringLiteral("pso"), space, settings, 1);
        optim::ThreadPoolEvaluator pool(calc, 2);
        QElapsedTimer clock;
        clock.start();
        const optim::RunResult res = optim::runOptimization(*pso, pool, {}, {});
        std::printf(
            "PSO 20 particles x 50 iterations of %g s on 2 threads: %.1f s wall, %lld evaluations, "
            "best distance %.3f m\n",
            duration, seconds(clock), (long long)res.evaluations, 1 / res.bestValue - 1);
    }
    return 0;
}
