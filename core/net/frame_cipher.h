#pragma once
// The sealed transport of core/net/PROTOCOL.md: after the handshake every frame is encrypted
// and authenticated with ChaCha20-Poly1305 (RFC 8439, OpenSSL's implementation) under a key
// per direction, derived from the shared secret and both handshake nonces. The nonce of a
// frame is its sequence number in its direction (never sent), so a tampered, replayed,
// reordered or dropped frame fails to open and the connection ends.

#include <QByteArray>
#include <QString>
#include <QtGlobal>
#include <optional>

namespace roombots::net {

/// Bytes a sealed frame adds to its payload (the Poly1305 tag).
constexpr int kSealTagBytes = 16;

/// The two keys of a session, as each side uses them.
struct SessionKeys {
    QByteArray send;     ///< 32 bytes
    QByteArray receive;  ///< 32 bytes
};

/// The keys of the session after a handshake with nonces serverNonce and clientNonce:
/// master = HMAC-SHA256(secret, "roombots-session" | Ns | Nc), then one key per direction,
/// HMAC-SHA256(master, "server->client") and HMAC-SHA256(master, "client->server"). forServer
/// picks which one is sent with.
SessionKeys sessionKeys(const QByteArray& secret, const QByteArray& serverNonce,
                        const QByteArray& clientNonce, bool forServer);

/// Seals and opens the frames of one connection, counting them in each direction.
class FrameCipher {
public:
    explicit FrameCipher(SessionKeys keys) : keys_(std::move(keys)) {}

    /// The sealed form of payload: ciphertext then tag. header (the frame's length prefix) is
    /// authenticated too.
    QByteArray seal(const QByteArray& header, const QByteArray& payload);
    /// The payload of the next frame received, or nothing (why set) when it does not open:
    /// tampered with, replayed, out of order, after a lost frame, or under another key.
    std::optional<QByteArray> open(const QByteArray& header, const QByteArray& sealed,
                                   QString* why);

    /// Frames sealed / opened so far.
    quint64 sent() const { return sendSequence_; }
    quint64 received() const { return receiveSequence_; }

private:
    SessionKeys keys_;
    quint64 sendSequence_ = 0;
    quint64 receiveSequence_ = 0;
};

}  // namespace roombots::net
