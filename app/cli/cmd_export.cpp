// roombots export FILE --format wbt|urdf|mjcf [-o OUT]: the robot for another simulator.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "core/util/error.h"
#include "core/util/files.h"
#include "sim/export/exporters.h"

#include <QFileInfo>
#include <cstdio>

namespace roombots::cli {

int runExport(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Configuration to export."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption format(
        QStringLiteral("format"),
        QStringLiteral("Output format: %1 (Webots world, URDF, MuJoCo MJCF).")
            .arg(sim::exportFormatNames().join(QLatin1Char('|'))),
        QStringLiteral("FORMAT"));
    const QCommandLineOption output({QStringLiteral("o"), QStringLiteral("output")},
                                    QStringLiteral("Write to OUT (atomically) instead of standard "
                                                   "output."),
                                    QStringLiteral("OUT"));
    parser.addOptions({format, output});
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Exports a configuration's robot as a Webots world (.wbt), a URDF robot or "
                       "a MuJoCo model (MJCF), placed from the kinematics, with the simulation's "
                       "rigid bodies and the servo limits."));
    if (exit >= 0)
        return exit;
    if (!expectOneFile(parser, args))
        return 2;
    if (!parser.isSet(format)) {
        err() << args.value(0) << ": --format is required ("
              << sim::exportFormatNames().join(QLatin1Char('|')) << ")\n";
        return 2;
    }
    const std::optional<sim::ExportFormat> f = sim::exportFormatFromName(parser.value(format));
    if (!f) {
        err() << args.value(0) << ": unknown format '" << parser.value(format)
              << "' (known: " << sim::exportFormatNames().join(QStringLiteral(", ")) << ")\n";
        return 2;
    }
    const QString file = parser.positionalArguments().first();
    const model::ConfigReadResult cfg = model::readConfigFile(file);
    if (!cfg.config) {
        err() << cfg.errorText() << "\n";
        return 1;
    }
    QByteArray bytes;
    try {
        bytes = sim::exportRobot(*cfg.config, *f);
    } catch (const Error& e) {
        err() << file << ": " << e.message() << "\n";
        return 1;
    }
    if (parser.isSet(output)) {
        // (MJCF is XML too: -o FILE would replace the robot with its export)
        const QFileInfo target(parser.value(output)), robot(file);
        if (target.exists() && target.canonicalFilePath() == robot.canonicalFilePath()) {
            err() << parser.value(output)
                  << ": is the robot's own file: export to another name (e.g. "
                  << robot.completeBaseName() << "." << parser.value(format) << "."
                  << sim::exportFileSuffix(*f) << ")\n";
            return 2;
        }
        QString error;
        if (!writeFileSafely(parser.value(output), bytes, &error)) {
            err() << error << "\n";
            return 1;
        }
        return 0;
    }
    out().flush();
    std::fwrite(bytes.constData(), 1, static_cast<size_t>(bytes.size()), stdout);
    std::fflush(stdout);
    return 0;
}

}  // namespace roombots::cli
