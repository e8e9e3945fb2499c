// `roombots serve` and `roombots work` as a user runs them, on loopback: the result equals
// `roombots optimize` with the same config and seed, whatever the workers and their failures
// (a worker killed mid-run, bad clients, the server killed and resumed from its checkpoint).
#include "core/net/protocol.h"

#include <signal.h>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTcpSocket>
#include <QTemporaryDir>
#include <QtEndian>
#include <QtTest>

using namespace roombots;

namespace {

constexpr int kSafetyMs = 120000;  // a safety net, never a timed assertion

// a copy of configs/single.xml simulating 2 s
QString shortConfig(const QTemporaryDir& dir) {
    QFile in(QStringLiteral(ROOMBOTS_CONFIGS_DIR "/single.xml"));
    in.open(QIODevice::ReadOnly);
    QByteArray text = in.readAll();
    const int at = text.indexOf("duration=\"");
    const int end = text.indexOf('"', at + 10);
    text.replace(at, end - at + 1, QByteArray("duration=\"2\""));
    const QString path = dir.filePath(QStringLiteral("single.xml"));
    QFile out(path);
    out.open(QIODevice::WriteOnly);
    out.write(text);
    return path;
}

QString writeFile(const QTemporaryDir& dir, const char* name, const QByteArray& content) {
    const QString path = dir.filePath(QLatin1String(name));
    QFile f(path);
    f.open(QIODevice::WriteOnly);
    f.write(content);
    return path;
}

// the optimizer arguments every run of a test shares
QStringList runArgs(int iterations) {
    return {QStringLiteral("--set"),        QStringLiteral("swarm_size=6"),
            QStringLiteral("--iterations"), QString::number(iterations),
            QStringLiteral("--seed"),       QStringLiteral("5"),
            QStringLiteral("--json")};
}

// the JSON result without the wall time
QJsonObject resultOf(const QByteArray& out) {
    QJsonObject o = QJsonDocument::fromJson(out).object();
    o.remove(QStringLiteral("wall_time"));
    return o;
}

QJsonObject optimizeLocally(const QString& config, int iterations, const QStringList& extra = {}) {
    QProcess p;
    p.start(QStringLiteral(ROOMBOTS_CLI),
            QStringList{QStringLiteral("optimize"), config, QStringLiteral("--threads"),
                        QStringLiteral("1")} +
                runArgs(iterations) + extra);
    p.waitForFinished(kSafetyMs);
    return resultOf(p.readAllStandardOutput());
}

// a running roombots process whose stderr is read as it comes
struct Cli {
    QProcess process;
    QString err;

    void start(const QStringList& args) {
        process.setReadChannel(QProcess::StandardError);
        process.start(QStringLiteral(ROOMBOTS_CLI), args);
    }
    // reads stderr until pattern matches (or the safety net); returns the match
    QRegularExpressionMatch waitFor(const QString& pattern) {
        const QRegularExpression re(pattern);
        QElapsedTimer t;
        t.start();
        for (;;) {
            err += QString::fromUtf8(process.readAllStandardError());
            const QRegularExpressionMatch m = re.match(err);
            if (m.hasMatch() || t.elapsed() > kSafetyMs || process.state() == QProcess::NotRunning)
                return m;
            process.waitForReadyRead(1000);
        }
    }
    bool finish() {
        const bool done = process.waitForFinished(kSafetyMs);
        err += QString::fromUtf8(process.readAllStandardError());
        return done && process.exitStatus() == QProcess::NormalExit;
    }
    void signal(int sig) { ::kill(static_cast<pid_t>(process.processId()), sig); }
};

// serve with --port 0; returns the port it printed
quint16 startServer(Cli& server, const QStringList& args) {
    server.start(QStringList{QStringLiteral("serve")} + args +
                 QStringList{QStringLiteral("--port"), QStringLiteral("0")});
    const QRegularExpressionMatch m =
        server.waitFor(QStringLiteral("listening on 127\\.0\\.0\\.1:(\\d+)"));
    return m.hasMatch() ? static_cast<quint16>(m.captured(1).toUInt()) : 0;
}

void startWorker(Cli& worker, quint16 port, const QStringList& extra = {}) {
    worker.start(QStringList{QStringLiteral("work"), QStringLiteral("127.0.0.1:%1").arg(port),
                             QStringLiteral("--threads"), QStringLiteral("1")} +
                 extra);
}

// the pattern of the server's line announcing a worker by its process id
QString joined(const Cli& worker) {
    return QStringLiteral(":%1 joined").arg(worker.process.processId());
}

// one frame read with a blocking socket
std::optional<net::Message> readFrame(QTcpSocket& s) {
    while (s.bytesAvailable() < 4)
        if (!s.waitForReadyRead(kSafetyMs))
            return std::nullopt;
    const QByteArray prefix = s.read(4);
    const quint32 n = qFromBigEndian<quint32>(prefix.constData());
    QByteArray payload;
    while (payload.size() < static_cast<int>(n)) {
        if (s.bytesAvailable() == 0 && !s.waitForReadyRead(kSafetyMs))
            return std::nullopt;
        payload += s.read(n - payload.size());
    }
    return net::decodePayload(payload, nullptr);
}

QByteArray lengthPrefix(quint32 n) {
    QByteArray b(4, Qt::Uninitialized);
    qToBigEndian<quint32>(n, b.data());
    return b;
}

// true when the server closed the connection
bool droppedByServer(QTcpSocket& s) {
    if (s.state() == QAbstractSocket::UnconnectedState)
        return true;
    QElapsedTimer t;
    t.start();
    while (s.state() != QAbstractSocket::UnconnectedState && t.elapsed() < kSafetyMs) {
        s.readAll();
        s.waitForReadyRead(200);
    }
    return s.state() == QAbstractSocket::UnconnectedState;
}

}  // namespace

