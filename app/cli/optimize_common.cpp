#include "app/cli/optimize_common.h"

#include "core/model/config_xml.h"
#include "core/optim/checkpoint.h"
#include "core/optim/factory.h"
#include "core/optim/optimization_log.h"
#include "core/optim/test_functions.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"

#include <QElapsedTimer>
#include <QJsonArray>
#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace roombots::cli {

using namespace roombots::optim;

// the settings of every algorithm with their defaults, for --help
QString settingsHelp() {
    QString text = QStringLiteral("Optimizer settings (--set NAME=VALUE), with defaults:\n");
    const SettingsMap common = OptimizerSettings().toMap();
    text += QStringLiteral("  all:");
    for (auto it = common.constBegin(); it != common.constEnd(); ++it)
        if (it.key() != QLatin1String("max_evaluations"))
            text += QStringLiteral(" %1=%2").arg(it.key(), it.value());
    text += QLatin1Char('\n');
    for (const QString& algorithm : algorithmNames()) {
        const SettingsMap all = defaultSettings(algorithm);
        // wrapped at 90 columns
        QString line = QStringLiteral("  %1:").arg(algorithm);
        for (auto it = all.constBegin(); it != all.constEnd(); ++it) {
            if (common.contains(it.key()))
                continue;
            const QString item = QStringLiteral(" %1=%2").arg(it.key(), it.value());
            if (line.size() + item.size() > 90) {
                text += line + QLatin1Char('\n');
                line = QStringLiteral("    ");
            }
            line += item;
        }
        text += line + QLatin1Char('\n');
    }
    return text;
}

// --------------------------------------------------------------------------------------------
// the objective of each mode

// CONFIG.xml: the gait of a robot; the file's <optimizer> gives the defaults
std::optional<Problem> configProblem(const QString& path, const QCommandLineParser& parser,
                                     OptimizeOptions* o) {
    const model::ConfigReadResult r = model::readConfigFile(path);
    if (!r.config) {
        err() << r.errorText() << "\n";
        return std::nullopt;
    }
    Problem p;
    p.config = *r.config;
    try {
        p.space = sim::parameterSpace(*p.config);
    } catch (const Error& e) {
        err() << path << ": " << e.message() << "\n";
        return std::nullopt;
    }
    if (p.space.size() == 0) {
        err() << path << ": the configuration has no open parameters to optimize\n";
        return std::nullopt;
    }
    const model::OptimizerSpec& spec = p.config->optimizer;
    if (!parser.isSet(QStringLiteral("algorithm")))
        o->algorithm = spec.algorithm;
    if (!parser.isSet(QStringLiteral("seed")))
        o->seed = spec.seed;
    if (!parser.isSet(QStringLiteral("budget")))
        o->budget = std::numeric_limits<int>::max();
    // the file's settings, then --set on top
    if (!parser.isSet(QStringLiteral("algorithm")) || o->algorithm == spec.algorithm) {
        SettingsMap merged;
        for (const auto& [name, value] : spec.settings)
            merged[name] = value;
        for (auto it = o->settings.constBegin(); it != o->settings.constEnd(); ++it)
            merged[it.key()] = it.value();
        o->settings = merged;
    }
    bool ok = true;
    p.iterations = parser.isSet(QStringLiteral("iterations"))
                       ? intOption(parser, QStringLiteral("iterations"), 1, 1000000, &ok)
                       : spec.iterations;
    if (!ok)
        return std::nullopt;
    o->settings[QStringLiteral("max_iterations")] = QString::number(p.iterations);
    p.description = {{QStringLiteral("config"), path}};
    p.objective = std::make_unique<sim::GaitCalculator>(*p.config);
    return p;
}

// --function NAME --dimension D
std::optional<Problem> functionProblem(const QCommandLineParser& parser, const QString& name,
                                       const QString& dimensionOption) {
    bool ok = true;
    const int dimension = intOption(parser, dimensionOption, 1, 10000, &ok);
    if (!ok)
        return std::nullopt;
    if (!testFunctionNames().contains(name)) {
        err() << "--function: expected one of " << testFunctionNames().join(QStringLiteral(", "))
              << ", got '" << name << "'\n";
        return std::nullopt;
    }
    try {
        auto f = std::make_unique<TestFunction>(TestFunction::byName(name, dimension));
        Problem p;
        p.space = f->domain();
        p.description = {{QStringLiteral("function"), name},
                         {QStringLiteral("dimension"), dimension}};
        p.objective = std::move(f);
        return p;
    } catch (const Error& e) {
        err() << "--function: " << e.message() << "\n";
        return std::nullopt;
    }
}

// --------------------------------------------------------------------------------------------
// running a problem, whatever its objective

