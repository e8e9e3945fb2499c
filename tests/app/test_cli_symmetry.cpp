// roombots analyze and roombots design-cpg, run as a user would.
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
    int code = -1;
    QByteArray out, err;
};
Run cli(const QStringList& args) {
    const roombots::testing::CliRun r = roombots::testing::runCli(args, 120000);
    return {r.exitCode, r.out, r.err.toUtf8()};
}

QString config(const char* name) {
    return roombots::testing::examplePath(QLatin1String(name));
}

}  // namespace

class TestCliSymmetry : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void analyzeJson() {
        const Run r =
            cli({QStringLiteral("analyze"), config("quadruped"), QStringLiteral("--json")});
        QCOMPARE(r.code, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o[QStringLiteral("root")].toString(), QStringLiteral("body"));
        QCOMPARE(o[QStringLiteral("group_size")].toDouble(), 2.0);
        QCOMPARE(o[QStringLiteral("unlabelled_group_size")].toDouble(), 24.0);
        const QJsonArray modules = o[QStringLiteral("modules")].toArray();
        QCOMPARE(modules.size(), 5);
        for (const auto& m : modules) {
            const QJsonObject mo = m.toObject();
            const bool body = mo[QStringLiteral("id")].toString() == QLatin1String("body");
            QCOMPARE(mo[QStringLiteral("role")].toString(),
                     body ? QStringLiteral("body") : QStringLiteral("effector"));
            QCOMPARE(mo[QStringLiteral("depth")].toInt(), body ? 0 : 1);
        }
        // one generator: the body's turn, as [module, image] pairs
        const QJsonArray gens = o[QStringLiteral("generators")].toArray();
        QCOMPARE(gens.size(), 1);
        QCOMPARE(gens[0].toArray().size(), 4);
        QStringList pairs;
        for (const auto& p : o[QStringLiteral("symmetric_pairs")].toArray())
            pairs << p.toObject()[QStringLiteral("a")].toString() + QLatin1Char('-') +
                         p.toObject()[QStringLiteral("b")].toString();
        QVERIFY(pairs.contains(QStringLiteral("leg_a-leg_d")));
        QVERIFY(pairs.contains(QStringLiteral("leg_b-leg_c")));
        const QJsonArray body =
            o[QStringLiteral("posture")].toObject()[QStringLiteral("body")].toArray();
        QCOMPARE(body.size(), 3);
        QCOMPARE(body[0].toDouble() + body[2].toDouble(), 0.0);
    }

    void analyzeText() {
        const Run r = cli({QStringLiteral("analyze"), config("hexapod")});
        QCOMPARE(r.code, 0);
        QVERIFY(r.out.contains("root b1"));
        QVERIFY(r.out.contains("group of order 16"));
    }

    void designCpgWritesAValidConfig() {
        QTemporaryDir dir;
        for (const char* name : {"quadruped", "snake", "hexapod"}) {
            const QString out = dir.filePath(QString::fromLatin1(name) + QStringLiteral(".xml"));
            const Run r =
                cli({QStringLiteral("design-cpg"), config(name), QStringLiteral("-o"), out});
            QCOMPARE(r.code, 0);
            QCOMPARE(cli({QStringLiteral("validate"), out}).code, 0);
            // the open parameters: few, and the CPG drives the robot in a short simulation
            const Run info = cli({QStringLiteral("info"), out, QStringLiteral("--json")});
            const QJsonObject io = QJsonDocument::fromJson(info.out).object();
            QVERIFY(io[QStringLiteral("open_parameters")].toArray().size() <= 10);
            QVERIFY(io[QStringLiteral("neurons")].toInt() > 0);
            const Run sim = cli({QStringLiteral("simulate"), out, QStringLiteral("--duration"),
                                 QStringLiteral("2"), QStringLiteral("--json")});
            QCOMPARE(sim.code, 0);
            const double d =
                QJsonDocument::fromJson(sim.out).object()[QStringLiteral("distance")].toDouble();
            QVERIFY(std::isfinite(d));
        }
    }

    void designCpgToStandardOutput() {
        const Run r = cli({QStringLiteral("design-cpg"), config("snake"), QStringLiteral("--gait"),
                           QStringLiteral("wave")});
        QCOMPARE(r.code, 0);
        QVERIFY(r.out.startsWith("<?xml"));
        QVERIFY(r.out.contains("wave_bias"));
    }

    void badInputWritesNothing() {
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("out.xml"));
        // a gait that does not fit the robot
        Run r = cli({QStringLiteral("design-cpg"), config("hexapod"), QStringLiteral("--gait"),
                     QStringLiteral("trot"), QStringLiteral("-o"), out});
        QCOMPARE(r.code, 1);
        QVERIFY(r.err.contains("needs 4 legs"));
        QVERIFY(!QFile::exists(out));
        // an unknown gait
        r = cli({QStringLiteral("design-cpg"), config("hexapod"), QStringLiteral("--gait"),
                 QStringLiteral("gallop"), QStringLiteral("-o"), out});
        QCOMPARE(r.code, 2);
        QVERIFY(!QFile::exists(out));
        // a broken file
        const QString broken = dir.filePath(QStringLiteral("broken.xml"));
        QFile f(broken);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("<roombot_config version=\"1\"><module_tree>");
        f.close();
        r = cli({QStringLiteral("design-cpg"), broken, QStringLiteral("-o"), out});
        QCOMPARE(r.code, 1);
        QVERIFY(r.err.contains("broken.xml:"));
        QVERIFY(!QFile::exists(out));
        QCOMPARE(cli({QStringLiteral("analyze"), broken}).code, 1);
        QCOMPARE(cli({QStringLiteral("analyze")}).code, 2);
    }
};

QTEST_GUILESS_MAIN(TestCliSymmetry)
#include "test_cli_symmetry.moc"
