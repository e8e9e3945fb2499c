#include "sim/physics_checks.h"

#include "core/model/module.h"
#include "sim/physics_world.h"
#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace roombots::sim {

namespace {

// one world of config's design in engine, stepped at that engine's step with every servo
// holding its design angle unless told otherwise
struct Bench {
    model::RobotConfig config;
    PhysicsModel model;
    std::unique_ptr<PhysicsWorld> world;
    std::vector<ServoState> servos;
    double h = 0;
    double time = 0;

    Bench(model::RobotConfig c, model::Engine engine) : config(std::move(c)) {
        config.simulation.engine = engine;
        model =
            PhysicsModel::build(config.design, rigidJoints(config), config.simulation.massScale);
        world = createWorld(model, config);
        servos.resize(model.joints.size());
        for (size_t j = 0; j < servos.size(); ++j)
            servos[j].angle = servos[j].target = model.joints[j].initialAngle;
        h = model::engineTimeStep(config.simulation);
    }
    void step() {
        world->step(servos);
        time += h;
    }
    Eigen::Vector3d com() const {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (size_t b = 0; b < model.bodies.size(); ++b)
            sum += model.bodies[b].mass * world->bodyPose(b).translation();
        return sum / model.totalMass;
    }
    double maxSpeed() const {
        double v = 0;
        for (size_t b = 0; b < model.bodies.size(); ++b)
            v = std::max(v, world->bodyVelocity(b).norm());
        return v;
    }
};

// a module lying on its faces with its lowest point `height` above the ground; its friction mu
model::RobotConfig loneModule(double height, double mu = 1.0) {
    model::RobotConfig c;
    model::RobotDesign d(QStringLiteral("m"));
    model::RootPose pose;
    pose.z = model::kHalfEdge + height;
    d.setRootPose(pose);
    c.design = d;
    c.name = QStringLiteral("module");
    c.simulation.friction = mu;
    return c;
}

}  // namespace

RestCase restCase(model::Engine engine, double seconds) {
    Bench b(loneModule(0), engine);
    Eigen::Vector3d settled = b.com();
    RestCase out;
    while (b.time < seconds) {
        b.step();
        if (std::abs(b.time - 0.5) < 0.5 * b.h)
            settled = b.com();
        if (b.time > seconds - 1)
            out.maxSpeed = std::max(out.maxSpeed, b.maxSpeed());
    }
    out.drift = (b.com() - settled).norm();
    return out;
}

DropCase dropCase(model::Engine engine, double height) {
    Bench b(loneModule(height), engine);
    DropCase out;
    out.impactSpeed = std::sqrt(2 * b.config.simulation.gravity * height);
    const double rest = model::kHalfEdge;  // the centre of mass's height lying on the ground
    double impact = -1, lastMoving = -1;
    const double fall = std::sqrt(2 * height / b.config.simulation.gravity);
    while (b.time < fall + 1.0) {
        b.step();
        if (impact < 0 && b.world->contactCount() > 0)
            impact = b.time;
        out.peakPenetration = std::max(out.peakPenetration, rest - b.com().z());
        if (b.maxSpeed() > 0.01)
            lastMoving = b.time;
    }
    out.restPenetration = rest - b.com().z();
    if (impact >= 0 && lastMoving < b.time - 0.2)
        out.restTime = std::max(0.0, lastMoving - impact);
    return out;
}

SlideCase slideCase(model::Engine engine, double headingDegrees, double mu, double speed) {
    Bench b(loneModule(0, mu), engine);
    // at rest on the ground first
    while (b.time < 0.3)
        b.step();
    const Eigen::Vector3d start = b.com();
    const double a = headingDegrees * M_PI / 180;
    b.world->push(speed * Eigen::Vector3d(std::cos(a), std::sin(a), 0));
    const double stop = b.time + 3 * speed / (mu * b.config.simulation.gravity) + 0.5;
    while (b.time < stop)
        b.step();
    SlideCase out;
    out.distance = (b.com() - start).head<2>().norm();
    out.expected = speed * speed / (2 * mu * b.config.simulation.gravity);
    return out;
}

