// roombots convergence FILE: does the gait's distance depend on the time step and solver?
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "sim/convergence.h"

#include <QJsonArray>
#include <algorithm>
#include <cmath>
#include <thread>

namespace roombots::cli {

namespace {

QJsonValue number(double v) {
    return std::isfinite(v) ? QJsonValue(v) : QJsonValue();
}

}  // namespace

int runConvergence(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration to check."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption settings(
        QStringLiteral("settings"),
        QStringLiteral("Comma-separated time steps [ms] and QuickStep iterations, MS/IT (MS/LCP "
                       "for ODE's Dantzig solver, exact but for friction); the first is compared "
                       "with the last, the reference (default: the file's, its step with 4x the "
                       "iterations, its step halved, its step quartered with 4x the iterations; "
                       "the second splits the error into the iterations' and the time step's). "
                       "MS/MuJoCo is a MuJoCo step (default with --engine mujoco: its step, "
                       "halved, quartered and an eighth); settings of both engines may mix."),
        QStringLiteral("LIST"));
    const QCommandLineOption headings(
        QStringLiteral("headings"),
        QStringLiteral("Starts per setting, turned 360/K degrees apart (default 8)."),
        QStringLiteral("K"));
    const QCommandLineOption threads(
        QStringLiteral("threads"),
        QStringLiteral("Simulations in parallel (default: one per core). The result is the "
                       "same for any number."),
        QStringLiteral("N"));
    const QCommandLineOption duration(
        QStringLiteral("duration"),
        QStringLiteral("Simulated time of each run in seconds (default: the file's)."),
        QStringLiteral("S"));
    const QCommandLineOption tolerance(
        QStringLiteral("tolerance"),
        QStringLiteral("Largest error of the first setting against the reference, in percent, "
                       "to call it converged (default 5)."),
        QStringLiteral("PCT"));
    const QCommandLineOption json(
        QStringLiteral("json"),
        QStringLiteral("Print one JSON object: headings, duration [s], tolerance, converged, "
                       "and settings: per setting label, time_step [s], iterations (0: exact), "
                       "mean_distance [m], standard_error [m], relative_error, failures, "
                       "distances [m] (null: failed); with a setting at the first's step and "
                       "the reference's iterations, error_split: between (its label), "
                       "iterations and time_step (relative errors)."));
    const QCommandLineOption engine = engineOption();
    parser.addOptions({settings, headings, threads, duration, tolerance, engine, json});
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral(
            "Checks whether a gait's distance depends on the time step and solver: for each\n"
            "setting it simulates the gait from K starts turned 360/K degrees apart and prints\n"
            "the mean distance, its standard error, the range of the runs and its error\n"
            "against the last setting.\n"
            "Many gaits are chaotic (a start turned by 1e-4 degrees can change one run's\n"
            "distance by a third), so the mean over headings is what is compared. A gait found\n"
            "by an optimizer is worth checking: it may exploit the solver's error at the file's\n"
            "setting. With the default settings the verdict also says how much of the error is\n"
            "the solver iterations' and how much the time step's: more iterations cannot fix\n"
            "the latter."));
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    bool ok = true;
    const int k =
        parser.isSet(headings) ? intOption(parser, QStringLiteral("headings"), 1, 1000, &ok) : 8;
    const int n = parser.isSet(threads)
                      ? intOption(parser, QStringLiteral("threads"), 1, 1024, &ok)
                      : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const double seconds = parser.isSet(duration)
                               ? numberOption(parser, QStringLiteral("duration"), 1e-3, 1e5, &ok)
                               : 0;
    const double tol = parser.isSet(tolerance)
                           ? numberOption(parser, QStringLiteral("tolerance"), 0, 1000, &ok)
                           : 5;
    std::vector<sim::SolverSetting> chosen;
    if (parser.isSet(settings)) {
        for (const QString& item : parser.value(settings).split(QLatin1Char(','))) {
            QString error;
            const std::optional<sim::SolverSetting> s = sim::parseSolverSetting(item, &error);
            if (!s) {
                err() << "--settings: " << error << "\n";
                ok = false;
                break;
            }
            chosen.push_back(*s);
        }
        if (ok && chosen.size() < 2) {
            err() << "--settings: give at least two settings, the last the "
                     "reference\n";
            ok = false;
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
    if (!applyEngineOption(parser, &*cfg.config))
        return 2;
    if (chosen.empty())
        chosen = sim::defaultStudySettings(cfg.config->simulation);
    for (const sim::SolverSetting& s : chosen)
        if (const std::optional<QString> problem = sim::settingProblem(s, cfg.config->simulation)) {
            err() << "--settings: " << *problem << "\n";
            return 2;
        }
    const double simulated = seconds > 0 ? seconds : cfg.config->simulation.duration;

    const std::vector<sim::SettingResult> rows =
        sim::runConvergenceStudy(*cfg.config, chosen, k, n, seconds, [](int done, int total) {
            err() << "\r" << done << "/" << total << " runs" << (done == total ? "\n" : "");
            err().flush();
        });
    const sim::ConvergenceVerdict verdict = sim::convergenceVerdict(rows, tol);

    if (parser.isSet(json)) {
        QJsonObject o;
        o[QStringLiteral("config")] = file;
        o[QStringLiteral("headings")] = k;
        o[QStringLiteral("duration")] = simulated;
        o[QStringLiteral("tolerance")] = tol / 100;
        o[QStringLiteral("converged")] = verdict.converged;
        o[QStringLiteral("difference_significant")] = verdict.significant;
        if (verdict.split) {
            QJsonObject split;
            split[QStringLiteral("between")] = verdict.between.label();
            split[QStringLiteral("iterations")] = verdict.iterationError;
            split[QStringLiteral("time_step")] = verdict.stepError;
            o[QStringLiteral("error_split")] = split;
        }
        QJsonArray list;
        for (const sim::SettingResult& r : rows) {
            QJsonObject s;
            s[QStringLiteral("label")] = r.setting.label();
            s[QStringLiteral("time_step")] = r.setting.timeStep;
            s[QStringLiteral("iterations")] = r.setting.iterations;
            s[QStringLiteral("mean_distance")] = number(r.mean);
            s[QStringLiteral("standard_error")] = number(r.standardError);
            s[QStringLiteral("relative_error")] = number(r.relativeError);
            s[QStringLiteral("failures")] = r.failures;
            if (r.failures)
                s[QStringLiteral("first_failure")] = r.firstError;
            QJsonArray d;
            for (double v : r.distances)
                d.append(number(v));
            s[QStringLiteral("distances")] = d;
            list.append(s);
        }
        o[QStringLiteral("settings")] = list;
        printJson(o);
        return 0;
    }
    out() << file << ": mean distance over " << k << " headings in " << simulated
          << " s, error against " << rows.back().setting.label() << "\n"
          << sim::convergenceReport(rows, tol);
    out().flush();
    return 0;
}

}  // namespace roombots::cli
