#pragma once
// The subcommands of the `roombots` command-line tool. Each takes the arguments after the
// command name (args[0] is "roombots <command>") and returns the process exit code.

#include <QStringList>
#include <vector>

namespace roombots::cli {

/// One subcommand: its name, a one-line summary for `roombots --help`, and its entry point.
struct Command {
    const char* name;
    const char* summary;
    int (*run)(const QStringList& args);
};

/// All subcommands, in the order `roombots --help` lists them.
const std::vector<Command>& commands();

/// Dispatches `roombots <command> ...`; handles --help, --version and unknown commands.
int run(const QStringList& arguments);

// subcommands (one file each: cmd_<name>.cpp)
int runValidate(const QStringList& args);
int runInfo(const QStringList& args);
int runSimulate(const QStringList& args);
int runConvergence(const QStringList& args);
int runOptimize(const QStringList& args);
int runServe(const QStringList& args);
int runWork(const QStringList& args);
int runAnalyze(const QStringList& args);
int runDesignCpg(const QStringList& args);
int runLearn(const QStringList& args);
int runZoo(const QStringList& args);
int runExport(const QStringList& args);

}  // namespace roombots::cli
