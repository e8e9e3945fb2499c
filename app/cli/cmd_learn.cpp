// roombots learn FILE: any robot learns to walk (report chapter 4): on the ground, from rest,
// a CPG designed from its structure with few open parameters, optimized within a budget,
// checked from 8 starts and written out.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "app/cli/optimize_common.h"
#include "app/cli/serve_common.h"
#ifdef ROOMBOTS_HAVE_MPI
#include "app/cli/mpi_evaluator.h"
#endif
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/optim/factory.h"
#include "core/util/error.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/online_learning.h"
#include "sim/optimization_session.h"

#include <QCryptographicHash>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <thread>

namespace roombots::cli {

namespace {

QString defaultOutput(const QString& file) {
    return QFileInfo(file).completeBaseName() + QStringLiteral("-learned.xml");
}

}  // namespace

int runLearn(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"),
                                 QStringLiteral("The robot (a configuration file)."),
                                 QStringLiteral("FILE"));
    // the optimizer's options as roombots optimize has them, with a learning run's budget
    OptimizeParser opts;
    opts.budget = QCommandLineOption(QStringLiteral("budget"),
                                     QStringLiteral("Objective evaluations at most (default 300)."),
                                     QStringLiteral("EVALS"), QStringLiteral("300"));
    opts.checkStarts = QCommandLineOption(
        QStringLiteral("check-starts"),
        QStringLiteral("Measure the untuned and the learned gait from K starts turned 360/K "
                       "degrees apart (default 8)."),
        QStringLiteral("K"), QStringLiteral("8"));
    opts.resume = QCommandLineOption(
        QStringLiteral("resume"),
        QStringLiteral("Continue the learning run saved in FILE (by --checkpoint) of the same "
                       "robot made ready with the same --gait, --max-open, --duration and "
                       "engine (anything else is refused, naming what differs); the algorithm, "
                       "its settings and the seed come from FILE, --budget raises its budget."),
        QStringLiteral("FILE"));
    opts.checkEngine = QCommandLineOption(
        QStringLiteral("check-engine"),
        QStringLiteral("Measure the learned gait from the same starts in the other engine too, "
                       "print both distances and flag a gait whose engines disagree by more "
                       "than 25% (the default; --no-check-engine: not)."));
    opts.json = QCommandLineOption(
        QStringLiteral("json"),
        QStringLiteral("Print one JSON object: open_parameters, neurons, gait, reductions, "
                       "initial_distance and learned_distance (the mean over the starts [m], "
                       "over the duration from rest), evaluations, online (and "
                       "online_simulated_time [s]), wall_time [s], best_parameters, output, "
                       "other_engine and engines_agree (unless --no-check-engine)."));
    const QCommandLineOption gait(
        QStringLiteral("gait"),
        QStringLiteral("Inter-leg coupling of the designed CPG: auto (by the number of legs), "
                       "walk, trot, pace, bound, tripod, wave (see roombots design-cpg)."),
        QStringLiteral("GAIT"), QStringLiteral("auto"));
    const QCommandLineOption duration(
        QStringLiteral("duration"),
        QStringLiteral("Simulated time of each evaluation in seconds, after the robot has come "
                       "to rest (default: the file's)."),
        QStringLiteral("S"));
    const QCommandLineOption maxOpen(
        QStringLiteral("max-open"),
        QStringLiteral("At most N open parameters (default 10; see roombots design-cpg)."),
        QStringLiteral("N"), QStringLiteral("10"));
    const QCommandLineOption output(
        QStringList{QStringLiteral("o"), QStringLiteral("output")},
        QStringLiteral("Write the robot with its learned gait to OUT.xml (default: "
                       "FILE's name with -learned.xml, in the current folder)."),
        QStringLiteral("OUT.xml"));
    const QCommandLineOption online(
        QStringLiteral("online"),
        QStringLiteral("Learn online, as on a physical robot: the candidates run back to back "
                       "in one continuing simulation, never reset; each is measured over a "
                       "window after a transition (the CPG's filters smooth the switch). The "
                       "untuned and the learned gait are still measured offline, from rest."));
    const QCommandLineOption window(
        QStringLiteral("window"),
        QStringLiteral("--online: seconds over which a candidate's distance is measured "
                       "(default 4)."),
        QStringLiteral("S"), QStringLiteral("4"));
    const QCommandLineOption windows(
        QStringLiteral("windows"),
        QStringLiteral("--online: windows measured back to back after the transition; a "
                       "candidate's fitness is the shortest distance of them (default 1)."),
        QStringLiteral("K"), QStringLiteral("1"));
    const QCommandLineOption transition(
        QStringLiteral("transition"),
        QStringLiteral("--online: seconds from a candidate's switch to its window (default 4: "
                       "the robot leaves its predecessor's stride first)."),
        QStringLiteral("S"), QStringLiteral("4"));
    const QCommandLineOption prepareOnly(
        QStringLiteral("prepare-only"),
        QStringLiteral("Only make the robot ready (its CPG designed, on the ground, from rest) "
                       "and write it to OUT.xml: then learn it with roombots optimize, serve "
                       "(remote workers) or optimize --mpi."));
    const QCommandLineOption serve(
        QStringLiteral("serve"),
        QStringLiteral("Learn with remote workers: serve the evaluations as 'roombots serve' "
                       "does, to 'roombots work HOST:PORT' (its options --port, --bind, "
                       "--token-file, --local-threads, --verify and the time-outs apply); the "
                       "same seed gives the same gait as without. The checks from 8 starts run "
                       "here, on --threads."));
    const ServerOptions network;
    const QCommandLineOption mpi(
        QStringLiteral("mpi"),
        QStringLiteral("Learn as one MPI job: mpirun -n N roombots learn FILE ... --mpi. Every "
                       "rank makes the same robot ready; rank 0 optimizes, checks and writes, "
                       "ranks 1..N-1 evaluate on --threads threads each (default 1). The same "
                       "seed gives the same gait as without."));
    opts.addTo(parser);
    parser.addOptions({gait, duration, maxOpen, serve, mpi, online, window, windows, transition,
                       prepareOnly, output});
    network.addTo(parser);
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Lets a robot learn to walk: puts it on the ground, designs its CPG from "
                       "its structure (legs, gait template, symmetric legs sharing their "
                       "parameters, at most 10 open), measures the untuned gait from 8 starts, "
                       "optimizes it within the budget with the distance measured from rest, "
                       "checks the best gait from the same 8 starts and writes the robot with "
                       "it. Progress on stderr, as roombots optimize; the optimizer's options "
                       "are those of roombots optimize (the file's <optimizer> is not used).\n\n") +
            settingsHelp());
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    bool ok = true;
    sim::LearnSettings learn;
    learn.gait = parser.value(gait);
    if (!symmetry::cpgGaitNames().contains(learn.gait)) {
        err() << "--gait: expected one of " << symmetry::cpgGaitNames().join(QStringLiteral(", "))
              << ", got '" << learn.gait << "'\n";
        ok = false;
    }
    learn.maxOpenParameters = intOption(parser, QStringLiteral("max-open"), 1, 1000, &ok);
    if (parser.isSet(duration))
        learn.duration = numberOption(parser, QStringLiteral("duration"), 0.1, 1e5, &ok);
    OptimizeOptions options;
    if (!opts.read(parser, &options))
        ok = false;
    if (options.checkStarts == 0) {
        err() << "--check-starts: learn measures its gaits from at least 1 start\n";
        ok = false;
    }
    const bool json = options.json;
    sim::SessionSettings session = sessionSettings(options, Problem{}, QString());
    sim::OnlineSettings onlineSettings;
    if (parser.isSet(online) && (parser.isSet(opts.checkpoint) || parser.isSet(opts.resume))) {
        err() << "--online continues one simulation from candidate to candidate: such a run "
                 "cannot be resumed (no --checkpoint or --resume)\n";
        ok = false;
    }
    if ((parser.isSet(window) || parser.isSet(windows) || parser.isSet(transition)) &&
        !parser.isSet(online)) {
        err() << "--window, --windows and --transition apply to --online only\n";
        ok = false;
    }
    ServerSetup setup;
    if (parser.isSet(mpi) &&
        (parser.isSet(serve) || parser.isSet(online) || parser.isSet(prepareOnly))) {
        err() << "--mpi learns offline on its ranks: not with --serve, --online or "
                 "--prepare-only\n";
        ok = false;
    }
