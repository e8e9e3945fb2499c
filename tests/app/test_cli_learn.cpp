// `roombots learn` and `roombots zoo` as a user runs them: a robot of three modules with no
// CPG learns to move farther than its untuned designed CPG with a small budget; the result is
// a valid file that walks as far; the zoo writes valid robots and overwrites nothing; bad
// arguments get clear errors.
#include "core/model/config_xml.h"
#include "tests/support/support.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

using namespace roombots;

namespace {

using Run = testing::CliRun;
Run cli(const QStringList& args) {
    return testing::runCli(args, 300000);
}

// three modules end to end, no CPG, lying somewhere above the ground
QString threeModules(const QTemporaryDir& dir) {
    model::RobotConfig config;
    config.name = QStringLiteral("three");
    model::RobotDesign d(QStringLiteral("m0"));
    d.addModule(QStringLiteral("m0"), model::Face::BpX, QStringLiteral("m1"), model::Face::AmX, 0);
    d.addModule(QStringLiteral("m1"), model::Face::BpX, QStringLiteral("m2"), model::Face::AmX, 1);
    model::RootPose pose;
    pose.z = 0.4;
    d.setRootPose(pose);
    config.design = d;
    const QString path = dir.filePath(QStringLiteral("three.xml"));
    QString why;
    if (!model::saveConfigFile(config, path, &why))
        qFatal("%s", qPrintable(why));
    return path;
}

}  // namespace

