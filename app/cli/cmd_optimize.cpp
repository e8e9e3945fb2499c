// roombots optimize: runs an optimizer on an objective and prints the best point found.
//
// The command is built in three independent parts so that a new kind of objective only adds a
// problem builder: (1) the options shared by every mode and their parsing (OptimizeOptions),
// (2) building the Problem (a parameter space and an OFCalculator) for the chosen mode, and
// (3) running it with progress on stderr, log, checkpoints and the result on stdout
// (runProblem). Modes: --function NAME (a built-in test function); CONFIG.xml (the gait of a
// robot configuration, simulated in ODE: objective 1 / (1 + distance)). The parts live in
// optimize_common.h, shared with `roombots serve`.
#include "app/cli/commands.h"
#include "app/cli/optimize_common.h"
#include "core/optim/test_functions.h"

namespace roombots::cli {

int runOptimize(const QStringList& args) {
    const QString command = args.value(0);
    QCommandLineParser parser;
    parser.addPositionalArgument(
        QStringLiteral("config"),
        QStringLiteral("Robot configuration whose gait to optimize (its <optimizer> gives the "
                       "defaults of --algorithm, --seed, --iterations and the settings)."),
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
    const QCommandLineOption iterations(
        QStringLiteral("iterations"),
        QStringLiteral("CONFIG mode: iterations (generations) to run "
                       "(default: the file's)."),
        QStringLiteral("N"));
    const QCommandLineOption output(
        QStringLiteral("output"),
        QStringLiteral("CONFIG mode: write the configuration with the best "
                       "parameters to FILE."),
        QStringLiteral("FILE"));
    parser.addOptions({function, dimension, iterations, output});
    const OptimizeParser common;
    common.addTo(parser);
    const QString description =
        QStringLiteral(
            "Runs an optimizer and prints best_objective, evaluations and best_parameters.\n"
            "With CONFIG.xml it learns a gait: each evaluation simulates the robot for the file's\n"
            "duration and the objective is 1 / (1 + D), D the distance its centre of mass covered\n"
            "(best_distance); with --json best_parameters maps names to values.\n"
            "Progress goes to stderr, one line per iteration (at most ten a second).\n\n") +
        optim::testFunctionHelp() + QLatin1Char('\n') + settingsHelp();
    const int exit = parseOrExit(parser, args, description);
    if (exit >= 0)
        return exit;

    // the mode: a configuration file or a test function
    const QStringList positional = parser.positionalArguments();
    if (positional.size() > 1 || (positional.isEmpty() && !parser.isSet(function)) ||
        (!positional.isEmpty() && parser.isSet(function))) {
        err() << command << ": expected one CONFIG.xml or --function NAME\n"
              << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    OptimizeOptions options;
    const bool optionsOk = common.read(parser, &options);
    if (!optionsOk) {
        err() << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    if (!positional.isEmpty()) {
        std::optional<Problem> problem = configProblem(positional.first(), parser, &options);
        if (!problem)
            return 1;
        return runProblem(command, options, *problem, parser.value(output));
    }
    if (parser.isSet(iterations) || parser.isSet(output)) {
        err() << command << ": --iterations and --output need a CONFIG.xml\n";
        return 2;
    }
    std::optional<Problem> problem =
        functionProblem(parser, parser.value(function), QStringLiteral("dimension"));
    if (!problem) {
        err() << "Run '" << command << " --help' for usage.\n";
        return 2;
    }
    return runProblem(command, options, *problem);
}

}  // namespace roombots::cli
