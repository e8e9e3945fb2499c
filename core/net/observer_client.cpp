#include "core/net/observer_client.h"

#include <algorithm>

namespace roombots::net {

ObserverClient::ObserverClient(ObserverSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)) {
    registerMetaTypes();
    if (settings_.name.isEmpty())
        settings_.name = defaultClientName();
    // a silent server is a lost one
    connect(&watchdog_, &QTimer::timeout, this, [this] {
        if (connection_ && connection_->idleMs() > settings_.peerTimeoutMs)
            connection_->abort(
                QStringLiteral("the server was silent for %1 ms").arg(connection_->idleMs()));
    });
}

ObserverClient::~ObserverClient() {
    drop();
}

void ObserverClient::connectToServer() {
    drop();
    welcomed_ = false;
    over_ = false;
    rows_.clear();
    auto* socket = new QTcpSocket();
    connection_ = new Connection(socket, settings_.maxFrameBytes, this);
    connect(connection_, &Connection::messageReceived, this, &ObserverClient::onMessage);
    connect(connection_, &Connection::closed, this, &ObserverClient::onClosed);
    watchdog_.start(std::max(10, std::min(settings_.peerTimeoutMs, 1000) / 4));
    socket->connectToHost(settings_.host, settings_.port);
}

void ObserverClient::disconnectFromServer() {
    drop();
}

void ObserverClient::drop() {
    watchdog_.stop();
    if (!connection_)
        return;
    connection_->disconnect(this);
    connection_->abort(QStringLiteral("observer closed"));
    connection_->deleteLater();
    connection_ = nullptr;
}

void ObserverClient::onMessage(const Message& m) {
    switch (m.type) {
        case MessageType::ServerHello:
            if (clientNonce_.isEmpty() || serverNonce_ != m.nonce) {
                // answer the challenge with ours
                serverNonce_ = m.nonce;
                clientNonce_ = makeNonce();
                connection_->send(
                    hello(Role::Observer, clientNonce_,
                          clientProof(settings_.secret, Role::Observer, serverNonce_, clientNonce_),
                          0, settings_.name, QByteArray()));
                // the server's answers are sealed from its Welcome on
                connection_->startSealing(
                    sessionKeys(settings_.secret, serverNonce_, clientNonce_, /*forServer=*/false));
                return;
            }
            break;
        case MessageType::Welcome:
            if (welcomed_ || clientNonce_.isEmpty())
                break;
            if (!sameProof(m.proof, serverProof(settings_.secret, serverNonce_, clientNonce_))) {
                drop();
                Q_EMIT failed(QStringLiteral("the server did not prove the shared secret"));
                return;
            }
            welcomed_ = true;
            config_ = m.config;
            Q_EMIT connected();
            return;
        case MessageType::Limits:
            if (!welcomed_)
                break;
            limits_ = m.limits;
            return;
        case MessageType::Progress:
            if (!welcomed_)
                break;
            rows_.push_back(m.row);
            Q_EMIT rowReceived(m.row);
            return;
        case MessageType::Ping:
            connection_->send(pong());
            return;
        case MessageType::Finished:
            over_ = true;
            drop();
            Q_EMIT runFinished(m.summary);
            return;
        case MessageType::Refused: {
            const QString reason = m.reason;
            drop();
            Q_EMIT failed(QStringLiteral("refused by the server: %1").arg(reason));
            return;
        }
        default:
            break;
    }
    connection_->abort(
        QStringLiteral("unexpected frame type %1 from the server").arg(static_cast<int>(m.type)));
}

void ObserverClient::onClosed(const QString& reason) {
    connection_->disconnect(this);
    connection_->deleteLater();
    connection_ = nullptr;
    watchdog_.stop();
    if (!over_)
        Q_EMIT failed(reason);
}

}  // namespace roombots::net
