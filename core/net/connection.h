#pragma once
// A framed connection: a TCP socket that sends and receives protocol messages (protocol.h).
// Used by the server for each peer and by the worker and observer clients.

#include "core/net/frame_cipher.h"
#include "core/net/protocol.h"

#include <QElapsedTimer>
#include <QHostAddress>
#include <QObject>
#include <QTcpSocket>
#include <memory>

namespace roombots::net {

/// One TCP connection speaking the frame protocol. Emits messageReceived() for each complete
/// frame and closed() once, with a reason, when the socket closes or a bad frame arrives (the
/// socket is then aborted). Lives in one thread (the one of its event loop).
class Connection : public QObject {
    Q_OBJECT
public:
    /// Takes ownership of socket (connected, or connecting for clients).
    Connection(QTcpSocket* socket, qint64 maxFrameBytes, QObject* parent = nullptr);
    ~Connection() override;

    /// Queues message for sending; ignored once closed.
    void send(const Message& message);

    /// Closes with reason: sends what is queued, then disconnects; closed() follows.
    void close(const QString& reason);
    /// Aborts at once (no flush) with reason; closed() follows.
    void abort(const QString& reason);

    /// From now on every frame sent is sealed, and every frame received must open, with keys
    /// (frame_cipher.h); call once, right after the handshake's proof.
    void startSealing(const SessionKeys& keys);
    /// Whether frames are sealed.
    bool isSealed() const { return cipher_ != nullptr; }

    /// Changes the largest frame accepted from now on.
    void setMaxFrameBytes(qint64 maxFrameBytes) { reader_.setMaxFrameBytes(maxFrameBytes); }

    /// True until closed() was emitted.
    bool isOpen() const { return open_; }
    /// Milliseconds since a frame was last received (or since the connection was made).
    qint64 idleMs() const { return lastReceived_.elapsed(); }
    /// Milliseconds since the connection object was made.
    qint64 ageMs() const { return age_.elapsed(); }
    /// "address:port" of the other end.
    QString peerText() const { return peer_; }
    /// The address of the other end, without the port.
    QString peerAddress() const { return socket_->peerAddress().toString(); }
    /// The socket (for flushing or inspection).
    QTcpSocket* socket() const { return socket_; }

Q_SIGNALS:
    /// A complete, well-formed frame arrived.
    void messageReceived(const roombots::net::Message& message);
    /// The connection is over (peer closed, error, bad frame, close()/abort()).
    void closed(const QString& reason);

private:
    void onReadyRead();
    void finish(const QString& reason);

    QTcpSocket* socket_;
    FrameReader reader_;
    std::unique_ptr<FrameCipher> cipher_;
    QElapsedTimer lastReceived_;
    QElapsedTimer age_;
    QString peer_;
    QString closeReason_;
    bool open_ = true;
};

}  // namespace roombots::net
