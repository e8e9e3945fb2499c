// roombots design-cpg FILE: a CPG generated from the structure (report section 4.2.3).
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "core/symmetry/cpg_design.h"
#include "core/util/error.h"

namespace roombots::cli {

int runDesignCpg(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration file."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption gait(
        QStringLiteral("gait"),
        QStringLiteral("Inter-leg coupling: auto (by the number of legs: 1 or a chain robot a "
                       "travelling wave, 2 anti-phase, 3 ripple, 4 trot, 6 tripod, 8 "
                       "alternating, else a centipede-like wave), walk, trot, pace, bound "
                       "(4 legs), tripod (an even number of legs), wave."),
        QStringLiteral("GAIT"), QStringLiteral("auto"));
    const QCommandLineOption output(
        QStringList{QStringLiteral("o"), QStringLiteral("output")},
        QStringLiteral("Write the configuration to OUT.xml (default: standard output)."),
        QStringLiteral("OUT.xml"));
    const QCommandLineOption maxOpen(
        QStringLiteral("max-open"),
        QStringLiteral("At most N open parameters: what symmetry cannot tie is reduced step by "
                       "step (leg offsets fixed, one amplitude and phase lag per leg, then for "
                       "all legs, one body amplitude, then none); 0: no limit (default 10)."),
        QStringLiteral("N"), QStringLiteral("10"));
    parser.addOptions({gait, maxOpen, output});
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Generates a phase-oscillator CPG for a robot from its structure: "
                       "driven joints, legs with master neurons, inter-leg couplings from a "
                       "gait template, body neurons in a chain, the most symmetric body "
                       "posture as fixed offsets and shared parameters for symmetric legs. "
                       "Writes the configuration with the new CPG and its open parameters."));
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    symmetry::CpgDesignSettings settings;
    settings.gait = parser.value(gait);
    if (!symmetry::cpgGaitNames().contains(settings.gait)) {
        err() << args.value(0) << ": unknown gait '" << settings.gait
              << "' (known: " << symmetry::cpgGaitNames().join(QStringLiteral(", ")) << ")\n";
        return 2;
    }
    bool ok = true;
    settings.maxOpenParameters = intOption(parser, QStringLiteral("max-open"), 0, 1000000, &ok);
    if (!ok)
        return 2;
    const QString file = parser.positionalArguments().first();
    const model::ConfigReadResult r = model::readConfigFile(file);
    if (!r.config) {
        err() << r.errorText() << "\n";
        return 1;
    }
    model::RobotConfig config;
    symmetry::CpgDesign design;
    try {
        config = symmetry::withDesignedCpg(*r.config, settings, &design);
    } catch (const Error& e) {
        err() << args.value(0) << ": " << e.message() << "\n";
        return 1;
    }
    if (!parser.isSet(output)) {
        out() << QString::fromUtf8(model::writeConfig(config));
        out().flush();
        return 0;
    }
    QString why;
    if (!model::saveConfigFile(config, parser.value(output), &why)) {
        err() << args.value(0) << ": " << why << "\n";
        return 1;
    }
    out() << parser.value(output) << ": " << config.design.network().neurons.size() << " neurons, "
          << design.legs.size() << (design.chain ? " chain" : " legs") << ", gait " << design.gait
          << ", " << design.openParameterCount << " open parameters";
    if (design.reduction > 0)
        out() << " ("
              << symmetry::reductionSteps().mid(0, design.reduction).join(QStringLiteral("; "))
              << ")";
    out() << "\n";
    out().flush();
    return 0;
}

}  // namespace roombots::cli
