// roombots simulate FILE: run one gait evaluation and report what it measured.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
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
                       "from its design angle, held by its servo), trials, trial_distances "
                       "[m]."));
    parser.addOptions({duration, trials, heading, setting, trace, json});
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
    if (!ok)
        return 2;
    const QString file = parser.positionalArguments().first();
    model::ConfigReadResult cfg = model::readConfigFile(file);
    if (!cfg.config) {
        err() << cfg.errorText() << "\n";
        return 1;
    }
    if (runs > 0)
        cfg.config->simulation.trials = runs;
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
    sim::StepObserver observer;
    if (parser.isSet(trace))
        observer = [&writer](const sim::Simulation& s) { writer.row(s); };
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
        o[QStringLiteral("trials")] = static_cast<int>(r.trialDistances.size());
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
    if (r.trialDistances.size() > 1) {
        out() << "  mean of " << r.trialDistances.size() << " trials turned "
              << 360.0 / static_cast<double>(r.trialDistances.size()) << " degrees apart:";
        for (double d : r.trialDistances)
            out() << " " << QString::number(d, 'f', 3);
        out() << " m\n";
    }
    out() << "  " << r.bodies << " bodies, " << r.joints << " joints, "
          << QString::number(r.contactsMean, 'f', 1) << " contacts per step, servo tracking error "
          << QString::number(r.trackingErrorRms, 'f', 3) << " rad RMS\n";
    if (r.idleDeflectionMax > 0)
        out() << "  idle joints (no neuron) held by their servos turned up to "
              << QString::number(r.idleDeflectionMax, 'f', 3)
              << " rad from their design angles (idle_joints=\"rigid\" holds them exactly)\n";
    out() << "  wall time " << QString::number(r.wallTime, 'f', 3) << " s, "
          << QString::number(r.realTimeFactor, 'f', 0) << "x real time, time step " << r.timeStep
          << " s\n";
    out().flush();
    return 0;
}

}  // namespace roombots::cli
