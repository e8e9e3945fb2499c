#pragma once
// The parts of `roombots optimize` that other commands share (`roombots serve` runs the same
// optimizer with the same options, progress and result, evaluating on remote workers): the
// options and their parsing, building the Problem (a parameter space and an OFCalculator) for
// a mode, and running it as a sim::OptimizationSession (the studio's too) with progress on
// stderr and the result on stdout.

#include "app/cli/cli_util.h"
#include "core/model/config.h"
#include "core/optim/evaluator.h"
#include "core/optim/factory.h"
#include "core/optim/optimizer.h"
#include "core/optim/run.h"
#include "core/optim/settings.h"
#include "sim/optimization_session.h"

#include <QCommandLineParser>
#include <QJsonObject>
#include <functional>
#include <memory>
#include <optional>

namespace roombots::cli {

using optim::OFCalculator;
using optim::ParameterSpace;
using optim::SettingsMap;

/// What the user asked for, whatever the objective.
struct OptimizeOptions {
    QString algorithm = QStringLiteral("pso");
    qint64 budget = 10000;
    quint64 seed = 1;
    int threads = 0;  // 0: one per core
    bool json = false;
    QString logPath;
    QString checkpointPath;
    QString resumePath;
    SettingsMap settings;     // --set NAME=VALUE
    int checkStarts = 8;      // CONFIG.xml: starts the best gait is checked from, 0 for none
    bool checkEngine = true;  // and the same in the other engine (--no-check-engine: not)
    // what the command line gave (with --resume: the budget extends the run; the algorithm,
    // seed and settings must be the checkpoint's)
    bool budgetGiven = false;
    bool algorithmGiven = false;
    bool seedGiven = false;
    SettingsMap givenSettings;
};

/// The command-line options of OptimizeOptions, with their help.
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
                       "objective (a different robot, CPG, simulation or servo setting is "
                       "refused, naming what differs). The algorithm, its settings and the seed "
                       "come from FILE (--algorithm, --seed and --set must agree with it); "
                       "--budget and --iterations raise its limits (a run that stopped at its "
                       "limit goes on)."),
        QStringLiteral("FILE")};

    QCommandLineOption checkStarts{
        QStringLiteral("check-starts"),
        QStringLiteral("With CONFIG.xml: once the run is over, simulate the best gait from K "
                       "starts turned 360/K degrees apart and print its mean distance and "
                       "range (default 8; 0: no check). An optimizer's best is often a lucky "
                       "run of a gait whose distance depends on its start."),
        QStringLiteral("K"), QStringLiteral("8")};

    QCommandLineOption engine = engineOption();
    QCommandLineOption robust = robustOption();
    QCommandLineOption checkEngine{
        QStringLiteral("check-engine"),
        QStringLiteral("With CONFIG.xml: check the best gait from the same starts in the other "
                       "engine too, print both distances and flag a gait whose engines "
                       "disagree by more than 25% (the default; a gait that walks in both is a "
                       "better candidate for a real robot than one exploiting an engine).")};
    QCommandLineOption noCheckEngine{QStringLiteral("no-check-engine"),
                                     QStringLiteral("Do not check the best gait in the other "
                                                    "engine.")};

    /// false: no --threads option (the command says where evaluations run in its own way).
    bool withThreads = true;

    /// Adds the options to parser.
    void addTo(QCommandLineParser& parser) const {
        parser.addOptions({algorithm, budget, seed, set, json, log, checkpoint, resume, checkStarts,
                           engine, robust, checkEngine, noCheckEngine});
        if (withThreads)
            parser.addOption(threads);
    }

    /// Reads the options; prints what is wrong and returns false on bad values.
    bool read(const QCommandLineParser& parser, OptimizeOptions* o) const {
        bool ok = true;
        o->algorithm = parser.value(algorithm);
        if (!optim::algorithmNames().contains(o->algorithm)) {
            err() << "--algorithm: expected one of "
                  << optim::algorithmNames().join(QStringLiteral(", ")) << ", got '" << o->algorithm
                  << "'\n";
            ok = false;
        }
        o->budget =
            intOption(parser, QStringLiteral("budget"), 1, std::numeric_limits<int>::max(), &ok);
        o->budgetGiven = parser.isSet(budget);
        bool seedOk = false;
        o->seed = parser.value(seed).toULongLong(&seedOk);
        if (!seedOk) {
            err() << "--seed: expected an integer in [0, 2^64), got '" << parser.value(seed)
                  << "'\n";
            ok = false;
        }
        if (withThreads)
            o->threads = intOption(parser, QStringLiteral("threads"), 0, 1024, &ok);
        o->checkStarts = intOption(parser, QStringLiteral("check-starts"), 0, 360, &ok);
        if (parser.isSet(checkEngine) && parser.isSet(noCheckEngine)) {
            err() << "--check-engine and --no-check-engine contradict each other\n";
            ok = false;
        }
        o->checkEngine = !parser.isSet(noCheckEngine);
        if (parser.isSet(checkEngine) && o->checkStarts == 0) {
            err() << "--check-engine needs --check-starts above 0\n";
            ok = false;
        }
        o->checkEngine = o->checkEngine && o->checkStarts > 0;
        o->json = parser.isSet(json);
        o->logPath = parser.value(log);
        o->checkpointPath = parser.value(checkpoint);
        o->resumePath = parser.value(resume);
        o->algorithmGiven = parser.isSet(algorithm);
        o->seedGiven = parser.isSet(seed);
        for (const QString& s : parser.values(set)) {
            const int eq = s.indexOf(QLatin1Char('='));
            if (eq <= 0) {
                err() << "--set: expected NAME=VALUE, got '" << s << "'\n";
                ok = false;
                continue;
            }
            o->settings[s.left(eq).trimmed()] = s.mid(eq + 1).trimmed();
            o->givenSettings[s.left(eq).trimmed()] = s.mid(eq + 1).trimmed();
        }
        if (o->settings.contains(QStringLiteral("max_evaluations"))) {
            err() << "--set: use --budget instead of max_evaluations\n";
            ok = false;
        }
        return ok;
    }
};
/// The settings of every algorithm with their defaults, for --help.
QString settingsHelp();

