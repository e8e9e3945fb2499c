#include "app/cli/commands.h"

#include "app/cli/cli_util.h"
#include "core/util/data_files.h"

#include <QCoreApplication>

namespace roombots::cli {

const std::vector<Command>& commands() {
    static const std::vector<Command> all = {
        {"validate", "check configuration files (exit 1 if any is invalid)", runValidate},
        {"info", "summarize a configuration: modules, joints, neurons, open parameters", runInfo},
        {"simulate",
         "simulate a configuration (ODE or MuJoCo): distance, speed, real-time factor, traces",
         runSimulate},
        {"convergence",
         "check a gait against finer time steps and solver settings (mean over headings)",
         runConvergence},
        {"optimize",
         "optimize a gait (or a standard test function) with PSO, CMA-ES, Powell, random",
         runOptimize},
        {"serve", "optimize like 'optimize', evaluating on networked workers (and local threads)",
         runServe},
        {"work", "evaluate the jobs of a 'serve' run (reconnects, stops when the run ends)",
         runWork},
        {"export", "export the robot as a Webots world, URDF or MuJoCo MJCF", runExport},
        {"analyze", "structure analysis: root, body/effector, symmetries, symmetric posture",
         runAnalyze},
        {"design-cpg", "generate a CPG from the structure (legs, gait template, symmetries)",
         runDesignCpg},
        {"learn", "let any robot learn to walk: designed CPG, optimized from rest, checked",
         runLearn},
        {"zoo", "write random valid robots (no overlaps, at rest on the ground)", runZoo},
    };
    return all;
}

namespace {

QString usage() {
    QString text = QStringLiteral(
        "Usage: roombots <command> [options] [arguments]\n"
        "\n"
        "Design, simulate and optimize Roombots modular robots from the command line.\n"
        "\n"
        "Commands:\n");
    for (const Command& c : commands())
        text += QStringLiteral("  %1  %2\n")
                    .arg(QString::fromLatin1(c.name), -12)
                    .arg(QString::fromLatin1(c.summary));
    text += QStringLiteral(
        "\n"
        "Options:\n"
        "  -h, --help     show this help\n"
        "  -v, --version  show the version\n"
        "\n"
        "Run 'roombots <command> --help' for the options of a command.\n");
    // where the examples and the file format are, installed or in the source tree
    const QString examples = examplesDirectory(), format = formatDirectory();
    if (!examples.isEmpty())
        text += QStringLiteral("\nExample robots: %1\n").arg(examples);
    if (!format.isEmpty())
        text += QStringLiteral("File format: %1/roombot_config.dtd (XML catalog: %1/catalog.xml)\n")
                    .arg(format);
    return text;
}

}  // namespace

int run(const QStringList& arguments) {
    if (arguments.size() < 2) {
        err() << usage();
        return 2;
    }
    const QString name = arguments.at(1);
    if (name == QLatin1String("-h") || name == QLatin1String("--help") ||
        name == QLatin1String("help")) {
        out() << usage();
        return 0;
    }
    if (name == QLatin1String("-v") || name == QLatin1String("--version")) {
        out() << "roombots " << QCoreApplication::applicationVersion() << "\n";
        return 0;
    }
    for (const Command& c : commands()) {
        if (name == QLatin1String(c.name)) {
            QStringList rest = arguments.mid(1);
            rest[0] = QStringLiteral("roombots ") + rest[0];
            return c.run(rest);
        }
    }
    err() << "roombots: unknown command '" << name << "'\n"
          << "Run 'roombots --help' for the list of commands.\n";
    return 2;
}

}  // namespace roombots::cli
