// The convergence study behind the default time step and solver iterations.
//
// Many gaits are chaotic: a 1e-4 degree turn of the robot's start can switch a leg between
// making it over its top and getting stuck, and the distance of one run between two values
// far apart. The distance of a single run therefore does not converge as the step shrinks;
// what does is the gait's mean distance over starts that differ only by heading (the ground
// is isotropic, so every heading is the same experiment). For each gait and setting this
// prints that mean over K headings (360/K degrees apart), its standard error, and its error
// relative to the finest setting (the last column).
//   sim_convergence [--headings K] [--threads N] [--settings MS/IT,...] [CONFIG.xml ...]
//   (default: K 8, one thread per core, the settings below, the example quadruped, snake and
//   hexapod; a setting is the time step in ms and the QuickStep iterations, LCP for the exact
//   solver, the last one the reference)
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

using namespace roombots;

namespace {

struct Setting {
    double timeStep;  // [s]
    int iterations;   // 0: the exact LCP solver
};

QString label(const Setting& s) {
    return QStringLiteral("%1ms/%2")
        .arg(s.timeStep * 1000)
        .arg(s.iterations ? QString::number(s.iterations) : QStringLiteral("LCP"));
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QStringList args = app.arguments().mid(1);
    int headings = 8;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    QStringList files;
    // the last setting is the reference
    std::vector<Setting> settings = {{0.005, 20}, {0.004, 40}, {0.002, 10},
                                     {0.002, 20}, {0.002, 30}, {0.002, 40},
                                     {0.001, 20}, {0.001, 40}, {0.0005, 40}};
    for (int i = 0; i < args.size(); ++i) {
        if (args[i] == QLatin1String("--settings") && i + 1 < args.size()) {
            settings.clear();
            for (const QString& item : args[++i].split(QLatin1Char(','))) {
                const QStringList parts = item.split(QLatin1Char('/'));
                bool okStep = false, okIterations = parts.size() == 2;
                const double ms = parts.value(0).toDouble(&okStep);
                const int iterations = parts.value(1) == QLatin1String("LCP")
                                           ? 0
                                           : parts.value(1).toInt(&okIterations);
                if (!okStep || !okIterations || ms <= 0 || iterations < 0) {
                    std::fprintf(stderr, "--settings: expected MS/ITERATIONS or MS/LCP, got '%s'\n",
                                 qPrintable(item));
                    return 2;
                }
                settings.push_back({ms / 1000, iterations});
            }
            continue;
        }
        if ((args[i] == QLatin1String("--headings") || args[i] == QLatin1String("--threads")) &&
            i + 1 < args.size()) {
            bool ok = false;
            const int v = args[i + 1].toInt(&ok);
            if (!ok || v < 1) {
                std::fprintf(stderr, "%s: expected a positive integer, got '%s'\n",
                             qPrintable(args[i]), qPrintable(args[i + 1]));
                return 2;
            }
            (args[i] == QLatin1String("--headings") ? headings : threads) = v;
            ++i;
        } else if (args[i].startsWith(QLatin1String("--"))) {
            std::fprintf(stderr,
                         "usage: sim_convergence [--headings K] [--threads N] "
                         "[--settings MS/IT,...] [FILE...]\n");
            return 2;
        } else {
            files << args[i];
        }
    }
    if (files.isEmpty())
        for (const char* name : {"quadruped.xml", "snake.xml", "hexapod.xml"})
            files << QStringLiteral(ROOMBOTS_CONFIGS_DIR "/") + QLatin1String(name);
    std::vector<std::pair<QString, model::RobotConfig>> gaits;
    for (const QString& f : files) {
        const auto r = model::readConfigFile(f);
        if (!r.config) {
            std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
            return 1;
        }
        gaits.emplace_back(QFileInfo(f).baseName(), *r.config);
    }

    std::printf("mean distance over %d headings [m] (standard error), error vs %s\n", headings,
                qPrintable(label(settings.back())));
    std::printf("%-20s", "gait");
    for (const Setting& s : settings)
        std::printf(" %16s", qPrintable(label(s)));
    std::printf("\n");
    std::vector<double> sumError(settings.size(), 0.0), worstError(settings.size(), 0.0);
    for (const auto& [name, base] : gaits) {
        // every (setting, heading) run, spread over the threads
        const size_t runs = settings.size() * static_cast<size_t>(headings);
        std::vector<double> distance(runs, std::nan(""));
        std::atomic<size_t> next{0};
        auto work = [&, &base = base] {
            for (size_t k; (k = next++) < runs;) {
                const Setting& s = settings[k / static_cast<size_t>(headings)];
                const int h = static_cast<int>(k % static_cast<size_t>(headings));
                model::RobotConfig c = base;
                c.simulation.timeStep = s.timeStep;
                c.simulation.solverIterations = std::max(s.iterations, 1);
                if (s.iterations == 0)
                    c.simulation.solver = QStringLiteral("exact");
                model::RootPose pose = c.design.rootPose();
                pose.yaw += 360.0 * h / headings;
                c.design.setRootPose(pose);
                const sim::GaitResult r = sim::evaluateGait(c);
                if (r.ok)
                    distance[k] = r.distance;
            }
        };
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t)
            pool.emplace_back(work);
        for (std::thread& t : pool)
            t.join();

        std::vector<double> mean(settings.size()), error(settings.size());
        for (size_t s = 0; s < settings.size(); ++s) {
            double sum = 0, sum2 = 0;
            for (int h = 0; h < headings; ++h) {
                const double d =
                    distance[s * static_cast<size_t>(headings) + static_cast<size_t>(h)];
                sum += d;
                sum2 += d * d;
            }
            mean[s] = sum / headings;
            const double var =
                headings > 1 ? std::max(0.0, (sum2 - headings * mean[s] * mean[s]) / (headings - 1))
                             : 0.0;
            error[s] = std::sqrt(var / headings);
        }
        std::printf("%-20s", qPrintable(name));
        for (size_t s = 0; s < settings.size(); ++s)
            std::printf(" %9.4f (%.3f)", mean[s], error[s]);
        std::printf("\n%-20s", "  error vs last");
        for (size_t s = 0; s < settings.size(); ++s) {
            const double e =
                std::abs(mean[s] - mean.back()) / std::max(1e-9, std::abs(mean.back()));
            sumError[s] += e;
            worstError[s] = std::max(worstError[s], e);
            std::printf(" %15.1f%%", 100 * e);
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    std::printf("%-20s", "mean error");
    for (double e : sumError)
        std::printf(" %15.1f%%", 100 * e / static_cast<double>(gaits.size()));
    std::printf("\n%-20s", "worst error");
    for (double e : worstError)
        std::printf(" %15.1f%%", 100 * e);
    std::printf("\n");
    return 0;
}
