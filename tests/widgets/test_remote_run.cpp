// The optimization view with a real `roombots serve` run on loopback, driven as a user drives
// it: watching the run live while contributing a thread gives the server's best objective; an
// observer joining late gets the earlier iterations first; a wrong token, a refused connection
// and a lost server are shown and leave the panel usable; a server's best parameters apply
// only to a design with the same open parameters, or whole to the design whose robot a
// `roombots learn --serve` run learns for. Also the objective of a server's config
// bytes, which the studio's worker and `roombots work` share.
#include "core/model/config_xml.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "widgets/design_document.h"
#include "widgets/main_window.h"
#include "widgets/optimization_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QProcess>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QTcpServer>
#include <QTemporaryDir>
#include <QtCharts/QLineSeries>
#include <QtTest>

using namespace roombots;
using widgets::MainWindow;
using widgets::OptimizationPanel;

namespace {

// a safety net for runs on a loaded machine, never a timed assertion [ms]
constexpr int kSafetyMs = 60000;

// a copy of configs/quadruped.xml simulating 3 s (about 0.1 s of computing per evaluation)
QString shortQuadruped(const QTemporaryDir& dir) {
    QFile in(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/quadruped.xml"));
    in.open(QIODevice::ReadOnly);
    QByteArray text = in.readAll();
    const int at = text.indexOf("duration=\"");
    const int end = text.indexOf('"', at + 10);
    text.replace(at, end - at + 1, QByteArray("duration=\"3\""));
    const QString path = dir.filePath(QStringLiteral("quadruped.xml"));
    QFile out(path);
    out.open(QIODevice::WriteOnly);
    out.write(text);
    return path;
}

QString writeToken(const QTemporaryDir& dir, const QByteArray& token) {
    const QString path = dir.filePath(QStringLiteral("token"));
    QFile f(path);
    f.open(QIODevice::WriteOnly);
    f.write(token + "\n");
    return path;
}

// `roombots serve` in the background; its stderr is read by the event loop as it comes
struct Server {
    QProcess process;
    QString err;

    Server() {
        QObject::connect(&process, &QProcess::readyReadStandardError,
                         [this] { err += QString::fromUtf8(process.readAllStandardError()); });
    }
    ~Server() {
        if (process.state() != QProcess::NotRunning) {
            process.kill();
            process.waitForFinished(kSafetyMs);
        }
    }
    // starts COMMAND CONFIG ARGS (serve, or learn --serve) on a free port; returns the port
    // it listens on (0: failed)
    quint16 start(const QString& config, const QStringList& args,
                  const QString& command = QStringLiteral("serve")) {
        process.start(QStringLiteral(ROOMBOTS_CLI),
                      QStringList{command, config, QStringLiteral("--port"), QStringLiteral("0"),
                                  QStringLiteral("--json")} +
                          args);
        const QRegularExpression re(QStringLiteral("listening on 127\\.0\\.0\\.1:(\\d+)"));
        QElapsedTimer t;
        t.start();
        while (!re.match(err).hasMatch() && process.state() != QProcess::NotRunning &&
               t.elapsed() < kSafetyMs)
            QTest::qWait(20);
        const QRegularExpressionMatch m = re.match(err);
        return m.hasMatch() ? static_cast<quint16>(m.captured(1).toUInt()) : 0;
    }
    // waits for the end of the run; its JSON result
    QJsonObject result() {
        QElapsedTimer t;
        t.start();
        while (process.state() != QProcess::NotRunning && t.elapsed() < kSafetyMs)
            QTest::qWait(20);
        return QJsonDocument::fromJson(process.readAllStandardOutput()).object();
    }
};

// the optimizer arguments of a small run
QStringList runArgs(int iterations) {
    return {QStringLiteral("--set"),        QStringLiteral("swarm_size=5"),
            QStringLiteral("--iterations"), QString::number(iterations),
            QStringLiteral("--seed"),       QStringLiteral("3")};
}

// opens config in the window and points its optimization view at the server on port
OptimizationPanel* setUp(MainWindow& w, const QString& config, quint16 port) {
    const auto r = model::readConfigFile(config);
    if (r.config)
        w.document()->reset(*r.config, QString());
    OptimizationPanel* opt = w.optimizationPanel();
    opt->modeTabs()->setCurrentIndex(1);
    opt->serverEdit()->setText(QStringLiteral("127.0.0.1:%1").arg(port));
    opt->tokenKindBox()->setCurrentIndex(0);
    opt->tokenEdit()->clear();
    opt->contributeBox()->setChecked(false);
    return opt;
}

// a port nothing listens on
quint16 closedPort() {
    QTcpServer s;
    s.listen(QHostAddress::LocalHost, 0);
    const quint16 port = s.serverPort();
    s.close();
    return port;
}

}  // namespace

class TestRemoteRun : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    // observer and contributing worker: the chart grows while the event loop runs, and the
    // run ends with the server's best objective, evaluated by this studio
    void watchAndContribute() {
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir);
        const QString token = writeToken(dir, "lab secret");
        Server server;
        const quint16 port =
            server.start(config, QStringList{QStringLiteral("--token-file"), token} + runArgs(4));
        QVERIFY2(port != 0, qPrintable(server.err));

