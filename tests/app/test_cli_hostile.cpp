// The command-line tool against hostile files: device nodes (made with mknod in a temporary
// folder), FIFOs and settings that would exhaust memory. Writes never replace a node, a full
// device is an error, reads never block or grow without bound, settings out of range are
// refused by validate with file:line and by --set.
#include "tests/support/support.h"

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

namespace {

using Run = roombots::testing::CliRun;
using roombots::testing::examplePath;
using roombots::testing::runCli;

// a character device like /dev/full (1, 7), /dev/null (1, 3), /dev/zero (1, 5) at path
bool makeCharDevice(const QString& path, unsigned minor) {
    return ::mknod(QFile::encodeName(path).constData(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

// whether this process may make device nodes (root, or CAP_MKNOD)
bool canMakeNodes() {
    QTemporaryDir probe;
    return makeCharDevice(probe.filePath(QStringLiteral("probe")), 3);
}

bool isCharDevice(const QString& path) {
    struct stat st {};
    return ::lstat(QFile::encodeName(path).constData(), &st) == 0 && S_ISCHR(st.st_mode);
}

bool isFifo(const QString& path) {
    struct stat st {};
    return ::lstat(QFile::encodeName(path).constData(), &st) == 0 && S_ISFIFO(st.st_mode);
}

// a copy of the quadruped with one optimizer setting added
QString configWithSetting(const QTemporaryDir& dir, const QString& name, const QString& value) {
    QFile in(examplePath(QStringLiteral("quadruped")));
    if (!in.open(QIODevice::ReadOnly))
        return QString();
    QByteArray text = in.readAll();
    // (the file's own value of the setting goes)
    const QByteArray own =
        QRegularExpression(QStringLiteral("<setting name=\"%1\"[^>]*>").arg(name))
            .match(QString::fromUtf8(text))
            .captured()
            .toUtf8();
    if (!own.isEmpty())
        text.replace(own, QByteArray());
    const QByteArray setting =
        QStringLiteral("<setting name=\"%1\" value=\"%2\"/>").arg(name, value).toUtf8();
    const int optimizer = text.indexOf("<optimizer");
    if (optimizer < 0)
        return QString();
    const int end = text.indexOf('>', optimizer);
    if (text.at(end - 1) == '/') {
        // <optimizer .../> -> <optimizer ...>SETTING</optimizer>
        text.replace(end - 1, 2, ">" + setting + "</optimizer>");
    } else {
        text.insert(end + 1, setting);
    }
    const QString path = dir.filePath(QStringLiteral("with-%1.xml").arg(name));
    QFile out(path);
    if (!out.open(QIODevice::WriteOnly))
        return QString();
    out.write(text);
    return path;
}

}  // namespace

class TestCliHostile : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aFullDeviceIsAnErrorAndStaysADevice_data() {
        QTest::addColumn<QString>("kind");
        QTest::newRow("optimize --checkpoint") << "checkpoint";
        QTest::newRow("optimize --log") << "log";
        QTest::newRow("simulate --trace") << "trace";
        QTest::newRow("export -o") << "export";
    }
    void aFullDeviceIsAnErrorAndStaysADevice() {
        if (!canMakeNodes())
            QSKIP("mknod needs root (or CAP_MKNOD)");
        QFETCH(QString, kind);
        QTemporaryDir dir;
        const QString full = dir.filePath(QStringLiteral("full"));
        QVERIFY(makeCharDevice(full, 7));
        const QString quadruped = examplePath(QStringLiteral("quadruped"));
        QStringList args;
        if (kind == QLatin1String("checkpoint") || kind == QLatin1String("log"))
            args = QStringList{"optimize",  "--function", "sphere",    "--budget", "40",
                               "--threads", "1",          "--" + kind, full};
        else if (kind == QLatin1String("trace"))
            args = QStringList{"simulate", quadruped, "--duration", "0.2", "--trace", full};
        else
            args = QStringList{"export", quadruped, "--format", "urdf", "-o", full};
        const Run r = runCli(args);
        QVERIFY2(r.exitCode != 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("No space left on device")), qPrintable(r.err));
        QVERIFY(isCharDevice(full));
    }

    void aNullDeviceTakesTheOutput() {
        if (!canMakeNodes())
            QSKIP("mknod needs root (or CAP_MKNOD)");
        QTemporaryDir dir;
        const QString null = dir.filePath(QStringLiteral("null"));
        QVERIFY(makeCharDevice(null, 3));
        const Run r = runCli({"optimize", "--function", "sphere", "--budget", "40", "--threads",
                              "1", "--checkpoint", null, "--log", null});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY(isCharDevice(null));
    }

    void aFifoWithoutReaderIsAnError() {
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("fifo"));
        QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0600) == 0);
        QElapsedTimer t;
        t.start();
        const Run r =
            runCli({"export", examplePath("quadruped"), "--format", "urdf", "-o", fifo}, 60000);
        QVERIFY2(r.exitCode > 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("FIFO")), qPrintable(r.err));
        QVERIFY(isFifo(fifo));
    }

    void nonRegularInputsAreRefusedAtOnce_data() {
        QTest::addColumn<QString>("kind");
        QTest::newRow("a FIFO nobody writes") << "fifo";
        QTest::newRow("an endless device (/dev/zero)") << "zero";
        QTest::newRow("a folder") << "folder";
    }
    void nonRegularInputsAreRefusedAtOnce() {
        QFETCH(QString, kind);
        QTemporaryDir dir;
        const QString path = dir.filePath(kind);
        if (kind == QLatin1String("fifo"))
            QVERIFY(::mkfifo(QFile::encodeName(path).constData(), 0600) == 0);
        else if (kind == QLatin1String("zero") && !canMakeNodes())
            QSKIP("mknod needs root (or CAP_MKNOD)");
        else if (kind == QLatin1String("zero"))
            QVERIFY(makeCharDevice(path, 5));
        else
            QVERIFY(QDir().mkpath(path));
        for (const QStringList& args :
             {QStringList{"validate", path}, QStringList{"simulate", path},
              QStringList{"optimize", "--function", "sphere", "--resume", path}}) {
            // (a blocking read would hang until the time-out: -1)
            const Run r = runCli(args, 60000);
            QVERIFY2(r.exitCode > 0, qPrintable(args.join(' ') + ": " + r.err));
            QVERIFY2(r.err.contains(QStringLiteral("not a regular file")),
                     qPrintable(args.join(' ') + ": " + r.err));
        }
    }

    void aDesignThatExplodesAtOnceIsNotValid() {
        // the single module started a metre under the ground: every simulation fails at once
        QTemporaryDir dir;
        QFile in(examplePath(QStringLiteral("single")));
        QVERIFY(in.open(QIODevice::ReadOnly));
        QByteArray text = in.readAll();
        QVERIFY(text.contains("z=\"0.056\""));
        text.replace("z=\"0.056\"", "z=\"-1\"");
        const QString path = dir.filePath(QStringLiteral("sunk.xml"));
        QFile out(path);
        QVERIFY(out.open(QIODevice::WriteOnly));
        out.write(text);
        out.close();
        const Run r = runCli({"validate", path});
        QCOMPARE(r.exitCode, 1);
        // at the module's element
        QVERIFY2(r.err.contains(QRegularExpression(QRegularExpression::escape(path) +
                                                   ":11:\\d+: the design fails at once")),
                 qPrintable(r.err));
        // optimizing it: every evaluation fails, so there is no best to print
        const Run o = runCli({"optimize", path, "--budget", "6", "--set", "swarm_size=6",
                              "--threads", "1", "--json"});
        QCOMPARE(o.exitCode, 1);
        QVERIFY2(o.err.contains(QStringLiteral("every evaluation failed (6 evaluations)")),
                 qPrintable(o.err));
        QVERIFY2(o.err.contains(QStringLiteral("exploded")), qPrintable(o.err));
        QVERIFY2(o.out.isEmpty(), o.out.constData());
        // the shipped examples all pass it
        QStringList all{"validate"};
        for (const QString& name : roombots::testing::exampleNames())
            all << examplePath(name);
        const Run examples = runCli(all);
        QVERIFY2(examples.exitCode == 0, qPrintable(examples.err));
    }

    void settingsOutOfRangeAreRefused_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("value");
        QTest::addColumn<QString>("message");
        QTest::newRow("a huge swarm") << "swarm_size"
                                      << "100000000"
                                      << "must be in [2, 10000]";
        QTest::newRow("informants beyond the swarm") << "informants"
                                                     << "1000"
                                                     << "informants";
        QTest::newRow("an unknown setting") << "particles"
                                            << "20"
                                            << "particles";
    }
    void settingsOutOfRangeAreRefused() {
        QFETCH(QString, name);
        QFETCH(QString, value);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString config = configWithSetting(dir, name, value);
        QVERIFY(!config.isEmpty());
        // validate names the file and line of the setting
        const Run v = runCli({"validate", config});
        QVERIFY2(v.exitCode != 0, qPrintable(v.err + v.outText()));
        const QString all = v.err + v.outText();
        QVERIFY2(
            all.contains(QRegularExpression(QRegularExpression::escape(config) + ":\\d+:\\d+: ")),
            qPrintable(all));
        QVERIFY2(all.contains(message), qPrintable(all));
        // and optimize refuses it before running (--set as well)
        const Run o = runCli({"optimize", config, "--budget", "10"});
        QCOMPARE(o.exitCode, 1);
        QVERIFY2(o.err.contains(message), qPrintable(o.err));
        const Run s = runCli(
            {"optimize", examplePath("quadruped"), "--budget", "10", "--set", name + "=" + value});
        QCOMPARE(s.exitCode, 2);
        QVERIFY2(s.err.contains(message), qPrintable(s.err));
    }
};

QTEST_GUILESS_MAIN(TestCliHostile)
#include "test_cli_hostile.moc"
