// roombots serve: `roombots optimize CONFIG.xml` with the evaluations handed out to workers
// over TCP (core/net, report 2.3 OptimizerServer), and optionally to local threads as well.
// Same options, progress and result as optimize, so a script can swap one for the other; the
// same config and seed give the same result, whatever the workers and their failures.
#include "app/cli/commands.h"
#include "app/cli/optimize_common.h"
#include "app/cli/serve_common.h"
#include "core/model/config_xml.h"
#include "core/util/files.h"

namespace roombots::cli {

int runServe(const QStringList& args) {
    const QString command = args.value(0);
    QCommandLineParser parser;
    parser.addPositionalArgument(
        QStringLiteral("config"),
        QStringLiteral("Robot configuration whose gait to optimize (as for roombots optimize)."),
        QStringLiteral("CONFIG.xml"));
    const QCommandLineOption iterations(
        QStringLiteral("iterations"),
        QStringLiteral("Iterations (generations) to run (default: the file's)."),
        QStringLiteral("N"));
    const QCommandLineOption output(
        QStringLiteral("output"),
        QStringLiteral("Write the configuration with the best parameters to FILE."),
        QStringLiteral("FILE"));
    const ServerOptions network;
    network.addTo(parser);
    parser.addOptions({iterations, output});
    OptimizeParser common;
    common.withThreads = false;
    common.addTo(parser);
    const QString description =
        QStringLiteral(
            "Runs the optimizer of CONFIG.xml like 'roombots optimize CONFIG.xml' and hands its\n"
            "evaluations to workers ('roombots work HOST:PORT') and --local-threads. Prints the\n"
            "same progress and result; the same seed gives the same result, whatever the\n"
            "number of workers and whatever failures happened. Workers that drop out have their\n"
            "jobs re-run elsewhere; with --checkpoint, a restarted server continues with\n"
            "--resume and the workers reconnect by themselves.\n\n") +
        settingsHelp();
    const int exit = parseOrExit(parser, args, description);
    if (exit >= 0)
        return exit;
    if (parser.positionalArguments().size() != 1) {
        err() << command << ": expected one CONFIG.xml\n"
              << "Run '" << command << " --help' for usage.\n";
        return 2;
    }

    // the network settings
    ServerSetup setup;
    const bool networkOk = network.read(command, parser, &setup);
    OptimizeOptions options;
    if (!common.read(parser, &options) || !networkOk) {
        err() << "Run '" << command << " --help' for usage.\n";
        return 2;
    }

    // the problem, and the file's bytes for the workers
    const QString path = parser.positionalArguments().first();
    std::optional<Problem> problem = configProblem(path, parser, &options);
    if (!problem)
        return 1;
    QString readError;
    const std::optional<QByteArray> configBytes =
        readRegularFile(path, model::kMaxConfigFileBytes, &readError);
    if (!configBytes) {
        err() << readError << "\n";
        return 1;
    }
    // with --engine or --robust the workers get the file as it runs here
    const QByteArray config = parser.isSet(QStringLiteral("engine")) ||
                                      parser.optionNames().contains(QStringLiteral("robust"))
                                  ? model::writeConfig(*problem->config)
                                  : *configBytes;

    // the server as the evaluator, with its messages on stderr
    const Backend backend = serverBackend(command, config, setup);
    return runProblem(command, options, *problem, parser.value(output), backend);
}

}  // namespace roombots::cli
