// OptimizerServer, Worker and ObserverClient on loopback (the clients in the test's thread,
// the run driven from a thread of its own, the server in its network thread): the run over the
// network equals the serial run; lost workers, time-outs, forged, repeated or false results,
// hoarding and bad clients change nothing; observers see every row.
#include "core/net/observer_client.h"
#include "core/net/optimizer_server.h"
#include "core/net/worker.h"
#include "core/optim/factory.h"
#include "core/optim/run.h"
#include "core/optim/test_functions.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"

#include <QSignalSpy>
#include <QTcpServer>
#include <QtEndian>
#include <QtTest>
#include <future>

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

// The served run, driven from a thread of its own while this thread serves the clients that
// live here (workers, fakes, proxies, observers): the driver never serves them.
optim::RunResult serve(optim::Optimizer& optimizer, OptimizerServer& server) {
    auto run = std::async(std::launch::async, [&] { return serveOptimization(optimizer, server); });
    while (run.wait_for(std::chrono::milliseconds(0)) != std::future_status::ready)
        QTest::qWait(1);
    QCoreApplication::processEvents();  // (the server's last signals)
    return run.get();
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

    FakeWorker(quint16 port, const QByteArray& secret, int threads,
               const QString& name = QStringLiteral("fake")) {
        auto* socket = new QTcpSocket();
        connection = new Connection(socket, kDefaultMaxFrameBytes, this);
        connect(connection, &Connection::closed, this, [this] { closed = true; });
        connect(connection, &Connection::messageReceived, this, [=](const Message& m) {
            if (m.type == MessageType::ServerHello) {
                const QByteArray nonce = makeNonce();
                connection->send(hello(Role::Worker, nonce,
                                       clientProof(secret, Role::Worker, m.nonce, nonce), threads,
                                       name, QByteArray()));
                connection->startSealing(sessionKeys(secret, m.nonce, nonce, false));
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

// A man in the middle: forwards one connection between a client and the server, and does
// something to the client's frame number `index` (0 is the clear Hello, then sealed frames)
// or, with toClient, to the server's; later connections pass untouched. Records what the
// server sent.
class TamperingProxy : public QObject {
public:
    enum class Action { Flip, Replay, Drop, Reorder };
    QByteArray fromServer;
    bool tampered = false;

    TamperingProxy(quint16 serverPort, Action action, int index, bool toClient = false)
        : serverPort_(serverPort), action_(action), index_(index), toClient_(toClient) {
        listener_.listen(QHostAddress::LocalHost, 0);
        connect(&listener_, &QTcpServer::newConnection, this, [this] { accept(); });
    }
    quint16 port() const { return listener_.serverPort(); }

private:
    struct Pipe {
        QByteArray buffer;
        int frames = 0;
        QByteArray held;  // Reorder: the frame sent after the next one
    };

    void accept() {
        while (QTcpSocket* client = listener_.nextPendingConnection()) {
            auto* server = new QTcpSocket(client);
            const bool first = connections_++ == 0;
            auto up = std::make_shared<Pipe>(), down = std::make_shared<Pipe>();
            server->connectToHost(QHostAddress::LocalHost, serverPort_);
            connect(client, &QTcpSocket::readyRead, this,
                    [=] { forward(*up, client->readAll(), server, first && !toClient_); });
            connect(server, &QTcpSocket::readyRead, this, [=] {
                const QByteArray bytes = server->readAll();
                fromServer += bytes;
                forward(*down, bytes, client, first && toClient_);
            });
            connect(client, &QTcpSocket::disconnected, server, &QTcpSocket::disconnectFromHost);
            connect(server, &QTcpSocket::disconnected, client, &QTcpSocket::disconnectFromHost);
        }
    }

    // splits the stream into frames and passes them on, tampering with one
    void forward(Pipe& pipe, const QByteArray& bytes, QTcpSocket* to, bool tamper) {
        if (!tamper) {
            to->write(bytes);
            return;
        }
        pipe.buffer += bytes;
        while (pipe.buffer.size() >= 4) {
            const quint32 length = qFromBigEndian<quint32>(pipe.buffer.constData());
            if (static_cast<quint32>(pipe.buffer.size()) < 4 + length)
                return;
            QByteArray frame = pipe.buffer.left(4 + static_cast<int>(length));
            pipe.buffer.remove(0, frame.size());
            const int n = pipe.frames++;
            if (n == index_) {
                tampered = true;
                switch (action_) {
                    case Action::Flip:
                        frame[frame.size() - 20] = static_cast<char>(frame[frame.size() - 20] ^ 1);
                        break;
                    case Action::Replay:
                        to->write(frame);
                        break;
                    case Action::Drop:
                        continue;
                    case Action::Reorder:
                        pipe.held = frame;
                        continue;
                }
            }
            to->write(frame);
            if (!pipe.held.isEmpty() && n == index_ + 1) {
                to->write(pipe.held);
                pipe.held.clear();
            }
        }
    }

    QTcpServer listener_;
    quint16 serverPort_;
    Action action_;
    int index_;
    bool toClient_;
    int connections_ = 0;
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
        serve(*optimizer, server);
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

    void theDriverNeverRunsANestedEventLoop() {
        // the run driven from this thread, the worker in a thread of its own
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        QSignalSpy joined(&server, &OptimizerServer::clientJoined);
        QThread workerThread;
        QObject inWorkerThread;
        inWorkerThread.moveToThread(&workerThread);
        workerThread.start();
        Worker* worker = nullptr;
        QMetaObject::invokeMethod(
            &inWorkerThread,
            [&] {
                WorkerSettings ws = workerSettings(server.port(), 2);
                ws.name = QStringLiteral("threaded");
                worker = new Worker(ws, makeCalculator);
                worker->start();
            },
            Qt::BlockingQueuedConnection);
        // an event of this thread posted before the run waits for this thread's event loop
        bool ranDuringTheRun = false;
        QObject here;
        QMetaObject::invokeMethod(
            &here, [&] { ranDuringTheRun = true; }, Qt::QueuedConnection);
        auto optimizer = makeRun();
        serveOptimization(*optimizer, server);
        QVERIFY(!ranDuringTheRun);
        compareRuns(*reference, *optimizer);
        // the server's signals still came, in this thread, from collect()
        QCOMPARE(joined.count(), 1);
        QCOMPARE(joined.first().at(0).toString(), QStringLiteral("threaded"));
        int sent = 0;
        QMetaObject::invokeMethod(
            &inWorkerThread,
            [&] {
                sent = static_cast<int>(worker->resultsSent());
                delete worker;
            },
            Qt::BlockingQueuedConnection);
        workerThread.quit();
        workerThread.wait();
        QCOMPARE(sent, optimizer->evaluations());
        QCoreApplication::processEvents();
        QVERIFY(ranDuringTheRun);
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
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QVERIFY(server.stats().jobsLocal > 0);
        QCOMPARE(server.stats().jobsLocal + worker.resultsSent(), optimizer->evaluations());
    }

    void lostWorkerJobsAreRequeued() {
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        QSignalSpy left(&server, &OptimizerServer::clientLeft);
        // a worker that dies on its first job (a new worker holds one job at first)
        FakeWorker dying(server.port(), kSecret, 2);
        dying.onJob = [](FakeWorker& w, const Message&) {
            w.connection->abort(QStringLiteral("crash"));
        };
        QTRY_VERIFY(dying.welcomed);
        Worker good(workerSettings(server.port()), makeCalculator);
        auto optimizer = makeRun();
        // the dying worker is the only one when the first batch comes
        QTimer::singleShot(0, &good, &Worker::start);
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(dying.jobs.size(), size_t(1));
        QCOMPARE(server.stats().workersLost, qint64(1));
        QCOMPARE(server.stats().jobsRequeued, qint64(1));
        QVERIFY(left.count() >= 1);
        QCOMPARE(left.first().at(2).toInt(), 1);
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
        // a worker that takes one job and sits on it (answering heartbeats)
        FakeWorker stuck(server.port(), kSecret, 1);
        QTRY_VERIFY(stuck.welcomed);
        Worker good(workerSettings(server.port()), makeCalculator);
        QTimer::singleShot(0, &good, &Worker::start);
        auto optimizer = makeRun();
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QVERIFY(timedOut.count() >= 1);
        QVERIFY(server.stats().jobsRequeued >= 1);
        // it held one job only, and still does
        QCOMPARE(stuck.jobs.size(), size_t(1));
    }

    void resultsForJobsNotGivenEndTheConnection_data() {
        QTest::addColumn<bool>("repeat");
        QTest::newRow("a job id it was never sent") << false;
        QTest::newRow("its own job, answered twice") << true;
    }
    void resultsForJobsNotGivenEndTheConnection() {
        QFETCH(bool, repeat);
        const auto reference = serialRun();
        OptimizerServer server(kConfig, serverSettings());
        server.listen();
        QSignalSpy left(&server, &OptimizerServer::clientLeft);
        // a forger: a result for the next id (ids are predictable), or its own job twice
        FakeWorker forger(server.port(), kSecret, 4);
        auto calculator = makeCalculator(kConfig);
        forger.onJob = [&](FakeWorker& w, const Message& m) {
            const optim::Evaluation e = optim::evaluateSafely(*calculator, m.x);
            w.connection->send(result({m.id, e}));
            w.connection->send(
                result({repeat ? m.id : m.id + 1000000, optim::Evaluation::success(-1e300)}));
        };
        QTRY_VERIFY(forger.welcomed);
        Worker good(workerSettings(server.port()), makeCalculator);
        QTimer::singleShot(0, &good, &Worker::start);
        auto optimizer = makeRun();
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QVERIFY(optimizer->bestValue() > -1e300);
        QCOMPARE(server.stats().resultsRejected, qint64(1));
        QVERIFY(forger.closed);
        QVERIFY(left.count() >= 1);
        QVERIFY2(left.first().at(1).toString().contains(QStringLiteral("which it was not given")),
                 qPrintable(left.first().at(1).toString()));
    }

    void aHoardingWorkerGetsOneJobAndStallsNothing() {
        const auto reference = serialRun();
        ServerSettings settings = serverSettings();
        settings.minSpeculationMs = 50;
        settings.housekeepingMs = 10;
        OptimizerServer server(kConfig, settings);
        server.listen();
        // announces 4096 threads, answers heartbeats, never a job
        FakeWorker hoarder(server.port(), kSecret, 4096);
        QTRY_VERIFY(hoarder.welcomed);
        Worker good(workerSettings(server.port(), 2), makeCalculator);
        QTimer::singleShot(0, &good, &Worker::start);
        auto optimizer = makeRun();
        QElapsedTimer t;
        t.start();
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(hoarder.jobs.size(), size_t(1));
        QVERIFY(server.stats().jobsSpeculated >= 1);
        QCOMPARE(good.resultsSent(), optimizer->evaluations());
        // far from the 10-minute job time-out (a generous bound for a loaded machine)
        QVERIFY2(t.elapsed() < 60000, qPrintable(QString::number(t.elapsed())));
    }

    void aLyingWorkerIsBannedAndTheRunEqualsTheLocalOne_data() {
        QTest::addColumn<double>("factor");
        QTest::newRow("better values") << 0.5;
        QTest::newRow("slightly off") << (1.0 + 1e-15);
    }
    void aLyingWorkerIsBannedAndTheRunEqualsTheLocalOne() {
        QFETCH(double, factor);
        const auto reference = serialRun();
        ServerSettings settings = serverSettings();
        settings.verifyFraction = 0.1;
        OptimizerServer server(kConfig, settings);
        auto checker = makeCalculator(kConfig);
        server.setLocalEvaluator(std::make_unique<optim::SerialEvaluator>(*checker), 1, false);
        server.listen();
        QSignalSpy banned(&server, &OptimizerServer::workerBanned);
        // a liar with plenty of threads, answering every job at once
        FakeWorker liar(server.port(), kSecret, 8, QStringLiteral("liar"));
        auto calculator = makeCalculator(kConfig);
        liar.onJob = [&](FakeWorker& w, const Message& m) {
            optim::Evaluation e = optim::evaluateSafely(*calculator, m.x);
            e.value *= factor;
            w.connection->send(result({m.id, e}));
        };
        QTRY_VERIFY(liar.welcomed);
        Worker good(workerSettings(server.port()), makeCalculator);
        QTimer::singleShot(0, &good, &Worker::start);
        auto optimizer = makeRun();
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(server.stats().workersBanned, qint64(1));
        QCOMPARE(banned.count(), 1);
        QCOMPARE(banned.first().at(0).toString(), QStringLiteral("liar"));
        QVERIFY(liar.closed);
        QVERIFY(server.stats().resultsChecked >= 1);
    }

    void aBannedWorkerCannotComeBack() {
        ServerSettings settings = serverSettings();
        settings.verifyFraction = 1.0;
        OptimizerServer server(kConfig, settings);
        auto checker = makeCalculator(kConfig);
        server.setLocalEvaluator(std::make_unique<optim::SerialEvaluator>(*checker), 1, false);
        server.listen();
        FakeWorker liar(server.port(), kSecret, 1, QStringLiteral("liar"));
        liar.onJob = [](FakeWorker& w, const Message& m) {
            w.connection->send(result({m.id, optim::Evaluation::success(0.0)}));
        };
        QTRY_VERIFY(liar.welcomed);
        auto optimizer = makeRun();
        server.submit(optimizer->ask());
        // (the server runs the checks in its own thread; this one serves the liar)
        for (int i = 0; i < 1000 && !liar.closed; ++i) {
            server.collect(0);
            QTest::qWait(10);
        }
        QVERIFY(liar.closed);
        QCOMPARE(server.stats().workersBanned, qint64(1));
        FakeWorker again(server.port(), kSecret, 1, QStringLiteral("liar"));
        QTRY_VERIFY(again.closed);
        QVERIFY(again.refusedByServer);
        QVERIFY(!again.welcomed);
    }

    void honestWorkersPassTheirProbation() {
        const auto reference = serialRun();
        ServerSettings settings = serverSettings();
        settings.verifyFraction = 0.25;
        settings.probationResults = 3;
        OptimizerServer server(kConfig, settings);
        auto checker = makeCalculator(kConfig);
        server.setLocalEvaluator(std::make_unique<optim::SerialEvaluator>(*checker), 1, false);
        server.listen();
        Worker a(workerSettings(server.port(), 2), makeCalculator);
        Worker b(workerSettings(server.port(), 2), makeCalculator);
        a.start();
        b.start();
        auto optimizer = makeRun();
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QCOMPARE(server.stats().workersBanned, qint64(0));
        QCOMPARE(a.resultsSent() + b.resultsSent(), optimizer->evaluations());
        // every result during the probation, then about a quarter: far from all of them
        QVERIFY(server.stats().resultsChecked >= 3);
        QVERIFY2(server.stats().resultsChecked < optimizer->evaluations(),
                 qPrintable(QString::number(server.stats().resultsChecked)));
    }

    void tamperedFramesEndTheConnection_data() {
        QTest::addColumn<int>("action");
        QTest::addColumn<bool>("toClient");
        using A = TamperingProxy::Action;
        QTest::newRow("a result with a flipped bit") << int(A::Flip) << false;
        QTest::newRow("a replayed frame") << int(A::Replay) << false;
        QTest::newRow("a dropped frame") << int(A::Drop) << false;
        QTest::newRow("two frames swapped") << int(A::Reorder) << false;
        QTest::newRow("a job with a flipped bit") << int(A::Flip) << true;
    }
    void tamperedFramesEndTheConnection() {
        QFETCH(int, action);
        QFETCH(bool, toClient);
        const auto reference = serialRun();
        ServerSettings settings = serverSettings();
        settings.heartbeatMs = 50;  // (pongs keep the worker's frames coming)
        OptimizerServer server(kConfig, settings);
        server.listen();
        QSignalSpy left(&server, &OptimizerServer::clientLeft);
        // the worker reaches the server through the proxy only; its second frame (the first
        // after the Hello, sealed) from the worker, or the server's second job, is tampered with
        TamperingProxy proxy(server.port(), static_cast<TamperingProxy::Action>(action),
                             toClient ? 3 : 1, toClient);
        WorkerSettings ws = workerSettings(proxy.port());
        ws.reconnectMinMs = 10;
        Worker worker(ws, makeCalculator);
        worker.start();
        auto optimizer = makeRun();
        serve(*optimizer, server);
        compareRuns(*reference, *optimizer);
        QVERIFY(proxy.tampered);
        // the tampered connection ended, then the worker came back and did the run
        QVERIFY(left.count() >= 1 || toClient);
        if (!toClient)
            QVERIFY2(
                left.first().at(1).toString().contains(QStringLiteral("failed authentication")),
                qPrintable(left.first().at(1).toString()));
        QVERIFY(worker.resultsSent() >= optimizer->evaluations());
        // the config never went through in clear
        QVERIFY(!proxy.fromServer.isEmpty());
        QVERIFY(!proxy.fromServer.contains(kConfig));
    }

    void verificationNeedsALocalEvaluator() {
        ServerSettings settings = serverSettings();
        settings.verifyFraction = 0.1;
        OptimizerServer server(kConfig, settings);
        QVERIFY_EXCEPTION_THROWN(server.listen(), Error);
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
        serve(*optimizer, server);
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
        QVERIFY(observer.limits() == RunLimits());
        auto optimizer = makeRun();
        const optim::RunResult r = serve(*optimizer, server);
        QTRY_COMPARE(finished.count(), 1);
        // the run's limits came once it started: no iteration limit, 160 evaluations
        QVERIFY(observer.limits() == (RunLimits{0, 160}));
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
