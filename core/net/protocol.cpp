#include "core/net/protocol.h"

#include "core/net/frame_cipher.h"

#include "core/util/error.h"
#include "core/util/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDataStream>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHostInfo>
#include <QMessageAuthenticationCode>
#include <QRandomGenerator>
#include <QtEndian>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace roombots::net {

namespace {

// --------------------------------------------------------------------------------------------
// fields with a length: written as quint32 length + raw bytes, read only when that many bytes
// are really left (a lying length never makes the reader allocate)

void writeBlob(QDataStream& out, const QByteArray& bytes) {
    out << static_cast<quint32>(bytes.size());
    out.writeRawData(bytes.constData(), bytes.size());
}

bool readBlob(QDataStream& in, QByteArray* bytes) {
    quint32 n = 0;
    in >> n;
    if (in.status() != QDataStream::Ok || n > static_cast<quint64>(in.device()->bytesAvailable()))
        return false;
    bytes->resize(static_cast<int>(n));
    return in.readRawData(bytes->data(), static_cast<int>(n)) == static_cast<int>(n);
}

void writeText(QDataStream& out, const QString& text) {
    writeBlob(out, text.toUtf8());
}

bool readText(QDataStream& in, QString* text) {
    QByteArray bytes;
    if (!readBlob(in, &bytes))
        return false;
    *text = QString::fromUtf8(bytes);
    return true;
}

void writeVector(QDataStream& out, const Eigen::VectorXd& v) {
    out << static_cast<quint32>(v.size());
    for (Eigen::Index i = 0; i < v.size(); ++i)
        out << v[i];
}

bool readVector(QDataStream& in, Eigen::VectorXd* v) {
    quint32 n = 0;
    in >> n;
    if (in.status() != QDataStream::Ok ||
        static_cast<quint64>(n) * 8 > static_cast<quint64>(in.device()->bytesAvailable()))
        return false;
    v->resize(n);
    for (quint32 i = 0; i < n; ++i)
        in >> (*v)[i];
    return in.status() == QDataStream::Ok;
}

Message ofType(MessageType type) {
    Message m;
    m.type = type;
    return m;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// message constructors

Message serverHello(const QByteArray& nonce) {
    Message m = ofType(MessageType::ServerHello);
    m.nonce = nonce;
    return m;
}

Message hello(Role role, const QByteArray& nonce, const QByteArray& proof, int threads,
              const QString& name, const QByteArray& cachedConfigHash) {
    Message m = ofType(MessageType::Hello);
    m.role = role;
    m.nonce = nonce;
    m.proof = proof;
    m.threads = threads;
    m.name = name;
    m.configHash = cachedConfigHash;
    return m;
}

Message welcome(const QByteArray& proof, const QByteArray& configHash, const QByteArray& config,
                int heartbeatMs) {
    Message m = ofType(MessageType::Welcome);
    m.proof = proof;
    m.configHash = configHash;
    m.config = config;
    m.heartbeatMs = heartbeatMs;
    return m;
}

Message job(const optim::Candidate& candidate) {
    Message m = ofType(MessageType::Job);
    m.id = candidate.id;
    m.x = candidate.x;
    return m;
}

Message result(const optim::EvaluationResult& result) {
    Message m = ofType(MessageType::Result);
    m.id = result.id;
    m.evaluation = result.evaluation;
    return m;
}

Message ping() {
    return ofType(MessageType::Ping);
}
Message pong() {
    return ofType(MessageType::Pong);
}

Message progress(const optim::LogRow& row) {
    Message m = ofType(MessageType::Progress);
    m.row = row;
    return m;
}

Message finished(const RunSummary& summary) {
    Message m = ofType(MessageType::Finished);
    m.summary = summary;
    return m;
}

Message refused(const QString& reason) {
    Message m = ofType(MessageType::Refused);
    m.reason = reason;
    return m;
}

Message limits(const RunLimits& l) {
    Message m = ofType(MessageType::Limits);
    m.limits = l;
    return m;
}

// ------------------------------------------------------------------------------------------------
// encoding

QByteArray encodeFrame(const Message& m, FrameCipher* cipher) {
    QByteArray payload;
    {
        QDataStream out(&payload, QIODevice::WriteOnly);
        out.setVersion(QDataStream::Qt_5_15);
        // header
        out << kFrameMagic << kProtocolVersion << static_cast<quint8>(m.type);
        // fields of the type
        switch (m.type) {
            case MessageType::ServerHello:
                writeBlob(out, m.nonce);
                break;
            case MessageType::Hello:
                out << static_cast<quint8>(m.role) << m.threads;
                writeBlob(out, m.nonce);
                writeBlob(out, m.proof);
                writeText(out, m.name);
                writeBlob(out, m.configHash);
                break;
            case MessageType::Welcome:
                out << m.heartbeatMs;
                writeBlob(out, m.proof);
                writeBlob(out, m.configHash);
                writeBlob(out, m.config);
                break;
            case MessageType::Job:
                out << m.id;
                writeVector(out, m.x);
                break;
            case MessageType::Result:
                out << m.id << m.evaluation.ok << m.evaluation.value;
                writeText(out, m.evaluation.error);
                break;
            case MessageType::Ping:
            case MessageType::Pong:
                break;
            case MessageType::Progress:
                out << m.row.iteration << m.row.evaluations << m.row.best << m.row.mean
                    << m.row.spread << m.row.failures;
                writeVector(out, m.row.bestX);
                break;
            case MessageType::Finished:
                out << m.summary.evaluations << m.summary.bestValue;
                writeText(out, m.summary.stopReason);
                break;
            case MessageType::Refused:
                writeText(out, m.reason);
                break;
            case MessageType::Limits:
                out << m.limits.iterations << m.limits.evaluations;
                break;
        }
    }
    // length prefix, then the payload, sealed or clear
    QByteArray frame(4, Qt::Uninitialized);
    const int sealedSize = payload.size() + (cipher ? kSealTagBytes : 0);
    qToBigEndian<quint32>(static_cast<quint32>(sealedSize), frame.data());
    return frame + (cipher ? cipher->seal(frame, payload) : payload);
}

std::optional<Message> decodePayload(const QByteArray& payload, QString* why) {
    QDataStream in(payload);
    in.setVersion(QDataStream::Qt_5_15);
    auto fail = [why](const QString& text) -> std::optional<Message> {
        if (why)
            *why = text;
        return std::nullopt;
    };
    // header
    quint32 magic = 0;
    quint16 version = 0;
    quint8 type = 0;
    in >> magic >> version >> type;
    if (in.status() != QDataStream::Ok || magic != kFrameMagic)
        return fail(QStringLiteral("not a roombots frame"));
    if (version != kProtocolVersion)
        return fail(QStringLiteral("protocol version %1 (this build speaks %2)")
                        .arg(version)
                        .arg(kProtocolVersion));
    Message m;
    m.type = static_cast<MessageType>(type);
    bool ok = true;
    // fields of the type
    switch (m.type) {
        case MessageType::ServerHello:
            ok = readBlob(in, &m.nonce);
            break;
        case MessageType::Hello: {
            quint8 role = 0;
            in >> role >> m.threads;
            m.role = static_cast<Role>(role);
            ok = (role == quint8(Role::Worker) || role == quint8(Role::Observer)) &&
                 readBlob(in, &m.nonce) && readBlob(in, &m.proof) && readText(in, &m.name) &&
                 readBlob(in, &m.configHash);
            break;
        }
        case MessageType::Welcome:
            in >> m.heartbeatMs;
            ok = readBlob(in, &m.proof) && readBlob(in, &m.configHash) && readBlob(in, &m.config);
            break;
        case MessageType::Limits:
            in >> m.limits.iterations >> m.limits.evaluations;
            ok = m.limits.iterations >= 0 && m.limits.evaluations >= 0;
            break;
        case MessageType::Job:
            in >> m.id;
            ok = readVector(in, &m.x);
            break;
        case MessageType::Result:
            in >> m.id >> m.evaluation.ok >> m.evaluation.value;
            ok = readText(in, &m.evaluation.error);
            break;
        case MessageType::Ping:
        case MessageType::Pong:
            break;
        case MessageType::Progress:
            in >> m.row.iteration >> m.row.evaluations >> m.row.best >> m.row.mean >>
                m.row.spread >> m.row.failures;
            ok = readVector(in, &m.row.bestX);
            break;
        case MessageType::Finished:
            in >> m.summary.evaluations >> m.summary.bestValue;
            ok = readText(in, &m.summary.stopReason);
            break;
        case MessageType::Refused:
            ok = readText(in, &m.reason);
            break;
        default:
            return fail(QStringLiteral("unknown frame type %1").arg(type));
    }
    if (!ok || in.status() != QDataStream::Ok)
        return fail(QStringLiteral("malformed frame (type %1)").arg(type));
    if (!in.atEnd())
        return fail(QStringLiteral("trailing bytes in frame (type %1)").arg(type));
    return m;
}

FrameReader::Status FrameReader::next(Message* message, QString* why) {
    if (failed_) {
        if (why)
            *why = QStringLiteral("stream already failed");
        return Status::Error;
    }
    if (buffer_.size() < 4)
        return Status::NeedMore;
    // the length, checked before waiting for the payload
    const quint32 length = qFromBigEndian<quint32>(buffer_.constData());
    if (static_cast<qint64>(length) > maxFrameBytes_) {
        failed_ = true;
        if (why)
            *why = QStringLiteral("frame of %1 bytes exceeds the maximum of %2")
                       .arg(length)
                       .arg(maxFrameBytes_);
        return Status::Error;
    }
    if (buffer_.size() - 4 < static_cast<qint64>(length))
        return Status::NeedMore;
    // the payload, opened when sealed
    const QByteArray header = buffer_.left(4);
    QByteArray payload = buffer_.mid(4, static_cast<int>(length));
    buffer_.remove(0, 4 + static_cast<int>(length));
    if (cipher_) {
        QString sealError;
        std::optional<QByteArray> opened = cipher_->open(header, payload, &sealError);
        if (!opened) {
            // before the first sealed frame, the server may still refuse in clear
            if (cipher_->received() == 0) {
                std::optional<Message> clear = decodePayload(payload, nullptr);
                if (clear && clear->type == MessageType::Refused) {
                    *message = std::move(*clear);
                    return Status::Frame;
                }
            }
            failed_ = true;
            if (why)
                *why = sealError;
            return Status::Error;
        }
        payload = std::move(*opened);
    }
    std::optional<Message> m = decodePayload(payload, why);
    if (!m) {
        failed_ = true;
        return Status::Error;
    }
    *message = std::move(*m);
    return Status::Frame;
}

// ------------------------------------------------------------------------------------------------
// authentication

QByteArray makeNonce() {
    QByteArray nonce(kNonceBytes, Qt::Uninitialized);
    for (int i = 0; i < kNonceBytes; i += 4) {
        const quint32 r = QRandomGenerator::system()->generate();
        for (int k = 0; k < 4 && i + k < kNonceBytes; ++k)
            nonce[i + k] = static_cast<char>((r >> (8 * k)) & 0xff);
    }
    return nonce;
}

QByteArray configHash(const QByteArray& config) {
    return QCryptographicHash::hash(config, QCryptographicHash::Sha256);
}

QByteArray clientProof(const QByteArray& secret, Role role, const QByteArray& serverNonce,
                       const QByteArray& clientNonce) {
    QMessageAuthenticationCode mac(QCryptographicHash::Sha256, secret);
    mac.addData(QByteArrayLiteral("roombots-client"));
    mac.addData(QByteArray(1, static_cast<char>(role)));
    mac.addData(serverNonce);
    mac.addData(clientNonce);
    return mac.result();
}

QByteArray serverProof(const QByteArray& secret, const QByteArray& serverNonce,
                       const QByteArray& clientNonce) {
    QMessageAuthenticationCode mac(QCryptographicHash::Sha256, secret);
    mac.addData(QByteArrayLiteral("roombots-server"));
    mac.addData(clientNonce);
    mac.addData(serverNonce);
    return mac.result();
}

bool sameProof(const QByteArray& a, const QByteArray& b) {
    if (a.size() != b.size())
        return false;
    // no early exit: the time does not tell how many bytes matched
    unsigned char diff = 0;
    for (int i = 0; i < a.size(); ++i)
        diff |= static_cast<unsigned char>(a[i] ^ b[i]);
    return diff == 0;
}

QByteArray readTokenFile(const QString& path, QStringList* warnings) {
    QString error;
    const std::optional<QByteArray> bytes = readRegularFile(path, 64 * 1024, &error);
    if (!bytes)
        throw Error(QStringLiteral("cannot read the token file: %1").arg(error));
    const QByteArray token = bytes->trimmed();
    if (token.isEmpty())
        throw Error(QStringLiteral("%1: the token file is empty").arg(path));
    if (warnings) {
        struct stat st {};
        if (::stat(QFile::encodeName(path).constData(), &st) == 0 && (st.st_mode & 077) != 0)
            *warnings << QStringLiteral(
                             "%1: the token file may be read by other users (mode "
                             "%2); make it private: chmod 600 %1")
                             .arg(path)
                             .arg(st.st_mode & 0777, 3, 8, QLatin1Char('0'));
        if (token.size() < kMinTokenBytes)
            *warnings << QStringLiteral(
                             "%1: the token has %2 bytes, under %3: it can be guessed; "
                             "use a long random one (e.g. openssl rand -hex 32)")
                             .arg(path)
                             .arg(token.size())
                             .arg(kMinTokenBytes);
    }
    return token;
}

QString defaultTokenPath() {
    const QByteArray env = qgetenv("ROOMBOTS_TOKEN_FILE");
    if (!env.isEmpty())
        return QFile::decodeName(env);
    // (the XDG rule itself, not QStandardPaths: every process of the user must agree on it,
    // whatever mode Qt runs in)
    const QByteArray xdg = qgetenv("XDG_CONFIG_HOME");
    const QString base = !xdg.isEmpty() && QDir::isAbsolutePath(QFile::decodeName(xdg))
                             ? QFile::decodeName(xdg)
                             : QDir::homePath() + QStringLiteral("/.config");
    return base + QStringLiteral("/roombots/token");
}

QByteArray loadOrCreateToken(const QString& path, bool* created, QStringList* warnings) {
    if (created)
        *created = false;
    if (QFileInfo::exists(path))
        return readTokenFile(path, warnings);
    // a private folder, then a private file
    const QString dir = QFileInfo(path).absolutePath();
    const bool dirExisted = QFileInfo::exists(dir);
    if (!QDir().mkpath(dir))
        throw Error(QStringLiteral("cannot make the folder %1 for the token").arg(dir));
    if (!dirExisted)
        ::chmod(QFile::encodeName(dir).constData(), 0700);
    QByteArray random(32, Qt::Uninitialized);
    QRandomGenerator::system()->generate(reinterpret_cast<quint32*>(random.data()),
                                         reinterpret_cast<quint32*>(random.data() + random.size()));
    const QByteArray token = random.toHex();
    // written in full under a temporary name, then linked in: another process making the
    // same file at the same time finds either no file or a whole one
    QByteArray temporary = QFile::encodeName(path) + ".XXXXXX";
    const int fd = ::mkstemp(temporary.data());  // (mode 0600)
    if (fd < 0)
        throw Error(QStringLiteral("cannot make the token file %1: %2")
                        .arg(path, QString::fromLocal8Bit(std::strerror(errno))));
    const QByteArray text = token + '\n';
    const bool written =
        ::write(fd, text.constData(), static_cast<size_t>(text.size())) == text.size();
    const bool closed = ::close(fd) == 0;
    const int linked =
        written && closed ? ::link(temporary.constData(), QFile::encodeName(path).constData()) : -1;
    const int linkError = errno;
    ::unlink(temporary.constData());
    if (linked != 0) {
        if (written && closed && linkError == EEXIST)
            return readTokenFile(path, warnings);  // made by another process meanwhile
        throw Error(QStringLiteral("cannot write the token file %1: %2")
                        .arg(path, QString::fromLocal8Bit(std::strerror(linkError))));
    }
    if (created)
        *created = true;
    return token;
}

QString defaultClientName() {
    return QStringLiteral("%1:%2")
        .arg(QHostInfo::localHostName())
        .arg(QCoreApplication::applicationPid());
}

void registerMetaTypes() {
    static const bool registered = [] {
        qRegisterMetaType<RunSummary>("roombots::net::RunSummary");
        qRegisterMetaType<Message>("roombots::net::Message");
        qRegisterMetaType<optim::LogRow>("roombots::optim::LogRow");
        qRegisterMetaType<Role>("roombots::net::Role");
        return true;
    }();
    (void)registered;
}

}  // namespace roombots::net
