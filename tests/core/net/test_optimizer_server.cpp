// OptimizerServer, Worker and ObserverClient on loopback, in one thread: the run over the
// network equals the serial run; lost workers, time-outs, repeated results and bad clients
// change nothing; observers see every row.
#include "core/net/observer_client.h"
#include "core/net/optimizer_server.h"
#include "core/net/worker.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/test_functions.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"

#include <QSignalSpy>
#include <QtEndian>
#include <QtTest>

using namespace roombots;
using namespace roombots::net;

namespace {

const QByteArray kSecret = "lab-secret";
const QByteArray kConfig = "rosenbrock 4";

// the objective every worker builds from the config bytes
std::unique_ptr<optim::OFCalculator> makeCalculator(const QByteArray& config) {
    if (config != kConfig)
        throw Error(QStringLiteral("unknown config"));
    return std::make_unique<optim::TestFunction>(optim::TestFunction::byName("rosenbrock", 4));
}

std::unique_ptr<optim::Optimizer> makeRun() {
    const optim::TestFunction f = optim::TestFunction::byName("rosenbrock", 4);
    return optim::makeOptimizer("pso", f.domain(),
                                {{"swarm_size", "8"}, {"max_evaluations", "160"}}, 11);
}

// the reference: the same run evaluated serially
std::unique_ptr<optim::Optimizer> serialRun() {
    auto optimizer = makeRun();
    auto calculator = makeCalculator(kConfig);
    optim::SerialEvaluator serial(*calculator);
    optim::runOptimization(*optimizer, serial);
    return optimizer;
}

void compareRuns(const optim::Optimizer& a, const optim::Optimizer& b) {
    QCOMPARE(a.evaluations(), b.evaluations());
    QCOMPARE(a.log().size(), b.log().size());
    for (size_t i = 0; i < a.log().size(); ++i)
        QVERIFY2(a.log()[i] == b.log()[i], qPrintable(QString::number(i)));
    QCOMPARE(a.bestValue(), b.bestValue());
}

ServerSettings serverSettings() {
    ServerSettings s;
    s.secret = kSecret;
    s.handshakeTimeoutMs = 300;
    return s;
}

WorkerSettings workerSettings(quint16 port, int threads = 1) {
    WorkerSettings s;
    s.port = port;
    s.secret = kSecret;
    s.threads = threads;
    return s;
}

QByteArray lengthPrefix(quint32 n) {
    QByteArray b(4, Qt::Uninitialized);
    qToBigEndian<quint32>(n, b.data());
    return b;
}

// a hand-driven client: authenticates, then reacts to jobs as the test says
class FakeWorker : public QObject {
public:
    std::function<void(FakeWorker&, const Message&)> onJob;
    Connection* connection = nullptr;
    std::vector<quint64> jobs;
    bool welcomed = false;
    bool refusedByServer = false;
    bool closed = false;

    FakeWorker(quint16 port, const QByteArray& secret, int threads) {
        auto* socket = new QTcpSocket();
        connection = new Connection(socket, kDefaultMaxFrameBytes, this);
        connect(connection, &Connection::closed, this, [this] { closed = true; });
        connect(connection, &Connection::messageReceived, this, [=](const Message& m) {
            if (m.type == MessageType::ServerHello) {
                const QByteArray nonce = makeNonce();
                connection->send(hello(Role::Worker, nonce,
                                       clientProof(secret, Role::Worker, m.nonce, nonce), threads,
                                       "fake", QByteArray()));
            } else if (m.type == MessageType::Welcome) {
                welcomed = true;
            } else if (m.type == MessageType::Refused) {
                refusedByServer = true;
            } else if (m.type == MessageType::Ping) {
                connection->send(pong());
            } else if (m.type == MessageType::Job) {
                jobs.push_back(m.id);
                if (onJob)
                    onJob(*this, m);
            }
        });
        socket->connectToHost(QHostAddress::LocalHost, port);
    }
};

}  // namespace