#ifndef ROOMBOTS_HAVE_MPI
    if (parser.isSet(mpi)) {
        err() << "--mpi: this build has no MPI support (install libopenmpi-dev and rebuild)\n";
        ok = false;
    }
#endif
    if (parser.isSet(mpi) && !parser.isSet(opts.threads))
        session.threads = 1;
    if (parser.isSet(serve)) {
        if (parser.isSet(online) || parser.isSet(prepareOnly)) {
            err() << "--serve learns offline: not with --online or --prepare-only\n";
            ok = false;
        } else if (!network.read(args.value(0), parser, &setup)) {
            ok = false;
        }
    } else {
        if (const QString given = network.firstGiven(parser); !given.isEmpty()) {
            err() << "--" << given << " applies to --serve only\n";
            ok = false;
        }
    }
    onlineSettings.window = numberOption(parser, QStringLiteral("window"), 0.1, 1e4, &ok);
    onlineSettings.transition = numberOption(parser, QStringLiteral("transition"), 0, 1e4, &ok);
    onlineSettings.windows = intOption(parser, QStringLiteral("windows"), 1, 100, &ok);
    if (!ok) {
        err() << "Run '" << args.value(0) << " --help' for usage.\n";
        return 2;
    }
    const QString file = parser.positionalArguments().first();
    session.outputPath = parser.isSet(output) ? parser.value(output) : defaultOutput(file);
    const int starts = session.checkStarts;

