// Do ODE and MuJoCo agree? The shipped gaits and random gaits of the report's quadruped (each
// open parameter drawn uniformly in its range, seeded), each walked in both engines from K
// starts turned 360/K degrees apart; per gait the mean distance in each engine and their
// ratio, then the share of the gaits that walk more than 0.2 m whose ratio is within +-15%
// (docs/simulation.md, "Do the engines agree?").
//   study_engines [--random N] [--seed S] [--headings K] [--duration S] [--threads N]
//   (default: 40 random gaits, seed 1, K 8, the files' 30 s, one thread per core)
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "sim/gait_evaluation.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

using namespace roombots;

namespace {

struct Gait {
    QString name;
    model::RobotConfig config;
    double distance[2] = {0, 0};  // ODE, MuJoCo [m]
    QString error;
};

model::RobotConfig example(const QString& name) {
    const model::ConfigReadResult r =
        model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/%1.xml").arg(name));
    if (!r.config) {
        std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
        std::exit(1);
    }
    return *r.config;
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments().mid(1);
    int randomGaits = 40, headings = 8;
    double duration = 0;
    quint64 seed = 1;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (int i = 0; i < args.size(); ++i) {
        const QString& a = args[i];
        bool ok = i + 1 < args.size();
        const double v = ok ? args[i + 1].toDouble(&ok) : 0;
        if (!ok || !(v >= 0) || (a != QLatin1String("--duration") && v != std::floor(v))) {
            std::fprintf(stderr,
                         "usage: study_engines [--random N] [--seed S] [--headings K] "
                         "[--duration S] [--threads N]\n");
            return 2;
        }
        if (a == QLatin1String("--random"))
            randomGaits = static_cast<int>(v);
        else if (a == QLatin1String("--seed"))
            seed = static_cast<quint64>(v);
        else if (a == QLatin1String("--headings") && v >= 1)
            headings = static_cast<int>(v);
        else if (a == QLatin1String("--duration") && v > 0)
            duration = v;
        else if (a == QLatin1String("--threads") && v >= 1)
            threads = static_cast<int>(v);
        else {
            std::fprintf(stderr, "study_engines: bad option %s\n", qPrintable(a));
            return 2;
        }
        ++i;
    }

    std::vector<Gait> gaits;
    for (const char* name :
         {"quadruped-optimized", "quadruped-frequency-optimized", "snake", "hexapod", "car"})
        gaits.push_back({QLatin1String(name), example(QLatin1String(name)), {0, 0}, QString()});
    const size_t shipped = gaits.size();
    const model::RobotConfig quadruped = example(QStringLiteral("quadruped"));
    const optim::ParameterSpace space = model::parameterSpace(quadruped);
    std::mt19937_64 random(seed);
    for (int g = 0; g < randomGaits; ++g) {
        Eigen::VectorXd x(space.size());
        for (int k = 0; k < space.size(); ++k) {
            const optim::Dimension& d = space.dimension(k);
            x[k] = std::uniform_real_distribution<double>(d.min, d.max)(random);
        }
        gaits.push_back({QStringLiteral("random-%1").arg(g + 1, 2, 10, QLatin1Char('0')),
                         model::withParameters(quadruped, x),
                         {0, 0},
                         QString()});
    }
    for (Gait& g : gaits) {
        g.config.simulation.trials = headings;
        if (duration > 0)
            g.config.simulation.duration = duration;
    }

    // every (gait, engine) on the threads
    QElapsedTimer clock;
    clock.start();
    std::atomic<size_t> next{0};
    const size_t jobs = 2 * gaits.size();
    auto work = [&] {
        for (size_t job; (job = next++) < jobs;) {
            Gait& g = gaits[job / 2];
            model::RobotConfig c = g.config;
            c.simulation.engine = job % 2 == 0 ? model::Engine::Ode : model::Engine::Mujoco;
            const sim::GaitResult r = sim::evaluateGait(c);
            if (r.ok)
                g.distance[job % 2] = r.distance;
            else
                g.error = r.error;
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back(work);
    for (std::thread& t : pool)
        t.join();

    std::printf("| gait | ODE [m] | MuJoCo [m] | MuJoCo / ODE |\n|---|---|---|---|\n");
    int walking = 0, within = 0, shippedWithin = 0;
    std::vector<double> ratios;
    for (size_t i = 0; i < gaits.size(); ++i) {
        const Gait& g = gaits[i];
        if (!g.error.isEmpty()) {
            std::printf("| %s | failed: %s | | |\n", qPrintable(g.name), qPrintable(g.error));
            continue;
        }
        const double ratio = g.distance[0] > 0 ? g.distance[1] / g.distance[0] : 0;
        std::printf("| %s | %.3f | %.3f | %.3f |\n", qPrintable(g.name), g.distance[0],
                    g.distance[1], ratio);
        if (i < shipped)
            shippedWithin += std::abs(ratio - 1) <= 0.10;
        if (std::max(g.distance[0], g.distance[1]) > 0.2) {
            ++walking;
            within += std::abs(ratio - 1) <= 0.15;
            ratios.push_back(ratio);
        }
    }
    std::sort(ratios.begin(), ratios.end());
    std::printf("\nshipped gaits within 10%%: %d of %zu\n", shippedWithin, shipped);
    std::printf("gaits walking more than 0.2 m in either engine: %d; within +-15%%: %d (%.0f%%)\n",
                walking, within, walking > 0 ? 100.0 * within / walking : 0.0);
    if (!ratios.empty())
        std::printf("ratio MuJoCo / ODE of those: median %.3f, range %.3f to %.3f\n",
                    ratios[ratios.size() / 2], ratios.front(), ratios.back());
    std::printf("(%d headings, %zu evaluations, %.0f s on %d threads)\n", headings, jobs,
                clock.elapsed() / 1000.0, threads);
    return 0;
}