class TestOptimizerServer : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void twoWorkersGiveTheSerialRun() {
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        QVERIFY(server.port() != 0);
        Worker a(workerSettings(server.port()), makeCalculator);
        Worker b(workerSettings(server.port()), makeCalculator);
        QSignalSpy aFinished(&a, &Worker::finished), bFinished(&b, &Worker::finished);
        a.start();
        b.start();
        auto optimizer = makeRun();
        serveOptimization(*optimizer, server);
        compareRuns(*reference, *optimizer);
        // both took part, and both were told the run is over
        QVERIFY(a.resultsSent() > 0);
        QVERIFY(b.resultsSent() > 0);
        QCOMPARE(a.resultsSent() + b.resultsSent(), optimizer->evaluations());
        QTRY_COMPARE(aFinished.count(), 1);
        QTRY_COMPARE(bFinished.count(), 1);
        QCOMPARE(server.stats().jobsRequeued, qint64(0));
        QCOMPARE(server.stats().resultsIgnored, qint64(0));
    }

    void localThreadsAlongsideAWorker() {
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        auto localCalculator = makeCalculator(kConfig);
        server.setLocalEvaluator(std::make_unique<optim::ThreadPoolEvaluator>(*localCalculator, 2),
                                 2);
        Worker worker(workerSettings(server.port(), 2), makeCalculator);
        worker.start();
        auto optimizer = makeRun();
        serveOptimization(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QVERIFY(server.stats().jobsLocal > 0);
        QCOMPARE(server.stats().jobsLocal + worker.resultsSent(), optimizer->evaluations());
    }

    void lostWorkerJobsAreRequeued() {
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        QSignalSpy left(&server, &OptimizerServer::clientLeft);
        // a worker that dies as soon as it holds two jobs
        FakeWorker dying(server.port(), kSecret, 2);
        dying.onJob = [](FakeWorker& w, const Message&) {
            if (w.jobs.size() == 2)
                w.connection->abort(QStringLiteral("crash"));
        };
        QTRY_VERIFY(dying.welcomed);
        Worker good(workerSettings(server.port()), makeCalculator);
        auto optimizer = makeRun();
        // the dying worker is the only one when the first batch comes
        QTimer::singleShot(0, &good, &Worker::start);
        serveOptimization(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(dying.jobs.size(), size_t(2));
        QCOMPARE(server.stats().workersLost, qint64(1));
        QCOMPARE(server.stats().jobsRequeued, qint64(2));
        QVERIFY(left.count() >= 1);
        QCOMPARE(left.first().at(2).toInt(), 2);
        QCOMPARE(good.resultsSent(), optimizer->evaluations());
    }

    void timedOutJobsAreHandedOutAgain() {
        const auto reference = serialRun();
        ServerSettings settings = serverSettings();
        settings.jobTimeoutMs = 200;
        settings.housekeepingMs = 20;
        OptimizerServer server(kConfig, settings);
        server.listen();
        QSignalSpy timedOut(&server, &OptimizerServer::jobTimedOut);
        // a worker that takes one job and sits on it (answering heartbeats), then sends a
        // result for a job that does not exist
        FakeWorker stuck(server.port(), kSecret, 1);
        stuck.onJob = [](FakeWorker& w, const Message&) {
            w.connection->send(result({999999, optim::Evaluation::success(-1e9)}));
        };
        QTRY_VERIFY(stuck.welcomed);
        Worker good(workerSettings(server.port()), makeCalculator);
        QTimer::singleShot(0, &good, &Worker::start);
        auto optimizer = makeRun();
        serveOptimization(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QVERIFY(timedOut.count() >= 1);
        QVERIFY(server.stats().jobsRequeued >= 1);
        QVERIFY(server.stats().resultsIgnored >= 1);
    }

    void repeatedResultsCountOnce() {
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        // a worker that answers every job correctly, twice
        FakeWorker twice(server.port(), kSecret, 3);
        auto calculator = makeCalculator(kConfig);
        twice.onJob = [&calculator](FakeWorker& w, const Message& m) {
            const optim::Evaluation e = optim::evaluateSafely(*calculator, m.x);
            w.connection->send(result({m.id, e}));
            w.connection->send(result({m.id, e}));
        };
        auto optimizer = makeRun();
        serveOptimization(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(static_cast<qint64>(twice.jobs.size()), optimizer->evaluations());
        QCOMPARE(server.stats().resultsIgnored, optimizer->evaluations());
    }

    void badClientsAreDroppedWhileGoodWorkersGoOn() {
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        QSignalSpy rejected(&server, &OptimizerServer::clientRejected);
        Worker good(workerSettings(server.port()), makeCalculator);
        good.start();
        QTRY_COMPARE(server.workerCount(), 1);
        // wrong token
        FakeWorker wrongToken(server.port(), "not-the-secret", 1);
        // a well-sized frame of garbage, a huge length prefix, silence
        QTcpSocket garbage, oversized, silent;
        for (QTcpSocket* s : {&garbage, &oversized, &silent})
            s->connectToHost(QHostAddress::LocalHost, server.port());
        for (QTcpSocket* s : {&garbage, &oversized, &silent})
            QVERIFY(s->waitForConnected(10000));
        garbage.write(lengthPrefix(12) + "hello world!");
        // (100 KiB is fine after authentication, too much before)
        oversized.write(lengthPrefix(100 * 1024) + "xxxx");
        // a Worker with the wrong token gives up (retrying would not help)
        WorkerSettings wrong = workerSettings(server.port());
        wrong.secret = "guess";
        Worker intruder(wrong, makeCalculator);
        QSignalSpy intruderFailed(&intruder, &Worker::failed);
        intruder.start();
        QTRY_COMPARE_WITH_TIMEOUT(server.stats().clientsRejected, qint64(5), 20000);
        QVERIFY(wrongToken.refusedByServer);
        QVERIFY(!wrongToken.welcomed);
        QTRY_VERIFY(wrongToken.closed);
        for (QTcpSocket* s : {&garbage, &oversized, &silent})
            QTRY_COMPARE(s->state(), QAbstractSocket::UnconnectedState);
        QTRY_COMPARE(intruderFailed.count(), 1);
        QVERIFY(intruderFailed.first().at(0).toString().contains(QStringLiteral("refused")));
        QCOMPARE(rejected.count(), 5);
        // the good worker is still there and does the whole run
        QCOMPARE(server.workerCount(), 1);
        auto optimizer = makeRun();
        serveOptimization(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(good.resultsSent(), optimizer->evaluations());
    }

    void mismatchedSecretsNeverConnect() {
        ServerSettings settings;
        settings.secret.clear();
        OptimizerServer server(kConfig, settings);
        server.listen();
        // a worker with a secret and a server without one: no connection is made
        Worker worker(workerSettings(server.port()), makeCalculator);
        QSignalSpy failed(&worker, &Worker::failed);
        worker.start();
        QTRY_COMPARE(failed.count(), 1);
        QCOMPARE(server.workerCount(), 0);
    }

    void unusableConfigStopsTheWorker() {
        OptimizerServer server("something else", serverSettings());
        server.listen();
        Worker worker(workerSettings(server.port()), makeCalculator);
        QSignalSpy failed(&worker, &Worker::failed);
        worker.start();
        QTRY_COMPARE(failed.count(), 1);
        QVERIFY(failed.first().at(0).toString().contains(QStringLiteral("unknown config")));
    }

    void observerReceivesEveryRow() {
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        Worker worker(workerSettings(server.port(), 2), makeCalculator);
        worker.start();
        ObserverSettings os;
        os.port = server.port();
        os.secret = kSecret;
        ObserverClient observer(os);
        QSignalSpy connected(&observer, &ObserverClient::connected);
        QSignalSpy rows(&observer, &ObserverClient::rowReceived);
        QSignalSpy finished(&observer, &ObserverClient::runFinished);
        observer.connectToServer();
        QTRY_COMPARE(connected.count(), 1);
        QCOMPARE(observer.config(), kConfig);
        auto optimizer = makeRun();
        const optim::RunResult r = serveOptimization(*optimizer, server);
        QTRY_COMPARE(finished.count(), 1);
        QCOMPARE(observer.rows().size(), optimizer->log().size());
        QVERIFY(!optimizer->log().empty());
        for (size_t i = 0; i < observer.rows().size(); ++i)
            QVERIFY(observer.rows()[i] == optimizer->log()[i]);
        QCOMPARE(rows.count(), static_cast<int>(optimizer->log().size()));
        const RunSummary summary = finished.first().at(0).value<RunSummary>();
        QCOMPARE(summary.evaluations, r.evaluations);
        QCOMPARE(summary.bestValue, r.bestValue);
        QCOMPARE(summary.stopReason, r.stopReason);
        QCOMPARE(server.stats().observersJoined, qint64(1));
    }

    void observerWithWrongSecretFails() {
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        ObserverSettings os;
        os.port = server.port();
        os.secret = "nope";
        ObserverClient observer(os);
        QSignalSpy failed(&observer, &ObserverClient::failed);
        observer.connectToServer();
        QTRY_COMPARE(failed.count(), 1);
        QVERIFY(!observer.isConnected());
    }

    void noSecretOnlyOnLoopback() {
        ServerSettings settings;
        settings.bindAddress = QHostAddress::AnyIPv4;
        OptimizerServer server(kConfig, settings);
        QVERIFY_EXCEPTION_THROWN(server.listen(), Error);
    }
};

QTEST_GUILESS_MAIN(TestOptimizerServer)
#include "test_optimizer_server.moc"