#ifdef ROOMBOTS_HAVE_MPI
    // --mpi: this process is one rank; the others hold their messages until they know whether
    // rank 0 has them too
    std::unique_ptr<MpiSession> ranks;
    QString held;
    if (parser.isSet(mpi)) {
        ranks = std::make_unique<MpiSession>();
        if (ranks->rank() > 0) {
            err().flush();
            err().setString(&held, QIODevice::WriteOnly);
        }
    }
#endif
    // the robot made ready: on the ground, from rest, its CPG designed
    model::RobotConfig config;
    symmetry::CpgDesign design;
    const int prepared = [&] {
        const model::ConfigReadResult read = model::readConfigFile(file);
        if (!read.config) {
            err() << read.errorText() << "\n";
            return 1;
        }
        model::RobotConfig given = *read.config;
        if (!applyEngineOption(parser, &given))
            return 2;
        try {
            config = sim::learningConfig(given, learn, &design);
        } catch (const Error& e) {
            err() << file << ": " << e.message() << "\n";
            return 1;
        }
        return 0;
    }();
#ifdef ROOMBOTS_HAVE_MPI
    if (ranks) {
        // nobody starts unless everybody can, with the same robot
        const int threadCount =
            session.threads > 0
                ? session.threads
                : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
        const QByteArray hash = prepared ? QByteArray()
                                         : QCryptographicHash::hash(model::writeConfig(config),
                                                                    QCryptographicHash::Sha256);
        int rankZeroCode = 0;
        const int code = ranks->agree(args.value(0), prepared, hash, threadCount, &rankZeroCode);
        if (ranks->rank() > 0) {
            err().flush();
            static QFile standardError;
            standardError.open(stderr, QIODevice::WriteOnly | QIODevice::Unbuffered);
            err().setDevice(&standardError);
            if (rankZeroCode == 0 && prepared != 0)
                for (const QString& line : held.split(QLatin1Char('\n'), Qt::SkipEmptyParts))
                    err() << "rank " << ranks->rank() << ": " << line << "\n";
            err().flush();
        }
        if (code != 0)
            return code;
        if (ranks->rank() > 0) {
            sim::GaitCalculator calculator(config);
            return serveMpiJobs(*ranks, calculator, threadCount);
        }
    }
