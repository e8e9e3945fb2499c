// roombots zoo: random valid robots for experiments and tests (sim/zoo.h).
#include "app/cli/cli_util.h"
#include "app/cli/commands.h"
#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/util/error.h"
#include "sim/zoo.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QRegularExpression>

namespace roombots::cli {

namespace {

// splitmix64: consecutive seeds, unrelated sizes
quint64 mixed(quint64 x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

}  // namespace

int runZoo(const QStringList& args) {
    QCommandLineParser parser;
    const QCommandLineOption count(QStringLiteral("count"),
                                   QStringLiteral("How many robots (default 10)."),
                                   QStringLiteral("N"), QStringLiteral("10"));
    const QCommandLineOption seed(
        QStringLiteral("seed"),
        QStringLiteral("Seed of the zoo (default 1): the same seed, the same robots."),
        QStringLiteral("S"), QStringLiteral("1"));
    const QCommandLineOption modules(
        QStringLiteral("modules"),
        QStringLiteral("Modules per robot, drawn uniformly from MIN..MAX (or one number; "
                       "default 3..8)."),
        QStringLiteral("MIN..MAX"), QStringLiteral("3..8"));
    const QCommandLineOption output(QStringList{QStringLiteral("o"), QStringLiteral("output")},
                                    QStringLiteral("Folder to write zoo-001.xml ... into "
                                                   "(made if missing; existing files are not "
                                                   "overwritten)."),
                                    QStringLiteral("DIR"));
    const QCommandLineOption json(
        QStringLiteral("json"),
        QStringLiteral("Print one JSON object: robots, each with file, modules, neurons, "
                       "open_parameters."));
    parser.addOptions({count, seed, modules, output, json});
    const int exit = parseOrExit(
        parser, args,
        QStringLiteral("Writes random valid Roombots robots: random trees of modules (no "
                       "overlaps), each with a CPG designed from its structure when a joint "
                       "qualifies, lying at rest on the ground."));
    if (exit >= 0)
        return exit;
    if (!parser.positionalArguments().isEmpty()) {
        err() << args.value(0) << ": unexpected argument '" << parser.positionalArguments().first()
              << "'\nRun '" << args.value(0) << " --help' for usage.\n";
        return 2;
    }
    bool ok = true;
    const int n = intOption(parser, QStringLiteral("count"), 1, 10000, &ok);
    bool seedOk = false;
    const quint64 zooSeed = parser.value(seed).toULongLong(&seedOk);
    if (!seedOk) {
        err() << "--seed: expected an integer in [0, 2^64), got '" << parser.value(seed) << "'\n";
        ok = false;
    }
    int minModules = 0, maxModules = 0;
    const QRegularExpressionMatch m =
        QRegularExpression(QStringLiteral("^\\s*(\\d{1,4})\\s*(?:\\.\\.\\s*(\\d{1,4}))?\\s*$"))
            .match(parser.value(modules));
    if (m.hasMatch()) {
        minModules = m.captured(1).toInt();
        maxModules = m.captured(2).isEmpty() ? minModules : m.captured(2).toInt();
    }
    if (!m.hasMatch() || minModules < 1 || maxModules < minModules || maxModules > 100) {
        err() << "--modules: expected MIN..MAX with 1 <= MIN <= MAX <= 100, got '"
              << parser.value(modules) << "'\n";
        ok = false;
    }
    if (!parser.isSet(output)) {
        err() << args.value(0) << ": give the folder to write into with -o DIR\n";
        ok = false;
    }
    if (!ok) {
        err() << "Run '" << args.value(0) << " --help' for usage.\n";
        return 2;
    }
    const QDir dir(parser.value(output));
    if (!QDir().mkpath(dir.path())) {
        err() << args.value(0) << ": cannot make the folder " << dir.path() << "\n";
        return 1;
    }
    // nothing is overwritten: every file is checked before the first is written
    const int digits = std::max(3, static_cast<int>(QString::number(n).size()));
    QStringList files;
    for (int k = 1; k <= n; ++k) {
        const QString file =
            dir.filePath(QStringLiteral("zoo-%1.xml").arg(k, digits, 10, QLatin1Char('0')));
        if (QFileInfo::exists(file)) {
            err() << args.value(0) << ": " << file
                  << " exists; write the zoo into another folder\n";
            return 1;
        }
        files << file;
    }
    QJsonArray robots;
    for (int k = 0; k < n; ++k) {
        // each robot from its own seed: a zoo's robots do not depend on its size
        const quint64 robotSeed = zooSeed * 1000003ULL + static_cast<quint64>(k);
        const int size =
            minModules +
            static_cast<int>(mixed(robotSeed) % static_cast<quint64>(maxModules - minModules + 1));
        model::RobotConfig robot;
        try {
            robot = sim::zooRobot(size, robotSeed);
        } catch (const Error& e) {
            err() << args.value(0) << ": robot " << k + 1 << " (seed " << robotSeed
                  << "): " << e.message() << "\n";
            return 1;
        }
        QString why;
        if (!model::saveConfigFile(robot, files[k], &why)) {
            err() << args.value(0) << ": " << why << "\n";
            return 1;
        }
        const int neurons = static_cast<int>(robot.design.network().neurons.size());
        const int open = model::parameterSpace(robot).size();
        if (parser.isSet(json)) {
            robots.append(QJsonObject{{QStringLiteral("file"), files[k]},
                                      {QStringLiteral("modules"), robot.design.moduleCount()},
                                      {QStringLiteral("neurons"), neurons},
                                      {QStringLiteral("open_parameters"), open}});
        } else {
            out() << files[k] << ": " << robot.design.moduleCount() << " modules, " << neurons
                  << " neurons, " << open << " open parameters\n";
            out().flush();
        }
    }
    if (parser.isSet(json))
        printJson(QJsonObject{{QStringLiteral("robots"), robots}});
    return 0;
}

}  // namespace roombots::cli
