// roombots optimize: runs an optimizer on an objective and prints the best point found.
//
// The command is built in three independent parts so that a new kind of objective only adds a
// problem builder: (1) the options shared by every mode and their parsing (OptimizeOptions),
// (2) building the Problem (a parameter space and an OFCalculator) for the chosen mode, and
// (3) running it with progress on stderr, log, checkpoints and the result on stdout
// (runProblem). Modes: --function NAME (a built-in test function); CONFIG.xml (a simulation of
// a robot configuration) is not built yet.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/optim/checkpoint.h"
#include "core/optim/factory.h"
#include "core/optim/optimization_log.h"
#include "core/optim/run.h"
#include "core/optim/test_functions.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"

#include <QElapsedTimer>
#include <QJsonArray>
#include <limits>
#include <memory>
#include <optional>

namespace roombots::cli {

namespace {

using namespace roombots::optim;

// --------------------------------------------------------------------------------------------
// options shared by every mode

// what the user asked for, whatever the objective
struct OptimizeOptions {
    QString algorithm = QStringLiteral("pso");
    qint64 budget = 10000;
    quint64 seed = 1;
    int threads = 0;  // 0: one per core
    bool json = false;
    QString logPath;
    QString checkpointPath;
    QString resumePath;
    SettingsMap settings;  // --set NAME=VALUE
};

// the command-line options of OptimizeOptions, with their help
struct OptimizeParser {
    QCommandLineOption algorithm{
        QStringLiteral("algorithm"),
        QStringLiteral("Optimizer: pso (default), cmaes, powell or random."),
        QStringLiteral("NAME"), QStringLiteral("pso")};
    QCommandLineOption budget{QStringLiteral("budget"),
                              QStringLiteral("Objective evaluations at most (default 10000)."),
                              QStringLiteral("EVALS"), QStringLiteral("10000")};
    QCommandLineOption seed{QStringLiteral("seed"),
                            QStringLiteral("Seed of the random generator (default 1); the same "
                                           "seed gives the same run, with any --threads."),
                            QStringLiteral("S"), QStringLiteral("1")};
    QCommandLineOption threads{QStringLiteral("threads"),
                               QStringLiteral("Evaluation threads (default: one per core)."),
                               QStringLiteral("N"), QStringLiteral("0")};
    QCommandLineOption set{QStringLiteral("set"),
                           QStringLiteral("An optimizer setting, e.g. --set swarm_size=20 "
                                          "(repeatable; see the list above)."),
                           QStringLiteral("NAME=VALUE")};
    QCommandLineOption json{QStringLiteral("json"),
                            QStringLiteral("Print the result as one JSON object.")};
    QCommandLineOption log{QStringLiteral("log"),
                           QStringLiteral("Write one line per iteration to FILE: CSV with a "
                                          "header, or JSON lines when FILE ends in .jsonl."),
                           QStringLiteral("FILE")};
    QCommandLineOption checkpoint{
        QStringLiteral("checkpoint"),
        QStringLiteral("Save the optimizer state to FILE after every iteration."),
        QStringLiteral("FILE")};
    QCommandLineOption resume{
        QStringLiteral("resume"),
        QStringLiteral("Continue the run saved in FILE (by --checkpoint) on the same "
                       "objective; --algorithm, --budget, --seed and --set are then taken from "
                       "FILE."),
        QStringLiteral("FILE")};

    void addTo(QCommandLineParser& parser) const {
        parser.addOptions({algorithm, budget, seed, threads, set, json, log, checkpoint, resume});
    }

