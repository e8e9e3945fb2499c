// The frame protocol: every message survives encoding, bad frames are rejected without
// crashing or buffering more than the maximum, and the proofs depend on secret and challenges.
#include "core/net/frame_cipher.h"
#include "core/net/protocol.h"
#include "core/util/error.h"

#include <QtEndian>
#include <QtTest>

using namespace roombots;
using namespace roombots::net;

namespace {

// the payload of a frame (without its length)
QByteArray payloadOf(const QByteArray& frame) {
    return frame.mid(4);
}

Message roundTrip(const Message& m) {
    FrameReader reader;
    reader.append(encodeFrame(m));
    Message back;
    QString why;
    if (reader.next(&back, &why) != FrameReader::Status::Frame)
        qWarning() << why;
    return back;
}

QByteArray lengthPrefix(quint32 n) {
    QByteArray b(4, Qt::Uninitialized);
    qToBigEndian<quint32>(n, b.data());
    return b;
}

}  // namespace

class TestProtocol : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void messagesRoundTrip() {
        const QByteArray nonce = makeNonce();
        QCOMPARE(nonce.size(), kNonceBytes);
        Message h = roundTrip(hello(Role::Observer, nonce, "proof", 3, "host:1", "hash"));
        QCOMPARE(h.type, MessageType::Hello);
        QCOMPARE(h.role, Role::Observer);
        QCOMPARE(h.nonce, nonce);
        QCOMPARE(h.proof, QByteArray("proof"));
        QCOMPARE(h.threads, 3);
        QCOMPARE(h.name, QStringLiteral("host:1"));
        QCOMPARE(h.configHash, QByteArray("hash"));

        const Message w = roundTrip(welcome("p", "h", "<xml/>", 1500));
        QCOMPARE(w.type, MessageType::Welcome);
        QCOMPARE(w.config, QByteArray("<xml/>"));
        QCOMPARE(w.heartbeatMs, 1500);

        optim::Candidate c{42, Eigen::Vector3d(1.5, -2.0, 1e-300)};
        const Message j = roundTrip(job(c));
        QCOMPARE(j.type, MessageType::Job);
        QCOMPARE(j.id, quint64(42));
        QVERIFY(j.x == c.x);

        const Message r = roundTrip(result({7, optim::Evaluation::failure("boom")}));
        QCOMPARE(r.id, quint64(7));
        QVERIFY(!r.evaluation.ok);
        QCOMPARE(r.evaluation.error, QStringLiteral("boom"));

        optim::LogRow row;
        row.iteration = 3;
        row.evaluations = 30;
        row.best = 0.25;
        row.mean = std::numeric_limits<double>::quiet_NaN();
        row.spread = 0.5;
        row.failures = 2;
        row.bestX = Eigen::Vector2d(0.1, 0.2);
        const Message p = roundTrip(progress(row));
        QCOMPARE(p.type, MessageType::Progress);
        QVERIFY(p.row == row);

