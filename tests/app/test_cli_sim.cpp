// `roombots simulate` and `roombots optimize CONFIG.xml` as a user runs them.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <cmath>
#include <utility>
#include <vector>
#include "tests/support/support.h"

#include <QtTest>

namespace {

// the command-line tool (tests/support)
using Run = roombots::testing::CliRun;
Run cli(const QStringList& args) {
    return roombots::testing::runCli(args, 300000);
}

QString config(const char* name) {
    return roombots::testing::examplePath(QLatin1String(name));
}

// a copy of an example with a shorter simulated duration
QString shortCopy(const QTemporaryDir& dir, const char* name, const char* duration) {
    QFile in(config(name));
    in.open(QIODevice::ReadOnly);
    QByteArray text = in.readAll();
    const int at = text.indexOf("duration=\"");
    const int end = text.indexOf('"', at + 10);
    text.replace(at, end - at + 1, QByteArray("duration=\"") + duration + "\"");
    const QString path = dir.filePath(QLatin1String(name));
    QFile out(path);
    out.open(QIODevice::WriteOnly);
    out.write(text);
    return path;
}

// a copy of an example named `as`, each `from` replaced by its `to`; empty when one of them
// is not in the file (so that a changed example fails the test rather than passing it)
QString editedCopy(const QTemporaryDir& dir, const char* name, const QString& as,
                   const std::vector<std::pair<QByteArray, QByteArray>>& edits) {
    QFile in(config(name));
    if (!in.open(QIODevice::ReadOnly))
        return QString();
    QByteArray text = in.readAll();
    for (const auto& [from, to] : edits) {
        if (!text.contains(from))
            return QString();
        text.replace(from, to);
    }
    const QString path = dir.filePath(as);
    QFile out(path);
    if (!out.open(QIODevice::WriteOnly))
        return QString();
    out.write(text);
    return path;
}

// "path:LINE:" of the line of the file at path that holds `text` first
QString placeOf(const QString& path, const QByteArray& text) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return QString();
    const QByteArray all = f.readAll();
    return QStringLiteral("%1:%2:").arg(path).arg(all.left(all.indexOf(text)).count('\n') + 1);
}

const QByteArray kNeuronJ1 = "<neuron id=\"m0.j1\" joint=\"1\" sign=\"1\" servo_offset=\"0\">";

}  // namespace

