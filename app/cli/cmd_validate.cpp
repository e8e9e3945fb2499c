// roombots validate FILE...: check configuration files.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"

namespace roombots::cli {

int runValidate(const QStringList& args) {
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("files"),
                                 QStringLiteral("Configuration files to check."),
                                 QStringLiteral("FILE..."));
    const QCommandLineOption quiet({QStringLiteral("q"), QStringLiteral("quiet")},
                                   QStringLiteral("Print only the problems."));
    parser.addOption(quiet);
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Checks configuration files: structure, values, ranges, "
                       "references, geometry, the optimizer's settings, and that "
                       "the design survives its first 0.1 s of simulation (the same "
                       "check every run would fail at). Problems are printed on standard "
                       "error as file:line:column: message. Exit status 0 when "
                       "every file is valid, 1 otherwise."));
    if (exit >= 0)
        return exit;
    const QStringList files = parser.positionalArguments();
    if (files.isEmpty()) {
        err() << args.value(0) << ": no file given\nRun '" << args.value(0)
              << " --help' for usage.\n";
        return 2;
    }
    bool allValid = true;
    for (const QString& file : files) {
        const model::ConfigReadResult r = model::readConfigFile(file);
        if (r.config) {
            // the check every simulation would fail at once: parts inside each other or in the
            // ground, an explosion in the first tenth of a second
            if (const auto problem = sim::preflight(*r.config)) {
                allValid = false;
                err() << r.at(problem->module,
                              QStringLiteral("the design fails at once in simulation: %1 (parts "
                                             "that start inside each other or the ground?)")
                                  .arg(problem->message))
                             .toString()
                      << "\n";
                continue;
            }
            if (!parser.isSet(quiet))
                out() << file << ": valid\n";
        } else {
            allValid = false;
            err() << r.errorText() << "\n";
        }
    }
    out().flush();
    err().flush();
    return allValid ? 0 : 1;
}

}  // namespace roombots::cli