#endif
    if (prepared != 0)
        return prepared;
    const QStringList reductions = symmetry::reductionSteps().mid(0, design.reduction);
    err() << file << ": " << config.design.network().neurons.size() << " neurons, "
          << design.legs.size() << (design.chain ? " chain" : " legs") << ", gait " << design.gait
          << ", " << design.openParameterCount << " open parameters";
    if (!reductions.isEmpty())
        err() << " (" << reductions.join(QStringLiteral("; ")) << ")";
    err() << "\n";
    err().flush();

    if (parser.isSet(prepareOnly)) {
        QString why;
        if (!model::saveConfigFile(config, session.outputPath, &why)) {
            err() << file << ": " << why << "\n";
            return 1;
        }
        if (json)
            printJson({{QStringLiteral("config"), file},
                       {QStringLiteral("open_parameters"), design.openParameterCount},
                       {QStringLiteral("neurons"),
                        static_cast<int>(config.design.network().neurons.size())},
                       {QStringLiteral("gait"), design.gait},
                       {QStringLiteral("reductions"), QJsonArray::fromStringList(reductions)},
                       {QStringLiteral("output"), session.outputPath}});
        else
            out() << "written: " << session.outputPath << " (ready to learn: roombots optimize, "
                  << "serve or optimize --mpi)\n";
        out().flush();
        return 0;
    }

    // the search (its settings and checkpoint checked first), the untuned gait, then the run
    QElapsedTimer clock;
    clock.start();
    std::unique_ptr<sim::OptimizationSession> run;
    try {
        run = std::make_unique<sim::OptimizationSession>(sim::gaitProblem(config), session);
    } catch (const Error& e) {
        err() << file << ": " << e.message() << "\n";
        return 2;
    }
    const std::optional<sim::StartsCheck> untuned =
        sim::checkFromStarts(config, starts, session.threads);
    const double initial = untuned ? untuned->runs.mean : 0.0;
    if (untuned)
        err() << "untuned gait " << untuned->summary() << "\n";
    err().flush();
#ifdef ROOMBOTS_HAVE_MPI
    // an MPI job of several ranks: they evaluate
    if (ranks && ranks->size() > 1) {
        MpiSession* job = ranks.get();
        run->setEvaluatorFactory(
            [job](sim::OptimizationProblem&) -> std::unique_ptr<optim::Evaluator> {
                return std::make_unique<MpiEvaluator>(*job);
            });
        err() << args.value(0) << ": MPI job of " << ranks->size()
              << " ranks: rank 0 learns, the others evaluate\n";
    }
