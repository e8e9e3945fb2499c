#pragma once
// The optimizer-server protocol (report 2.3: OptimizerServer), described in core/net/PROTOCOL.md:
// versioned, length-prefixed QDataStream frames with a maximum size, an HMAC-SHA256
// challenge-response on a shared secret, heartbeats, jobs and results, progress for observers.
// This file holds the messages, their encoding and the authentication proofs; the server,
// worker and observer classes build on it.

#include "core/optim/evaluation.h"
#include "core/optim/optimizer.h"

#include <QByteArray>
#include <QMetaType>
#include <QString>
#include <QStringList>
#include <optional>

namespace roombots::net {

/// The protocol version this build speaks; a peer speaking another one is refused.
constexpr quint16 kProtocolVersion = 2;
/// Every frame payload starts with this magic ("RBNP").
constexpr quint32 kFrameMagic = 0x52424e50;
/// Default largest accepted frame payload [bytes].
constexpr qint64 kDefaultMaxFrameBytes = 16 * 1024 * 1024;
/// Largest frame accepted from a client before it has authenticated [bytes].
constexpr qint64 kHandshakeMaxFrameBytes = 64 * 1024;
/// Length of the random challenges [bytes].
constexpr int kNonceBytes = 32;

/// The kinds of frames.
enum class MessageType : quint8 {
    ServerHello = 1,  ///< server -> client: version and challenge
    Hello = 2,        ///< client -> server: role, own challenge, proof, threads, cached config
    Welcome = 3,      ///< server -> client: server proof, config (hash and, if needed, bytes)
    Job = 4,          ///< server -> worker: a candidate to evaluate
    Result = 5,       ///< worker -> server: the evaluation of a job
    Ping = 6,         ///< server -> client: heartbeat
    Pong = 7,         ///< client -> server: heartbeat answer
    Progress = 8,     ///< server -> observer: one log row
    Finished = 9,     ///< server -> client: the run is over
    Refused = 10,     ///< server -> client: why the connection is closed
    Limits = 11,      ///< server -> observer: how long the run goes
};

/// What a client connects as.
enum class Role : quint8 {
    Worker = 1,    ///< evaluates jobs
    Observer = 2,  ///< watches the progress (e.g. the GUI)
};

/// How a run ended, as the server announces it.
struct RunSummary {
    QString stopReason;                                          ///< optimizer's reason
    qint64 evaluations = 0;                                      ///< evaluations processed
    double bestValue = std::numeric_limits<double>::infinity();  ///< best objective value
};

/// How long a run goes (0: no such limit), as the server tells its observers so that they can
/// say when it ends.
struct RunLimits {
    qint64 iterations = 0;   ///< the optimizer's iteration limit
    qint64 evaluations = 0;  ///< its evaluation budget (of the whole run, a resumed one's too)

    friend bool operator==(const RunLimits& a, const RunLimits& b) {
        return a.iterations == b.iterations && a.evaluations == b.evaluations;
    }
};

/// One decoded frame. Only the fields of its type are meaningful; the others keep their
/// defaults.
struct Message {
    MessageType type = MessageType::Ping;
    // handshake (ServerHello, Hello, Welcome)
    QByteArray nonce;          ///< ServerHello, Hello: the sender's random challenge
    QByteArray proof;          ///< Hello, Welcome: HMAC proving the shared secret
    Role role = Role::Worker;  ///< Hello
    qint32 threads = 0;        ///< Hello: how many jobs the worker runs at once
    QString name;              ///< Hello: the client's name (host and process), for logs
    QByteArray configHash;     ///< Hello: hash of the cached config; Welcome: the run's
    QByteArray config;         ///< Welcome: the config bytes, empty when the client has them
    qint32 heartbeatMs = 0;    ///< Welcome: the server's heartbeat period [ms]
    // jobs (Job, Result)
    quint64 id = 0;                ///< the candidate id
    Eigen::VectorXd x;             ///< Job: real parameter values
    optim::Evaluation evaluation;  ///< Result
    // progress (Progress, Finished, Refused)
    optim::LogRow row;   ///< Progress
    RunSummary summary;  ///< Finished
    RunLimits limits;    ///< Limits
    QString reason;      ///< Refused: a message for the user
};

/// Message constructors, one per frame type.
Message serverHello(const QByteArray& nonce);
Message hello(Role role, const QByteArray& nonce, const QByteArray& proof, int threads,
              const QString& name, const QByteArray& cachedConfigHash);
Message welcome(const QByteArray& proof, const QByteArray& configHash, const QByteArray& config,
                int heartbeatMs);
Message job(const optim::Candidate& candidate);
Message result(const optim::EvaluationResult& result);
Message ping();
Message pong();
Message progress(const optim::LogRow& row);
Message finished(const RunSummary& summary);
Message refused(const QString& reason);
Message limits(const RunLimits& limits);

class FrameCipher;

/// The complete frame of message: 4-byte big-endian payload length, then the payload
/// (QDataStream Qt_5_15: magic, version, type, fields), sealed by cipher when given (the
/// length then counts the tag; frame_cipher.h).
QByteArray encodeFrame(const Message& message, FrameCipher* cipher = nullptr);

/// Decodes one payload (the bytes after the length). Returns nothing, with why set, when the
/// payload is not a well-formed frame of this version (bad magic, other version, unknown type,
/// truncated or trailing bytes, oversized fields). Never throws.
std::optional<Message> decodePayload(const QByteArray& payload, QString* why);

/// Splits a byte stream into frames. Rejects a length prefix above the maximum before reading
/// the payload, so a peer cannot make it buffer more than maxFrameBytes.
class FrameReader {
public:
    /// A reader accepting payloads of at most maxFrameBytes.
    explicit FrameReader(qint64 maxFrameBytes = kDefaultMaxFrameBytes)
        : maxFrameBytes_(maxFrameBytes) {}