class TestCliNet : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void twoWorkersGiveTheLocalResult() {
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        const QJsonObject local = optimizeLocally(config, 3);
        QCOMPARE(local.value(QStringLiteral("evaluations")).toInt(), 18);
        Cli server, a, b;
        const QString best = dir.filePath(QStringLiteral("best.xml"));
        const quint16 port =
            startServer(server, QStringList{config, QStringLiteral("--output"), best} + runArgs(3));
        QVERIFY(port != 0);
        startWorker(a, port);
        startWorker(b, port);
        QVERIFY(server.finish());
        QCOMPARE(server.process.exitCode(), 0);
        QCOMPARE(resultOf(server.process.readAllStandardOutput()), local);
        QVERIFY(server.err.contains(QStringLiteral("iteration 3")));
        QVERIFY(QFile::exists(best));
        // both workers stop when the run is over
        QVERIFY(a.finish());
        QVERIFY(b.finish());
        QCOMPARE(a.process.exitCode(), 0);
        QCOMPARE(b.process.exitCode(), 0);
    }

    // in MuJoCo: the workers simulate in the engine the server's problem names, and the run is
    // the local one
    void mujocoWorkersGiveTheLocalResult() {
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        const QStringList engine{QStringLiteral("--engine"), QStringLiteral("mujoco")};
        const QJsonObject local = optimizeLocally(config, 2, engine);
        QCOMPARE(local.value(QStringLiteral("evaluations")).toInt(), 12);
        QVERIFY(local.value(QStringLiteral("best_objective")) !=
                optimizeLocally(config, 2).value(QStringLiteral("best_objective")));
        Cli server, a;
        const quint16 port = startServer(server, QStringList{config} + runArgs(2) + engine);
        QVERIFY(port != 0);
        startWorker(a, port);
        QVERIFY(server.finish());
        QCOMPARE(server.process.exitCode(), 0);
        QCOMPARE(resultOf(server.process.readAllStandardOutput()), local);
        QVERIFY(a.finish());
    }

    // roombots learn --serve: the robot made ready here, learned by a worker; the same gait as
    // learned locally
    void learnWithAWorkerGivesTheLocalGait() {
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        const QStringList args{QStringLiteral("learn"),      config,
                               QStringLiteral("--budget"),   QStringLiteral("12"),
                               QStringLiteral("--duration"), QStringLiteral("2"),
                               QStringLiteral("--threads"),  QStringLiteral("1"),
                               QStringLiteral("--json")};
        QProcess local;
        local.start(
            QStringLiteral(ROOMBOTS_CLI),
            args + QStringList{QStringLiteral("-o"), dir.filePath(QStringLiteral("a.xml"))});
        QVERIFY(local.waitForFinished(kSafetyMs));
        QCOMPARE(local.exitCode(), 0);
        QJsonObject expected = resultOf(local.readAllStandardOutput());
        Cli server, a;
        server.start(args + QStringList{QStringLiteral("-o"), dir.filePath(QStringLiteral("b.xml")),
                                        QStringLiteral("--serve"), QStringLiteral("--port"),
                                        QStringLiteral("0")});
        const QRegularExpressionMatch m =
            server.waitFor(QStringLiteral("listening on 127\\.0\\.0\\.1:(\\d+)"));
        QVERIFY(m.hasMatch());
        startWorker(a, static_cast<quint16>(m.captured(1).toUInt()));
        QVERIFY(server.finish());
        QCOMPARE(server.process.exitCode(), 0);
        QJsonObject got = resultOf(server.process.readAllStandardOutput());
        QVERIFY(server.err.contains(QStringLiteral("joined")));
        for (QJsonObject* o : {&expected, &got})
            o->remove(QStringLiteral("output"));
        QCOMPARE(got, expected);
        QVERIFY(a.finish());
        // network options without --serve: said
        QProcess bad;
        bad.start(QStringLiteral(ROOMBOTS_CLI),
                  QStringList{QStringLiteral("learn"), config, QStringLiteral("--port"),
                              QStringLiteral("7000")});
        QVERIFY(bad.waitForFinished(kSafetyMs));
        QCOMPARE(bad.exitCode(), 2);
        QVERIFY(bad.readAllStandardError().contains("--port applies to --serve only"));
    }

    void killedWorkerJobsRunElsewhere() {
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        const QJsonObject local = optimizeLocally(config, 10);
        Cli server, a, b;
        const quint16 port = startServer(
            server, QStringList{config, QStringLiteral("--peer-timeout"), QStringLiteral("600")} +
                        runArgs(10));
        QVERIFY(port != 0);
        // a joins and freezes holding a job: the run cannot complete without that job
        startWorker(a, port);
        QVERIFY(server.waitFor(joined(a)).hasMatch());
        a.signal(SIGSTOP);
        const qint64 pidA = a.process.processId();
        startWorker(b, port);
        QVERIFY(server.waitFor(joined(b)).hasMatch());
        // a dies mid-job
        a.process.kill();
        a.process.waitForFinished(kSafetyMs);
        QVERIFY(
            server
                .waitFor(QStringLiteral(":%1 left \\([^\n]*\\); 1 job\\(s\\) re-queued").arg(pidA))
                .hasMatch());
        QVERIFY(server.finish());
        QCOMPARE(server.process.exitCode(), 0);
        QCOMPARE(resultOf(server.process.readAllStandardOutput()), local);
        QVERIFY(b.finish());
        QCOMPARE(b.process.exitCode(), 0);
    }

    void badClientsAreDroppedWhileTheRunGoesOn() {
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        const QString token = writeFile(dir, "token", "the-lab-secret\n");
        const QString wrong = writeFile(dir, "wrong", "a-guess\n");
        const QJsonObject local = optimizeLocally(config, 3);
        Cli server, a, b, intruder;
        const quint16 port = startServer(
            server, QStringList{config, QStringLiteral("--token-file"), token,
                                QStringLiteral("--handshake-timeout"), QStringLiteral("1")} +
                        runArgs(3));
        QVERIFY(port != 0);
        // a good worker joins and is frozen while the bad clients come
        startWorker(a, port, {QStringLiteral("--token-file"), token});
        QVERIFY(server.waitFor(joined(a)).hasMatch());
        a.signal(SIGSTOP);
        // a client proving a wrong secret is refused
        QTcpSocket wrongToken;
        wrongToken.connectToHost(QHostAddress::LocalHost, port);
        QVERIFY(wrongToken.waitForConnected(kSafetyMs));
        const std::optional<net::Message> challenge = readFrame(wrongToken);
        QVERIFY(challenge && challenge->type == net::MessageType::ServerHello);
        const QByteArray nonce = net::makeNonce();
        wrongToken.write(net::encodeFrame(net::hello(
            net::Role::Worker, nonce,
            net::clientProof("a-guess", net::Role::Worker, challenge->nonce, nonce), 1, "x", "")));
        const std::optional<net::Message> answer = readFrame(wrongToken);
        QVERIFY(answer && answer->type == net::MessageType::Refused);
        QVERIFY(droppedByServer(wrongToken));
        // malformed frames, an oversized length prefix, silence
        QTcpSocket garbage, oversized, silent;
        for (QTcpSocket* s : {&garbage, &oversized, &silent}) {
            s->connectToHost(QHostAddress::LocalHost, port);
            QVERIFY(s->waitForConnected(kSafetyMs));
        }
        garbage.write(lengthPrefix(16) + "0123456789abcdef");
        oversized.write(lengthPrefix(0xfffffff0));
        for (QTcpSocket* s : {&garbage, &oversized, &silent})
            QVERIFY(droppedByServer(*s));
        // a worker with the wrong token gives up with exit code 1
        startWorker(intruder, port, {QStringLiteral("--token-file"), wrong});
        QVERIFY(intruder.finish());
        QCOMPARE(intruder.process.exitCode(), 1);
        QVERIFY(intruder.err.contains(QStringLiteral("authentication failed")));
        QVERIFY(server.waitFor(QStringLiteral("(?s)(dropped.*){5}")).hasMatch());
        // the good workers finish the run, with the local result
        a.signal(SIGCONT);
        startWorker(b, port, {QStringLiteral("--token-file"), token});
        QVERIFY(server.finish());
        QCOMPARE(server.process.exitCode(), 0);
        QCOMPARE(resultOf(server.process.readAllStandardOutput()), local);
        QVERIFY(!server.err.contains(QStringLiteral("re-queued")));
        QVERIFY(a.finish());
        QVERIFY(b.finish());
        QCOMPARE(a.process.exitCode(), 0);
        QCOMPARE(b.process.exitCode(), 0);
    }

    void restartedServerResumesFromItsCheckpoint() {
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        const QString checkpoint = dir.filePath(QStringLiteral("run.ckpt"));
        const QJsonObject local = optimizeLocally(config, 30);
        Cli first, worker;
        const quint16 port = startServer(
            first, QStringList{config, QStringLiteral("--checkpoint"), checkpoint} + runArgs(30));
        QVERIFY(port != 0);
        startWorker(worker, port);
        // after the first iteration (its checkpoint is written before the line), freeze the
        // worker so the run cannot end, and kill the server
        QVERIFY(first.waitFor(QStringLiteral("iteration \\d+ ")).hasMatch());
        worker.signal(SIGSTOP);
        first.process.kill();
        first.process.waitForFinished(kSafetyMs);
        QVERIFY(!first.err.contains(QStringLiteral("iteration 30 ")));
        QVERIFY(QFile::exists(checkpoint));
        // a new server on the same port resumes; the worker comes back by itself
        Cli second;
        second.start(QStringList{QStringLiteral("serve"), config, QStringLiteral("--port"),
                                 QString::number(port), QStringLiteral("--resume"), checkpoint,
                                 QStringLiteral("--checkpoint"), checkpoint} +
                     runArgs(30));
        QVERIFY(second.waitFor(QStringLiteral("listening on")).hasMatch());
        worker.signal(SIGCONT);
        QVERIFY(second.finish());
        QCOMPARE(second.process.exitCode(), 0);
        QCOMPARE(resultOf(second.process.readAllStandardOutput()), local);
        QVERIFY(second.err.contains(QStringLiteral("joined")));
        // it went on from the checkpoint: its first row is not the first iteration
        QVERIFY(second.err.contains(QStringLiteral("iteration ")));
        QVERIFY(!second.err.contains(QRegularExpression(QStringLiteral("(^|\\n)iteration 1 "))));
        QVERIFY(worker.finish());
        QCOMPARE(worker.process.exitCode(), 0);
    }

    void argumentErrors() {
        QProcess p;
        p.start(QStringLiteral(ROOMBOTS_CLI), {QStringLiteral("work"), QStringLiteral("nohost")});
        QVERIFY(p.waitForFinished(kSafetyMs));
        QCOMPARE(p.exitCode(), 2);
        QVERIFY(p.readAllStandardError().contains("HOST:PORT"));
        QTemporaryDir dir;
        const QString config = shortConfig(dir);
        // no token given: this user's is made, private, and used (never the empty key)
        {
            QProcess server;
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            const QString token = dir.filePath(QStringLiteral("user/token"));
            env.insert(QStringLiteral("ROOMBOTS_TOKEN_FILE"), token);
            server.setProcessEnvironment(env);
            server.start(
                QStringLiteral(ROOMBOTS_CLI),
                {QStringLiteral("serve"), config, QStringLiteral("--bind"),
                 QStringLiteral("0.0.0.0"), QStringLiteral("--port"), QStringLiteral("0")});
            QByteArray err;
            QElapsedTimer t;
            t.start();
            while (!err.contains("listening on") && t.elapsed() < kSafetyMs &&
                   server.state() != QProcess::NotRunning) {
                server.waitForReadyRead(100);
                err += server.readAllStandardError();
            }
            QVERIFY2(err.contains("made now"), err.constData());
            QVERIFY2(err.contains(token.toUtf8()), err.constData());
            server.kill();
            server.waitForFinished(kSafetyMs);
            QVERIFY(QFileInfo(token).size() >= 64);
            QCOMPARE(int(QFileInfo(token).permissions() & 0x0ff), 0);
        }
        p.start(QStringLiteral(ROOMBOTS_CLI),
                {QStringLiteral("serve"), config, QStringLiteral("--token-file"),
                 dir.filePath(QStringLiteral("missing"))});
        QVERIFY(p.waitForFinished(kSafetyMs));
        QCOMPARE(p.exitCode(), 2);
        // serve takes optimize's options
        p.start(QStringLiteral(ROOMBOTS_CLI), {QStringLiteral("serve"), QStringLiteral("--help")});
        QVERIFY(p.waitForFinished(kSafetyMs));
        const QByteArray help = p.readAllStandardOutput();
        for (const char* option : {"--algorithm", "--iterations", "--seed", "--json", "--output",
                                   "--checkpoint", "--resume", "--local-threads", "--token-file"})
            QVERIFY2(help.contains(option), option);
    }
};

QTEST_GUILESS_MAIN(TestCliNet)
#include "test_cli_net.moc"
