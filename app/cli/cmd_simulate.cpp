// roombots simulate FILE: run one gait evaluation and report what it measured.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/cpg/distributed_network.h"
#include "core/cpg/network.h"
#include "core/model/config_xml.h"
#include "core/util/files.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "sim/simulation.h"

#include <QJsonArray>

namespace roombots::cli {

namespace {

// the --trace CSV: time, per driven joint neuron output and servo angle, COM
class TraceWriter {
public:
    void header(const sim::Simulation& s) {
        QStringList cols{QStringLiteral("time")};
        for (size_t j = 0; j < s.servos().size(); ++j) {
            if (s.neuronOfJoint(static_cast<int>(j)) < 0)
                continue;
            const QString name = s.network().neuron(s.neuronOfJoint(static_cast<int>(j))).id;
            cols << name + QStringLiteral("_output") << name + QStringLiteral("_target")
                 << name + QStringLiteral("_angle");
        }
        cols << QStringLiteral("com_x") << QStringLiteral("com_y") << QStringLiteral("com_z");
        text_ += cols.join(QLatin1Char(',')) + QLatin1Char('\n');
    }
    void row(const sim::Simulation& s) {
        if (text_.isEmpty())
            header(s);
        QStringList cols{QString::number(s.time(), 'f', 4)};
        for (size_t j = 0; j < s.servos().size(); ++j) {
            const int n = s.neuronOfJoint(static_cast<int>(j));
            if (n < 0)
                continue;
            cols << QString::number(s.network().output(n), 'g', 8)
                 << QString::number(s.servos()[j].target, 'g', 8)
                 << QString::number(s.servos()[j].angle, 'g', 8);
        }
        const Eigen::Vector3d c = s.centerOfMass();
        cols << QString::number(c.x(), 'g', 8) << QString::number(c.y(), 'g', 8)
             << QString::number(c.z(), 'g', 8);
        text_ += cols.join(QLatin1Char(',')) + QLatin1Char('\n');
    }
    QByteArray bytes() const { return text_.toUtf8(); }

private:
    QString text_;
};

}  // namespace

int runSimulate(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"),
                                 QStringLiteral("Configuration to simulate."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption duration(
        QStringLiteral("duration"),
        QStringLiteral("Simulated time in seconds (default: the file's)."), QStringLiteral("S"));
    const QCommandLineOption trace(
        QStringLiteral("trace"),
        QStringLiteral("Write a CSV trace: time, per driven joint the neuron "
                       "output, servo target and servo angle [rad], and the "
                       "centre of mass [m]."),
        QStringLiteral("CSV"));
    const QCommandLineOption trials(
        QStringLiteral("trials"),
        QStringLiteral("Runs from starts turned 360/N degrees apart; the distance is their mean "
                       "(default: the file's trials, usually 1). The trace is the first run's."),
        QStringLiteral("N"));
    const QCommandLineOption heading(
        QStringLiteral("heading"),
        QStringLiteral("Start turned by DEG degrees about the vertical (roombots convergence's "
                       "k-th of K starts is turned 360 k/K)."),
        QStringLiteral("DEG"));
    const QCommandLineOption setting(
        QStringLiteral("setting"),
        QStringLiteral("Time step [ms] and QuickStep iterations, MS/IT (MS/LCP for ODE's "
                       "Dantzig solver), instead of the file's: a run of roombots "
                       "convergence."),
        QStringLiteral("MS/IT"));
    const QCommandLineOption json(
        QStringLiteral("json"),
        QStringLiteral("Print one JSON object: distance [m], speed [m/s], objective, "
                       "duration [s], wall_time [s], real_time_factor, time_step [s], "
                       "bodies, joints, contacts_mean, tracking_error_rms [rad], "
                       "idle_deflection_max [rad] (the most a joint no neuron drives turned "
                       "from its design angle, held by its servo), rest_time [s] (with "
                       "settle_time=\"auto\": how long the robot took to come to rest before "
                       "its gait), phase_error_rms [deg] (how far "
                       "the links are from their phase biases over the second half, -1 when not "
                       "measured), cpg, engine, trials, trial_distances [m], robustness; with a "
                       "distributed CPG also "
                       "bus_delay [s], bus_loss, bus_messages, bus_lost, bus_bytes, "
                       "bus_link_age [s] (the mean age of the states the links read)."));
    const QCommandLineOption cpgMode(
        QStringLiteral("cpg"),
        QStringLiteral("Where the CPG runs: central (one network) or distributed (every module "
                       "its own neurons, states exchanged with its neighbours over the module "
                       "tree; default: the file's)."),
        QStringLiteral("MODE"));
    const QCommandLineOption busDelay(
        QStringLiteral("bus-delay"),
        QStringLiteral("Distributed CPG: the latency of one hop between modules in seconds, "
                       "rounded up to control steps (implies --cpg distributed)."),
        QStringLiteral("S"));
    const QCommandLineOption busLoss(
        QStringLiteral("bus-loss"),
        QStringLiteral("Distributed CPG: the probability 0..1 that a hop loses a message "
                       "(implies --cpg distributed)."),
        QStringLiteral("P"));
    const QCommandLineOption busSeed(
        QStringLiteral("bus-seed"),
        QStringLiteral("Distributed CPG: the seed of the loss draws (implies --cpg "
                       "distributed)."),
        QStringLiteral("N"));
    const QCommandLineOption engine = engineOption();
    const QCommandLineOption robust = robustOption();
    parser.addOptions({duration, trials, heading, setting, engine, robust, cpgMode, busDelay,
                       busLoss, busSeed, trace, json});
    const int exit =
        parseOrExit(parser, args,
                    QStringLiteral("Simulates a configuration in ODE with its CPG and prints the "
                                   "distance its centre of mass covered, its speed, the wall time "
                                   "and the real-time factor."));
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    bool ok = true;
    const double seconds = parser.isSet(duration)
                               ? numberOption(parser, QStringLiteral("duration"), 1e-3, 1e5, &ok)
                               : 0;
    const int runs =
        parser.isSet(trials) ? intOption(parser, QStringLiteral("trials"), 1, 1000, &ok) : 0;
    const double turn =
        parser.isSet(heading) ? numberOption(parser, QStringLiteral("heading"), -360, 360, &ok) : 0;
    std::optional<sim::SolverSetting> chosen;
    if (parser.isSet(setting)) {
        QString error;
        chosen = sim::parseSolverSetting(parser.value(setting), &error);
        if (!chosen) {
            err() << "--setting: " << error << "\n";
            return 2;
        }
    }
    std::optional<model::CpgMode> mode;
    if (parser.isSet(cpgMode)) {
        mode = model::choiceFromName<model::CpgMode>(parser.value(cpgMode));
        if (!mode) {
            err() << "--cpg: expected one of " << model::choiceNames<model::CpgMode>().join(", ")
                  << ", got '" << parser.value(cpgMode) << "'\n";
            return 2;
        }
    }
    const bool busGiven = parser.isSet(busDelay) || parser.isSet(busLoss) || parser.isSet(busSeed);
    if (busGiven && mode == model::CpgMode::Central) {
        err() << "--bus-delay, --bus-loss and --bus-seed apply to --cpg distributed only\n";
        return 2;
    }
    const double delay =
        parser.isSet(busDelay) ? numberOption(parser, QStringLiteral("bus-delay"), 0, 10, &ok) : 0;
    const double loss =
        parser.isSet(busLoss) ? numberOption(parser, QStringLiteral("bus-loss"), 0, 1, &ok) : 0;
    const int seed = parser.isSet(busSeed)
                         ? intOption(parser, QStringLiteral("bus-seed"), 0, 2147483647, &ok)
                         : 1;
    if (!ok)
        return 2;
    const QString file = parser.positionalArguments().first();
    model::ConfigReadResult cfg = model::readConfigFile(file);
    if (!cfg.config) {
        err() << cfg.errorText() << "\n";
        return 1;
    }
    if (!applyEngineOption(parser, &*cfg.config))
        return 2;
    if (runs > 0)
        cfg.config->simulation.trials = runs;
    model::SimulationSettings& settings = cfg.config->simulation;
    if (mode)
        settings.cpg = *mode;
    if (busGiven)
        settings.cpg = model::CpgMode::Distributed;
    if (settings.cpg == model::CpgMode::Central) {
        settings.busDelay = settings.busLoss = 0;
        settings.busSeed = 1;
    }
    if (parser.isSet(busDelay))
        settings.busDelay = delay;
    if (parser.isSet(busLoss))
        settings.busLoss = loss;
    if (parser.isSet(busSeed))
        settings.busSeed = seed;
    if (turn != 0)
        *cfg.config = sim::turnedStart(*cfg.config, turn);
    if (chosen) {
        if (const std::optional<QString> problem =
                sim::settingProblem(*chosen, cfg.config->simulation)) {
            err() << "--setting: " << *problem << "\n";
            return 2;
        }
        sim::applySetting(*chosen, &cfg.config->simulation);
    }
    TraceWriter writer;
    std::optional<cpg::BusStats> bus;  // the first trial's
    const bool tracing = parser.isSet(trace);
    const sim::StepObserver observer = [&](const sim::Simulation& s) {
        if (tracing)
            writer.row(s);
        if (s.distributedNetwork())
            bus = s.distributedNetwork()->stats();
    };
    const sim::GaitResult r = sim::evaluateGait(*cfg.config, seconds, observer);
    if (parser.isSet(trace)) {
        QString error;
        if (!writeFileSafely(parser.value(trace), writer.bytes(), &error)) {
            err() << error << "\n";
            return 1;
        }
    }
    if (!r.ok) {
        err() << file << ": " << r.error << "\n";
        return 1;
    }
    if (parser.isSet(json)) {
        QJsonObject o;
        o[QStringLiteral("distance")] = r.distance;
        o[QStringLiteral("speed")] = r.speed;
        o[QStringLiteral("objective")] = r.objective;
        o[QStringLiteral("duration")] = r.duration;
        o[QStringLiteral("wall_time")] = r.wallTime;
        o[QStringLiteral("real_time_factor")] = r.realTimeFactor;
        o[QStringLiteral("time_step")] = r.timeStep;
        o[QStringLiteral("bodies")] = r.bodies;
        o[QStringLiteral("joints")] = r.joints;
        o[QStringLiteral("contacts_mean")] = r.contactsMean;
        o[QStringLiteral("tracking_error_rms")] = r.trackingErrorRms;
        o[QStringLiteral("idle_deflection_max")] = r.idleDeflectionMax;
        o[QStringLiteral("phase_error_rms")] = r.phaseErrorRms;
        o[QStringLiteral("rest_time")] = r.restTime;
        o[QStringLiteral("cpg")] = model::choiceName(settings.cpg);
        o[QStringLiteral("engine")] = model::choiceName(settings.engine);
        if (bus) {
            o[QStringLiteral("bus_delay")] = settings.busDelay;
            o[QStringLiteral("bus_loss")] = settings.busLoss;
            o[QStringLiteral("bus_messages")] = static_cast<double>(bus->messagesSent);
            o[QStringLiteral("bus_lost")] = static_cast<double>(bus->messagesLost);
            o[QStringLiteral("bus_bytes")] = static_cast<double>(bus->bytesSent);
            o[QStringLiteral("bus_link_age")] = bus->meanLinkAge;
        }
        o[QStringLiteral("trials")] = static_cast<int>(r.trialDistances.size());
        o[QStringLiteral("robustness")] = settings.robustness;
        QJsonArray distances;
        for (double d : r.trialDistances)
            distances.append(d);
        o[QStringLiteral("trial_distances")] = distances;
        printJson(o);
        return 0;
    }
    out() << file << ": " << QString::number(r.distance, 'f', 3) << " m in " << r.duration << " s ("
          << QString::number(r.speed, 'f', 4) << " m/s), objective "
          << QString::number(r.objective, 'f', 4) << "\n";
    if (settings.robustness > 0) {
        out() << "  mean over " << settings.robustness << " perturbed models ("
              << std::max(1, settings.trials) << " trials each):";
        for (double d : r.trialDistances)
            out() << " " << QString::number(d, 'f', 3);
        out() << " m\n";
    } else if (r.trialDistances.size() > 1) {
        out() << "  mean of " << r.trialDistances.size() << " trials turned "
              << 360.0 / static_cast<double>(r.trialDistances.size()) << " degrees apart:";
        for (double d : r.trialDistances)
            out() << " " << QString::number(d, 'f', 3);
        out() << " m\n";
    }
    out() << "  " << r.bodies << " bodies, " << r.joints << " joints, "
          << QString::number(r.contactsMean, 'f', 1) << " contacts per step, servo tracking error "
          << QString::number(r.trackingErrorRms, 'f', 3) << " rad RMS\n";
    if (r.restTime > 0)
        out() << "  came to rest in " << QString::number(r.restTime, 'f', 2)
              << " s before its gait; the distance counts from there\n";
    if (r.phaseErrorRms >= 0)
        out() << "  phase locking: the CPG's links held their phase biases within "
              << QString::number(r.phaseErrorRms, 'f', 1) << " deg RMS over the second half\n";
    if (bus)
        out() << "  distributed CPG: " << bus->messagesSent << " hops ("
              << QString::number(static_cast<double>(bus->bytesSent) / 1024.0, 'f', 0) << " KiB), "
              << bus->messagesLost << " lost; the links read states "
              << QString::number(bus->meanLinkAge * 1e3, 'f', 1) << " ms old on average\n";
    if (r.idleDeflectionMax > 0)
        out() << "  idle joints (no neuron) held by their servos turned up to "
              << QString::number(r.idleDeflectionMax, 'f', 3)
              << " rad from their design angles (idle_joints=\"rigid\" holds them exactly)\n";
    out() << "  wall time " << QString::number(r.wallTime, 'f', 3) << " s, "
          << QString::number(r.realTimeFactor, 'f', 0) << "x real time, "
          << (settings.engine == model::Engine::Mujoco ? "MuJoCo" : "ODE") << ", time step "
          << r.timeStep << " s\n";
    out().flush();
    return 0;
}

}  // namespace roombots::cli