/// What gets optimized (the space, the objective, the robot in CONFIG.xml mode), and how to
/// describe it in the output.
struct Problem : sim::OptimizationProblem {
    QJsonObject description;       // merged into the JSON result
    int iterations = 0;            // the iteration budget, 0 for none
    bool iterationsGiven = false;  // --iterations on the command line
};

/// CONFIG.xml mode: the gait of a robot; the file's <optimizer> gives the defaults of o (and
/// the option "iterations", when the parser has it). Prints what is wrong and returns nothing
/// on errors.
std::optional<Problem> configProblem(const QString& path, const QCommandLineParser& parser,
                                     OptimizeOptions* o);

/// --function NAME --dimension D mode. Prints what is wrong and returns nothing on errors.
std::optional<Problem> functionProblem(const QCommandLineParser& parser, const QString& name,
                                       const QString& dimensionOption);

/// The settings of the session that runs o on problem (output: the --output file).
sim::SessionSettings sessionSettings(const OptimizeOptions& o, const Problem& problem,
                                     const QString& outputPath);

/// One progress line on stderr, with the rate, and the time left when the number of
/// iterations is known.
void printProgress(const sim::SessionProgress& progress);

/// Where runProblem() evaluates and how it drives the run; empty members take the defaults.
struct Backend {
    /// The evaluator (default: this thread for --threads 1, else a thread pool). May throw
    /// roombots::Error (exit code 1).
    sim::OptimizationSession::EvaluatorFactory makeEvaluator;
    /// The driver (default: optim::runOptimization).
    sim::OptimizationSession::Driver run;
};

/// Runs the optimizer on the problem (progress, --log, --checkpoint, --output, result);
/// returns the exit code: 0, 1 for files that cannot be written, 2 for bad settings or a bad
/// checkpoint.
int runProblem(const QString& command, const OptimizeOptions& o, Problem& problem,
               const QString& outputPath = QString(), const Backend& backend = {});

}  // namespace roombots::cli
