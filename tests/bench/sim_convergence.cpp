// The convergence study behind the default time step and solver iterations: the distance of
// the same gaits with the physics step halved and quartered (and the iterations changed),
// relative to the finest step.
//   sim_convergence [CONFIG.xml ...]   (default: the example quadruped, snake and hexapod)
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <cstdio>

using namespace roombots;

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    // the gaits: the files given, or the examples as shipped
    std::vector<std::pair<QString, model::RobotConfig>> gaits;
    QStringList files = app.arguments().mid(1);
    if (files.isEmpty())
        for (const char* name : {"quadruped.xml", "snake.xml", "hexapod.xml"})
            files << QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + QLatin1String(name);
    for (const QString& f : files) {
        const auto r = model::readConfigFile(f);
        if (!r.config) {
            std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
            return 1;
        }
        gaits.emplace_back(QFileInfo(f).baseName(), *r.config);
    }

    // settings: (time step, iterations); the last is the reference
    // iterations 0: the exact LCP solver
    const std::vector<std::pair<double, int>> settings = {{0.005, 20}, {0.002, 10}, {0.002, 40},
                                                          {0.002, 0},  {0.001, 0},  {0.002, 20},
                                                          {0.001, 20}, {0.0005, 20}};
    std::printf("%-16s", "gait");
    for (const auto& [dt, it] : settings)
        std::printf(" %9s", qPrintable(QStringLiteral("%1ms/%2").arg(dt * 1000).arg(
                                it ? QString::number(it) : QStringLiteral("LCP"))));
    std::printf("   (step/iterations: distance [m])\n");
    std::vector<double> sumError(settings.size(), 0.0);
    for (const auto& [name, base] : gaits) {
        std::vector<double> d;
        for (const auto& [dt, it] : settings) {
            model::RobotConfig c = base;
            c.simulation.timeStep = dt;
            c.simulation.solverIterations = std::max(it, 1);
            if (it == 0)
                c.simulation.solver = QStringLiteral("exact");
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