    /// What next() found.
    enum class Status { NeedMore, Frame, Error };

    /// Appends received bytes.
    void append(const QByteArray& bytes) { buffer_.append(bytes); }

    /// The next complete frame into message (Frame), NeedMore when incomplete, or Error with
    /// why set (oversized length or malformed payload; the stream is then unusable).
    Status next(Message* message, QString* why);

    /// Changes the largest accepted payload (e.g. raised after authentication).
    void setMaxFrameBytes(qint64 maxFrameBytes) { maxFrameBytes_ = maxFrameBytes; }

    /// From now on every frame must open with cipher (not owned), except that a clear
    /// Refused is still accepted before the first sealed frame (the server refuses a client
    /// before it has the keys).
    void setCipher(FrameCipher* cipher) { cipher_ = cipher; }

    /// Bytes buffered and not yet consumed.
    qint64 buffered() const { return buffer_.size(); }

private:
    qint64 maxFrameBytes_;
    QByteArray buffer_;
    bool failed_ = false;
    FrameCipher* cipher_ = nullptr;
};

/// A fresh random challenge of kNonceBytes bytes (system generator).
QByteArray makeNonce();
/// SHA-256 of config bytes (identifies the config a worker has cached).
QByteArray configHash(const QByteArray& config);
/// The client's proof: HMAC-SHA256(secret, "roombots-client" | role | serverNonce | clientNonce).
QByteArray clientProof(const QByteArray& secret, Role role, const QByteArray& serverNonce,
                       const QByteArray& clientNonce);
/// The server's proof: HMAC-SHA256(secret, "roombots-server" | clientNonce | serverNonce).
QByteArray serverProof(const QByteArray& secret, const QByteArray& serverNonce,
                       const QByteArray& clientNonce);
/// Constant-time comparison of two proofs.
bool sameProof(const QByteArray& a, const QByteArray& b);

/// Tokens shorter than this draw a warning [bytes].
constexpr int kMinTokenBytes = 16;

/// Reads a shared secret from a token file: its content without surrounding white space.
/// Throws roombots::Error when the file cannot be read or holds no token. When warnings is
/// given, appends what is weak about it: a file others may read (group or world permissions),
/// a token shorter than kMinTokenBytes.
QByteArray readTokenFile(const QString& path, QStringList* warnings = nullptr);

/// This user's token file, used when no token is given: $ROOMBOTS_TOKEN_FILE, or
/// <config dir>/roombots/token (e.g. ~/.config/roombots/token).
QString defaultTokenPath();

/// The token of path, made first when there is no such file: 32 random bytes, hex-encoded, in
/// a file only its owner may read (0600; a folder made for it 0700). created says whether it was
/// made. Throws roombots::Error when it can neither be read nor made.
QByteArray loadOrCreateToken(const QString& path, bool* created = nullptr,
                             QStringList* warnings = nullptr);

/// A name for this client in the server's logs: "host:pid".
QString defaultClientName();

/// Registers the types of the signals of this layer with Qt's meta-type system (idempotent;
/// the server, worker and observer constructors call it).
void registerMetaTypes();

}  // namespace roombots::net

// for queued signals and QSignalSpy (registered by registerMetaTypes())
Q_DECLARE_METATYPE(roombots::net::RunSummary)
Q_DECLARE_METATYPE(roombots::net::Role)
Q_DECLARE_METATYPE(roombots::net::Message)
Q_DECLARE_METATYPE(roombots::optim::LogRow)
