// Optimization logs: CSV with a header row and JSON lines, numbers that read back exactly.
#include "core/optim/optimization_log.h"
#include "core/util/error.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

using namespace roombots::optim;

namespace {

LogRow sampleRow() {
    LogRow row;
    row.iteration = 3;
    row.evaluations = 120;
    row.best = 0.1;
    row.mean = 2.0 / 3.0;
    row.spread = std::nan("");
    row.failures = 2;
    row.bestX = Eigen::Vector2d(-1.5, 1e-300);
    return row;
}

}  // namespace

class TestOptimizationLog : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void csv() {
        const ParameterSpace space({{"leg_amplitude", 0, 1, {}}, {"odd, name", -1, 1, {}}});
        QCOMPARE(csvHeader(space),
                 QStringLiteral("iteration,evaluations,best,mean,spread,failures,leg_amplitude,"
                                "\"odd, name\""));
        const QString line = csvLine(sampleRow());
        QCOMPARE(line, QStringLiteral("3,120,0.1,0.6666666666666666,nan,2,-1.5,1e-300"));
        QCOMPARE(line.split(QLatin1Char(','))[3].toDouble(), 2.0 / 3.0);
    }

    void jsonLines() {
        const QJsonObject o = QJsonDocument::fromJson(jsonLine(sampleRow()).toUtf8()).object();
        QCOMPARE(o.value("iteration").toInt(), 3);
        QCOMPARE(o.value("evaluations").toInt(), 120);
        QCOMPARE(o.value("best").toDouble(), 0.1);
        QCOMPARE(o.value("mean").toDouble(), 2.0 / 3.0);
        QVERIFY(o.value("spread").isNull());
        QCOMPARE(o.value("failures").toInt(), 2);
        QCOMPARE(o.value("best_parameters").toArray().size(), 2);
        QVERIFY(!jsonLine(sampleRow()).contains(QLatin1Char('\n')));
    }

    void writer() {
        QTemporaryDir dir;
        const ParameterSpace space = ParameterSpace::box(2, 0, 1);
        const QString csvPath = dir.filePath("log.csv");
        const QString jsonPath = dir.filePath("log.jsonl");
        QCOMPARE(LogWriter::formatForPath(csvPath), LogFormat::Csv);
        QCOMPARE(LogWriter::formatForPath(jsonPath), LogFormat::JsonLines);
        {
            LogWriter csv(csvPath, LogFormat::Csv, space);
            LogWriter json(jsonPath, LogFormat::JsonLines, space);
            for (int i = 0; i < 3; ++i) {
                csv.write(sampleRow());
                json.write(sampleRow());
            }
        }
        QFile csv(csvPath);
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = csv.readAll().split('\n');
        QCOMPARE(lines.size(), 5);  // header, 3 rows, the empty rest after the last newline
        QVERIFY(lines[0].startsWith("iteration,"));
        QFile json(jsonPath);
        QVERIFY(json.open(QIODevice::ReadOnly));
        QCOMPARE(json.readAll().count('\n'), 3);
        QVERIFY_EXCEPTION_THROWN(
            LogWriter(dir.filePath("no/such/dir/log.csv"), LogFormat::Csv, space), roombots::Error);
    }
};

QTEST_GUILESS_MAIN(TestOptimizationLog)
#include "test_optimization_log.moc"