        const Message f = roundTrip(finished({"iterations", 60, 0.125}));
        QCOMPARE(f.summary.stopReason, QStringLiteral("iterations"));
        QCOMPARE(f.summary.evaluations, qint64(60));
        QCOMPARE(f.summary.bestValue, 0.125);
        QCOMPARE(roundTrip(refused("no")).reason, QStringLiteral("no"));
        const Message l = roundTrip(limits({50, (qint64(1) << 40)}));
        QCOMPARE(l.type, MessageType::Limits);
        QVERIFY(l.limits == (RunLimits{50, qint64(1) << 40}));
        QCOMPARE(roundTrip(ping()).type, MessageType::Ping);
        QCOMPARE(roundTrip(pong()).type, MessageType::Pong);
    }

    void framesSplitAndJoined() {
        // two frames arriving byte by byte
        const QByteArray bytes = encodeFrame(job({1, Eigen::Vector2d(1, 2)})) + encodeFrame(ping());
        FrameReader reader;
        Message m;
        QString why;
        int frames = 0;
        for (char b : bytes) {
            reader.append(QByteArray(1, b));
            while (reader.next(&m, &why) == FrameReader::Status::Frame)
                ++frames;
        }
        QCOMPARE(frames, 2);
        QCOMPARE(m.type, MessageType::Ping);
        QCOMPARE(reader.buffered(), qint64(0));
    }

    void oversizedLengthRejectedAtOnce() {
        FrameReader reader(1024);
        reader.append(lengthPrefix(0x7fffffff));
        Message m;
        QString why;
        QCOMPARE(reader.next(&m, &why), FrameReader::Status::Error);
        QVERIFY(why.contains(QStringLiteral("exceeds")));
        // and the stream stays failed
        reader.append(encodeFrame(ping()));
        QCOMPARE(reader.next(&m, &why), FrameReader::Status::Error);
    }

    void malformedPayloadsRejected() {
        QString why;
        // garbage, truncated, trailing bytes, other version, unknown type, lying lengths
        QVERIFY(!decodePayload("garbage garbage", &why));
        const QByteArray jobPayload = payloadOf(encodeFrame(job({3, Eigen::Vector3d(1, 2, 3)})));
        QVERIFY(decodePayload(jobPayload, &why));
        QVERIFY(!decodePayload(jobPayload.left(jobPayload.size() - 1), &why));
        QVERIFY(!decodePayload(jobPayload + "x", &why));
        QVERIFY(why.contains(QStringLiteral("trailing")));
        QByteArray otherVersion = jobPayload;
        otherVersion[5] = static_cast<char>(kProtocolVersion + 1);
        QVERIFY(!decodePayload(otherVersion, &why));
        QVERIFY(why.contains(QStringLiteral("version")));
        QByteArray unknownType = payloadOf(encodeFrame(ping()));
        unknownType[6] = static_cast<char>(99);
        QVERIFY(!decodePayload(unknownType, &why));
        // a vector claiming 2^32-1 elements in a short frame
        QByteArray lying = jobPayload.left(7 + 8) + lengthPrefix(0xffffffff);
        QVERIFY(!decodePayload(lying, &why));
        QByteArray lyingText =
            payloadOf(encodeFrame(refused("x"))).left(7) + lengthPrefix(1u << 30);
        QVERIFY(!decodePayload(lyingText, &why));
        // limits below 0
        QVERIFY(decodePayload(payloadOf(encodeFrame(limits({0, 10}))), &why));
        QVERIFY(!decodePayload(payloadOf(encodeFrame(limits({-1, 10}))), &why));
        QVERIFY(!decodePayload(payloadOf(encodeFrame(limits({5, -10}))), &why));
        // a reader turns them into an error
        FrameReader reader;
        reader.append(lengthPrefix(5) + "abcde");
        Message m;
        QCOMPARE(reader.next(&m, &why), FrameReader::Status::Error);
    }

    void proofsNeedTheSecretAndTheChallenges() {
        const QByteArray s = makeNonce(), c = makeNonce();
        QVERIFY(s != c);
        const QByteArray proof = clientProof("secret", Role::Worker, s, c);
        QCOMPARE(proof.size(), 32);
        QVERIFY(sameProof(proof, clientProof("secret", Role::Worker, s, c)));
        QVERIFY(!sameProof(proof, clientProof("Secret", Role::Worker, s, c)));
        QVERIFY(!sameProof(proof, clientProof("secret", Role::Observer, s, c)));
        QVERIFY(!sameProof(proof, clientProof("secret", Role::Worker, c, s)));
        // the server's proof differs from the client's (no reflection)
        QVERIFY(!sameProof(serverProof("secret", s, c), proof));
        QVERIFY(!sameProof(proof, proof.left(31)));
        // the secret itself never appears in a hello
        const QByteArray frame = encodeFrame(hello(Role::Worker, c, proof, 1, "n", ""));
        QVERIFY(!frame.contains("secret"));
    }

    void tokenFile() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("token"));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("  s3cr3t\n");
        f.close();
        QCOMPARE(readTokenFile(path), QByteArray("s3cr3t"));
        QVERIFY_EXCEPTION_THROWN(readTokenFile(dir.filePath(QStringLiteral("missing"))), Error);
        QFile empty(dir.filePath(QStringLiteral("empty")));
        QVERIFY(empty.open(QIODevice::WriteOnly));
        empty.close();
        QVERIFY_EXCEPTION_THROWN(readTokenFile(empty.fileName()), Error);
    }

    void weakTokensAreWarnedAbout() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("token"));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("abc\n");
        f.close();
        QVERIFY(QFile::setPermissions(
            path, QFile::ReadOwner | QFile::WriteOwner | QFile::ReadGroup | QFile::ReadOther));
        QStringList warnings;
        QCOMPARE(readTokenFile(path, &warnings), QByteArray("abc"));
        QCOMPARE(warnings.size(), 2);
        QVERIFY2(warnings.join('\n').contains(QStringLiteral("other users (mode 644)")),
                 qPrintable(warnings.join('\n')));
        QVERIFY(warnings.join('\n').contains(QStringLiteral("3 bytes")));
        // a private, long token: nothing to say
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("0123456789abcdef0123\n");
        f.close();
        QVERIFY(QFile::setPermissions(path, QFile::ReadOwner | QFile::WriteOwner));
        warnings.clear();
        readTokenFile(path, &warnings);
        QVERIFY2(warnings.isEmpty(), qPrintable(warnings.join('\n')));
    }

    void aMissingTokenIsMadeRandomAndPrivate() {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("roombots/token"));
        bool created = false;
        const QByteArray token = loadOrCreateToken(path, &created);
        QVERIFY(created);
        QCOMPARE(token.size(), 64);  // 32 random bytes in hex
        // readable by its owner only (no group or other bits)
        QVERIFY(QFileInfo(path).permissions() & QFile::ReadOwner);
        QCOMPARE(int(QFileInfo(path).permissions() & 0x0ff), 0);
        QStringList warnings;
        QCOMPARE(loadOrCreateToken(path, &created, &warnings), token);
        QVERIFY(!created);
        QVERIFY(warnings.isEmpty());
        // another file, another token
        QVERIFY(loadOrCreateToken(dir.filePath(QStringLiteral("other")), &created) != token);
    }

    void sealedFramesOpenOnlyOnceInOrderUntouched() {
        const QByteArray s = makeNonce(), c = makeNonce();
        const SessionKeys server = sessionKeys("secret", s, c, true);
        const SessionKeys client = sessionKeys("secret", s, c, false);
        QCOMPARE(server.send, client.receive);
        QCOMPARE(server.receive, client.send);
        QVERIFY(server.send != server.receive);
        FrameCipher sender(server);
        const Message config = welcome("proof", "hash", "<roombot_config secret-design/>", 2000);
        const QByteArray a = encodeFrame(config, &sender);
        const QByteArray b = encodeFrame(job({7, Eigen::VectorXd::Constant(3, 0.5)}), &sender);
        const QByteArray d = encodeFrame(ping(), &sender);
        // nothing of the config in clear
        QVERIFY(!a.contains("secret-design"));
        QCOMPARE(a.size(), encodeFrame(config).size() + kSealTagBytes);
        auto readAll = [&](const QList<QByteArray>& frames, const SessionKeys& keys, QString* why) {
            FrameCipher cipher(keys);
            FrameReader reader;
            reader.setCipher(&cipher);
            int n = 0;
            for (const QByteArray& f : frames) {
                reader.append(f);
                Message m;
                if (reader.next(&m, why) != FrameReader::Status::Frame)
                    return n;
                ++n;
            }
            return n;
        };
        QString why;
        QCOMPARE(readAll({a, b, d}, client, &why), 3);
        // reordered, replayed, dropped, flipped bit, other key: the stream ends there
        QCOMPARE(readAll({b, a}, client, &why), 0);
        QVERIFY2(why.contains(QStringLiteral("failed authentication")), qPrintable(why));
        QCOMPARE(readAll({a, a}, client, &why), 1);
        QCOMPARE(readAll({a, d}, client, &why), 1);
        QByteArray flipped = b;
        flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 1);
        QCOMPARE(readAll({a, flipped, d}, client, &why), 1);
        QCOMPARE(readAll({a, b, d}, sessionKeys("Secret", s, c, false), &why), 0);
        QCOMPARE(readAll({a, b, d}, sessionKeys("secret", c, s, false), &why), 0);
        // a clear frame is refused, but a clear Refused before the first sealed frame is read
        QCOMPARE(readAll({encodeFrame(ping())}, client, &why), 0);
        QCOMPARE(readAll({encodeFrame(refused("authentication failed"))}, client, &why), 1);
        QCOMPARE(readAll({a, encodeFrame(refused("late"))}, client, &why), 1);
    }
};

QTEST_GUILESS_MAIN(TestProtocol)
#include "test_protocol.moc"
