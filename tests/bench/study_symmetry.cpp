// The report's hypothesis, measured: a CPG whose parameters are shared by symmetry (and
// reduced to at most 10, core/symmetry/README.md) against a full per-joint CPG (every driven
// joint's amplitude, offset and incoming phase biases open, one frequency) at equal budgets.
// For every robot, PSO (swarm 10, seed 1) on each CPG; the best distance after each
// iteration; then, per robot size, the median best distance against evaluations, as a table
// and an SVG plot. The robots: the example quadruped and snake (and with --with-hexapod the
// hexapod, whose 27 bodies simulate many times slower than the others), and a zoo.
//   study_symmetry [--robots N] [--budget B] [--duration S] [--threads T] [--svg FILE]
//                  [--with-hexapod]
//   (default: a zoo of 20 robots of 3-8 modules (seed 2026), 100 evaluations, 8 s from rest,
//   one thread per core, docs/symmetry-study.svg)
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "sim/convergence.h"
#include "sim/gait_evaluation.h"
#include "sim/learning.h"
#include "sim/zoo.h"

#include <QCoreApplication>
#include <QFile>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

using namespace roombots;

namespace {

// every driven joint's amplitude, offset and incoming phase biases open, each on its own
model::RobotConfig fullCpg(model::RobotConfig config) {
    cpg::NetworkSpec net = config.design.network();
    const auto open = [](cpg::ParamSpec& p, double lo, double hi) {
        p.open = true;
        p.share.clear();
        p.min = lo;
        p.max = hi;
        p.value = std::clamp(p.value, lo, hi);
    };
    for (cpg::NeuronSpec& n : net.neurons) {
        open(n.params[QStringLiteral("amplitude")], 0, 60);
        open(n.params[QStringLiteral("offset")], -45, 45);
        for (cpg::LinkSpec& l : n.links)
            open(l.params[QStringLiteral("phase_bias")], -180, 180);
    }
    const model::EditResult r = config.design.setNetwork(net);
    if (!r.ok())
        throw Error(r.reason());
    return config;
}

// the best distance after each iteration [m], by evaluations; *checked: the best gait's mean
// distance from 8 starts
std::vector<std::pair<qint64, double>> learn(const model::RobotConfig& config, int budget,
                                             int threads, double* checked) {
    const optim::ParameterSpace space = model::parameterSpace(config);
    auto optimizer =
        optim::makeOptimizer(QStringLiteral("pso"), space,
                             {{QStringLiteral("swarm_size"), QStringLiteral("10")},
                              {QStringLiteral("max_evaluations"), QString::number(budget)}},
                             1);
    sim::GaitCalculator objective(config);
    optim::ThreadPoolEvaluator evaluator(objective, threads);
    optim::runOptimization(*optimizer, evaluator);
    *checked = 0;
    if (optimizer->bestParameters().size() > 0) {
        const std::optional<sim::StartsCheck> check = sim::checkFromStarts(
            model::withParameters(config, optimizer->bestParameters()), 8, threads);
        if (check)
            *checked = check->runs.mean;
    }
    std::vector<std::pair<qint64, double>> curve;
    for (const optim::LogRow& row : optimizer->log())
        curve.push_back(
            {row.evaluations, std::isfinite(row.best) && row.best > 0 ? 1 / row.best - 1 : 0});
    return curve;
}

double median(std::vector<double> v) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Robot {
    QString name;
    int modules = 0;
    int openReduced = 0, openFull = 0;
    double checkedReduced = 0, checkedFull = 0;  // the best gaits from 8 starts [m]
    std::vector<std::pair<qint64, double>> reduced, full;
};

QString sizeClass(int modules) {
    return modules <= 4
               ? QStringLiteral("3-4 modules")
               : (modules <= 6 ? QStringLiteral("5-6 modules") : QStringLiteral("7+ modules"));
}

// the best distance at evaluations e (the last row at or before it)
double at(const std::vector<std::pair<qint64, double>>& curve, qint64 e) {
    double d = 0;
    for (const auto& [evaluations, distance] : curve)
        if (evaluations <= e)
            d = distance;
    return d;
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments().mid(1);
    int robots = 20, budget = 100;
    double duration = 8;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    QString svg = QStringLiteral("docs/symmetry-study.svg");
    bool withHexapod = false;
    for (int i = 0; i < args.size(); i += 2) {
        if (args[i] == QLatin1String("--with-hexapod")) {
            withHexapod = true;
            --i;  // (no value)
            continue;
        }
        if (i + 1 >= args.size()) {
            std::fprintf(stderr, "%s: expected a value\n", qPrintable(args[i]));
            return 2;
        }
        bool ok = false;
        const double v = args[i + 1].toDouble(&ok);
        if (args[i] == QLatin1String("--svg")) {
            svg = args[i + 1];
            continue;
        }
        if (!ok || v <= 0) {
            std::fprintf(stderr, "%s: expected a positive number, got '%s'\n", qPrintable(args[i]),
                         qPrintable(args[i + 1]));
            return 2;
        }
        if (args[i] == QLatin1String("--robots"))
            robots = static_cast<int>(v);
        else if (args[i] == QLatin1String("--budget"))
            budget = static_cast<int>(v);
        else if (args[i] == QLatin1String("--duration"))
            duration = v;
        else if (args[i] == QLatin1String("--threads"))
            threads = static_cast<int>(v);
        else {
            std::fprintf(stderr,
                         "usage: study_symmetry [--robots N] [--budget B] [--duration S] "
                         "[--threads T] [--svg FILE] [--with-hexapod]\n");
            return 2;
        }
    }

    // the robots: three examples and a zoo (each made ready: on the ground, from rest)
    std::vector<std::pair<QString, model::RobotConfig>> inputs;
    QStringList examples = {QStringLiteral("quadruped"), QStringLiteral("snake")};
    if (withHexapod)
        examples << QStringLiteral("hexapod");
    for (const QString& name : examples) {
        const model::ConfigReadResult r =
            model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/%1.xml").arg(name));
        if (!r.config) {
            std::fprintf(stderr, "%s\n", qPrintable(r.errorText()));
            return 1;
        }
        inputs.push_back({name, *r.config});
    }
    for (int k = 0; k < robots; ++k) {
        const quint64 seed = 2026 * 1000 + static_cast<quint64>(k);
        inputs.push_back({QStringLiteral("zoo %1").arg(k + 1), sim::zooRobot(3 + k % 6, seed)});
    }
    std::vector<Robot> results;
    for (const auto& [name, input] : inputs) {
        Robot robot;
        robot.name = name;
        robot.modules = input.design.moduleCount();
        sim::LearnSettings settings;
        settings.duration = duration;
        model::RobotConfig reduced, unlimited;
        try {
            reduced = sim::learningConfig(input, settings);
            settings.maxOpenParameters = 0;
            unlimited = fullCpg(sim::learningConfig(input, settings));
        } catch (const Error& e) {
            std::fprintf(stderr, "%s: no CPG (%s)\n", qPrintable(name), qPrintable(e.message()));
            continue;
        }
        robot.openReduced = model::parameterSpace(reduced).size();
        robot.openFull = model::parameterSpace(unlimited).size();
        robot.reduced = learn(reduced, budget, threads, &robot.checkedReduced);
        robot.full = learn(unlimited, budget, threads, &robot.checkedFull);
        std::fprintf(stderr,
                     "%s: %d modules, %d / %d open, %.3f / %.3f m, from 8 starts %.3f / %.3f m\n",
                     qPrintable(name), robot.modules, robot.openReduced, robot.openFull,
                     at(robot.reduced, budget), at(robot.full, budget), robot.checkedReduced,
                     robot.checkedFull);
        results.push_back(std::move(robot));
    }

    // the table: every robot, then the medians per size
    std::printf("PSO (swarm 10, seed 1), %d evaluations of %g s from rest per CPG\n\n", budget,
                duration);
    std::printf(
        "| robot | modules | open: symmetry / full | best distance: symmetry / full [m] "
        "| the best gait from 8 starts: symmetry / full [m] |\n|---|---|---|---|---|\n");
    for (const Robot& r : results)
        std::printf("| %s | %d | %d / %d | %.3f / %.3f | %.3f / %.3f |\n", qPrintable(r.name),
                    r.modules, r.openReduced, r.openFull, at(r.reduced, budget), at(r.full, budget),
                    r.checkedReduced, r.checkedFull);
    const std::vector<qint64> marks = {budget / 4, budget / 2, budget};
    std::printf("\n| robots | n | median open: symmetry / full |");
    for (qint64 m : marks)
        std::printf(" median best at %lld evaluations [m] |", static_cast<long long>(m));
    std::printf(" median from 8 starts [m] |\n|---|---|---|");
    for (size_t i = 0; i <= marks.size(); ++i)
        std::printf("---|");
    std::printf("\n");
    std::map<QString, std::vector<const Robot*>> classes;
    for (const Robot& r : results) {
        classes[sizeClass(r.modules)].push_back(&r);
        classes[QStringLiteral("all")].push_back(&r);
    }
    for (const auto& [label, members] : classes) {
        std::vector<double> openR, openF;
        for (const Robot* r : members) {
            openR.push_back(r->openReduced);
            openF.push_back(r->openFull);
        }
        std::printf("| %s | %zu | %g / %g |", qPrintable(label), members.size(), median(openR),
                    median(openF));
        for (qint64 m : marks) {
            std::vector<double> a, b;
            for (const Robot* r : members) {
                a.push_back(at(r->reduced, m));
                b.push_back(at(r->full, m));
            }
            std::printf(" %.3f / %.3f |", median(a), median(b));
        }
        std::vector<double> ca, cb;
        for (const Robot* r : members) {
            ca.push_back(r->checkedReduced);
            cb.push_back(r->checkedFull);
        }
        std::printf(" %.3f / %.3f |\n", median(ca), median(cb));
    }

    // the plot: median best distance against evaluations, per size, both CPGs
    const int w = 640, h = 400, left = 60, right = 150, top = 30, bottom = 50;
    double top_ = 0.01;
    std::map<QString, std::pair<std::vector<double>, std::vector<double>>> curves;
    std::vector<qint64> xs;
    for (qint64 e = 10; e <= budget; e += 10)
        xs.push_back(e);
    for (const auto& [label, members] : classes) {
        auto& [a, b] = curves[label];
        for (qint64 e : xs) {
            std::vector<double> ra, rb;
            for (const Robot* r : members) {
                ra.push_back(at(r->reduced, e));
                rb.push_back(at(r->full, e));
            }
            a.push_back(median(ra));
            b.push_back(median(rb));
            top_ = std::max({top_, a.back(), b.back()});
        }
    }
    const auto px = [&](qint64 e) {
        return left + (w - left - right) * static_cast<double>(e) / budget;
    };
    const auto py = [&](double d) { return h - bottom - (h - top - bottom) * d / (1.1 * top_); };
    QString out;
    out += QStringLiteral(
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%1\" height=\"%2\" "
               "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" "
               "height=\"100%\" fill=\"white\"/>\n")
               .arg(w)
               .arg(h);
    out += QStringLiteral(
               "<text x=\"%1\" y=\"18\">median best distance [m] against "
               "evaluations: symmetry-shared (solid) vs full (dashed)</text>\n")
               .arg(left);
    out += QStringLiteral(
               "<line x1=\"%1\" y1=\"%2\" x2=\"%3\" y2=\"%2\" stroke=\"black\"/>\n"
               "<line x1=\"%1\" y1=\"%2\" x2=\"%1\" y2=\"%4\" stroke=\"black\"/>\n")
               .arg(left)
               .arg(h - bottom)
               .arg(w - right)
               .arg(top);
    for (int k = 0; k <= 4; ++k) {
        const double d = 1.1 * top_ * k / 4;
        out += QStringLiteral("<text x=\"%1\" y=\"%2\" text-anchor=\"end\">%3</text>\n")
                   .arg(left - 6)
                   .arg(py(d) + 4)
                   .arg(d, 0, 'f', 2);
        const qint64 e = budget * k / 4;
        out += QStringLiteral("<text x=\"%1\" y=\"%2\" text-anchor=\"middle\">%3</text>\n")
                   .arg(px(e))
                   .arg(h - bottom + 16)
                   .arg(e);
    }
    out += QStringLiteral("<text x=\"%1\" y=\"%2\" text-anchor=\"middle\">evaluations</text>\n")
               .arg((left + w - right) / 2)
               .arg(h - 12);
    const QStringList colours = {QStringLiteral("#1f77b4"), QStringLiteral("#d62728"),
                                 QStringLiteral("#2ca02c"), QStringLiteral("#9467bd")};
    int c = 0;
    for (const auto& [label, pair] : curves) {
        const QString colour = colours[c % colours.size()];
        for (int variant = 0; variant < 2; ++variant) {
            const std::vector<double>& ys = variant == 0 ? pair.first : pair.second;
            QString points;
            for (size_t i = 0; i < xs.size(); ++i)
                points +=
                    QStringLiteral("%1,%2 ").arg(px(xs[i]), 0, 'f', 1).arg(py(ys[i]), 0, 'f', 1);
            out +=
                QStringLiteral(
                    "<polyline fill=\"none\" stroke=\"%1\" stroke-width=\"2\"%2 "
                    "points=\"%3\"/>\n")
                    .arg(colour, variant ? QStringLiteral(" stroke-dasharray=\"6,4\"") : QString(),
                         points.trimmed());
        }
        out += QStringLiteral("<text x=\"%1\" y=\"%2\" fill=\"%3\">%4 (n=%5)</text>\n")
                   .arg(w - right + 10)
                   .arg(top + 20 + 18 * c)
                   .arg(colour, label)
                   .arg(classes[label].size());
        ++c;
    }
    out += QStringLiteral("</svg>\n");
    QFile file(svg);
    if (!file.open(QIODevice::WriteOnly) || file.write(out.toUtf8()) < 0) {
        std::fprintf(stderr, "%s: cannot write\n", qPrintable(svg));
        return 1;
    }
    std::printf("\nplot: %s\n", qPrintable(svg));
    return 0;
}
