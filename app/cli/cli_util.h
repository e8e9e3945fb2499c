#pragma once
// Small helpers shared by the subcommands: streams, argument parsing and JSON output.

#include "core/model/config.h"

#include <QCommandLineParser>
#include <QJsonObject>
#include <QTextStream>

namespace roombots::cli {

/// Standard output / error as text streams (flushed on every line written with endl or "\n").
QTextStream& out();
QTextStream& err();

/// Parses args with parser (which already has the command's options); handles --help.
/// Returns -1 to go on, otherwise the exit code to return (0 after --help, 2 after an error).
int parseOrExit(QCommandLineParser& parser, const QStringList& args, const QString& description);

/// Whether the command got exactly one positional argument; prints "<command>: expected one
/// FILE" and the usage hint otherwise.
bool expectOneFile(const QCommandLineParser& parser, const QStringList& args);

/// Prints obj as indented JSON on standard output.
void printJson(const QJsonObject& obj);

/// Parses an option value as a number in [min, max]; on failure prints "<command>: ..." and
/// sets ok to false.
double numberOption(const QCommandLineParser& parser, const QString& name, double min, double max,
                    bool* ok);
int intOption(const QCommandLineParser& parser, const QString& name, int min, int max, bool* ok);

/// --engine ode|mujoco: the physics engine every simulation of the command runs in, instead of
/// the file's.
QCommandLineOption engineOption();
/// --robust N: the robust objective on N perturbed models (<simulation robustness>; 0: none).
/// applyEngineOption() applies it too, where a command has it.
QCommandLineOption robustOption();
/// Applies --engine (when given) to config: the engine, keeping each engine's own time step.
/// Prints what is wrong and returns false for an unknown engine or a control step the
/// engine's time step does not divide.
bool applyEngineOption(const QCommandLineParser& parser, model::RobotConfig* config);

}  // namespace roombots::cli
