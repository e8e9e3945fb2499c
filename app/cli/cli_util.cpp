#include "app/cli/cli_util.h"

#include <QJsonDocument>
#include <cstdio>
#include <limits>

namespace roombots::cli {

QTextStream& out() {
    static QTextStream stream(stdout);
    return stream;
}

QTextStream& err() {
    static QTextStream stream(stderr);
    return stream;
}

int parseOrExit(QCommandLineParser& parser, const QStringList& args, const QString& description) {
    parser.setApplicationDescription(description);
    const QCommandLineOption help({QStringLiteral("h"), QStringLiteral("help")},
                                  QStringLiteral("Show this help."));
    parser.addOption(help);
    if (!parser.parse(args)) {
        err() << args.value(0) << ": " << parser.errorText() << "\n"
              << "Run '" << args.value(0) << " --help' for usage.\n";
        err().flush();
        return 2;
    }
    if (parser.isSet(help)) {
        QString text = parser.helpText();
        // QCommandLineParser names the executable; show the subcommand instead
        const int firstNewline = text.indexOf(QLatin1Char('\n'));
        QString positional;
        const QString firstLine = text.left(firstNewline);
        const int optionsAt = firstLine.indexOf(QStringLiteral("[options]"));
        if (optionsAt >= 0)
            positional = firstLine.mid(optionsAt);
        text = QStringLiteral("Usage: ") + args.value(0) + QLatin1Char(' ') + positional +
               text.mid(firstNewline);
        out() << text;
        out().flush();
        return 0;
    }
    return -1;
}

bool expectOneFile(const QCommandLineParser& parser, const QStringList& args) {
    if (parser.positionalArguments().size() == 1)
        return true;
    err() << args.value(0) << ": expected one FILE\nRun '" << args.value(0)
          << " --help' for usage.\n";
    err().flush();
    return false;
}

void printJson(const QJsonObject& obj) {
    out() << QJsonDocument(obj).toJson(QJsonDocument::Indented);
    out().flush();
}

double numberOption(const QCommandLineParser& parser, const QString& name, double min, double max,
                    bool* ok) {
    const QString text = parser.value(name);
    bool parsed = false;
    const double v = text.toDouble(&parsed);
    if (!parsed || !(v >= min && v <= max)) {
        err() << "--" << name << ": expected a number in [" << min << ", " << max << "], got '"
              << text << "'\n";
        *ok = false;
        return 0.0;
    }
    return v;
}

int intOption(const QCommandLineParser& parser, const QString& name, int min, int max, bool* ok) {
    const QString text = parser.value(name);
    bool parsed = false;
    const qlonglong v = text.toLongLong(&parsed);
    if (!parsed || v < min || v > max) {
        err() << "--" << name << ": expected an integer in [" << min << ", " << max << "], got '"
              << text << "'\n";
        *ok = false;
        return 0;
    }
    return static_cast<int>(v);
}

QCommandLineOption engineOption() {
    return QCommandLineOption(
        QStringLiteral("engine"),
        QStringLiteral("Physics engine: ode (the report's) or mujoco (its step is the "
                       "file's mujoco_time_step, 1 ms by default). Default: the file's engine."),
        QStringLiteral("NAME"));
}

QCommandLineOption robustOption() {
    return QCommandLineOption(
        QStringLiteral("robust"),
        QStringLiteral("Evaluate every gait on N models perturbed within the physical model's "
                       "uncertainty (friction +-30%, contact stiffness x/÷3, servo gain +-20%, "
                       "module mass +-10%, start heading; drawn from the file's "
                       "robustness_seed), the distance their mean: gaits that do not depend on "
                       "one simulator's numbers. 0: none. Default: the file's robustness."),
        QStringLiteral("N"));
}

bool applyEngineOption(const QCommandLineParser& parser, model::RobotConfig* config) {
    if (parser.optionNames().contains(QStringLiteral("robust"))) {
        bool ok = false;
        const int n = parser.value(QStringLiteral("robust")).toInt(&ok);
        if (!ok || n < 0 || n > model::kMaxRobustness) {
            err() << "--robust: expected an integer in [0, " << model::kMaxRobustness << "], got '"
                  << parser.value(QStringLiteral("robust")) << "'\n";
            return false;
        }
        config->simulation.robustness = n;
    }
    if (!parser.isSet(QStringLiteral("engine")))
        return true;
    const QString name = parser.value(QStringLiteral("engine"));
    const std::optional<model::Engine> engine = model::choiceFromName<model::Engine>(name);
    if (!engine) {
        err() << "--engine: expected one of " << model::choiceNames<model::Engine>().join(", ")
              << ", got '" << name << "'\n";
        return false;
    }
    config->simulation.engine = *engine;
    const QStringList problems = model::simulationSettingsProblems(config->simulation);
    if (!problems.isEmpty()) {
        err() << "--engine " << name << ": " << problems.join(QStringLiteral("; ")) << "\n";
        return false;
    }
    return true;
}

}  // namespace roombots::cli
