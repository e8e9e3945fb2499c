#include "core/net/connection.h"

namespace roombots::net {

Connection::Connection(QTcpSocket* socket, qint64 maxFrameBytes, QObject* parent)
    : QObject(parent), socket_(socket), reader_(maxFrameBytes) {
    socket_->setParent(this);
    socket_->setSocketOption(QAbstractSocket::LowDelayOption, 1);
    lastReceived_.start();
    age_.start();
    peer_ = QStringLiteral("%1:%2").arg(socket_->peerAddress().toString()).arg(socket_->peerPort());
    // frames in, end of the connection out
    connect(socket_, &QTcpSocket::readyRead, this, &Connection::onReadyRead);
    connect(socket_, &QTcpSocket::connected, this, [this] {
        peer_ =
            QStringLiteral("%1:%2").arg(socket_->peerAddress().toString()).arg(socket_->peerPort());
        socket_->setSocketOption(QAbstractSocket::LowDelayOption, 1);
        lastReceived_.restart();
    });
    connect(socket_, &QTcpSocket::disconnected, this, [this] {
        finish(closeReason_.isEmpty() ? QStringLiteral("connection closed") : closeReason_);
    });
    connect(socket_, &QAbstractSocket::errorOccurred, this, [this](QAbstractSocket::SocketError) {
        if (closeReason_.isEmpty())
            closeReason_ = socket_->errorString();
        if (socket_->state() == QAbstractSocket::UnconnectedState)
            finish(closeReason_);
    });
}

Connection::~Connection() {
    // no signals from a half-destroyed object
    socket_->disconnect(this);
    socket_->abort();
}

void Connection::send(const Message& message) {
    if (open_ && socket_->state() != QAbstractSocket::UnconnectedState)
        socket_->write(encodeFrame(message, cipher_.get()));
}

void Connection::startSealing(const SessionKeys& keys) {
    cipher_ = std::make_unique<FrameCipher>(keys);
    reader_.setCipher(cipher_.get());
}

void Connection::close(const QString& reason) {
    if (!open_)
        return;
    closeReason_ = reason;
    socket_->disconnectFromHost();
    if (socket_->state() == QAbstractSocket::UnconnectedState)
        finish(reason);
}

void Connection::abort(const QString& reason) {
    if (!open_)
        return;
    closeReason_ = reason;
    socket_->abort();
    finish(reason);
}

void Connection::onReadyRead() {
    if (!open_)
        return;
    reader_.append(socket_->readAll());
    // every complete frame; a bad one ends the connection
    for (;;) {
        Message m;
        QString why;
        const FrameReader::Status status = reader_.next(&m, &why);
        if (status == FrameReader::Status::NeedMore)
            return;
        if (status == FrameReader::Status::Error) {
            abort(why);
            return;
        }
        lastReceived_.restart();
        Q_EMIT messageReceived(m);
        if (!open_)
            return;
    }
}

void Connection::finish(const QString& reason) {
    if (!open_)
        return;
    open_ = false;
    Q_EMIT closed(reason);
}

}  // namespace roombots::net
