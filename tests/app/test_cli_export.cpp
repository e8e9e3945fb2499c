// `roombots export` as a user runs it: every example in every format, to standard output and
// to a file, and the errors a user can make.
#include <QDir>
#include <QProcess>
#include <QTemporaryDir>
#include "tests/support/support.h"

#include <QtTest>

namespace {

// the command-line tool (tests/support)
using Run = roombots::testing::CliRun;
Run cli(const QStringList& args) {
    return roombots::testing::runCli(args, 120000);
}

QString config(const QString& name) {
    return roombots::testing::examplePath(name);
}

}  // namespace

class TestCliExport : public QObject {
    Q_OBJECT

private slots:
    // standard output and -o give the same bytes, in the format asked for
    void everyConfigEveryFormat() {
        QTemporaryDir dir;
        const QStringList files = QDir(QStringLiteral(ROOMBOTS_CONFIGS_DIR))
                                      .entryList({QStringLiteral("*.xml")}, QDir::Files);
        QVERIFY(files.size() >= 5);
        for (const QString& f : files)
            for (const QString& format :
                 {QStringLiteral("wbt"), QStringLiteral("urdf"), QStringLiteral("mjcf")}) {
                const Run toStdout =
                    cli({QStringLiteral("export"), config(f), QStringLiteral("--format"), format});
                QVERIFY2(toStdout.exitCode == 0, qPrintable(toStdout.err));
                const QString path = dir.filePath(f + QLatin1Char('.') + format);
                const Run toFile =
                    cli({QStringLiteral("export"), config(f), QStringLiteral("--format"), format,
                         QStringLiteral("-o"), path});
                QVERIFY2(toFile.exitCode == 0, qPrintable(toFile.err));
                QVERIFY(toFile.out.isEmpty());
                QFile written(path);
                QVERIFY(written.open(QIODevice::ReadOnly));
                QCOMPARE(written.readAll(), toStdout.out);
                if (format == QLatin1String("wbt"))
                    QVERIFY(toStdout.out.startsWith("#VRML_SIM R2023b utf8"));
                else if (format == QLatin1String("urdf"))
                    QVERIFY(toStdout.out.contains("<robot name="));
                else
                    QVERIFY(toStdout.out.contains("<mujoco model="));
            }
    }

    void unknownFormat() {
        const Run r = cli({QStringLiteral("export"), config(QStringLiteral("single.xml")),
                           QStringLiteral("--format"), QStringLiteral("sdf")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY(r.out.isEmpty());
        QVERIFY2(r.err.contains(QLatin1String("unknown format 'sdf'")) &&
                     r.err.contains(QLatin1String("wbt, urdf, mjcf")),
                 qPrintable(r.err));
    }

    void missingFormatOrFile() {
        Run r = cli({QStringLiteral("export"), config(QStringLiteral("single.xml"))});
        QCOMPARE(r.exitCode, 2);
        QVERIFY(r.err.contains(QLatin1String("--format")));
        r = cli({QStringLiteral("export"), QStringLiteral("--format"), QStringLiteral("urdf")});
        QCOMPARE(r.exitCode, 2);
        r = cli({QStringLiteral("export"), QStringLiteral("/nonexistent/robot.xml"),
                 QStringLiteral("--format"), QStringLiteral("urdf")});
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.err.contains(QLatin1String("/nonexistent/robot.xml")));
    }

    // a broken file is reported at its location and nothing is written
    void badConfigWritesNothing() {
        QTemporaryDir dir;
        const QString bad = dir.filePath(QStringLiteral("bad.xml"));
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("<roombot_config version=\"1\"><module_tree>");
        f.close();
        const QString out = dir.filePath(QStringLiteral("out.urdf"));
        const Run r = cli({QStringLiteral("export"), bad, QStringLiteral("--format"),
                           QStringLiteral("urdf"), QStringLiteral("-o"), out});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.err.contains(QLatin1String("bad.xml:")), qPrintable(r.err));
        QVERIFY(!QFile::exists(out));
    }

    // -o naming the robot's own file would replace it with its export: refused, untouched
    void refusesTheRobotsOwnFile() {
        QTemporaryDir dir;
        const QString robot = dir.filePath(QStringLiteral("robot.xml"));
        QVERIFY(QFile::copy(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"), robot));
        QFile before(robot);
        QVERIFY(before.open(QIODevice::ReadOnly));
        const QByteArray bytes = before.readAll();
        before.close();
        const Run r = cli({QStringLiteral("export"), robot, QStringLiteral("--format"),
                           QStringLiteral("mjcf"), QStringLiteral("-o"),
                           dir.filePath(QStringLiteral("./robot.xml"))});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QLatin1String("the robot's own file")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QLatin1String("robot.mjcf.xml")), qPrintable(r.err));
        QFile after(robot);
        QVERIFY(after.open(QIODevice::ReadOnly));
        QCOMPARE(after.readAll(), bytes);
    }

    void listedInHelp() {
        const Run r = cli({QStringLiteral("--help")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.contains("export"));
    }
};

QTEST_GUILESS_MAIN(TestCliExport)
#include "test_cli_export.moc"