// the optimizer: a new one, or the one saved in --resume
std::unique_ptr<Optimizer> makeOrResume(const OptimizeOptions& o, const Problem& problem) {
    if (!o.resumePath.isEmpty()) {
        std::unique_ptr<Optimizer> optimizer = loadCheckpoint(o.resumePath);
        if (optimizer->space() != problem.space)
            throw Error(QStringLiteral("%1: the checkpoint was made for another parameter space "
                                       "(%2 dimensions: %3)")
                            .arg(o.resumePath)
                            .arg(optimizer->space().size())
                            .arg(optimizer->space().names().join(QStringLiteral(", "))));
        return optimizer;
    }
    SettingsMap settings = o.settings;
    settings[QStringLiteral("max_evaluations")] = QString::number(o.budget);
    return makeOptimizer(o.algorithm, problem.space, settings, o.seed);
}

// one progress line on stderr: with the rate, and the time left when the number of
// iterations is known
void printProgress(const LogRow& row, double seconds, qint64 evaluationsBefore,
                   int iterationsBefore, int iterations) {
    const double rate =
        seconds > 0 ? static_cast<double>(row.evaluations - evaluationsBefore) / seconds : 0.0;
    QString eta;
    const qint64 done = row.iteration - iterationsBefore;
    if (iterations > 0 && done > 0 && seconds > 0) {
        const double left =
            seconds / done * static_cast<double>(std::max<qint64>(0, iterations - row.iteration));
        eta = QStringLiteral("  ETA %1 s").arg(left, 0, 'f', 0);
    }
    err() << QStringLiteral(
                 "iteration %1  evaluations %2  best %3  mean %4  spread %5  %6 eval/s%7%8\n")
                 .arg(row.iteration)
                 .arg(row.evaluations)
                 .arg(row.best, 0, 'g', 8)
                 .arg(row.mean, 0, 'g', 4)
                 .arg(row.spread, 0, 'g', 4)
                 .arg(rate, 0, 'f', 1)
                 .arg(eta)
                 .arg(row.failures > 0 ? QStringLiteral("  failures %1").arg(row.failures)
                                       : QString());
    err().flush();
}

// the best gait from o.checkStarts starts, when there is one to check
std::optional<sim::StartsCheck> checkStarts(const OptimizeOptions& o, const Problem& problem,
                                            const RunResult& r) {
    if (!problem.config || o.checkStarts <= 0 || r.bestParameters.size() != problem.space.size() ||
        !std::isfinite(r.bestValue))
        return std::nullopt;
    const int threads =
        o.threads > 0 ? o.threads : std::max(1, int(std::thread::hardware_concurrency()));
    err() << "checking the best gait from " << o.checkStarts << " starts\n";
    err().flush();
    return sim::checkFromStarts(sim::withParameters(*problem.config, r.bestParameters),
                                o.checkStarts, threads);
}

// the result on stdout: plain lines or one JSON object
void printResult(const OptimizeOptions& o, const Problem& problem, const Optimizer& optimizer,
                 const RunResult& r, const std::optional<sim::StartsCheck>& starts,
                 double wallTime) {
    const auto finite = [](double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(); };
    if (o.json) {
        QJsonObject obj = problem.description;
        obj[QStringLiteral("wall_time")] = wallTime;
        if (problem.config) {
            // the gait: distance from the objective 1 / (1 + D), parameters by name
            obj[QStringLiteral("best_distance")] = std::isfinite(r.bestValue) && r.bestValue > 0
                                                       ? QJsonValue(1.0 / r.bestValue - 1.0)
                                                       : QJsonValue();
            QJsonObject named;
            for (int i = 0; i < problem.space.size() && i < r.bestParameters.size(); ++i)
                named[problem.space.dimension(i).name] = r.bestParameters[i];
            obj[QStringLiteral("best_parameters")] = named;
        }
        if (starts) {
            QJsonObject check;
            check[QStringLiteral("count")] = int(starts->runs.distances.size());
            check[QStringLiteral("mean")] = finite(starts->runs.mean);
            check[QStringLiteral("standard_error")] = finite(starts->runs.standardError);
            check[QStringLiteral("min")] = finite(starts->min);
            check[QStringLiteral("max")] = finite(starts->max);
            check[QStringLiteral("failures")] = starts->runs.failures;
            QJsonArray distances;
            for (double d : starts->runs.distances)
                distances.append(finite(d));
            check[QStringLiteral("distances")] = distances;
            check[QStringLiteral("depends_on_start")] = starts->dependsOnStart;
            obj[QStringLiteral("starts")] = check;
        }
        QJsonArray x;
        for (Eigen::Index i = 0; i < r.bestParameters.size(); ++i)
            x.append(r.bestParameters[i]);
        obj[QStringLiteral("algorithm")] = optimizer.algorithm();
        // seeds beyond 2^53 do not fit a JSON number exactly
        const quint64 seed = optimizer.seed();
        obj[QStringLiteral("seed")] = seed <= (quint64(1) << 53)
                                          ? QJsonValue(static_cast<double>(seed))
                                          : QJsonValue(QString::number(seed));
        obj[QStringLiteral("best_objective")] =
            std::isfinite(r.bestValue) ? QJsonValue(r.bestValue) : QJsonValue();
        obj[QStringLiteral("evaluations")] = r.evaluations;
        obj[QStringLiteral("iterations")] = optimizer.iteration();
        if (!problem.config)
            obj[QStringLiteral("best_parameters")] = x;
        obj[QStringLiteral("parameter_names")] = QJsonArray::fromStringList(problem.space.names());
        obj[QStringLiteral("stop_reason")] = r.stopReason;
        printJson(obj);
        return;
    }
    QStringList x;
    for (Eigen::Index i = 0; i < r.bestParameters.size(); ++i)
        x << QString::number(r.bestParameters[i], 'g', 17);
    out() << "best_objective: " << QString::number(r.bestValue, 'g', 17) << "\n";
    if (problem.config && r.bestValue > 0)
        out() << "best_distance: " << QString::number(1.0 / r.bestValue - 1.0, 'f', 4) << " m\n";
    if (starts) {
        out() << starts->summary() << "\n";
        if (starts->dependsOnStart)
            out() << "  its distance depends on its start: the best may be a lucky run. Compare "
                     "gaits by their mean over starts (trials in <simulation>) and check this "
                     "one with 'roombots convergence'.\n";
    }
    out() << "evaluations: " << r.evaluations << "\n"
          << "best_parameters: " << x.join(QLatin1Char(' ')) << "\n";
    if (problem.config)
        for (int i = 0; i < problem.space.size() && i < r.bestParameters.size(); ++i)
            out() << "  " << problem.space.dimension(i).name << " = "
                  << QString::number(r.bestParameters[i], 'g', 8) << "\n";
    out() << "stop_reason: " << r.stopReason << "\n"
          << "wall_time: " << QString::number(wallTime, 'f', 2) << " s\n";
    out().flush();
}

