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
    if (!applyEngineOption(parser, &*p.config))
        return std::nullopt;
    try {
        p.space = model::parameterSpace(*p.config);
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
    p.iterationsGiven = parser.isSet(QStringLiteral("iterations"));
    p.iterations = p.iterationsGiven
                       ? intOption(parser, QStringLiteral("iterations"), 1, 1000000, &ok)
                       : spec.iterations;
    if (!ok)
        return std::nullopt;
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

// the session's settings: the options, and the iterations of CONFIG.xml mode
sim::SessionSettings sessionSettings(const OptimizeOptions& o, const Problem& problem,
                                     const QString& outputPath) {
    sim::SessionSettings s;
    s.algorithm = o.algorithm;
    s.settings = o.settings;
    s.seed = o.seed;
    s.iterations = problem.iterations;
    s.budget = o.budget;
    s.threads = o.threads;
    s.resumePath = o.resumePath;
    if (!o.resumePath.isEmpty()) {
        s.resumeIterations = problem.iterationsGiven ? problem.iterations : 0;
        s.resumeBudget = o.budgetGiven ? o.budget : 0;
    }
    s.checkpointPath = o.checkpointPath;
    s.logPath = o.logPath;
    s.outputPath = outputPath;
    s.checkStarts = o.checkStarts;
    s.checkOtherEngine = o.checkEngine;
    return s;
}

// one progress line on stderr: with the rate, and the time left when the number of
// iterations is known
void printProgress(const sim::SessionProgress& p) {
    const LogRow& row = p.row;
    const QString eta =
        p.secondsLeft >= 0 ? QStringLiteral("  ETA %1 s").arg(p.secondsLeft, 0, 'f', 0) : QString();
    err() << QStringLiteral(
                 "iteration %1  evaluations %2  best %3  mean %4  spread %5  %6 eval/s%7%8\n")
                 .arg(row.iteration)
                 .arg(row.evaluations)
                 .arg(row.best, 0, 'g', 8)
                 .arg(row.mean, 0, 'g', 4)
                 .arg(row.spread, 0, 'g', 4)
                 .arg(p.evaluationsPerSecond, 0, 'f', 1)
                 .arg(eta)
                 .arg(row.failures > 0 ? QStringLiteral("  failures %1").arg(row.failures)
                                       : QString());
    err().flush();
}

// the result on stdout: plain lines or one JSON object
void printResult(const OptimizeOptions& o, const Problem& problem, const Optimizer& optimizer,
                 const sim::SessionResult& result) {
    const RunResult& r = result.run;
    const std::optional<sim::StartsCheck>& starts = result.starts;
    const double wallTime = result.wallTime;
    const auto finite = [](double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(); };
    const model::Engine engine =
        problem.config ? problem.config->simulation.engine : model::Engine::Ode;
    const auto engineName = [](model::Engine e) {
        return e == model::Engine::Mujoco ? QStringLiteral("MuJoCo") : QStringLiteral("ODE");
    };
    const model::Engine other =
        engine == model::Engine::Ode ? model::Engine::Mujoco : model::Engine::Ode;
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
            check[QStringLiteral("engine")] = model::choiceName(engine);
            obj[QStringLiteral("starts")] = check;
        }
        if (const std::optional<sim::StartsCheck>& o2 = result.otherEngine) {
            QJsonObject check;
            check[QStringLiteral("engine")] = model::choiceName(other);
            check[QStringLiteral("mean")] = finite(o2->runs.mean);
            check[QStringLiteral("min")] = finite(o2->min);
            check[QStringLiteral("max")] = finite(o2->max);
            check[QStringLiteral("failures")] = o2->runs.failures;
            obj[QStringLiteral("other_engine")] = check;
            if (starts)
                obj[QStringLiteral("engines_agree")] = sim::enginesAgree(*starts, *o2);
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
        out() << (result.otherEngine ? engineName(engine) + QStringLiteral(" ") : QString())
              << starts->summary() << "\n";
        if (result.otherEngine) {
            out() << engineName(other) << " " << result.otherEngine->summary() << "\n";
            if (!sim::enginesAgree(*starts, *result.otherEngine))
                out() << "  warning: " << sim::enginesVerdict(*starts, engine, *result.otherEngine)
                      << ": the gait may exploit one engine's model rather than walk; a gait for "
                         "a real robot should walk in both.\n";
        }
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

// what the command line asks that differs from the resumed run's algorithm, seed or settings
static QStringList resumeConflicts(const OptimizeOptions& o, const Optimizer& resumed) {
    QStringList out;
    if (o.algorithmGiven && o.algorithm != resumed.algorithm())
        out << QStringLiteral("its algorithm is %1, not %2").arg(resumed.algorithm(), o.algorithm);
    if (o.seedGiven && o.seed != resumed.seed())
        out << QStringLiteral("its seed is %1, not %2").arg(resumed.seed()).arg(o.seed);
    SettingsMap effective = resumed.settings().toMap();
    const SettingsMap own = resumed.algorithmSettings();
    for (auto it = own.constBegin(); it != own.constEnd(); ++it)
        effective[it.key()] = it.value();
    for (auto it = o.givenSettings.constBegin(); it != o.givenSettings.constEnd(); ++it) {
        const QString was = effective.value(it.key());
        bool a = false, b = false;
        const double x = was.toDouble(&a), y = it.value().toDouble(&b);
        if (was != it.value() && !(a && b && x == y))
            out << QStringLiteral("its %1 is %2, not %3")
                       .arg(it.key(), was.isEmpty() ? QStringLiteral("(not a setting)") : was,
                            it.value());
    }
    return out;
}

// runs the optimizer on the problem; returns the exit code
int runProblem(const QString& command, const OptimizeOptions& o, Problem& problem,
               const QString& outputPath, const Backend& backend) {
    // bad settings or a bad checkpoint are argument errors
    std::unique_ptr<sim::OptimizationSession> session;
    try {
        session = std::make_unique<sim::OptimizationSession>(
            problem, sessionSettings(o, problem, outputPath));
    } catch (const Error& e) {
        err() << command << ": " << e.message() << "\n";
        return 2;
    }
    if (!o.resumePath.isEmpty()) {
        const QStringList conflicts = resumeConflicts(o, session->optimizer());
        if (!conflicts.isEmpty()) {
            err() << command << ": --resume continues the run saved in " << o.resumePath
                  << " as it was started: " << conflicts.join(QStringLiteral("; "))
                  << " (leave these options out, or start a new run)\n";
            return 2;
        }
    }
    session->setEvaluatorFactory(backend.makeEvaluator);
    session->setDriver(backend.run);

    // progress at most ten lines a second, the last one always
    QElapsedTimer clock;
    clock.start();
    qint64 lastPrinted = -1000;
    std::optional<sim::SessionProgress> last, lastShown;
    QObject::connect(session.get(), &sim::OptimizationSession::iterationCompleted,
                     [&](const sim::SessionProgress& p) {
                         last = p;
                         if (clock.elapsed() - lastPrinted >= 100) {
                             printProgress(p);
                             lastPrinted = clock.elapsed();
                             lastShown = p;
                         }
                     });
    QObject::connect(
        session.get(), &sim::OptimizationSession::stateChanged, [&](sim::SessionState state) {
            if (state != sim::SessionState::Checking)
                return;
            if (last && (!lastShown || lastShown->row.iteration != last->row.iteration))
                printProgress(*last);
            lastShown = last;
            err() << "checking the best gait from " << o.checkStarts << " starts\n";
            err().flush();
        });
    const sim::SessionResult result = session->run();
    if (last && (!lastShown || lastShown->row.iteration != last->row.iteration))
        printProgress(*last);
    if (!result.error.isEmpty()) {
        // files that cannot be written, a back-end that cannot start
        err() << command << ": " << result.error << "\n";
        return 1;
    }
    printResult(o, problem, session->optimizer(), result);
    return 0;
}

}  // namespace roombots::cli
