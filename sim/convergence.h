#pragma once
// The convergence study of a gait: does its distance depend on the time step and the solver?
//
// Many gaits are chaotic: turning a robot's start by 1e-4 degrees can switch a leg between
// making it over its top and getting stuck, and one run's distance between values far apart.
// One run's distance therefore does not converge as the step shrinks; the gait's mean
// distance over starts that differ only by heading does (the ground is isotropic, so every
// heading is the same experiment). For each setting the study runs the gait from K starts
// turned 360/K degrees apart and reports that mean, its standard error, and its error relative
// to the last setting, the reference.

#include "core/model/config.h"

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

namespace roombots::sim {

/// An engine, its time step and solver for the study.
struct SolverSetting {
    double timeStep = 0.001;  ///< physics step [s]
    int iterations = 40;      ///< QuickStep iterations; 0: ODE's exact LCP solver (or MuJoCo's)
    model::Engine engine = model::Engine::Ode;

    /// "1ms/40", "0.5ms/LCP" for ODE's exact solver, "2ms/MuJoCo" for MuJoCo.
    QString label() const;
    friend bool operator==(const SolverSetting& a, const SolverSetting& b) {
        return a.timeStep == b.timeStep && a.iterations == b.iterations && a.engine == b.engine;
    }
};

/// Parses "MS/ITERATIONS", "MS/LCP" (ODE) or "MS/MuJoCo" (a time step in milliseconds; the
/// case of LCP and MuJoCo does not matter). Nothing, with *error saying what is wrong, for
/// anything else.
std::optional<SolverSetting> parseSolverSetting(const QString& text, QString* error);

/// Why setting cannot run with s, or nothing: its time step must divide s's control step (the
/// CPG's period), as the configuration file requires.
std::optional<QString> settingProblem(const SolverSetting& setting,
                                      const model::SimulationSettings& s);

/// s with setting's engine, time step and solver (its other settings kept).
void applySetting(const SolverSetting& setting, model::SimulationSettings* s);

/// The setting of a configuration's simulation settings.
SolverSetting settingOf(const model::SimulationSettings& s);

/// The settings a study checks by default: the file's, its step with four times the iterations,
/// its step halved, and its step quartered with four times the iterations (the reference). The
/// second tells the iterations' error from the time step's (ConvergenceVerdict). For the exact
/// solver, which has no iterations: the file's, its step halved and quartered. In MuJoCo
/// (whose solver converges each step): the file's step, halved, quartered and an eighth.
std::vector<SolverSetting> defaultStudySettings(const model::SimulationSettings& s);

/// One setting's runs.
struct SettingResult {
    SolverSetting setting;
    std::vector<double> distances;  ///< per heading [m]; NaN where the run failed
    int failures = 0;               ///< runs that failed (instability, ODE error)
    QString firstError;             ///< the first failure's reason
    double mean = 0;                ///< mean distance of the runs that did not fail [m]
    double standardError = 0;       ///< of the mean [m] (0 with fewer than two runs)
    double relativeError = 0;       ///< |mean - reference mean| / reference mean
};

/// Runs the simulation of config from `headings` starts for every setting, on `threads`
/// threads (the results do not depend on their number), for duration seconds (<= 0: the
/// file's). Trials are off: the headings are the trials. progress(done, total) is called after
/// each run, from the thread that ran it, one call at a time. The last setting is the
/// reference. When *stop turns true no more runs start, and the result is empty.
std::vector<SettingResult> runConvergenceStudy(const model::RobotConfig& config,
                                               const std::vector<SolverSetting>& settings,
                                               int headings, int threads, double duration = 0,
                                               const std::function<void(int, int)>& progress = {},
                                               const std::atomic<bool>* stop = nullptr);

/// What a study says about its first setting (usually the file's).
struct ConvergenceVerdict {
    bool failed = false;       ///< some run failed
    bool converged = false;    ///< no run failed, and the first setting's mean is within the
                               ///< tolerance of the reference's
    bool significant = false;  ///< the two means differ by more than two standard errors
    /// With a setting at the first one's time step and the reference's iterations (between),
    /// the first setting's error splits into the iterations' (first to between) and the time
    /// step's (between to the reference), each relative to the reference's mean.
    bool split = false;
    SolverSetting between;
    double iterationError = 0;
    double stepError = 0;
};
ConvergenceVerdict convergenceVerdict(const std::vector<SettingResult>& rows,
                                      double tolerancePercent);

/// The study as text: a line per setting (mean, standard error, error against the reference,
/// failures) and the verdict, with its split into the iterations' and time step's errors when
/// the study has one, on the last line.
QString convergenceReport(const std::vector<SettingResult>& rows, double tolerancePercent);

/// A gait from K starts turned 360/K degrees apart, at its file's settings: does its distance
/// depend on the start? An optimizer compares one run per gait (or the file's trials), and the
/// best of many such runs is often a lucky one of a gait that walks much less from most starts.
struct StartsCheck {
    SettingResult runs;           ///< the K runs (runs.mean, runs.failures, ...)
    double min = 0, max = 0;      ///< of the runs that did not fail [m]
    bool dependsOnStart = false;  ///< a run 10% or more from the mean, or a failed one

    /// "from 8 starts turned 45 degrees apart: mean 2.0743 m, runs 2.065 to 2.096 m", with the
    /// failures and the first one's reason when some failed.
    QString summary() const;
};

/// How far apart two engines' distances of a gait may be and the gait still be taken as one both
/// engines walk: 25% of the larger.
constexpr double kEnginesAgree = 0.25;
/// Whether the mean distances of a gait from the same starts in two engines agree: within
/// kEnginesAgree of the larger, and no run failed in either. A gait whose engines disagree may
/// exploit one engine's model rather than walk.
bool enginesAgree(const StartsCheck& one, const StartsCheck& other);
/// "the engines disagree: ODE 1.595 m, MuJoCo 0.161 m (-90%)": what to print when they do.
QString enginesVerdict(const StartsCheck& check, model::Engine engine, const StartsCheck& other);

/// config in the other engine (ODE for MuJoCo, MuJoCo for ODE), each engine at its own step.
model::RobotConfig otherEngine(const model::RobotConfig& config);

/// Runs config from starts (>= 1) turned 360/starts degrees apart on threads threads (the
/// result does not depend on their number). Nothing when *stop turned true before the end.
std::optional<StartsCheck> checkFromStarts(const model::RobotConfig& config, int starts,
                                           int threads, const std::atomic<bool>* stop = nullptr);

}  // namespace roombots::sim
