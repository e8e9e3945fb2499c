#include "sim/convergence.h"

#include "sim/gait_evaluation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

namespace roombots::sim {

QString SolverSetting::label() const {
    return QStringLiteral("%1ms/%2")
        .arg(timeStep * 1000, 0, 'g', 6)
        .arg(engine == model::Engine::Mujoco ? QStringLiteral("MuJoCo")
             : iterations                    ? QString::number(iterations)
                                             : QStringLiteral("LCP"));
}

std::optional<QString> settingProblem(const SolverSetting& setting,
                                      const model::SimulationSettings& s) {
    if (!model::controlStepFits(s.controlStep, setting.timeStep))
        return QStringLiteral("%1: the time step must divide the control step, %2 ms")
            .arg(setting.label())
            .arg(s.controlStep * 1000, 0, 'g', 6);
    return std::nullopt;
}

void applySetting(const SolverSetting& setting, model::SimulationSettings* s) {
    s->engine = setting.engine;
    if (setting.engine == model::Engine::Mujoco) {
        s->mujocoTimeStep = setting.timeStep;
        return;
    }
    s->timeStep = setting.timeStep;
    s->solver = setting.iterations ? model::Solver::QuickStep : model::Solver::Exact;
    s->solverIterations = std::max(1, setting.iterations);
}

std::optional<SolverSetting> parseSolverSetting(const QString& text, QString* error) {
    const QStringList parts = text.trimmed().split(QLatin1Char('/'));
    bool okStep = false, okIterations = parts.size() == 2;
    const double ms = parts.value(0).toDouble(&okStep);
    const bool exact = parts.value(1).compare(QLatin1String("LCP"), Qt::CaseInsensitive) == 0;
    const bool mujoco = parts.value(1).compare(QLatin1String("MuJoCo"), Qt::CaseInsensitive) == 0;
    const int iterations = exact || mujoco ? 0 : parts.value(1).toInt(&okIterations);
    if (parts.size() != 2 || !okStep || !okIterations) {
        *error = QStringLiteral("'%1': expected MS/ITERATIONS, MS/LCP or MS/MuJoCo, e.g. 1/40")
                     .arg(text);
        return std::nullopt;
    }
    if (!(ms >= 1e-3 && ms <= 100)) {
        *error = QStringLiteral("'%1': the time step must be 0.001..100 ms").arg(text);
        return std::nullopt;
    }
    if (!exact && !mujoco && (iterations < 1 || iterations > 100000)) {
        *error = QStringLiteral("'%1': the iterations must be 1..100000 (or LCP)").arg(text);
        return std::nullopt;
    }
    return SolverSetting{ms / 1000, iterations,
                         mujoco ? model::Engine::Mujoco : model::Engine::Ode};
}

bool enginesAgree(const StartsCheck& one, const StartsCheck& other) {
    if (one.runs.failures > 0 || other.runs.failures > 0)
        return false;
    const double a = one.runs.mean, b = other.runs.mean;
    const double larger = std::max(a, b);
    return !(larger > 0) || std::abs(a - b) <= kEnginesAgree * larger;
}

QString enginesVerdict(const StartsCheck& check, model::Engine engine, const StartsCheck& other) {
    const model::Engine second =
        engine == model::Engine::Ode ? model::Engine::Mujoco : model::Engine::Ode;
    auto label = [](model::Engine e) {
        return e == model::Engine::Ode ? QStringLiteral("ODE") : QStringLiteral("MuJoCo");
    };
    const double a = check.runs.mean, b = other.runs.mean;
    QString change;
    if (a > 0 && check.runs.failures == 0 && other.runs.failures == 0)
        change = QStringLiteral(" (%1%2%)")
                     .arg(b >= a ? QStringLiteral("+") : QString())
                     .arg(std::lround(100 * (b - a) / a));
    return QStringLiteral("the engines %1: %2 %3 m, %4 %5 m%6")
        .arg(enginesAgree(check, other) ? QStringLiteral("agree") : QStringLiteral("disagree"),
             label(engine), QString::number(a, 'f', 3), label(second), QString::number(b, 'f', 3),
             change);
}

model::RobotConfig otherEngine(const model::RobotConfig& config) {
    model::RobotConfig c = config;
    c.simulation.engine =
        config.simulation.engine == model::Engine::Ode ? model::Engine::Mujoco : model::Engine::Ode;
    return c;
}

SolverSetting settingOf(const model::SimulationSettings& s) {
    if (s.engine == model::Engine::Mujoco)
        return {s.mujocoTimeStep, 0, model::Engine::Mujoco};
    return {s.timeStep, s.solver == model::Solver::Exact ? 0 : s.solverIterations};
}

std::vector<SolverSetting> defaultStudySettings(const model::SimulationSettings& s) {
    const SolverSetting file = settingOf(s);
    if (file.engine == model::Engine::Mujoco) {
        std::vector<SolverSetting> out{file};
        for (double f : {2.0, 4.0, 8.0})
            out.push_back({file.timeStep / f, 0, model::Engine::Mujoco});
        return out;
    }
    if (!file.iterations)
        return {file, {file.timeStep / 2, 0}, {file.timeStep / 4, 0}};
    return {file,
            {file.timeStep, file.iterations * 4},
            {file.timeStep / 2, file.iterations},
            {file.timeStep / 4, file.iterations * 4}};
}

std::vector<SettingResult> runConvergenceStudy(const model::RobotConfig& config,
                                               const std::vector<SolverSetting>& settings,
                                               int headings, int threads, double duration,
                                               const std::function<void(int, int)>& progress,
                                               const std::atomic<bool>* stop) {
    headings = std::max(1, headings);
    const size_t perSetting = static_cast<size_t>(headings);
    const size_t runs = settings.size() * perSetting;
    std::vector<double> distance(runs, std::nan(""));
    std::vector<QString> failure(runs);
    std::atomic<size_t> next{0};
    std::mutex progressMutex;
    int done = 0;
    // every run writes its own slot: the result does not depend on which thread ran it
    auto work = [&] {
        for (size_t k; (k = next++) < runs;) {
            if (stop && *stop)
                return;
            const SolverSetting& s = settings[k / perSetting];
            model::RobotConfig c =
                turnedStart(config, 360.0 * static_cast<double>(k % perSetting) / headings);
            c.simulation.trials = 1;
            applySetting(s, &c.simulation);
            const GaitResult r = evaluateGait(c, duration);
            if (r.ok)
                distance[k] = r.distance;
            else
                failure[k] = r.error;
            if (progress) {
                std::lock_guard<std::mutex> lock(progressMutex);
                progress(++done, static_cast<int>(runs));
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, threads) && static_cast<size_t>(t) < runs; ++t)
        pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
        t.join();
    if (stop && *stop)
        return {};

    std::vector<SettingResult> rows;
    for (size_t s = 0; s < settings.size(); ++s) {
        SettingResult row;
        row.setting = settings[s];
        double sum = 0;
        int n = 0;
        for (size_t h = 0; h < perSetting; ++h) {
            const size_t k = s * perSetting + h;
            row.distances.push_back(distance[k]);
            if (std::isnan(distance[k])) {
                if (!row.failures++)
                    row.firstError = failure[k];
                continue;
            }
            sum += distance[k];
            ++n;
        }
        row.mean = n ? sum / n : std::nan("");
        // the spread about the mean, in two passes (no cancellation when the runs agree)
        double squares = 0;
        for (double d : row.distances)
            if (!std::isnan(d))
                squares += (d - row.mean) * (d - row.mean);
        row.standardError = n > 1 ? std::sqrt(squares / (n - 1) / n) : 0;
        rows.push_back(row);
    }
    if (!rows.empty()) {
        const double reference = rows.back().mean;
        for (SettingResult& row : rows)
            row.relativeError =
                std::abs(row.mean - reference) / std::max(1e-9, std::abs(reference));
    }
    return rows;
}

ConvergenceVerdict convergenceVerdict(const std::vector<SettingResult>& rows,
                                      double tolerancePercent) {
    ConvergenceVerdict v;
    if (rows.empty())
        return v;
    const SettingResult& first = rows.front();
    const SettingResult& reference = rows.back();
    v.failed = std::any_of(rows.begin(), rows.end(),
                           [](const SettingResult& r) { return r.failures > 0; });
    v.converged = !v.failed && first.relativeError * 100 <= tolerancePercent;
    // K headings are a sample: a difference within two standard errors could be chance
    v.significant = std::abs(first.mean - reference.mean) >
                    2 * std::hypot(first.standardError, reference.standardError);
    if (rows.size() < 3 || v.failed || !reference.setting.iterations ||
        first.setting.iterations == reference.setting.iterations ||
        first.setting.timeStep == reference.setting.timeStep)
        return v;
    for (size_t i = 1; i + 1 < rows.size(); ++i) {
        const SettingResult& between = rows[i];
        if (between.setting.timeStep != first.setting.timeStep ||
            between.setting.iterations != reference.setting.iterations)
            continue;
        v.split = true;
        v.between = between.setting;
        const double scale = std::max(1e-9, std::abs(reference.mean));
        v.iterationError = std::abs(first.mean - between.mean) / scale;
        v.stepError = std::abs(between.mean - reference.mean) / scale;
        break;
    }
    return v;
}

QString convergenceReport(const std::vector<SettingResult>& rows, double tolerancePercent) {
    if (rows.empty())
        return {};
    QString text;
    for (const SettingResult& r : rows) {
        text += QStringLiteral("  %1 %2 m (standard error %3")
                    .arg(r.setting.label().leftJustified(12))
                    .arg(r.mean, 0, 'f', 4)
                    .arg(r.standardError, 0, 'f', 4);
        // the range shows a gait that goes one way from some starts and another from others
        // (one that turns back walks half as far), which a mean and its error hide
        double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
        for (double d : r.distances)
            if (std::isfinite(d)) {
                lowest = std::min(lowest, d);
                highest = std::max(highest, d);
            }
        if (highest > lowest)
            text +=
                QStringLiteral(", runs %1 to %2 m").arg(lowest, 0, 'f', 3).arg(highest, 0, 'f', 3);
        text += QStringLiteral(")  %1%").arg(100 * r.relativeError, 0, 'f', 1);
        if (r.failures)
            text += QStringLiteral("  %1 failed: %2").arg(r.failures).arg(r.firstError);
        text += QLatin1Char('\n');
    }
    const ConvergenceVerdict v = convergenceVerdict(rows, tolerancePercent);
    if (v.failed) {
        text += QStringLiteral("  not converged: some runs failed\n");
        return text;
    }
    text += QStringLiteral("  %1 is %2% from %3: %4")
                .arg(rows.front().setting.label())
                .arg(100 * rows.front().relativeError, 0, 'f', 1)
                .arg(rows.back().setting.label())
                .arg(v.converged
                         ? QStringLiteral("converged (within %1%)").arg(tolerancePercent)
                         : QStringLiteral("not converged (tolerance %1%)").arg(tolerancePercent));
    if (!v.significant)
        text += QStringLiteral(
            "; the difference is within two standard errors, more headings "
            "would tell");
    if (v.split)
        text += QStringLiteral("; iterations %1% (to %2), time step %3% (%2 to %4)")
                    .arg(100 * v.iterationError, 0, 'f', 1)
                    .arg(v.between.label())
                    .arg(100 * v.stepError, 0, 'f', 1)
                    .arg(rows.back().setting.label());
    return text + QLatin1Char('\n');
}

QString StartsCheck::summary() const {
    const int n = static_cast<int>(runs.distances.size());
    QString text = QStringLiteral("from %1 starts turned %2 degrees apart: ")
                       .arg(n)
                       .arg(360.0 / std::max(1, n), 0, 'g', 4);
    if (runs.failures < n)
        text += QStringLiteral("mean %1 m, runs %2 to %3 m")
                    .arg(runs.mean, 0, 'f', 4)
                    .arg(min, 0, 'f', 3)
                    .arg(max, 0, 'f', 3);
    if (runs.failures > 0)
        text += QStringLiteral("%1%2 failed (%3)")
                    .arg(runs.failures < n ? QStringLiteral("; ") : QString())
                    .arg(runs.failures)
                    .arg(runs.firstError);
    return text;
}

std::optional<StartsCheck> checkFromStarts(const model::RobotConfig& config, int starts,
                                           int threads, const std::atomic<bool>* stop) {
    const std::vector<SettingResult> rows =
        runConvergenceStudy(config, {settingOf(config.simulation)}, starts, threads, 0, {}, stop);
    if (rows.empty())
        return std::nullopt;
    StartsCheck c;
    c.runs = rows.front();
    c.min = std::numeric_limits<double>::infinity();
    c.max = -c.min;
    for (double d : c.runs.distances)
        if (!std::isnan(d)) {
            c.min = std::min(c.min, d);
            c.max = std::max(c.max, d);
        }
    c.dependsOnStart =
        c.runs.failures > 0 || c.min < 0.9 * c.runs.mean || c.max > 1.1 * c.runs.mean;
    return c;
}

}  // namespace roombots::sim