class TestCliSim : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void simulateJson() {
        const Run r =
            cli({QStringLiteral("simulate"), config("snake.xml"), QStringLiteral("--duration"),
                 QStringLiteral("2"), QStringLiteral("--json")});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        for (const char* key :
             {"distance", "speed", "objective", "duration", "wall_time", "real_time_factor",
              "time_step", "bodies", "joints", "contacts_mean"})
            QVERIFY2(o.contains(QLatin1String(key)), key);
        QCOMPARE(o.value(QStringLiteral("duration")).toDouble(), 2.0);
        QCOMPARE(o.value(QStringLiteral("joints")).toInt(), 15);
        QVERIFY(o.value(QStringLiteral("distance")).toDouble() > 0);
        const double d = o.value(QStringLiteral("distance")).toDouble();
        QVERIFY(std::abs(o.value(QStringLiteral("objective")).toDouble() - 1 / (1 + d)) < 1e-12);
    }

    void simulateTrials() {
        // --trials 3: three runs from turned starts, the distance their mean; the first is the
        // run without --trials
        const QStringList args = {QStringLiteral("simulate"), config("snake.xml"),
                                  QStringLiteral("--duration"), QStringLiteral("1"),
                                  QStringLiteral("--json")};
        const Run one = cli(args);
        const Run three = cli(args + QStringList{QStringLiteral("--trials"), QStringLiteral("3")});
        QCOMPARE(one.exitCode, 0);
        QCOMPARE(three.exitCode, 0);
        const QJsonObject a = QJsonDocument::fromJson(one.out).object();
        const QJsonObject b = QJsonDocument::fromJson(three.out).object();
        QCOMPARE(a.value(QStringLiteral("trials")).toInt(), 1);
        QCOMPARE(b.value(QStringLiteral("trials")).toInt(), 3);
        const QJsonArray runs = b.value(QStringLiteral("trial_distances")).toArray();
        QCOMPARE(runs.size(), 3);
        QCOMPARE(runs[0].toDouble(), a.value(QStringLiteral("distance")).toDouble());
        const double mean = (runs[0].toDouble() + runs[1].toDouble() + runs[2].toDouble()) / 3;
        QVERIFY(std::abs(b.value(QStringLiteral("distance")).toDouble() - mean) < 1e-12);

        const Run bad = cli({QStringLiteral("simulate"), config("snake.xml"),
                             QStringLiteral("--trials"), QStringLiteral("0")});
        QCOMPARE(bad.exitCode, 2);
        QVERIFY2(bad.err.contains(QStringLiteral("--trials")), qPrintable(bad.err));
    }

    void simulateInMujoco() {
        const Run r =
            cli({QStringLiteral("simulate"), config("quadruped-optimized.xml"),
                 QStringLiteral("--duration"), QStringLiteral("2"), QStringLiteral("--engine"),
                 QStringLiteral("mujoco"), QStringLiteral("--json")});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o.value(QStringLiteral("engine")).toString(), QStringLiteral("mujoco"));
        QCOMPARE(o.value(QStringLiteral("time_step")).toDouble(), 0.001);  // MuJoCo's default step
        QVERIFY(o.value(QStringLiteral("distance")).toDouble() > 0);
        const Run ode =
            cli({QStringLiteral("simulate"), config("quadruped-optimized.xml"),
                 QStringLiteral("--duration"), QStringLiteral("2"), QStringLiteral("--json")});
        QCOMPARE(QJsonDocument::fromJson(ode.out).object().value(QStringLiteral("engine")),
                 QJsonValue(QStringLiteral("ode")));
        QVERIFY(QJsonDocument::fromJson(ode.out).object().value(QStringLiteral("distance")) !=
                o.value(QStringLiteral("distance")));
        // an unknown engine: refused, naming the known ones
        const Run bad = cli({QStringLiteral("simulate"), config("single.xml"),
                             QStringLiteral("--engine"), QStringLiteral("bullet")});
        QCOMPARE(bad.exitCode, 2);
        QVERIFY2(bad.err.contains(QStringLiteral("--engine: expected one of ode, mujoco")),
                 qPrintable(bad.err));
        // the convergence study of a MuJoCo step against a finer one
        const Run study =
            cli({QStringLiteral("convergence"), config("single.xml"), QStringLiteral("--engine"),
                 QStringLiteral("mujoco"), QStringLiteral("--settings"),
                 QStringLiteral("2/MuJoCo,1/MuJoCo"), QStringLiteral("--headings"),
                 QStringLiteral("2"), QStringLiteral("--duration"), QStringLiteral("1")});
        QCOMPARE(study.exitCode, 0);
        QVERIFY2(study.outText().contains(QStringLiteral("2ms/MuJoCo")),
                 qPrintable(study.outText()));
    }

    void simulateADistributedCpg() {
        // every module its own neurons, over a bus with a delay and losses
        const Run r =
            cli({QStringLiteral("simulate"), config("quadruped-optimized.xml"),
                 QStringLiteral("--duration"), QStringLiteral("2"), QStringLiteral("--bus-delay"),
                 QStringLiteral("0.02"), QStringLiteral("--bus-loss"), QStringLiteral("0.1"),
                 QStringLiteral("--json")});
        QCOMPARE(r.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(r.out).object();
        QCOMPARE(o.value(QStringLiteral("cpg")).toString(), QStringLiteral("distributed"));
        QCOMPARE(o.value(QStringLiteral("bus_delay")).toDouble(), 0.02);
        const double sent = o.value(QStringLiteral("bus_messages")).toDouble();
        const double lost = o.value(QStringLiteral("bus_lost")).toDouble();
        QVERIFY(sent > 0);
        QVERIFY2(lost > 0.05 * sent && lost < 0.15 * sent, qPrintable(QString::number(lost)));
        // one hop at least: 20 ms old, more for what came further
        QVERIFY(o.value(QStringLiteral("bus_link_age")).toDouble() >= 0.02);
        QVERIFY(o.value(QStringLiteral("phase_error_rms")).toDouble() >= 0);
        // the text says it too
        const Run text = cli({QStringLiteral("simulate"), config("quadruped-optimized.xml"),
                              QStringLiteral("--duration"), QStringLiteral("1"),
                              QStringLiteral("--cpg"), QStringLiteral("distributed")});
        QCOMPARE(text.exitCode, 0);
        QVERIFY2(text.outText().contains(QStringLiteral("distributed CPG:")),
                 qPrintable(text.outText()));
        QVERIFY2(text.outText().contains(QStringLiteral("0 lost")), qPrintable(text.outText()));

        const Run central =
            cli({QStringLiteral("simulate"), config("single.xml"), QStringLiteral("--cpg"),
                 QStringLiteral("central"), QStringLiteral("--bus-loss"), QStringLiteral("0.1")});
        QCOMPARE(central.exitCode, 2);
        QVERIFY2(central.err.contains(QStringLiteral("--cpg distributed only")),
                 qPrintable(central.err));
        const Run unknown = cli({QStringLiteral("simulate"), config("single.xml"),
                                 QStringLiteral("--cpg"), QStringLiteral("everywhere")});
        QCOMPARE(unknown.exitCode, 2);
        QVERIFY2(
            unknown.err.contains(QStringLiteral("--cpg: expected one of central, distributed")),
            qPrintable(unknown.err));
        const Run loss = cli({QStringLiteral("simulate"), config("single.xml"),
                              QStringLiteral("--bus-loss"), QStringLiteral("2")});
        QCOMPARE(loss.exitCode, 2);
        QVERIFY2(loss.err.contains(QStringLiteral("--bus-loss")), qPrintable(loss.err));
    }

    void convergenceReport() {
        // the mean over headings per setting, its error against the last; the same on 1 or 2
        // threads
        const QStringList args = {QStringLiteral("convergence"), config("single.xml"),
                                  QStringLiteral("--duration"),  QStringLiteral("1"),
                                  QStringLiteral("--headings"),  QStringLiteral("2"),
                                  QStringLiteral("--settings"),  QStringLiteral("2/10,1/20"),
                                  QStringLiteral("--json")};
        const Run one = cli(args + QStringList{QStringLiteral("--threads"), "1"});
        const Run two = cli(args + QStringList{QStringLiteral("--threads"), "2"});
        QCOMPARE(one.exitCode, 0);
        QCOMPARE(two.exitCode, 0);
        QCOMPARE(one.out, two.out);
        const QJsonObject o = QJsonDocument::fromJson(one.out).object();
        QCOMPARE(o.value(QStringLiteral("headings")).toInt(), 2);
        QCOMPARE(o.value(QStringLiteral("duration")).toDouble(), 1.0);
        const QJsonArray rows = o.value(QStringLiteral("settings")).toArray();
        QCOMPARE(rows.size(), 2);
        QCOMPARE(rows[0].toObject().value(QStringLiteral("label")).toString(),
                 QStringLiteral("2ms/10"));
        QCOMPARE(rows[1].toObject().value(QStringLiteral("iterations")).toInt(), 20);
        double means[2];
        for (int i = 0; i < 2; ++i) {
            const QJsonObject r = rows[i].toObject();
            const QJsonArray d = r.value(QStringLiteral("distances")).toArray();
            QCOMPARE(d.size(), 2);
            means[i] = r.value(QStringLiteral("mean_distance")).toDouble();
            QVERIFY(std::abs(means[i] - (d[0].toDouble() + d[1].toDouble()) / 2) < 1e-12);
        }
        const double error = std::abs(means[0] - means[1]) / means[1];
        QVERIFY(std::abs(rows[0].toObject().value(QStringLiteral("relative_error")).toDouble() -
                         error) < 1e-12);
        QCOMPARE(o.value(QStringLiteral("converged")).toBool(), error <= 0.05);

        // the text report names the verdict; the defaults come from the file (1 ms / 40)
        const Run text =
            cli({QStringLiteral("convergence"), config("single.xml"), QStringLiteral("--duration"),
                 QStringLiteral("0.2"), QStringLiteral("--headings"), QStringLiteral("1")});
        QCOMPARE(text.exitCode, 0);
        const QString report = QString::fromUtf8(text.out);
        QVERIFY2(report.contains(QStringLiteral("1ms/40")) &&
                     report.contains(QStringLiteral("1ms/160")) &&
                     report.contains(QStringLiteral("0.5ms/40")) &&
                     report.contains(QStringLiteral("0.25ms/160")) &&
                     report.contains(QStringLiteral("converged")) &&
                     report.contains(QStringLiteral("time step")),
                 qPrintable(report));

        // with a setting at the first one's step and the reference's iterations, the JSON
        // splits the error into the iterations' and the time step's
        const Run split =
            cli({QStringLiteral("convergence"), config("single.xml"), QStringLiteral("--duration"),
                 QStringLiteral("0.5"), QStringLiteral("--headings"), QStringLiteral("2"),
                 QStringLiteral("--settings"), QStringLiteral("2/5,2/20,1/20"),
                 QStringLiteral("--json")});
        QCOMPARE(split.exitCode, 0);
        const QJsonObject so = QJsonDocument::fromJson(split.out).object();
        const QJsonArray sr = so.value(QStringLiteral("settings")).toArray();
        QCOMPARE(sr.size(), 3);
        double m[3];
        for (int i = 0; i < 3; ++i)
            m[i] = sr[i].toObject().value(QStringLiteral("mean_distance")).toDouble();
        const QJsonObject e = so.value(QStringLiteral("error_split")).toObject();
        QCOMPARE(e.value(QStringLiteral("between")).toString(), QStringLiteral("2ms/20"));
        QVERIFY(std::abs(e.value(QStringLiteral("iterations")).toDouble() -
                         std::abs(m[0] - m[1]) / m[2]) < 1e-12);
        QVERIFY(std::abs(e.value(QStringLiteral("time_step")).toDouble() -
                         std::abs(m[1] - m[2]) / m[2]) < 1e-12);
        QVERIFY(!o.contains(QStringLiteral("error_split")));
    }

    void convergenceBadInput() {
        const Run setting = cli({QStringLiteral("convergence"), config("single.xml"),
                                 QStringLiteral("--settings"), QStringLiteral("1/40,0.5/abc")});
        QCOMPARE(setting.exitCode, 2);
        QVERIFY2(setting.err.contains(QStringLiteral("0.5/abc")), qPrintable(setting.err));
        const Run single = cli({QStringLiteral("convergence"), config("single.xml"),
                                QStringLiteral("--settings"), QStringLiteral("1/40")});
        QCOMPARE(single.exitCode, 2);
        QVERIFY2(single.err.contains(QStringLiteral("at least two")), qPrintable(single.err));
        // 4 ms does not divide the 10-ms control step: it would run the CPG every 12 ms
        const Run step = cli({QStringLiteral("convergence"), config("single.xml"),
                              QStringLiteral("--settings"), QStringLiteral("4/40,1/40")});
        QCOMPARE(step.exitCode, 2);
        QVERIFY2(step.err.contains(QStringLiteral("--settings: 4ms/40")) &&
                     step.err.contains(QStringLiteral("10 ms")),
                 qPrintable(step.err));
        const Run headings = cli({QStringLiteral("convergence"), config("single.xml"),
                                  QStringLiteral("--headings"), QStringLiteral("0")});
        QCOMPARE(headings.exitCode, 2);
        QVERIFY2(headings.err.contains(QStringLiteral("--headings")), qPrintable(headings.err));
        const Run missing =
            cli({QStringLiteral("convergence"), QStringLiteral("/nonexistent.xml")});
        QCOMPARE(missing.exitCode, 1);
        QVERIFY(missing.err.contains(QStringLiteral("cannot open")));
    }

    void simulateOneRunOfTheStudy() {
        // --heading and --setting repeat one run of the convergence study, bit for bit (the
        // quadruped's distance depends on its heading and setting; a lone module's would not)
        const QString file = config("quadruped-optimized.xml");
        const Run study = cli({QStringLiteral("convergence"), file, QStringLiteral("--duration"),
                               QStringLiteral("1"), QStringLiteral("--headings"),
                               QStringLiteral("4"), QStringLiteral("--settings"),
                               QStringLiteral("2/10,1/20"), QStringLiteral("--json")});
        QCOMPARE(study.exitCode, 0);
        const QJsonArray rows =
            QJsonDocument::fromJson(study.out).object().value(QStringLiteral("settings")).toArray();
        const QJsonArray coarse = rows[0].toObject().value(QStringLiteral("distances")).toArray();
        QCOMPARE(coarse.size(), 4);
        QVERIFY(coarse[0].toDouble() != coarse[1].toDouble());
        const Run run =
            cli({QStringLiteral("simulate"), file, QStringLiteral("--duration"),
                 QStringLiteral("1"), QStringLiteral("--heading"), QStringLiteral("90"),
                 QStringLiteral("--setting"), QStringLiteral("2/10"), QStringLiteral("--json")});
        QCOMPARE(run.exitCode, 0);
        const QJsonObject o = QJsonDocument::fromJson(run.out).object();
        QCOMPARE(o.value(QStringLiteral("time_step")).toDouble(), 0.002);
        QCOMPARE(o.value(QStringLiteral("distance")).toDouble(), coarse[1].toDouble());

        const Run badSetting = cli({QStringLiteral("simulate"), file, QStringLiteral("--setting"),
                                    QStringLiteral("2/many")});
        QCOMPARE(badSetting.exitCode, 2);
        QVERIFY2(badSetting.err.contains(QStringLiteral("--setting")) &&
                     badSetting.err.contains(QStringLiteral("2/many")),
                 qPrintable(badSetting.err));
        const Run badHeading = cli({QStringLiteral("simulate"), file, QStringLiteral("--heading"),
                                    QStringLiteral("north")});
        QCOMPARE(badHeading.exitCode, 2);
        QVERIFY2(badHeading.err.contains(QStringLiteral("--heading")), qPrintable(badHeading.err));
        const Run badStep = cli({QStringLiteral("simulate"), file, QStringLiteral("--setting"),
                                 QStringLiteral("3/40")});
        QCOMPARE(badStep.exitCode, 2);
        QVERIFY2(badStep.err.contains(QStringLiteral("--setting: 3ms/40")) &&
                     badStep.err.contains(QStringLiteral("divide")),
                 qPrintable(badStep.err));
    }

    void simulateTrace() {
        QTemporaryDir dir;
        const QString csv = dir.filePath(QStringLiteral("trace.csv"));
        const Run r =
            cli({QStringLiteral("simulate"), config("quadruped.xml"), QStringLiteral("--duration"),
                 QStringLiteral("1"), QStringLiteral("--trace"), csv});
        QCOMPARE(r.exitCode, 0);
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
        QCOMPARE(lines.size(), 1 + 100);  // header + one row per 10 ms control step
        const QList<QByteArray> header = lines[0].split(',');
        QCOMPARE(header.first(), QByteArray("time"));
        QVERIFY(header.contains("thorax_output") && header.contains("thorax_angle"));
        QVERIFY(header.contains("com_x") && header.contains("com_z"));
        QCOMPARE(header.size(), 1 + 7 * 3 + 3);
        QCOMPARE(lines.last().split(',').size(), header.size());
    }

    void simulateBadInput() {
        const Run missing = cli({QStringLiteral("simulate"), QStringLiteral("/nonexistent.xml")});
        QCOMPARE(missing.exitCode, 1);
        QVERIFY(missing.err.contains(QStringLiteral("cannot open")));
        const Run duration = cli({QStringLiteral("simulate"), config("snake.xml"),
                                  QStringLiteral("--duration"), QStringLiteral("-1")});
        QCOMPARE(duration.exitCode, 2);
        QVERIFY(duration.err.contains(QStringLiteral("--duration")));
    }

    // a phase neuron the CPG step cannot integrate even in 1000 RK4 sub-steps is refused by
    // validate at its line, with the largest value that works; that value is valid and walks
    void aNeuronTooStiffForTheCpgStepIsRefusedAtItsLine_data() {
        QTest::addColumn<QByteArray>("from");
        QTest::addColumn<QByteArray>("to");  // with %1 for the value
        QTest::addColumn<QString>("says");
        QTest::addColumn<QString>("largest");
        QTest::newRow("a_r") << kNeuronJ1 << kNeuronJ1 + "<param name=\"a_r\" value=\"%1\"/>"
                             << "neuron 'm0.j1': a_r 1e+06 is too stiff for the CPG step of 0.01 s"
                             << "100000";
        // the link from m0.j0 into m0.j1: 1e5/s / (2 x 45 deg)
        const QByteArray link =
            "<link from=\"m0.j0\">\n            <param name=\"phase_bias\" "
            "value=\"90\"/>\n            <param name=\"weight\" value=";
        QTest::newRow("weight") << link + "\"1\"/>" << link + "\"%1\"/>"
                                << "neuron 'm0.j1': weight 1e+06 of the link from 'm0.j0' is too "
                                   "stiff for the CPG step of 0.01 s"
                                << "63660";
    }
    void aNeuronTooStiffForTheCpgStepIsRefusedAtItsLine() {
        QFETCH(QByteArray, from);
        QFETCH(QByteArray, to);
        QFETCH(QString, says);
        QFETCH(QString, largest);
        QTemporaryDir dir;
        auto edited = [&](const char* value) {
            return editedCopy(dir, "single.xml", QStringLiteral("stiff-%1.xml").arg(value),
                              {{from, QString::fromLatin1(to).arg(value).toLatin1()}});
        };
        const QString stiff = edited("1e6");
        QVERIFY(!stiff.isEmpty());
        const Run v = cli({QStringLiteral("validate"), stiff});
        QCOMPARE(v.exitCode, 1);
        const QString place = placeOf(stiff, kNeuronJ1);
        QVERIFY2(v.err.startsWith(place), qPrintable(v.err + place));
        QVERIFY2(v.err.contains(QStringLiteral(": ") + says), qPrintable(v.err));
        QVERIFY2(v.err.trimmed().endsWith(QStringLiteral("; at most ") + largest),
                 qPrintable(v.err));
        const Run s = cli(
            {QStringLiteral("simulate"), stiff, QStringLiteral("--duration"), QStringLiteral("1")});
        QCOMPARE(s.exitCode, 1);
        QVERIFY2(s.err.contains(says), qPrintable(s.err));
        QVERIFY(s.out.isEmpty());
        // the largest value said: valid, and it rolls
        const QString ok = edited(largest.toLatin1().constData());
        QVERIFY(!ok.isEmpty());
        const Run valid = cli({QStringLiteral("validate"), ok});
        QVERIFY2(valid.exitCode == 0, qPrintable(valid.err));
        const Run walk = cli({QStringLiteral("simulate"), ok, QStringLiteral("--duration"),
                              QStringLiteral("1"), QStringLiteral("--json")});
        QVERIFY2(walk.exitCode == 0, qPrintable(walk.err));
        const double d =
            QJsonDocument::fromJson(walk.out).object().value(QStringLiteral("distance")).toDouble();
        QVERIFY2(std::isfinite(d) && d > 0, qPrintable(walk.outText()));
    }

    // a CPG that blows up (here a Hopf neuron whose servo feedback is far too fast for the
    // step: 5/s over a 1-deg amplitude with its servo 90 deg off) ends the simulation with the
    // neuron and the time, no distance and exit status 1, central or distributed; validate
    // reports it at the neuron's line
    void aCpgThatIsNoLongerANumberEndsTheSimulation() {
        QTemporaryDir dir;
        const QByteArray bias = "<param name=\"phase_bias\" value=\"90\"/>\n            ";
        const QByteArray amplitude =
            "<param name=\"amplitude\" value=\"45\" open=\"true\" min=\"0\" max=\"90\" "
            "share=\"amplitude\"/>";
        const QByteArray frequency =
            "<param name=\"frequency\" value=\"0.5\" open=\"true\" min=\"0.1\" max=\"1\" "
            "share=\"frequency\"/>";
        const QByteArray j1 = "<neuron id=\"m0.j1\" joint=\"1\" sign=\"1\" servo_offset=\"90\">";
        const QString file =
            editedCopy(dir, "single.xml", QStringLiteral("runaway.xml"),
                       {{"<cpg model=\"phase\">",
                         "<cpg model=\"hopf\"><param name=\"feedback_gain\" value=\"5\"/>"},
                        {"<param name=\"a_r\" value=\"20\"/>", ""},
                        {"<param name=\"a_x\" value=\"20\"/>", ""},
                        {amplitude, "<param name=\"amplitude\" value=\"1\"/>"},
                        {frequency, ""},
                        {"<param name=\"offset\" value=\"0\"/>", ""},
                        {bias, ""},
                        {"<param name=\"weight\" value=\"1\"/>", "<param name=\"k\" value=\"1\"/>"},
                        {kNeuronJ1, j1}});
        QVERIFY(!file.isEmpty());
        const QString says = QStringLiteral(
            "the CPG failed at t = 0.03 s: neuron 'm0.j1': its state is no longer a finite number");
        for (const char* cpg : {"central", "distributed"}) {
            for (const bool json : {false, true}) {
                QStringList args = {QStringLiteral("simulate"),   file,
                                    QStringLiteral("--duration"), QStringLiteral("1"),
                                    QStringLiteral("--cpg"),      QLatin1String(cpg)};
                if (json)
                    args << QStringLiteral("--json");
                const Run r = cli(args);
                QCOMPARE(r.exitCode, 1);
                QVERIFY2(r.err.startsWith(file + QStringLiteral(": ") + says), qPrintable(r.err));
                QVERIFY2(r.out.isEmpty(), r.out.constData());  // no distance
            }
        }
        const Run v = cli({QStringLiteral("validate"), file});
        QCOMPARE(v.exitCode, 1);
        QVERIFY2(v.err.startsWith(placeOf(file, j1)) && v.err.contains(says), qPrintable(v.err));
    }

    void optimizeConfig() {
        QTemporaryDir dir;
        const QString file = shortCopy(dir, "single.xml", "2");
        const QString best = dir.filePath(QStringLiteral("best.xml"));
        const QStringList args{QStringLiteral("optimize"),     file,
                               QStringLiteral("--iterations"), QStringLiteral("3"),
                               QStringLiteral("--set"),        QStringLiteral("swarm_size=6"),
                               QStringLiteral("--json")};
        const Run one = cli(args + QStringList{QStringLiteral("--threads"), QStringLiteral("1"),
                                               QStringLiteral("--output"), best});
        QCOMPARE(one.exitCode, 0);
        QVERIFY(one.err.contains(QStringLiteral("eval/s")));
        QVERIFY(one.err.contains(QStringLiteral("ETA")));
        QJsonObject a = QJsonDocument::fromJson(one.out).object();
        QCOMPARE(a.value(QStringLiteral("evaluations")).toInt(), 18);
        const QJsonObject params = a.value(QStringLiteral("best_parameters")).toObject();
        QCOMPARE(params.keys(),
                 (QStringList{QStringLiteral("amplitude"), QStringLiteral("frequency")}));
        const double objective = a.value(QStringLiteral("best_objective")).toDouble();
        QVERIFY(std::abs(a.value(QStringLiteral("best_distance")).toDouble() -
                         (1 / objective - 1)) < 1e-9);
        QVERIFY(a.value(QStringLiteral("wall_time")).toDouble() > 0);
        // the best gait checked from 8 starts turned 45 degrees apart; the first start is the
        // one the optimizer ran it from
        const QJsonObject starts = a.value(QStringLiteral("starts")).toObject();
        QCOMPARE(starts.value(QStringLiteral("count")).toInt(), 8);
        const QJsonArray runs = starts.value(QStringLiteral("distances")).toArray();
        QCOMPARE(runs.size(), 8);
        QCOMPARE(runs[0].toDouble(), a.value(QStringLiteral("best_distance")).toDouble());
        double sum = 0, lo = 1e9, hi = -1e9;
        for (const QJsonValue& v : runs) {
            sum += v.toDouble();
            lo = std::min(lo, v.toDouble());
            hi = std::max(hi, v.toDouble());
        }
        const double mean = starts.value(QStringLiteral("mean")).toDouble();
        QVERIFY(std::abs(mean - sum / 8) < 1e-12);
        QCOMPARE(starts.value(QStringLiteral("min")).toDouble(), lo);
        QCOMPARE(starts.value(QStringLiteral("max")).toDouble(), hi);
        QCOMPARE(starts.value(QStringLiteral("failures")).toInt(), 0);
        QCOMPARE(starts.value(QStringLiteral("depends_on_start")).toBool(),
                 lo < 0.9 * mean || hi > 1.1 * mean);
        // as text, from 2 starts; none with --check-starts 0
        const Run text =
            cli({QStringLiteral("optimize"), file, QStringLiteral("--iterations"),
                 QStringLiteral("1"), QStringLiteral("--set"), QStringLiteral("swarm_size=6"),
                 QStringLiteral("--check-starts"), QStringLiteral("2")});
        QCOMPARE(text.exitCode, 0);
        QVERIFY2(text.out.contains("from 2 starts turned 180 degrees apart: mean "),
                 text.out.constData());
        const Run unchecked =
            cli(args + QStringList{QStringLiteral("--check-starts"), QStringLiteral("0")});
        QCOMPARE(unchecked.exitCode, 0);
        QVERIFY(
            !QJsonDocument::fromJson(unchecked.out).object().contains(QStringLiteral("starts")));
        // the best gait written back is a valid configuration that walks that far
        QCOMPARE(cli({QStringLiteral("validate"), best}).exitCode, 0);
        const Run replay = cli({QStringLiteral("simulate"), best, QStringLiteral("--json")});
        QCOMPARE(QJsonDocument::fromJson(replay.out)
                     .object()
                     .value(QStringLiteral("objective"))
                     .toDouble(),
                 objective);
        // the same result on two threads
        const Run two = cli(args + QStringList{QStringLiteral("--threads"), QStringLiteral("2")});
        QJsonObject b = QJsonDocument::fromJson(two.out).object();
        a.remove(QStringLiteral("wall_time"));
        b.remove(QStringLiteral("wall_time"));
        QCOMPARE(a, b);
    }

    void optimizeBadConfig() {
        QTemporaryDir dir;
        const QString bad = dir.filePath(QStringLiteral("bad.xml"));
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(
            "<roombot_config version=\"1\"><module_tree><module "
            "id=\"m\"/></module_tree></roombot_config>\n");
        f.close();
        const Run none = cli({QStringLiteral("optimize"), bad});
        QCOMPARE(none.exitCode, 1);
        QVERIFY2(none.err.contains(QStringLiteral("no open parameters")), qPrintable(none.err));
        f.open(QIODevice::WriteOnly);
        f.write("<roombot_config version=\"1\"><module_tree>");
        f.close();
        const Run broken = cli({QStringLiteral("optimize"), bad});
        QCOMPARE(broken.exitCode, 1);
        QVERIFY(broken.err.startsWith(bad + QLatin1Char(':')));
    }
};

QTEST_GUILESS_MAIN(TestCliSim)
#include "test_cli_sim.moc"