    // reads the options; prints what is wrong and returns false on bad values
    bool read(const QCommandLineParser& parser, OptimizeOptions* o) const {
        bool ok = true;
        o->algorithm = parser.value(algorithm);
        if (!algorithmNames().contains(o->algorithm)) {
            err() << "--algorithm: expected one of " << algorithmNames().join(QStringLiteral(", "))
                  << ", got '" << o->algorithm << "'\n";
            ok = false;
        }
        o->budget =
            intOption(parser, QStringLiteral("budget"), 1, std::numeric_limits<int>::max(), &ok);
        bool seedOk = false;
        o->seed = parser.value(seed).toULongLong(&seedOk);
        if (!seedOk) {
            err() << "--seed: expected an integer in [0, 2^64), got '" << parser.value(seed)
                  << "'\n";
            ok = false;
        }
        o->threads = intOption(parser, QStringLiteral("threads"), 0, 1024, &ok);
        o->json = parser.isSet(json);
        o->logPath = parser.value(log);
        o->checkpointPath = parser.value(checkpoint);
        o->resumePath = parser.value(resume);
        for (const QString& s : parser.values(set)) {
            const int eq = s.indexOf(QLatin1Char('='));
            if (eq <= 0) {
                err() << "--set: expected NAME=VALUE, got '" << s << "'\n";
                ok = false;
                continue;
            }
            o->settings[s.left(eq).trimmed()] = s.mid(eq + 1).trimmed();
        }
        if (o->settings.contains(QStringLiteral("max_evaluations"))) {
            err() << "--set: use --budget instead of max_evaluations\n";
            ok = false;
        }
        return ok;
    }
};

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

// what gets optimized: the space, the objective, and how to describe it in the output
struct Problem {
    ParameterSpace space;
    std::unique_ptr<OFCalculator> objective;
    QJsonObject description;  // merged into the JSON result
};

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

// one progress line on stderr
void printProgress(const LogRow& row) {
    err() << QStringLiteral("iteration %1  evaluations %2  best %3  mean %4  spread %5%6\n")
                 .arg(row.iteration)
                 .arg(row.evaluations)
                 .arg(row.best, 0, 'g', 8)
                 .arg(row.mean, 0, 'g', 4)
                 .arg(row.spread, 0, 'g', 4)
                 .arg(row.failures > 0 ? QStringLiteral("  failures %1").arg(row.failures)
                                       : QString());
    err().flush();
}

// the result on stdout: plain lines or one JSON object
void printResult(const OptimizeOptions& o, const Problem& problem, const Optimizer& optimizer,
                 const RunResult& r) {
    if (o.json) {
        QJsonObject obj = problem.description;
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
        obj[QStringLiteral("best_parameters")] = x;
        obj[QStringLiteral("parameter_names")] = QJsonArray::fromStringList(problem.space.names());
        obj[QStringLiteral("stop_reason")] = r.stopReason;
        printJson(obj);
        return;
    }
    QStringList x;
    for (Eigen::Index i = 0; i < r.bestParameters.size(); ++i)
        x << QString::number(r.bestParameters[i], 'g', 17);
    out() << "best_objective: " << QString::number(r.bestValue, 'g', 17) << "\n"
          << "evaluations: " << r.evaluations << "\n"
          << "best_parameters: " << x.join(QLatin1Char(' ')) << "\n"
          << "stop_reason: " << r.stopReason << "\n";
    out().flush();
}

// runs the optimizer on the problem; returns the exit code
int runProblem(const QString& command, const OptimizeOptions& o, Problem& problem) {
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
        if (o.threads == 1)
            evaluator = std::make_unique<SerialEvaluator>(*problem.objective);
        else
            evaluator = std::make_unique<ThreadPoolEvaluator>(*problem.objective, o.threads);
        // progress at most ten lines a second, the last one always
        QElapsedTimer clock;
        clock.start();
        qint64 lastPrinted = -1000;
        RunCallbacks callbacks;
        callbacks.onIteration = [&](const LogRow& row) {
            if (log)
                log->write(row);
            if (clock.elapsed() - lastPrinted >= 100) {
                printProgress(row);
                lastPrinted = clock.elapsed();
            }
        };
        RunOptions options;
        options.checkpointPath = o.checkpointPath;
        const RunResult r = runOptimization(*optimizer, *evaluator, callbacks, options);
        if (!optimizer->log().empty())
            printProgress(optimizer->log().back());
        printResult(o, problem, *optimizer, r);
        return 0;
    } catch (const Error& e) {
        // files that cannot be written
        err() << command << ": " << e.message() << "\n";
        return 1;
    }
}

}  // namespace

int runOptimize(const QStringList& args) {
    const QString command = args.value(0);
    QCommandLineParser parser;
    parser.addPositionalArgument(
        QStringLiteral("config"),
        QStringLiteral("Robot configuration whose gait to optimize (not built yet)."),
        QStringLiteral("[CONFIG.xml]"));
    const QCommandLineOption function(
        QStringLiteral("function"),
        QStringLiteral("Optimize a test function instead of a simulation: sphere, ellipsoid, "
                       "rosenbrock, rastrigin or schwefel."),
        QStringLiteral("NAME"));
    const QCommandLineOption dimension(QStringLiteral("dimension"),
                                       QStringLiteral("Dimension of the test function (default "
                                                      "10)."),
                                       QStringLiteral("D"), QStringLiteral("10"));
    parser.addOptions({function, dimension});
    const OptimizeParser common;
    common.addTo(parser);
    const QString description =
        QStringLiteral(
            "Runs an optimizer and prints best_objective, evaluations and best_parameters.\n"
            "Progress goes to stderr, one line per iteration (at most ten a second).\n\n") +
        testFunctionHelp() + QLatin1Char('\n') + settingsHelp();
    const int exit = parseOrExit(parser, args, description);
    if (exit >= 0)
        return exit;

    // the mode: a configuration file or a test function
    const QStringList positional = parser.positionalArguments();
    if (!positional.isEmpty()) {
        err() << command << ": optimizing the gait of a configuration (" << positional.first()
              << ") needs the simulation-backed objective, which is not built yet; use "
                 "--function NAME to try an optimizer on a test function\n";
        return 2;
    }
    if (!parser.isSet(function)) {
        err() << command << ": expected --function NAME (or a CONFIG.xml, not built yet)\n"
              << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    OptimizeOptions options;
    std::optional<Problem> problem =
        functionProblem(parser, parser.value(function), QStringLiteral("dimension"));
    if (!common.read(parser, &options) || !problem) {
        err() << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    return runProblem(command, options, *problem);
}

}  // namespace roombots::cli
