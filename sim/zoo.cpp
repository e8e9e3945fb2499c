#include "sim/zoo.h"

#include "core/symmetry/cpg_design.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/simulation.h"

#include <random>

namespace roombots::sim {

namespace {

model::RobotDesign randomTree(int modules, std::mt19937_64& rng) {
    model::RobotDesign d(QStringLiteral("m0"));
    const auto& faces = model::allFaces();
    std::uniform_int_distribution<int> face(0, static_cast<int>(faces.size()) - 1), turn(0, 3);
    for (int tries = 0; d.moduleCount() < modules && tries < 1000 * modules; ++tries) {
        std::uniform_int_distribution<int> parent(0, d.moduleCount() - 1);
        const QString p = d.modules()[static_cast<size_t>(parent(rng))].id;
        const model::Face at = faces[static_cast<size_t>(face(rng))];
        const model::Face by = faces[static_cast<size_t>(face(rng))];
        const int rotation = turn(rng);
        if (d.isFaceFree(p, at))
            d.addModule(p, at, QStringLiteral("m%1").arg(d.moduleCount()), by, rotation);
    }
    return d;
}

}  // namespace

model::RobotConfig settled(const model::RobotConfig& config) {
    model::RobotConfig c = config;
    c.design = placedOnGround(c.design);
    Simulation sim(c);
    comeToRest(sim);
    if (sim.instability())
        throw Error(*sim.instability());
    // the root module's rest frame as it lies now
    const int root = 0;
    c.design.setRootPose(model::RootPose::fromIsometry(sim.partPoses()[root][0]));
    c.design = placedOnGround(c.design);
    return c;
}

model::RobotConfig zooRobot(int modules, quint64 seed) {
    if (modules < 1 || modules > 1000)
        throw Error(QStringLiteral("a zoo robot has 1 to 1000 modules, not %1").arg(modules));
    std::mt19937_64 rng(seed);
    model::RobotConfig config;
    config.name = QStringLiteral("zoo-%1-%2").arg(modules).arg(seed);
    config.design = randomTree(modules, rng);
    config.simulation.settleAuto = true;
    config.simulation.settleTime = 0;
    try {
        config = symmetry::withDesignedCpg(config);
    } catch (const Error&) {
        // no joint qualifies (or no gait fits): the robot without a CPG
    }
    config.description = QStringLiteral("A random robot of %1 modules (roombots zoo, seed %2). %3")
                             .arg(config.design.moduleCount())
                             .arg(seed)
                             .arg(config.description)
                             .trimmed();
    return settled(config);
}

}  // namespace roombots::sim