#endif
    // with workers: the ready robot goes to them, the server drives the search
    if (parser.isSet(serve)) {
        const Backend backend = serverBackend(args.value(0), model::writeConfig(config), setup);
        run->setEvaluatorFactory(backend.makeEvaluator);
        run->setDriver(backend.run);
    }
    // online: one continuing simulation in the driver's thread
    // (the session drops its evaluator before the check: the times are kept here)
    double onlineSeconds = 0;
    int onlineRestarts = 0;
    if (parser.isSet(online))
        run->setEvaluatorFactory([&](sim::OptimizationProblem& p) {
            auto e = std::make_unique<sim::OnlineEvaluator>(*p.config, onlineSettings);
            e->setAfterEach([&](double simulated, int restarts) {
                onlineSeconds = simulated;
                onlineRestarts = restarts;
            });
            return std::unique_ptr<optim::Evaluator>(std::move(e));
        });
    qint64 lastPrinted = -1000;
    QObject::connect(run.get(), &sim::OptimizationSession::iterationCompleted,
                     [&](const sim::SessionProgress& p) {
                         if (clock.elapsed() - lastPrinted >= 100) {
                             printProgress(p);
                             lastPrinted = clock.elapsed();
                         }
                     });
    QObject::connect(run.get(), &sim::OptimizationSession::stateChanged,
                     [&](sim::SessionState state) {
                         if (state != sim::SessionState::Checking)
                             return;
                         if (parser.isSet(online))
                             err() << "learned online in " << QString::number(onlineSeconds, 'f', 1)
                                   << " s of continuous simulated time (" << onlineRestarts
                                   << " restarts from rest)\n";
                         err() << "checking the learned gait from " << starts << " starts\n";
                         err().flush();
                     });
    const sim::SessionResult result = run->run();
    if (!result.error.isEmpty()) {
        err() << file << ": " << result.error << "\n";
        return 1;
    }
    if (!result.hasBest() || !result.starts) {
        err() << file << ": no evaluation succeeded: nothing learned\n";
        return 1;
    }
    const double learned = result.starts->runs.mean;
    const optim::ParameterSpace space = model::parameterSpace(config);

    if (json) {
        QJsonObject o;
        o[QStringLiteral("config")] = file;
        o[QStringLiteral("open_parameters")] = space.size();
        o[QStringLiteral("engine")] = model::choiceName(config.simulation.engine);
        o[QStringLiteral("neurons")] = static_cast<int>(config.design.network().neurons.size());
        o[QStringLiteral("gait")] = design.gait;
        o[QStringLiteral("reductions")] = QJsonArray::fromStringList(reductions);
        o[QStringLiteral("initial_distance")] = initial;
        o[QStringLiteral("learned_distance")] = learned;
        o[QStringLiteral("evaluations")] = result.run.evaluations;
        o[QStringLiteral("online")] = parser.isSet(online);
        if (parser.isSet(online))
            o[QStringLiteral("online_simulated_time")] = onlineSeconds;
        o[QStringLiteral("wall_time")] = static_cast<double>(clock.elapsed()) / 1000.0;
        QJsonObject named;
        for (int i = 0; i < space.size() && i < result.run.bestParameters.size(); ++i)
            named[space.dimension(i).name] = result.run.bestParameters[i];
        o[QStringLiteral("best_parameters")] = named;
        o[QStringLiteral("output")] = session.outputPath;
        if (const std::optional<sim::StartsCheck>& other = result.otherEngine)
            o[QStringLiteral("other_engine")] =
                QJsonObject{{QStringLiteral("engine"),
                             model::choiceName(sim::otherEngine(config).simulation.engine)},
                            {QStringLiteral("learned_distance"), other->runs.mean},
                            {QStringLiteral("failures"), other->runs.failures}};
        if (result.starts && result.otherEngine)
            o[QStringLiteral("engines_agree")] =
                sim::enginesAgree(*result.starts, *result.otherEngine);
        printJson(o);
        return 0;
    }
    out() << file << ": learned to walk " << QString::number(learned, 'f', 3)
          << " m from rest (mean of " << starts << " starts), untuned "
          << QString::number(initial, 'f', 3) << " m\n"
          << "  " << result.starts->summary() << "\n";
    if (const std::optional<sim::StartsCheck>& other = result.otherEngine) {
        out() << "  in " << (config.simulation.engine == model::Engine::Ode ? "MuJoCo" : "ODE")
              << ": " << other->summary() << "\n";
        if (result.starts && !sim::enginesAgree(*result.starts, *other))
            out() << "  warning: "
                  << sim::enginesVerdict(*result.starts, config.simulation.engine, *other)
                  << ": the gait may exploit one engine's model rather than walk; a gait for a "
                     "real robot should walk in both.\n";
    }
    out() << "  " << space.size() << " open parameters, " << result.run.evaluations
          << " evaluations, " << QString::number(clock.elapsed() / 1000.0, 'f', 1) << " s\n";
    for (int i = 0; i < space.size() && i < result.run.bestParameters.size(); ++i)
        out() << "  " << space.dimension(i).name << " = "
              << QString::number(result.run.bestParameters[i], 'g', 8) << "\n";
    if (learned <= initial)
        out() << "  the learned gait walks no farther than the untuned one: try a larger "
                 "--budget\n";
    out() << "written: " << session.outputPath << "\n";
    out().flush();
    return 0;
}

}  // namespace roombots::cli
