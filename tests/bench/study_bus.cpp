// The distributed CPG on a Roombots bus: how the latency and the loss of the messages between
// modules change the phase locking and the distance of a gait. For each bus (delay per hop,
// loss per hop) the gait's mean distance over K headings (360/K degrees apart), the RMS of its
// links' phase errors over the second half of each run, and the mean age of the states its
// links read; the first rows are the central CPG and the distributed one on a perfect bus.
//   study_bus [--headings K] [--threads N] [CONFIG.xml]
//   (default: K 8, one thread per core, the report's optimized quadruped)
#include "core/cpg/distributed_network.h"
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"

#include <QCoreApplication>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

using namespace roombots;

namespace {

struct Row {
    model::CpgMode cpg = model::CpgMode::Central;
    double delay = 0, loss = 0;  // [s], [1]
    sim::GaitResult result;
    double linkAge = 0;  // [s], of the first heading
};

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments().mid(1);
    int headings = 8;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    QString file = QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped-optimized.xml");
    for (int i = 0; i < args.size(); ++i) {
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
            std::fprintf(stderr, "usage: study_bus [--headings K] [--threads N] [FILE]\n");
            return 2;
        } else {
            file = args[i];
        }
    }
    const model::ConfigReadResult read = model::readConfigFile(file);
    if (!read.config) {
        std::fprintf(stderr, "%s\n", qPrintable(read.errorText()));
        return 1;
    }
    model::RobotConfig base = *read.config;
    base.simulation.trials = headings;

    std::vector<Row> rows;
    rows.push_back({model::CpgMode::Central, 0, 0, {}, 0});
    for (double delay : {0.0, 0.01, 0.02, 0.05, 0.1})
        for (double loss : {0.0, 0.1, 0.3, 0.5})
            rows.push_back({model::CpgMode::Distributed, delay, loss, {}, 0});

    std::atomic<size_t> next{0};
    auto work = [&] {
        for (size_t i = next++; i < rows.size(); i = next++) {
            Row& row = rows[i];
            model::RobotConfig config = base;
            config.simulation.cpg = row.cpg;
            config.simulation.busDelay = row.delay;
            config.simulation.busLoss = row.loss;
            row.result = sim::evaluateGait(config, 0, [&row](const sim::Simulation& s) {
                if (s.distributedNetwork())
                    row.linkAge = s.distributedNetwork()->stats().meanLinkAge;
            });
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back(work);
    for (std::thread& t : pool)
        t.join();

    std::printf("%s, %d headings, control step %g ms\n\n", qPrintable(file), headings,
                base.simulation.controlStep * 1e3);
    std::printf(
        "| CPG | delay per hop [ms] | loss per hop | link age [ms] | phase error RMS "
        "[deg] | distance [m] | vs central |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    const double central = rows.front().result.distance;
    for (const Row& row : rows) {
        const sim::GaitResult& r = row.result;
        if (!r.ok) {
            std::printf("| %s | %g | %g | | | failed: %s | |\n",
                        qPrintable(model::choiceName(row.cpg)), row.delay * 1e3, row.loss,
                        qPrintable(r.error));
            continue;
        }
        std::printf("| %s | %g | %g | %.1f | %.1f | %.3f | %+.0f%% |\n",
                    qPrintable(model::choiceName(row.cpg)), row.delay * 1e3, row.loss,
                    row.linkAge * 1e3, r.phaseErrorRms, r.distance,
                    central > 0 ? 100.0 * (r.distance - central) / central : 0.0);
    }
    return 0;
}
