// roombots optimize --function: runs as a user would run it, checks output, determinism across
// threads, logs, checkpoints and argument errors (exit code 2 with a message).
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <algorithm>
#include <cmath>
#include "tests/support/support.h"

#include <QtTest>

namespace {

// the command-line tool (tests/support)
using Run = roombots::testing::CliRun;
Run cli(const QStringList& args) {
    return roombots::testing::runCli(QStringList{QStringLiteral("optimize")} + args, 120000);
}

}  // namespace

class TestCliOptimize : public QObject {
    Q_OBJECT
private Q_SLOTS:
    // the best gait checked in both engines by default: each engine's distance, MuJoCo's
    // differs, and whether they agree within 25%
    void checkEngine() {
        const QString file = roombots::testing::examplePath(QStringLiteral("single"));
        const Run r =
            cli({file, "--budget", "2", "--check-starts", "2", "--threads", "2", "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        const QJsonObject own = o.value("starts").toObject();
        const QJsonObject other = o.value("other_engine").toObject();
        QCOMPARE(own.value("engine").toString(), QStringLiteral("ode"));
        QCOMPARE(other.value("engine").toString(), QStringLiteral("mujoco"));
        QVERIFY(other.value("mean").toDouble() > 0);
        QVERIFY(other.value("mean").toDouble() != own.value("mean").toDouble());
        const double a = own.value("mean").toDouble(), b = other.value("mean").toDouble();
        QCOMPARE(o.value("engines_agree").toBool(), std::abs(a - b) <= 0.25 * std::max(a, b));
        // --no-check-engine: one engine only
        const Run one = cli({file, "--budget", "2", "--check-starts", "2", "--no-check-engine",
                             "--threads", "2", "--json"});
        QCOMPARE(one.exitCode, 0);
        const QJsonObject p = QJsonDocument::fromJson(one.out).object();
        QVERIFY(p.contains("starts") && !p.contains("other_engine") &&
                !p.contains("engines_agree"));
        const Run both = cli({file, "--budget", "2", "--check-engine", "--no-check-engine"});
        QCOMPARE(both.exitCode, 2);
        // the other way round, and as text
        const Run mj = cli({file, "--budget", "2", "--check-starts", "2", "--check-engine",
                            "--engine", "mujoco", "--threads", "2"});
        QCOMPARE(mj.exitCode, 0);
        QVERIFY2(mj.outText().contains(QStringLiteral("MuJoCo from 2 starts")) &&
                     mj.outText().contains(QStringLiteral("ODE from 2 starts")),
                 qPrintable(mj.outText()));
        // nothing to check in the other engine without starts
        const Run none = cli({file, "--budget", "2", "--check-starts", "0", "--check-engine"});
        QCOMPARE(none.exitCode, 2);
        QVERIFY2(none.err.contains(QStringLiteral("--check-engine needs --check-starts")),
                 qPrintable(none.err));
    }

    // --robust N: every evaluation on N perturbed models, the same best on 1 or 2 threads, and a
    // checkpoint of a robust run resumes only as one
    void robustObjective() {
        const QString file = roombots::testing::examplePath(QStringLiteral("single"));
        QTemporaryDir dir;
        const QString checkpoint = dir.filePath(QStringLiteral("robust.ckpt"));
        const QStringList common{file,     "--budget",       "4", "--robust", "2", "--algorithm",
                                 "random", "--check-starts", "0", "--json"};
        const Run one = cli(common + QStringList{"--threads", "1", "--checkpoint", checkpoint});
        QVERIFY2(one.exitCode == 0, qPrintable(one.err));
        const Run two = cli(common + QStringList{"--threads", "2"});
        QVERIFY2(two.exitCode == 0, qPrintable(two.err));
        const QJsonObject a = QJsonDocument::fromJson(one.out).object(),
                          b = QJsonDocument::fromJson(two.out).object();
        QCOMPARE(a.value("best_objective").toDouble(), b.value("best_objective").toDouble());
        // not the plain objective
        const Run plain = cli(QStringList{file, "--budget", "4", "--algorithm", "random",
                                          "--check-starts", "0", "--json", "--threads", "2"});
        QVERIFY(QJsonDocument::fromJson(plain.out).object().value("best_objective").toDouble() !=
                a.value("best_objective").toDouble());
        const Run resumed = cli(QStringList{file, "--resume", checkpoint, "--budget", "6"});
        QVERIFY(resumed.exitCode != 0);
        QVERIFY2(resumed.err.contains(QStringLiteral("robustness")), qPrintable(resumed.err));
        const Run bad = cli({file, "--robust", "-1"});
        QVERIFY(bad.exitCode != 0);
        QVERIFY2(bad.err.contains(QStringLiteral("--robust")), qPrintable(bad.err));
    }

    void jsonResult() {
        const Run r = cli({"--function", "sphere", "--dimension", "5", "--budget", "3000",
                           "--algorithm", "cmaes", "--seed", "4", "--json"});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o.value("evaluations").toInt(), 3000);
        QVERIFY(o.value("best_objective").toDouble() < 1e-8);
        QCOMPARE(o.value("best_parameters").toArray().size(), 5);
        QCOMPARE(o.value("algorithm").toString(), QStringLiteral("cmaes"));
        QCOMPARE(o.value("function").toString(), QStringLiteral("sphere"));
        // progress went to stderr
        QVERIFY(r.err.contains(QStringLiteral("iteration ")));
    }

    void plainResult() {
        const Run r = cli({"--function", "rastrigin", "--dimension", "3", "--budget", "200"});
        QCOMPARE(r.exitCode, 0);
        const QString out = QString::fromUtf8(r.out);
        QVERIFY(out.contains(QStringLiteral("best_objective: ")));
        QVERIFY(out.contains(QStringLiteral("evaluations: 200\n")));
        const QString x = out.section(QStringLiteral("best_parameters: "), 1).section('\n', 0, 0);
        QCOMPARE(x.split(' ').size(), 3);
    }

    void sameResultWithAnyThreadCount() {
        for (const char* algorithm : {"pso", "cmaes", "powell", "random"}) {
            const QStringList args{"--function", "rosenbrock",  "--dimension", "6",     "--budget",
                                   "2000",       "--algorithm", algorithm,     "--json"};
            const Run one = cli(args + QStringList{"--threads", "1"});
            const Run four = cli(args + QStringList{"--threads", "4"});
            QCOMPARE(one.exitCode, 0);
            // everything but the wall time
            QJsonObject a = QJsonDocument::fromJson(one.out).object();
            QJsonObject b = QJsonDocument::fromJson(four.out).object();
            QVERIFY(a.contains(QStringLiteral("wall_time")));
            a.remove(QStringLiteral("wall_time"));
            b.remove(QStringLiteral("wall_time"));
            QCOMPARE(a, b);
        }
    }

    void logsAndCheckpoints() {
        QTemporaryDir dir;
        const QString csv = dir.filePath("run.csv");
        const QString jsonl = dir.filePath("run.jsonl");
        const QString checkpoint = dir.filePath("run.checkpoint");
        const QStringList args{"--function", "ellipsoid",     "--dimension", "4",
                               "--budget",   "400",           "--algorithm", "pso",
                               "--set",      "swarm_size=20", "--json"};
        const Run a = cli(args + QStringList{"--log", csv, "--checkpoint", checkpoint});
        QCOMPARE(a.exitCode, 0);
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
        QCOMPARE(lines.first(),
                 QByteArray("iteration,evaluations,best,mean,spread,failures,x0,x1,x2,x3"));
        QCOMPARE(lines.size(), 1 + 400 / 20);
        QVERIFY(QFile::exists(checkpoint));
        const Run b = cli(args + QStringList{"--log", jsonl});
        QFile j(jsonl);
        QVERIFY(j.open(QIODevice::ReadOnly));
        const QList<QByteArray> rows = j.readAll().trimmed().split('\n');
        QCOMPARE(rows.size(), 20);
        QCOMPARE(QJsonDocument::fromJson(rows.last()).object().value("evaluations").toInt(), 400);
        // resuming a finished run gives its result again
        const Run c = cli(args + QStringList{"--resume", checkpoint});
        QCOMPARE(c.exitCode, 0);
        QCOMPARE(QJsonDocument::fromJson(c.out).object().value("best_objective"),
                 QJsonDocument::fromJson(a.out).object().value("best_objective"));
    }

    void badArguments_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        QTest::newRow("no mode") << QStringList{} << "expected one CONFIG.xml or --function NAME";
        QTest::newRow("both modes") << QStringList{"configs/quadruped.xml", "--function", "sphere"}
                                    << "expected one CONFIG.xml or --function NAME";
        QTest::newRow("check starts")
            << QStringList{"--function", "sphere", "--check-starts", "-1"} << "--check-starts";
        QTest::newRow("iterations without config")
            << QStringList{"--function", "sphere", "--iterations", "3"} << "need a CONFIG.xml";
        QTest::newRow("function") << QStringList{"--function", "banana"} << "got 'banana'";
        QTest::newRow("algorithm") << QStringList{"--function", "sphere", "--algorithm", "ga"}
                                   << "--algorithm: expected one of";
        QTest::newRow("dimension")
            << QStringList{"--function", "sphere", "--dimension", "0"} << "--dimension";
        QTest::newRow("budget") << QStringList{"--function", "sphere", "--budget", "-3"}
                                << "--budget";
        QTest::newRow("seed") << QStringList{"--function", "sphere", "--seed", "x"} << "--seed";
        QTest::newRow("set form") << QStringList{"--function", "sphere", "--set", "chi"}
                                  << "NAME=VALUE";
        QTest::newRow("unknown setting")
            << QStringList{"--function", "sphere", "--set", "temperature=3"}
            << "unknown setting 'temperature'";
        QTest::newRow("bad setting")
            << QStringList{"--function", "sphere", "--set", "chi=2"} << "setting 'chi'";
        QTest::newRow("bad checkpoint")
            << QStringList{"--function", "sphere", "--resume", "/nonexistent/run.checkpoint"}
            << "/nonexistent/run.checkpoint: cannot open";
        QTest::newRow("unknown option") << QStringList{"--function", "sphere", "--fast"} << "fast";
    }

    void badArguments() {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const Run r = cli(args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
        QVERIFY(r.out.isEmpty());
    }

    void helpStatesTheFunctions() {
        const Run r = cli({"--help"});
        QCOMPARE(r.exitCode, 0);
        const QString help = QString::fromUtf8(r.out);
        for (const char* name : {"sphere", "ellipsoid", "rosenbrock", "rastrigin", "schwefel"})
            QVERIFY(help.contains(QLatin1String(name)));
        QVERIFY(help.contains(QStringLiteral("minimum 0 at a shifted optimum")));
        QVERIFY(help.contains(QStringLiteral("swarm_size=40")));
    }
};

QTEST_GUILESS_MAIN(TestCliOptimize)
#include "test_cli_optimize.moc"
