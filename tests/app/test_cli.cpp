// The `roombots` command line: help, errors, validate and info.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include "tests/support/support.h"

#include <QtTest>

namespace {

// the command-line tool (tests/support)
struct Run {
    int exitCode = -1;
    QString out;
    QString err;
};
Run cli(const QStringList& args) {
    const roombots::testing::CliRun r = roombots::testing::runCli(args, 60000);
    return {r.exitCode, r.outText(), r.err};
}

QString config(const char* name) {
    return roombots::testing::examplePath(QLatin1String(name));
}

}  // namespace

class TestCli : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void helpListsCommands() {
        const Run r = cli({QStringLiteral("--help")});
        QCOMPARE(r.exitCode, 0);
        for (const char* c : {"validate", "info", "optimize"})
            QVERIFY2(r.out.contains(QLatin1String(c)), qPrintable(r.out));
    }

    void commandHelp() {
        for (const char* c : {"validate", "info"}) {
            const Run r = cli({QLatin1String(c), QStringLiteral("--help")});
            QCOMPARE(r.exitCode, 0);
            QVERIFY2(r.out.startsWith(QStringLiteral("Usage: roombots ") + QLatin1String(c)),
                     qPrintable(r.out));
        }
    }

    void unknownCommandFails() {
        const Run r = cli({QStringLiteral("fly")});
        QVERIFY(r.exitCode != 0);
        QVERIFY(r.err.contains(QStringLiteral("unknown command 'fly'")));
        QVERIFY(cli({}).exitCode != 0);
        const Run bad = cli({QStringLiteral("info"), QStringLiteral("--frobnicate")});
        QCOMPARE(bad.exitCode, 2);
        QVERIFY(bad.err.contains(QStringLiteral("frobnicate")));
    }

    void validateExamples() {
        QStringList files;
        for (const char* f : {"quadruped.xml", "single.xml", "snake.xml", "hexapod.xml", "car.xml"})
            files << config(f);
        const Run r = cli(QStringList{QStringLiteral("validate")} + files);
        QCOMPARE(r.exitCode, 0);
        QCOMPARE(r.out.count(QStringLiteral(": valid")), 5);
    }

    void validateReportsLocatedErrors() {
        QTemporaryDir dir;
        const QString bad = dir.filePath(QStringLiteral("bad.xml"));
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(
            "<roombot_config version=\"1\">\n<module_tree>\n<module id=\"m\"><joints "
            "j0=\"x\"/></module>\n"
            "</module_tree></roombot_config>\n");
        f.close();
        const Run r = cli({QStringLiteral("validate"), config("single.xml"), bad});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.startsWith(bad + QStringLiteral(":3:")), qPrintable(r.err));
        QVERIFY(r.err.contains(QStringLiteral("'j0'")));
        const Run missing =
            cli({QStringLiteral("validate"), dir.filePath(QStringLiteral("none.xml"))});
        QCOMPARE(missing.exitCode, 1);
        QVERIFY(missing.err.contains(QStringLiteral("cannot open")));
    }

    void infoJson() {
        const Run r =
            cli({QStringLiteral("info"), config("quadruped.xml"), QStringLiteral("--json")});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
        QCOMPARE(o.value(QStringLiteral("modules")).toArray().size(), 5);
        QCOMPARE(o.value(QStringLiteral("modules")).toArray().first().toString(),
                 QStringLiteral("body"));
        QCOMPARE(o.value(QStringLiteral("joints")).toInt(), 15);
        QCOMPARE(o.value(QStringLiteral("neurons")).toInt(), 7);
        const QJsonArray open = o.value(QStringLiteral("open_parameters")).toArray();
        QCOMPARE(open.size(), 5);
        for (const QJsonValue& v : open) {
            const QJsonObject p = v.toObject();
            QVERIFY(p.contains(QStringLiteral("name")) && p.contains(QStringLiteral("min")) &&
                    p.contains(QStringLiteral("max")) && p.contains(QStringLiteral("share")));
            QVERIFY(p.value(QStringLiteral("min")).toDouble() <
                    p.value(QStringLiteral("max")).toDouble());
        }
    }

    void infoTable() {
        const Run r = cli({QStringLiteral("info"), config("hexapod.xml")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.contains(QStringLiteral("9 modules, 27 joints, 6 neurons")));
        QVERIFY(r.out.contains(QStringLiteral("leg_amplitude")));
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