        MainWindow w;
        OptimizationPanel* opt = setUp(w, config, port);
        opt->tokenEdit()->setText(token);
        opt->contributeBox()->setChecked(true);
        opt->contributeThreadsBox()->setValue(1);
        QSignalSpy finished(opt, &OptimizationPanel::remoteFinished);
        QSignalSpy failed(opt, &OptimizationPanel::remoteFailed);
        // a timer of the GUI thread ticks while rows come in
        int ticks = 0, ticksAtFirstRow = -1;
        QTimer timer;
        connect(&timer, &QTimer::timeout, [&ticks] { ++ticks; });
        timer.start(5);
        connect(opt, &OptimizationPanel::iterationShown, [&] {
            if (ticksAtFirstRow < 0)
                ticksAtFirstRow = ticks;
        });

        opt->connectButton()->click();
        QVERIFY(opt->isRemote());
        QVERIFY(opt->isContributing());
        QVERIFY(!opt->connectButton()->isEnabled());
        QVERIFY(opt->disconnectButton()->isEnabled());
        QVERIFY(!opt->modeTabs()->isTabEnabled(0));
        QTRY_VERIFY_WITH_TIMEOUT(opt->isWatching(), kSafetyMs);
        QTRY_VERIFY_WITH_TIMEOUT(opt->bestSeries()->count() >= 1, kSafetyMs);
        QTRY_COMPARE_WITH_TIMEOUT(finished.count() + failed.count(), 1, kSafetyMs);
        QCOMPARE(failed.count(), 0);
        QVERIFY(ticks > ticksAtFirstRow);

        // the server's result, and the same in the panel
        const QJsonObject result = server.result();
        QCOMPARE(server.process.exitCode(), 0);
        const double best = result.value(QStringLiteral("best_objective")).toDouble();
        QVERIFY(opt->remoteSummary().has_value());
        QCOMPARE(opt->remoteSummary()->bestValue, best);
        QCOMPARE(opt->remoteSummary()->evaluations, qint64(20));
        QCOMPARE(opt->rows().size(), size_t(4));
        for (size_t i = 0; i < 4; ++i)
            QCOMPARE(opt->rows()[i].iteration, qint64(i + 1));
        QCOMPARE(opt->rows().back().best, best);
        QCOMPARE(opt->bestSeries()->count(), 4);
        QVERIFY(opt->progressLabel()->text().contains(QString::number(best, 'g', 8)));
        QCOMPARE(opt->parameterNames(),
                 result.value(QStringLiteral("parameter_names")).toVariant().toStringList());

        // every job was evaluated here (the server had no other worker)
        QTRY_VERIFY_WITH_TIMEOUT(!opt->isContributing(), kSafetyMs);
        QCOMPARE(opt->jobsContributed(), qint64(20));
        QVERIFY2(opt->contributionLabel()->text().contains(QStringLiteral("20 jobs")),
                 qPrintable(opt->contributionLabel()->text()));
        QVERIFY(!opt->isRemote());
        QVERIFY(opt->connectButton()->isEnabled());
        QVERIFY(opt->modeTabs()->isTabEnabled(0));

