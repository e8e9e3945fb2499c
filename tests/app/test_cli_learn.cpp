// `roombots learn` as a user runs it: a robot of three modules with no CPG learns to move
// farther than its untuned designed CPG with a small budget; the result is a valid file that
// walks as far; bad arguments get clear errors.
#include "core/model/config_xml.h"
#include "tests/support/support.h"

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
