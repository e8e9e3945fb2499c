// The convergence study behind the default time step and solver iterations: the distance of
// the same gaits with the physics step (and the iterations) refined, relative to the finest.
//   sim_convergence [GAITS]   (default 6: quadruped at 4 parameter points, snake, hexapod)
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"

#include <QCoreApplication>
#include <cstdio>

using namespace roombots;

namespace {

model::RobotConfig load(const char* name) {
    const auto r =
        model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + QLatin1String(name));
    if (!r.config) {
        std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
        std::exit(1);
    }
    return *r.config;
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    // the gaits: the quadruped at points across its box, the snake and hexapod as shipped
    std::vector<std::pair<QString, model::RobotConfig>> gaits;
    const model::RobotConfig quad = load("quadruped.xml");
    const optim::ParameterSpace space = sim::parameterSpace(quad);
    for (double t : {0.25, 0.5, 0.7, 0.85})
        gaits.emplace_back(
            QStringLiteral("quadruped@%1").arg(t),
            sim::withParameters(quad, space.lower() + t * (space.upper() - space.lower())));
    gaits.emplace_back(QStringLiteral("snake"), load("snake.xml"));
    gaits.emplace_back(QStringLiteral("hexapod"), load("hexapod.xml"));
    if (argc > 1)
        gaits.resize(std::min<size_t>(gaits.size(), size_t(std::atoi(argv[1]))));

    // settings: (time step, iterations); the last is the reference
    const std::vector<std::pair<double, int>> settings = {{0.005, 20}, {0.0025, 20}, {0.002, 10},
                                                          {0.002, 20}, {0.002, 40},  {0.001, 20},
                                                          {0.001, 40}, {0.0005, 40}, {0.00025, 80}};
    std::printf("%-16s", "gait");
    for (const auto& [dt, it] : settings)
        std::printf(" %9s", qPrintable(QStringLiteral("%1ms/%2").arg(dt * 1000).arg(it)));
    std::printf("   (distance [m], 30 s)\n");
    std::vector<double> sumError(settings.size(), 0.0);
    for (const auto& [name, base] : gaits) {
        std::vector<double> d;
        for (const auto& [dt, it] : settings) {
            model::RobotConfig c = base;
            c.simulation.timeStep = dt;
            c.simulation.solverIterations = it;
            const sim::GaitResult r = sim::evaluateGait(c);
            d.push_back(r.ok ? r.distance : std::nan(""));
        }
        std::printf("%-16s", qPrintable(name));
        for (double v : d)
            std::printf(" %9.4f", v);
        std::printf("\n%-16s", "  error vs last");
        for (size_t i = 0; i < d.size(); ++i) {
            const double e = std::abs(d[i] - d.back()) / std::max(1e-9, std::abs(d.back()));
            sumError[i] += e;
            std::printf(" %8.1f%%", 100 * e);
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    std::printf("%-16s", "mean error");
    for (double e : sumError)
        std::printf(" %8.1f%%", 100 * e / gaits.size());
    std::printf("\n");
    return 0;
}
