// roombots optimize: runs an optimizer on an objective and prints the best point found.
//
// The command is built in three independent parts so that a new kind of objective only adds a
// problem builder: (1) the options shared by every mode and their parsing (OptimizeOptions),
// (2) building the Problem (a parameter space and an OFCalculator) for the chosen mode, and
// (3) running it with progress on stderr, log, checkpoints and the result on stdout
// (runProblem). Modes: --function NAME (a built-in test function); CONFIG.xml (the gait of a
// robot configuration, simulated in ODE: objective 1 / (1 + distance)). The parts live in
// optimize_common.h, shared with `roombots serve`. With --mpi the same run is one MPI job
// (app/cli/mpi_evaluator.h): every rank builds the problem, rank 0 optimizes, the others
// evaluate.
#include "app/cli/commands.h"
#include "app/cli/optimize_common.h"
#include "core/model/config_xml.h"
#include "core/optim/test_functions.h"
#include "core/util/files.h"

#include <QCryptographicHash>
#include <QFile>
#include <thread>

#ifdef ROOMBOTS_HAVE_MPI
#include "app/cli/mpi_evaluator.h"
#endif

namespace roombots::cli {

namespace {

// what the command line asks for: the options and the problem, or the exit code saying what
// is wrong (the message printed)
struct Request {
    int exitCode = 0;
    OptimizeOptions options;
    std::optional<Problem> problem;
    QString outputPath;
    QByteArray problemHash;  // --mpi: SHA-256 of FILE's bytes, or of the test function's name
};

// reads the mode, the options and builds the problem
Request prepare(const QString& command, const QCommandLineParser& parser,
                const OptimizeParser& common) {
    Request q;
    const QStringList positional = parser.positionalArguments();
    const bool function = parser.isSet(QStringLiteral("function"));
    if (positional.size() > 1 || (positional.isEmpty() && !function) ||
        (!positional.isEmpty() && function)) {
        err() << command << ": expected one CONFIG.xml or --function NAME\n"
              << "Run '" << command << " --help' for usage.\n";
        q.exitCode = 2;
        return q;
    }
    if (!common.read(parser, &q.options)) {
        err() << "Run '" << command << " --help' for usage.\n";
        q.exitCode = 2;
        return q;
    }
    // under MPI one evaluation thread per rank unless told otherwise
    if (parser.isSet(QStringLiteral("mpi")) && !parser.isSet(QStringLiteral("threads")))
        q.options.threads = 1;
    if (!positional.isEmpty()) {
        const QString path = positional.first();
        q.problem = configProblem(path, parser, &q.options);
        if (!q.problem) {
            q.exitCode = 1;
            return q;
        }
        // under MPI the ranks compare what they read
        if (parser.isSet(QStringLiteral("mpi"))) {
            QString readError;
            const std::optional<QByteArray> bytes =
                readRegularFile(path, model::kMaxConfigFileBytes, &readError);
            if (!bytes) {
                err() << readError << "\n";
                q.problem.reset();
                q.exitCode = 1;
                return q;
            }
            q.problemHash = QCryptographicHash::hash(*bytes, QCryptographicHash::Sha256);
        }
        q.outputPath = parser.value(QStringLiteral("output"));
        return q;
    }
    if (parser.isSet(QStringLiteral("iterations")) || parser.isSet(QStringLiteral("output"))) {
        err() << command << ": --iterations and --output need a CONFIG.xml\n";
        q.exitCode = 2;
        return q;
    }
    q.problem = functionProblem(parser, parser.value(QStringLiteral("function")),
                                QStringLiteral("dimension"));
    if (!q.problem) {
        err() << "Run '" << command << " --help' for usage.\n";
        q.exitCode = 2;
        return q;
    }
    q.problemHash =
        QCryptographicHash::hash((parser.value(QStringLiteral("function")) + QLatin1Char(' ') +
                                  parser.value(QStringLiteral("dimension")))
                                     .toUtf8(),
                                 QCryptographicHash::Sha256);
    return q;
}

#ifdef ROOMBOTS_HAVE_MPI
// --mpi: this process is one rank of the job; every rank gets here with the same arguments
int runMpi(const QString& command, const QCommandLineParser& parser, const OptimizeParser& common) {
    MpiSession session;
    // the other ranks hold their messages back until they know whether rank 0 has them too: a
    // bad argument is reported once, not N times
    QString held;
    if (session.rank() > 0) {
        err().flush();
        err().setString(&held, QIODevice::WriteOnly);
    }
    Request q = prepare(command, parser, common);
    int threads = q.options.threads;
    if (threads <= 0)
        threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    // nobody starts unless everybody can, with the same problem
    int rankZeroCode = 0;
    const int code = session.agree(command, q.exitCode, q.problemHash, threads, &rankZeroCode);
    if (session.rank() > 0) {
        err().flush();
        static QFile standardError;
        standardError.open(stderr, QIODevice::WriteOnly | QIODevice::Unbuffered);
        err().setDevice(&standardError);
        if (rankZeroCode == 0)
            for (const QString& line : held.split(QLatin1Char('\n'), Qt::SkipEmptyParts))
                err() << "rank " << session.rank() << ": " << line << "\n";
        err().flush();
    }
    if (code != 0)
        return code;
    if (session.rank() > 0)
        return serveMpiJobs(session, *q.problem->objective, threads);
    try {
        Backend backend;
        if (session.size() > 1) {
            int total = 0;
            for (int k = 1; k < session.size(); ++k)
                total += session.threads().at(static_cast<size_t>(k));
            const QString evaluators =
                session.size() == 2 ? QStringLiteral("rank 1 evaluates")
                                    : QStringLiteral("ranks 1-%1 evaluate").arg(session.size() - 1);
            err() << command << ": MPI job of " << session.size() << " ranks: rank 0 optimizes, "
                  << evaluators << " on " << total << (total == 1 ? " thread\n" : " threads\n");
            backend.makeEvaluator =
                [&session](sim::OptimizationProblem&) -> std::unique_ptr<optim::Evaluator> {
                return std::make_unique<MpiEvaluator>(session);
            };
        } else {
            err() << command << ": MPI job of 1 rank: rank 0 optimizes and evaluates (" << threads
                  << (threads == 1 ? " thread)\n" : " threads)\n");
        }
        err().flush();
        return runProblem(command, q.options, *q.problem, q.outputPath, backend);
    } catch (const std::exception& e) {
        // anything else ends the whole job rather than leaving the workers waiting
        session.abort(command + QStringLiteral(": ") + QString::fromLocal8Bit(e.what()), 1);
    }
}
#endif

}  // namespace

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
    const QCommandLineOption mpi(
        QStringLiteral("mpi"),
        QStringLiteral("Run as one MPI job: mpirun -n N roombots optimize ... --mpi. Rank 0 "
                       "optimizes (progress, --log, --checkpoint, result), ranks 1..N-1 "
                       "evaluate on --threads threads each (default 1); with -n 1 rank 0 "
                       "evaluates. Every rank reads the same FILE; the result is the one "
                       "without --mpi. A rank that dies ends the whole job (mpirun aborts it): "
                       "rerun with --resume on the --checkpoint file to go on."));
    parser.addOptions({function, dimension, iterations, output, mpi});
    const OptimizeParser common;
    common.addTo(parser);
    const QString description =
        QStringLiteral(
            "Runs an optimizer and prints best_objective, evaluations and best_parameters.\n"
            "With CONFIG.xml it learns a gait: each evaluation simulates the robot for the file's\n"
            "duration and the objective is 1 / (1 + D), D the distance its centre of mass covered\n"
            "(best_distance); with --json best_parameters maps names to values. A gait found this\n"
            "way may exploit the solver's error at the file's time step: check the --output file\n"
            "with 'roombots convergence'.\n"
            "Progress goes to stderr, one line per iteration (at most ten a second).\n\n") +
        optim::testFunctionHelp() + QLatin1Char('\n') + settingsHelp();
    const int exit = parseOrExit(parser, args, description);
    if (exit >= 0)
        return exit;

    if (parser.isSet(mpi)) {
#ifdef ROOMBOTS_HAVE_MPI
        return runMpi(command, parser, common);
#else
        err() << command
              << ": --mpi: this build has no MPI support (install libopenmpi-dev and rebuild)\n";
        return 2;
#endif
    }

    // the mode: a configuration file or a test function
    Request q = prepare(command, parser, common);
    if (q.exitCode != 0)
        return q.exitCode;
    return runProblem(command, q.options, *q.problem, q.outputPath);
}

}  // namespace roombots::cli