        // the remote best applies to the design of the same file, as one undoable edit
        const model::RobotDesign before = w.document()->design();
        opt->applyButton()->click();
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(!(w.document()->design() == before));
    }

    // an observer joining a run in progress gets its earlier rows first, then the live ones
    // with a rate; a design with other open parameters does not take the server's best
    void lateObserverSeesTheEarlierRowsFirst() {
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir);
        Server server;
        const quint16 port = server.start(
            config,
            QStringList{QStringLiteral("--local-threads"), QStringLiteral("1")} + runArgs(10));
        QVERIFY2(port != 0, qPrintable(server.err));
        QTRY_VERIFY_WITH_TIMEOUT(server.err.contains(QStringLiteral("iteration 3")), kSafetyMs);

        MainWindow w;
        OptimizationPanel* opt = setUp(w, config, port);
        QSignalSpy finished(opt, &OptimizationPanel::remoteFinished);
        QStringList texts;
        connect(opt, &OptimizationPanel::iterationShown,
                [&texts, opt] { texts << opt->progressLabel()->text(); });
        QVERIFY2(opt->connectToServer(), qPrintable(opt->lastError()));
        QVERIFY(!opt->isContributing());
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kSafetyMs);
        const QJsonObject result = server.result();
        QCOMPARE(opt->rows().size(), size_t(10));
        for (size_t i = 0; i < 10; ++i)
            QCOMPARE(opt->rows()[i].iteration, qint64(i + 1));
        QCOMPARE(opt->remoteSummary()->bestValue,
                 result.value(QStringLiteral("best_objective")).toDouble());
        QCOMPARE(opt->jobsContributed(), qint64(0));
        // live rows came with the evaluation rate and the time left to the run's 10 iterations
        // (the server's --iterations, not the file's 50)
        QVERIFY2(texts.last().contains(QStringLiteral("evaluations/s")), qPrintable(texts.last()));
        QVERIFY2(texts.last().contains(QStringLiteral("(10 iterations)")),
                 qPrintable(texts.last()));

        // another design: the server's best is refused with a message
        const auto single =
            model::readConfigFile(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"));
        QVERIFY(single.config);
        w.document()->reset(*single.config, QString());
        int handedOut = 0;
        connect(opt, &OptimizationPanel::applyBestRequested, [&handedOut] { ++handedOut; });
        connect(opt, &OptimizationPanel::watchBestRequested, [&handedOut] { ++handedOut; });
        opt->applyButton()->click();
        opt->watchButton()->click();
        QCOMPARE(handedOut, 0);
        QVERIFY2(opt->lastError().contains(QStringLiteral("other open parameters")),
                 qPrintable(opt->lastError()));
        QCOMPARE(w.document()->undoStack()->count(), 0);
    }

    // `roombots learn FILE --serve` of the design's file: the run's open parameters are those
    // of the CPG it designed, not the design's; its robot with the best gait is watched and
    // applied whole, as one undo step (as Learn to walk applies its robot)
    void serversLearningRunAppliesItsRobot() {
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir);
        const QString written = dir.filePath(QStringLiteral("learned.xml"));
        Server server;
        const quint16 port = server.start(
            config,
            {QStringLiteral("--serve"), QStringLiteral("--local-threads"), QStringLiteral("1"),
             QStringLiteral("--budget"), QStringLiteral("20"), QStringLiteral("--set"),
             QStringLiteral("swarm_size=5"), QStringLiteral("--duration"), QStringLiteral("2"),
             QStringLiteral("--check-starts"), QStringLiteral("1"), QStringLiteral("-o"), written},
            QStringLiteral("learn"));
        QVERIFY2(port != 0, qPrintable(server.err));

        MainWindow w;
        OptimizationPanel* opt = setUp(w, config, port);
        const QStringList designs = model::parameterSpace(w.document()->config()).names();
        QSignalSpy finished(opt, &OptimizationPanel::remoteFinished);
        QStringList texts;
        connect(opt, &OptimizationPanel::iterationShown,
                [&texts, opt] { texts << opt->progressLabel()->text(); });
        QVERIFY2(opt->connectToServer(), qPrintable(opt->lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(opt->isWatching(), kSafetyMs);
        QVERIFY2(w.statusBar()->currentMessage().startsWith(QStringLiteral("Connected to")),
                 qPrintable(w.statusBar()->currentMessage()));
        QVERIFY2(
            opt->progressLabel()->text().contains(QStringLiteral("learns a gait for this robot")),
            qPrintable(opt->progressLabel()->text()));
        QVERIFY(opt->parameterNames() != designs);
        QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, kSafetyMs);
        QCOMPARE(server.result().value(QStringLiteral("evaluations")).toInt(), 20);
        // the time left is the budget's: a learning run has no iteration limit
        QVERIFY2(texts.last().contains(QStringLiteral("(20 evaluations)")),
                 qPrintable(texts.join(QLatin1Char('\n'))));
        QCOMPARE(server.process.exitCode(), 0);
        const auto learned = model::readConfigFile(written);
        QVERIFY(learned.config);

        // watched: the server's robot with its best gait plays
        opt->watchButton()->click();
        QVERIFY(w.simulationPanel()->config().design == learned.config->design);
        QTRY_VERIFY_WITH_TIMEOUT(w.simulationPanel()->isPlaying(), kSafetyMs);
        w.simulationPanel()->pause();
        QCOMPARE(w.document()->undoStack()->count(), 0);

        // applied: the design takes the server's CPG and gait, as one undo step
        opt->applyButton()->click();
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(w.document()->config().design == learned.config->design);
        QVERIFY(w.document()->config().simulation == learned.config->simulation);
        QCOMPARE(w.document()->config().simulation.duration, 2.0);
        QCOMPARE(model::parameterSpace(w.document()->config()).names(), opt->parameterNames());
        w.document()->undoStack()->undo();
        QCOMPARE(model::parameterSpace(w.document()->config()).names(), designs);
        QVERIFY(!w.document()->isModified());
    }

    // a wrong token, a refused connection, bad input: shown, and the panel stays usable
    void errorsAreShownAndThePanelStaysUsable() {
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir);
        const QString token = writeToken(dir, "lab secret");
        MainWindow w;
        OptimizationPanel* opt = setUp(w, config, closedPort());
        QSignalSpy failed(opt, &OptimizationPanel::remoteFailed);

        // nothing listens
        QVERIFY(opt->connectToServer());
        QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, kSafetyMs);
        QVERIFY2(opt->lastError().contains(QStringLiteral("refused"), Qt::CaseInsensitive),
                 qPrintable(opt->lastError()));
        QVERIFY(!opt->isRemote());
        QVERIFY(opt->connectButton()->isEnabled());

        // input that cannot be used is refused at once
        opt->serverEdit()->setText(QStringLiteral("no port here"));
        QVERIFY(!opt->connectToServer());
        QVERIFY(opt->lastError().contains(QStringLiteral("HOST:PORT")));
        opt->serverEdit()->setText(QStringLiteral("127.0.0.1:7447"));
        opt->tokenEdit()->setText(dir.filePath(QStringLiteral("missing-token")));
        QVERIFY(!opt->connectToServer());
        QVERIFY(opt->lastError().contains(QStringLiteral("missing-token")));
        QVERIFY(!opt->isRemote());

        // the wrong secret: the observer and the worker are both refused
        Server server;
        const quint16 port = server.start(
            config, QStringList{QStringLiteral("--token-file"), token,
                                QStringLiteral("--local-threads"), QStringLiteral("1")} +
                        runArgs(1000));
        QVERIFY2(port != 0, qPrintable(server.err));
        opt->serverEdit()->setText(QStringLiteral("127.0.0.1:%1").arg(port));
        opt->tokenKindBox()->setCurrentIndex(1);
        opt->tokenEdit()->setText(QStringLiteral("not the secret"));
        QCOMPARE(opt->tokenEdit()->echoMode(), QLineEdit::Password);
        opt->contributeBox()->setChecked(true);
        QVERIFY(opt->connectToServer());
        QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 2, kSafetyMs);
        QVERIFY2(opt->lastError().contains(QStringLiteral("authentication failed")),
                 qPrintable(opt->lastError()));
        QTRY_VERIFY_WITH_TIMEOUT(!opt->isContributing(), kSafetyMs);
        QVERIFY(!opt->isRemote());
        QVERIFY(opt->rows().empty());

        // the right one, from the file: watching, then disconnecting
        opt->tokenKindBox()->setCurrentIndex(0);
        opt->tokenEdit()->setText(token);
        opt->contributeBox()->setChecked(false);
        QVERIFY(opt->connectToServer());
        QTRY_VERIFY_WITH_TIMEOUT(opt->bestSeries()->count() >= 1, kSafetyMs);
        opt->disconnectButton()->click();
        QVERIFY(!opt->isRemote());
        QVERIFY(opt->progressLabel()->text().contains(QStringLiteral("Disconnected")));
        const int points = opt->bestSeries()->count();
        QTest::qWait(500);
        QCOMPARE(opt->bestSeries()->count(), points);
        QCOMPARE(failed.count(), 2);
        QVERIFY(opt->startButton()->isEnabled());
    }

    // the server killed mid-run: the panel says so and is usable again
    void lostServerIsShown() {
        QTemporaryDir dir;
        const QString config = shortQuadruped(dir);
        Server server;
        const quint16 port = server.start(
            config,
            QStringList{QStringLiteral("--local-threads"), QStringLiteral("1")} + runArgs(1000));
        QVERIFY2(port != 0, qPrintable(server.err));
        MainWindow w;
        OptimizationPanel* opt = setUp(w, config, port);
        opt->contributeBox()->setChecked(true);
        QSignalSpy failed(opt, &OptimizationPanel::remoteFailed);
        QVERIFY(opt->connectToServer());
        QTRY_VERIFY_WITH_TIMEOUT(opt->bestSeries()->count() >= 1, kSafetyMs);
        server.process.kill();
        QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, kSafetyMs);
        QVERIFY2(opt->lastError().startsWith(QStringLiteral("Lost the server")),
                 qPrintable(opt->lastError()));
        QVERIFY(!opt->isRemote());
        QTRY_VERIFY_WITH_TIMEOUT(!opt->isContributing(), kSafetyMs);
        QVERIFY(opt->startButton()->isEnabled());
        QVERIFY(opt->modeTabs()->isTabEnabled(0));
    }

    // the objective built from a server's config bytes is the file's gait objective
    void calculatorFromConfigBytes() {
        QTemporaryDir dir;
        QFile file(shortQuadruped(dir));
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QByteArray bytes = file.readAll();
        const auto r = model::parseConfig(bytes, QStringLiteral("quadruped"));
        QVERIFY(r.config);
        const std::unique_ptr<optim::OFCalculator> fromBytes =
            sim::makeCalculatorFromConfigBytes(bytes, QStringLiteral("config of test"));
        sim::GaitCalculator direct(*r.config);
        const optim::ParameterSpace space = model::parameterSpace(*r.config);
        const Eigen::VectorXd x = space.toReal(Eigen::VectorXd::Constant(space.size(), 0.3));
        const optim::Evaluation a = fromBytes->evaluate(x);
        const optim::Evaluation b = direct.evaluate(x);
        QVERIFY(a.ok);
        QCOMPARE(a.value, b.value);
        QVERIFY(fromBytes->threadSafe());
        // bytes that are no config: an error naming where they came from
        try {
            sim::makeCalculatorFromConfigBytes("<robot>", QStringLiteral("config of test"));
            QFAIL("no error");
        } catch (const Error& e) {
            QVERIFY2(e.message().contains(QStringLiteral("config of test")),
                     qPrintable(e.message()));
        }
    }
};

QTEST_MAIN(TestRemoteRun)
#include "test_remote_run.moc"