// runs the optimizer on the problem; returns the exit code
int runProblem(const QString& command, const OptimizeOptions& o, Problem& problem,
               const QString& outputPath, const Backend& backend) {
    // bad settings or a bad checkpoint are argument errors
    std::unique_ptr<Optimizer> optimizer;
    try {
        optimizer = makeOrResume(o, problem);
    } catch (const Error& e) {
        err() << command << ": " << e.message() << "\n";
        return 2;
    }
    try {
        std::unique_ptr<LogWriter> log;
        if (!o.logPath.isEmpty())
            log = std::make_unique<LogWriter>(o.logPath, LogWriter::formatForPath(o.logPath),
                                              problem.space);
        // evaluation in this thread or on a pool
        std::unique_ptr<Evaluator> evaluator;
        if (backend.makeEvaluator)
            evaluator = backend.makeEvaluator(problem);
        else if (o.threads == 1)
            evaluator = std::make_unique<SerialEvaluator>(*problem.objective);
        else
            evaluator = std::make_unique<ThreadPoolEvaluator>(*problem.objective, o.threads);
        // progress at most ten lines a second, the last one always
        QElapsedTimer clock;
        clock.start();
        qint64 lastPrinted = -1000;
        int lastPrintedIteration = -1;
        const qint64 evaluationsBefore = optimizer->evaluations();
        const int iterationsBefore = optimizer->iteration();
        auto seconds = [&clock] { return static_cast<double>(clock.nsecsElapsed()) * 1e-9; };
        RunCallbacks callbacks;
        callbacks.onIteration = [&](const LogRow& row) {
            if (log)
                log->write(row);
            if (clock.elapsed() - lastPrinted >= 100) {
                printProgress(row, seconds(), evaluationsBefore, iterationsBefore,
                              problem.iterations);
                lastPrinted = clock.elapsed();
                lastPrintedIteration = row.iteration;
            }
        };
        RunOptions options;
        options.checkpointPath = o.checkpointPath;
        const RunResult r = backend.run
                                ? backend.run(*optimizer, *evaluator, callbacks, options)
                                : runOptimization(*optimizer, *evaluator, callbacks, options);
        if (!optimizer->log().empty() && optimizer->log().back().iteration != lastPrintedIteration)
            printProgress(optimizer->log().back(), seconds(), evaluationsBefore, iterationsBefore,
                          problem.iterations);
        // the best gait written back into a valid configuration
        if (!outputPath.isEmpty() && problem.config &&
            r.bestParameters.size() == problem.space.size()) {
            model::RobotConfig best = sim::withParameters(*problem.config, r.bestParameters);
            QString error;
            if (!model::saveConfigFile(best, outputPath, &error))
                throw Error(error);
        }
        const double wallTime = seconds();
        const std::optional<sim::StartsCheck> starts = checkStarts(o, problem, r);
        printResult(o, problem, *optimizer, r, starts, wallTime);
        return 0;
    } catch (const Error& e) {
        // files that cannot be written
        err() << command << ": " << e.message() << "\n";
        return 1;
    }
}

}  // namespace roombots::cli