class TestCliLearn : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void threeModulesLearnToMove() {
        QTemporaryDir dir;
        const QString in = threeModules(dir);
        const QString learned = dir.filePath(QStringLiteral("learned.xml"));
        const Run r = cli({QStringLiteral("learn"), in, QStringLiteral("--budget"),
                           QStringLiteral("40"), QStringLiteral("--duration"), QStringLiteral("4"),
                           QStringLiteral("-o"), learned, QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        const int open = o.value(QStringLiteral("open_parameters")).toInt();
        QVERIFY(open >= 1 && open <= 10);
        const double initial = o.value(QStringLiteral("initial_distance")).toDouble();
        const double after = o.value(QStringLiteral("learned_distance")).toDouble();
        QVERIFY2(after > initial,
                 qPrintable(QStringLiteral("%1 m, untuned %2 m").arg(after).arg(initial)));
        QCOMPARE(o.value(QStringLiteral("evaluations")).toInt(), 40);
        QCOMPARE(o.value(QStringLiteral("output")).toString(), learned);
        // progress and the design on stderr
        QVERIFY2(r.err.contains(QStringLiteral("open parameters")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("untuned gait from 8 starts")), qPrintable(r.err));

        // the learned file is valid and walks what was reported, from the same 8 starts
        QCOMPARE(cli({QStringLiteral("validate"), learned}).exitCode, 0);
        const Run check = cli({QStringLiteral("simulate"), learned, QStringLiteral("--trials"),
                               QStringLiteral("8"), QStringLiteral("--json")});
        QCOMPARE(check.exitCode, 0);
        const QJsonObject c = QJsonDocument::fromJson(check.out).object();
        QCOMPARE(c.value(QStringLiteral("distance")).toDouble(), after);
        QVERIFY(c.value(QStringLiteral("rest_time")).toDouble() > 0);
    }

    // the same in MuJoCo: learned there, written for MuJoCo, walking there what was reported
    void learnsInMujoco() {
        QTemporaryDir dir;
        const QString in = threeModules(dir);
        const QString learned = dir.filePath(QStringLiteral("learned.xml"));
        const Run r = cli({QStringLiteral("learn"), in, QStringLiteral("--budget"),
                           QStringLiteral("30"), QStringLiteral("--duration"), QStringLiteral("4"),
                           QStringLiteral("--engine"), QStringLiteral("mujoco"),
                           QStringLiteral("-o"), learned, QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o.value(QStringLiteral("engine")).toString(), QStringLiteral("mujoco"));
        const double initial = o.value(QStringLiteral("initial_distance")).toDouble();
        const double after = o.value(QStringLiteral("learned_distance")).toDouble();
        QVERIFY2(after > initial,
                 qPrintable(QStringLiteral("%1 m, untuned %2 m").arg(after).arg(initial)));
        const Run check = cli({QStringLiteral("simulate"), learned, QStringLiteral("--trials"),
                               QStringLiteral("8"), QStringLiteral("--json")});
        QCOMPARE(check.exitCode, 0);
        const QJsonObject c = QJsonDocument::fromJson(check.out).object();
        QCOMPARE(c.value(QStringLiteral("engine")).toString(), QStringLiteral("mujoco"));
        QCOMPARE(c.value(QStringLiteral("distance")).toDouble(), after);
    }

    // --prepare-only: the robot made ready, for optimize, serve or --mpi to learn
    void preparesForAnyBackEnd() {
        QTemporaryDir dir;
        const QString in = threeModules(dir);
        const QString ready = dir.filePath(QStringLiteral("ready.xml"));
        const Run r = cli({QStringLiteral("learn"), in, QStringLiteral("--prepare-only"),
                           QStringLiteral("--duration"), QStringLiteral("2"), QStringLiteral("-o"),
                           ready, QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QVERIFY(o.value(QStringLiteral("open_parameters")).toInt() >= 1);
        QVERIFY(!o.contains(QStringLiteral("learned_distance")));
        QFile f(ready);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray text = f.readAll();
        QVERIFY(text.contains("settle_time=\"auto\""));
        QVERIFY(text.contains("duration=\"2\""));
        const Run optimize =
            cli({QStringLiteral("optimize"), ready, QStringLiteral("--iterations"),
                 QStringLiteral("1"), QStringLiteral("--set"), QStringLiteral("swarm_size=6"),
                 QStringLiteral("--check-starts"), QStringLiteral("0"), QStringLiteral("--json")});
        QVERIFY2(optimize.exitCode == 0, qPrintable(optimize.err));
        QCOMPARE(QJsonDocument::fromJson(optimize.out)
                     .object()
                     .value(QStringLiteral("evaluations"))
                     .toInt(),
                 6);
    }

    // the optimizer's options of roombots optimize: a setting, the log, a checkpoint that
    // resumes to the same gait, the check in the other engine; an online run refuses them
    void takesTheOptimizersOptions() {
        QTemporaryDir dir;
        const QString in = threeModules(dir);
        const QString log = dir.filePath(QStringLiteral("run.csv"));
        const QString checkpoint = dir.filePath(QStringLiteral("run.ckpt"));
        const QStringList common{QStringLiteral("learn"),      in,
                                 QStringLiteral("--duration"), QStringLiteral("2"),
                                 QStringLiteral("--set"),      QStringLiteral("swarm_size=5"),
                                 QStringLiteral("--json")};
        // the whole run, and the same run stopped at 10 evaluations and resumed to 20
        const Run whole =
            cli(common + QStringList{QStringLiteral("--budget"), QStringLiteral("20"),
                                     QStringLiteral("--check-engine"), QStringLiteral("-o"),
                                     dir.filePath(QStringLiteral("whole.xml"))});
        QVERIFY2(whole.exitCode == 0, qPrintable(whole.err));
        const Run first =
            cli(common + QStringList{QStringLiteral("--budget"), QStringLiteral("10"),
                                     QStringLiteral("--log"), log, QStringLiteral("--checkpoint"),
                                     checkpoint, QStringLiteral("-o"),
                                     dir.filePath(QStringLiteral("first.xml"))});
        QVERIFY2(first.exitCode == 0, qPrintable(first.err));
        // swarm_size=5: two iterations of five, one log line each
        QFile csv(log);
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = csv.readAll().trimmed().split('\n');
        QCOMPARE(lines.size(), 3);
        QVERIFY(lines[0].startsWith("iteration,evaluations,best"));
        QVERIFY(lines[2].startsWith("2,10,"));
        const Run resumed =
            cli(common + QStringList{QStringLiteral("--budget"), QStringLiteral("20"),
                                     QStringLiteral("--resume"), checkpoint, QStringLiteral("-o"),
                                     dir.filePath(QStringLiteral("resumed.xml"))});
        QVERIFY2(resumed.exitCode == 0, qPrintable(resumed.err));
        const QJsonObject w = QJsonDocument::fromJson(whole.out).object();
        const QJsonObject r = QJsonDocument::fromJson(resumed.out).object();
        QCOMPARE(r.value(QStringLiteral("evaluations")).toInt(), 20);
        QCOMPARE(r.value(QStringLiteral("best_parameters")),
                 w.value(QStringLiteral("best_parameters")));
        QCOMPARE(r.value(QStringLiteral("learned_distance")).toDouble(),
                 w.value(QStringLiteral("learned_distance")).toDouble());
        // the learned gait measured in MuJoCo too
        const QJsonObject other = w.value(QStringLiteral("other_engine")).toObject();
        QCOMPARE(other.value(QStringLiteral("engine")).toString(), QStringLiteral("mujoco"));
        QVERIFY(other.value(QStringLiteral("learned_distance")).toDouble() > 0);
        QVERIFY(w.value(QStringLiteral("engines_agree")).isBool());
        // the check is the default (the resumed run did it too); --no-check-engine skips it
        QVERIFY(r.contains(QStringLiteral("other_engine")));

        // a checkpoint of another learning run (another duration) is refused before any work
        const Run other2 = cli({QStringLiteral("learn"), in, QStringLiteral("--duration"),
                                QStringLiteral("3"), QStringLiteral("--resume"), checkpoint});
        QCOMPARE(other2.exitCode, 2);
        QVERIFY2(other2.err.contains(QStringLiteral("duration 2 -> 3")), qPrintable(other2.err));
        QVERIFY2(!other2.err.contains(QStringLiteral("untuned gait")), qPrintable(other2.err));
        const Run setting =
            cli({QStringLiteral("learn"), in, QStringLiteral("--set"), QStringLiteral("swarm=4")});
        QCOMPARE(setting.exitCode, 2);
        QVERIFY2(setting.err.contains(QStringLiteral("unknown setting 'swarm'")),
                 qPrintable(setting.err));
        const Run online = cli({QStringLiteral("learn"), in, QStringLiteral("--online"),
                                QStringLiteral("--checkpoint"), checkpoint});
        QCOMPARE(online.exitCode, 2);
        QVERIFY2(online.err.contains(QStringLiteral("cannot be resumed")), qPrintable(online.err));
        const Run none = cli(
            {QStringLiteral("learn"), in, QStringLiteral("--check-starts"), QStringLiteral("0")});
        QCOMPARE(none.exitCode, 2);
        QVERIFY2(none.err.contains(QStringLiteral("--check-starts")), qPrintable(none.err));
    }

    // online: one continuing simulation, its time reported; the result checked offline
    void learnsOnline() {
        QTemporaryDir dir;
        const QString in = threeModules(dir);
        const QString learned = dir.filePath(QStringLiteral("online.xml"));
        const Run r = cli(
            {QStringLiteral("learn"), in, QStringLiteral("--online"), QStringLiteral("--budget"),
             QStringLiteral("20"), QStringLiteral("--window"), QStringLiteral("1"),
             QStringLiteral("--windows"), QStringLiteral("2"), QStringLiteral("--transition"),
             QStringLiteral("0.5"), QStringLiteral("--duration"), QStringLiteral("2"),
             QStringLiteral("-o"), learned, QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QVERIFY(o.value(QStringLiteral("online")).toBool());
        // 20 candidates of 0.5 + 2 x 1 s after the rest (at most 3 s)
        const double t = o.value(QStringLiteral("online_simulated_time")).toDouble();
        QVERIFY2(t >= 50 && t <= 53.01, qPrintable(QString::number(t)));
        QCOMPARE(o.value(QStringLiteral("evaluations")).toInt(), 20);
        QVERIFY(o.value(QStringLiteral("learned_distance")).toDouble() >= 0);
        QVERIFY2(r.err.contains(QStringLiteral("continuous simulated time")), qPrintable(r.err));
        QCOMPARE(cli({QStringLiteral("validate"), learned}).exitCode, 0);

        const Run offline =
            cli({QStringLiteral("learn"), in, QStringLiteral("--windows"), QStringLiteral("2")});
        QCOMPARE(offline.exitCode, 2);
        QVERIFY2(offline.err.contains(QStringLiteral("apply to --online only")),
                 qPrintable(offline.err));
    }

    void theZooWritesValidRobotsAndOverwritesNothing() {
        QTemporaryDir dir;
        const QString zoo = dir.filePath(QStringLiteral("zoo"));
        const QStringList args = {
            QStringLiteral("zoo"),    QStringLiteral("--count"), QStringLiteral("4"),
            QStringLiteral("--seed"), QStringLiteral("9"),       QStringLiteral("--modules"),
            QStringLiteral("3..6"),   QStringLiteral("-o"),      zoo,
            QStringLiteral("--json")};
        const Run r = cli(args);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const QJsonArray robots =
            QJsonDocument::fromJson(r.out).object().value(QStringLiteral("robots")).toArray();
        QCOMPARE(robots.size(), 4);
        QStringList files;
        for (const QJsonValue& v : robots) {
            const QJsonObject o = v.toObject();
            const int modules = o.value(QStringLiteral("modules")).toInt();
            QVERIFY(modules >= 3 && modules <= 6);
            QVERIFY(o.value(QStringLiteral("open_parameters")).toInt() <= 10);
            files << o.value(QStringLiteral("file")).toString();
        }
        QCOMPARE(cli(QStringList{QStringLiteral("validate")} + files).exitCode, 0);
        // the same seed, the same robots; an existing file is never overwritten
        QFile first(files.first());
        QVERIFY(first.open(QIODevice::ReadOnly));
        const QByteArray before = first.readAll();
        first.close();
        const Run again = cli(args);
        QCOMPARE(again.exitCode, 1);
        QVERIFY2(again.err.contains(QStringLiteral("exists")), qPrintable(again.err));
        QVERIFY(first.open(QIODevice::ReadOnly));
        QCOMPARE(first.readAll(), before);
        QStringList elsewhere = args;
        elsewhere[8] = dir.filePath(QStringLiteral("zoo2"));
        QCOMPARE(cli(elsewhere).exitCode, 0);
        QFile copy(dir.filePath(QStringLiteral("zoo2/zoo-001.xml")));
        QVERIFY(copy.open(QIODevice::ReadOnly));
        QCOMPARE(copy.readAll(), before);

        const Run range = cli({QStringLiteral("zoo"), QStringLiteral("--modules"),
                               QStringLiteral("5..2"), QStringLiteral("-o"), zoo});
        QCOMPARE(range.exitCode, 2);
        QVERIFY2(range.err.contains(QStringLiteral("--modules")), qPrintable(range.err));
        const Run noDir = cli({QStringLiteral("zoo")});
        QCOMPARE(noDir.exitCode, 2);
        QVERIFY2(noDir.err.contains(QStringLiteral("-o DIR")), qPrintable(noDir.err));
    }

    void badArgumentsAreSaidClearly() {
        QTemporaryDir dir;
        const QString in = threeModules(dir);
        const Run gait =
            cli({QStringLiteral("learn"), in, QStringLiteral("--gait"), QStringLiteral("gallop")});
        QCOMPARE(gait.exitCode, 2);
        QVERIFY2(gait.err.contains(QStringLiteral("--gait: expected one of")),
                 qPrintable(gait.err));
        const Run budget =
            cli({QStringLiteral("learn"), in, QStringLiteral("--budget"), QStringLiteral("0")});
        QCOMPARE(budget.exitCode, 2);
        QVERIFY2(budget.err.contains(QStringLiteral("--budget")), qPrintable(budget.err));
        // a gait the robot cannot have
        const Run trot =
            cli({QStringLiteral("learn"), in, QStringLiteral("--gait"), QStringLiteral("trot"),
                 QStringLiteral("-o"), dir.filePath(QStringLiteral("never.xml"))});
        QCOMPARE(trot.exitCode, 1);
        QVERIFY2(trot.err.contains(QStringLiteral("three.xml: ")), qPrintable(trot.err));
        QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("never.xml"))));
        const Run missing = cli({QStringLiteral("learn"), dir.filePath(QStringLiteral("no.xml"))});
        QCOMPARE(missing.exitCode, 1);
    }
};

QTEST_GUILESS_MAIN(TestCliLearn)
#include "test_cli_learn.moc"