CreepCase creepCase(model::Engine engine, double creep, double share) {
    model::RobotConfig c = loneModule(0, 0.5);
    c.simulation.frictionCreep = creep;
    c.simulation.idleJoints = model::IdleJoints::Rigid;
    Bench b(c, engine);
    while (b.time < 0.3)
        b.step();
    const double pull = share * c.simulation.friction * b.model.totalMass * c.simulation.gravity;
    b.world->setForce(0, Eigen::Vector3d(pull, 0, 0));
    Eigen::Vector3d from = b.com();
    CreepCase out;
    while (b.time < 3.3) {
        b.step();
        if (std::abs(b.time - 1.3) < 0.5 * b.h)
            from = b.com();
    }
    out.speed = (b.com() - from).x() / 2.0;
    out.contacts = b.world->contactCount();
    out.expected = creep * pull / 6;
    return out;
}

RollCase rollCase(const model::RobotConfig& car, model::Engine engine, double seconds) {
    Bench b(car, engine);
    // the wheels: the joints the CPG drives, turned the way their neurons' signs say
    std::vector<std::pair<size_t, double>> wheels;
    for (const cpg::NeuronSpec& n : car.design.network().neurons) {
        const int m = car.design.indexOf(n.module);
        if (m >= 0)
            wheels.emplace_back(static_cast<size_t>(3 * m + n.joint), n.sign > 0 ? 1.0 : -1.0);
    }
    auto drive = [&] {
        for (const auto& [j, sign] : wheels)
            b.servos[j].target = b.servos[j].angle + sign * 10.0;  // always beyond reach
    };
    // the height of a wheel's axis: its anchor, carried by its first body
    auto axisHeight = [&](size_t j) {
        const JointModel& jm = b.model.joints[j];
        const BodyModel& body = b.model.bodies[static_cast<size_t>(jm.body1)];
        const Eigen::Vector3d local = body.initialPose.inverse() * jm.anchor;
        return (b.world->bodyPose(static_cast<size_t>(jm.body1)) * local).z();
    };
    while (b.time < 1.0) {
        drive();
        b.step();
    }
    double heights = 0;
    int samples = 0;
    const Eigen::Vector3d start = b.com();
    std::vector<Eigen::Vector2d> path;
    const double end = b.time + seconds;
    int k = 0;
    while (b.time < end) {
        drive();
        b.step();
        if (++k % 10 == 0) {
            path.push_back(b.com().head<2>());
            for (const auto& w : wheels) {
                heights += axisHeight(w.first);
                ++samples;
            }
        }
    }
    RollCase out;
    const Eigen::Vector2d chord = b.com().head<2>() - start.head<2>();
    out.distance = chord.norm();
    out.speed = out.distance / seconds;
    out.expected = b.config.servo.maxSpeed * (samples > 0 ? heights / samples : 0);
    // the path's departure from the line it started along (its first tenth's direction)
    if (path.size() > 10) {
        Eigen::Vector2d dir = path[path.size() / 10] - start.head<2>();
        if (dir.norm() > 1e-9) {
            dir.normalize();
            for (const Eigen::Vector2d& p : path) {
                const Eigen::Vector2d d = p - start.head<2>();
                out.sideways = std::max(out.sideways, std::abs(d.x() * dir.y() - d.y() * dir.x()));
            }
        }
    }
    return out;
}

ServoSpeedCase servoSpeedCase(const model::RobotConfig& config, double seconds) {
    model::RobotConfig c = config;
    c.simulation.settleAuto = false;
    c.simulation.settleTime = 0;
    Simulation s(c);
    ServoSpeedCase out;
    out.limit = c.servo.maxSpeed;
    std::vector<double> last;
    for (const ServoState& sv : s.servos())
        last.push_back(sv.angle);
    long long samples = 0, over = 0;
    while (s.time() < seconds) {
        s.step();
        if (s.instability())
            break;
        for (size_t j = 0; j < s.servos().size(); ++j) {
            const double speed = std::abs(s.servos()[j].angle - last[j]) / s.controlStep();
            last[j] = s.servos()[j].angle;
            if (s.neuronOfJoint(static_cast<int>(j)) < 0)
                continue;
            out.fastest = std::max(out.fastest, speed);
            ++samples;
            over += speed > 1.02 * out.limit;
        }
    }
    out.overLimit = samples > 0 ? double(over) / double(samples) : 0;
    return out;
}

}  // namespace roombots::sim
