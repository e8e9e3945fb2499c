// The convergence study behind the default time step and solver iterations, over several
// gaits: for each gait and setting, its mean distance over K headings (360/K degrees apart),
// the standard error, and the error relative to the finest setting (the last column); then the
// mean and worst error per setting over the gaits. One gait at a time: `roombots convergence`
// (sim/convergence.h explains why the mean over headings is what converges).
//   sim_convergence [--headings K] [--threads N] [--settings MS/IT,...] [CONFIG.xml ...]
//   (default: K 8, one thread per core, the settings below, the example quadruped, snake and
//   hexapod; a setting is the time step in ms and the QuickStep iterations, LCP for the exact
//   solver, the last one the reference)
#include "core/model/config_xml.h"
#include "sim/convergence.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

using namespace roombots;

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QStringList args = app.arguments().mid(1);
    int headings = 8;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    QStringList files;
    // the last setting is the reference
    std::vector<sim::SolverSetting> settings = {{0.004, 40},  {0.002, 20}, {0.002, 40},
                                                {0.001, 20},  {0.001, 40}, {0.0005, 40},
                                                {0.0005, 160}};
    for (int i = 0; i < args.size(); ++i) {
        if (args[i] == QLatin1String("--settings") && i + 1 < args.size()) {
            settings.clear();
            for (const QString& item : args[++i].split(QLatin1Char(','))) {
                QString error;
                const std::optional<sim::SolverSetting> s = sim::parseSolverSetting(item, &error);
                if (!s) {
                    std::fprintf(stderr, "--settings: %s\n", qPrintable(error));
                    return 2;
                }
                settings.push_back(*s);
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
                qPrintable(settings.back().label()));
    std::printf("%-20s", "gait");
    for (const sim::SolverSetting& s : settings)
        std::printf(" %16s", qPrintable(s.label()));
    std::printf("\n");
    std::vector<double> sumError(settings.size(), 0.0), worstError(settings.size(), 0.0);
    for (const auto& [name, base] : gaits) {
        const std::vector<sim::SettingResult> rows =
            sim::runConvergenceStudy(base, settings, headings, threads);
        std::printf("%-20s", qPrintable(name));
        for (const sim::SettingResult& r : rows)
            std::printf(" %9.4f (%.3f)", r.mean, r.standardError);
        std::printf("\n%-20s", "  error vs last");
        for (size_t s = 0; s < settings.size(); ++s) {
            const double e = rows[s].relativeError;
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
