// roombots validate FILE...: check configuration files.
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "sim/gait_evaluation.h"
#include "sim/mujoco_model.h"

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
                       "check every run would fail at), with a CPG its control step can "
                       "integrate. Problems are printed on standard "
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
            // ground, an explosion in the first tenth of a second, a CPG too stiff for the
            // control step or one that stops being a number
            if (const auto problem = sim::preflight(*r.config)) {
                allValid = false;
                // a refused or failing CPG says what to change itself, at its neuron
                const QString message =
                    problem->physical ? QStringLiteral(
                                            "the design fails at once in simulation: %1 (parts "
                                            "that start inside each other or the ground?)")
                                            .arg(problem->message)
                                      : problem->message;
                err() << r.at(problem->subject, message).toString() << "\n";
                continue;
            }
            // what MuJoCo cannot represent: contacts stiffer than its explicit step integrates
            const model::SimulationSettings& sim = r.config->simulation;
            if (sim.engine == model::Engine::Mujoco) {
                try {
                    const sim::MujocoContactLimits limits = sim::mujocoContactLimits(*r.config);
                    QStringList over;
                    if (sim.contactStiffness > limits.stiffness)
                        over << QStringLiteral("contact_stiffness %1 N/m (at most %2)")
                                    .arg(sim.contactStiffness)
                                    .arg(limits.stiffness, 0, 'g', 3);
                    if (sim.contactDamping > limits.damping)
                        over << QStringLiteral("contact_damping %1 N s/m (at most %2)")
                                    .arg(sim.contactDamping)
                                    .arg(limits.damping, 0, 'g', 3);
                    if (!over.isEmpty())
                        err() << r.at(QStringLiteral("<simulation>"),
                                      QStringLiteral(
                                          "warning: MuJoCo at mujoco_time_step %1 ms cannot "
                                          "integrate %2 on its lightest body (part %3): its "
                                          "contacts there are that much softer; a smaller "
                                          "mujoco_time_step represents more")
                                          .arg(sim.mujocoTimeStep * 1e3)
                                          .arg(over.join(QStringLiteral(" and ")))
                                          .arg(limits.body))
                                     .toString()
                              << "\n";
                    if (sim.frictionCreep > limits.creep)
                        err() << r.at(QStringLiteral("<simulation>"),
                                      QStringLiteral("warning: MuJoCo's contacts creep %1 m/s "
                                                     "per N at most here; the file's "
                                                     "friction_creep %2 is taken as that")
                                          .arg(limits.creep, 0, 'g', 3)
                                          .arg(sim.frictionCreep))
                                     .toString()
                              << "\n";
                } catch (const Error& e) {
                    allValid = false;
                    err() << r.at(QStringLiteral("<simulation>"), e.message()).toString() << "\n";
                    continue;
                }
            }
            err().flush();
            if (!parser.isSet(quiet))
                out() << file << ": valid\n";
            out().flush();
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
