#include "core/net/worker.h"

#include "core/util/error.h"

#include <algorithm>
#include <thread>

namespace roombots::net {

Worker::Worker(WorkerSettings settings, CalculatorFactory factory, QObject* parent)
    : QObject(parent), settings_(std::move(settings)), factory_(std::move(factory)) {
    registerMetaTypes();
    if (settings_.name.isEmpty())
        settings_.name = defaultClientName();
    if (settings_.threads <= 0)
        settings_.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    backoffMs_ = settings_.reconnectMinMs;
    reconnectTimer_.setSingleShot(true);
    connect(&reconnectTimer_, &QTimer::timeout, this, &Worker::connectNow);
    connect(&pollTimer_, &QTimer::timeout, this, &Worker::pollResults);
    connect(&watchdogTimer_, &QTimer::timeout, this, &Worker::watchdog);
}

Worker::~Worker() {
    stop();
    pool_.reset();  // before the calculator it uses
}

int Worker::threads() const {
    return pool_ ? pool_->threadCount() : settings_.threads;
}

void Worker::start() {
    if (state_ != State::Idle && state_ != State::Stopped)
        return;
    state_ = State::Idle;
    watchdogTimer_.start(std::max(10, std::min(settings_.peerTimeoutMs, 1000) / 4));
    connectNow();
}

void Worker::stop() {
    state_ = State::Stopped;
    reconnectTimer_.stop();
    pollTimer_.stop();
    watchdogTimer_.stop();
    if (pool_)
        pool_->cancel();
    inFlight_.clear();
    if (connection_) {
        connection_->disconnect(this);
        connection_->abort(QStringLiteral("worker stopped"));
        connection_->deleteLater();
        connection_ = nullptr;
    }
}

// ------------------------------------------------------------------------------------------------
// the connection

void Worker::connectNow() {
    if (state_ == State::Stopped)
        return;
    ++generation_;
    state_ = State::Connecting;
    auto* socket = new QTcpSocket();
    connection_ = new Connection(socket, settings_.maxFrameBytes, this);
    connect(connection_, &Connection::messageReceived, this, &Worker::onMessage);
    connect(connection_, &Connection::closed, this, &Worker::onClosed);
    socket->connectToHost(settings_.host, settings_.port);
}

void Worker::onMessage(const Message& m) {
    switch (m.type) {
        case MessageType::ServerHello:
            if (state_ != State::Connecting)
                break;
            // answer the challenge with ours
            serverNonce_ = m.nonce;
            clientNonce_ = makeNonce();
            connection_->send(
                hello(Role::Worker, clientNonce_,
                      clientProof(settings_.secret, Role::Worker, serverNonce_, clientNonce_),
                      threads(), settings_.name, cachedHash_));
            // the server's answers are sealed from its Welcome on
            connection_->startSealing(
                sessionKeys(settings_.secret, serverNonce_, clientNonce_, /*forServer=*/false));
            state_ = State::AwaitWelcome;
            return;
        case MessageType::Welcome:
            if (state_ != State::AwaitWelcome)
                break;
            onWelcome(m);
            return;
        case MessageType::Job: {
            if (state_ != State::Working)
                break;
            // run it under a local id tied to this connection
            const quint64 local = nextLocalId_++;
            inFlight_[local] = {generation_, m.id};
            pool_->submit({{local, m.x}});
            if (!pollTimer_.isActive())
                pollTimer_.start(std::max(1, settings_.pollMs));
            return;
        }
        case MessageType::Ping:
            connection_->send(pong());
            return;
        case MessageType::Finished: {
            const RunSummary summary = m.summary;
            stop();
            Q_EMIT finished(summary);
            return;
        }
        case MessageType::Refused:
            fail(QStringLiteral("refused by the server: %1").arg(m.reason));
            return;
        default:
            break;
    }
    connection_->abort(
        QStringLiteral("unexpected frame type %1 from the server").arg(static_cast<int>(m.type)));
}

void Worker::onWelcome(const Message& m) {
    // the server must know the secret too
    if (!sameProof(m.proof, serverProof(settings_.secret, serverNonce_, clientNonce_))) {
        fail(QStringLiteral("the server at %1 did not prove the shared secret")
                 .arg(connection_->peerText()));
        return;
    }
    // a new config: a new objective and its threads
    if (!m.config.isEmpty() || m.configHash != cachedHash_) {
        if (m.config.isEmpty() || configHash(m.config) != m.configHash) {
            connection_->abort(
                QStringLiteral("the server sent a config that does not match its "
                               "hash"));
            return;
        }
        inFlight_.clear();
        pool_.reset();
        calculator_.reset();
        try {
            calculator_ = factory_(m.config);
        } catch (const Error& e) {
            fail(QStringLiteral("cannot use the server's config: %1").arg(e.message()));
            return;
        }
        pool_ = std::make_unique<optim::ThreadPoolEvaluator>(*calculator_, settings_.threads);
        cachedHash_ = m.configHash;
    }
    state_ = State::Working;
    backoffMs_ = settings_.reconnectMinMs;
    Q_EMIT connected(connection_->peerText());
}

void Worker::onClosed(const QString& reason) {
    if (state_ == State::Stopped)
        return;
    // queued jobs of this connection are dropped; running ones finish and are discarded
    if (pool_)
        pool_->cancel();
    inFlight_.clear();
    connection_->disconnect(this);
    connection_->deleteLater();
    connection_ = nullptr;
    state_ = State::Idle;
    const int retry = backoffMs_;
    backoffMs_ = std::min(settings_.reconnectMaxMs, std::max(1, backoffMs_) * 2);
    reconnectTimer_.start(retry);
    Q_EMIT disconnected(reason, retry);
}

void Worker::fail(const QString& message) {
    stop();
    Q_EMIT failed(message);
}

// ------------------------------------------------------------------------------------------------
// results and time-outs

void Worker::pollResults() {
    if (!pool_) {
        pollTimer_.stop();
        return;
    }
    for (const optim::EvaluationResult& r : pool_->collect(0)) {
        auto it = inFlight_.find(r.id);
        if (it == inFlight_.end())
            continue;
        const InFlight job = it->second;
        inFlight_.erase(it);
        // only to the connection that asked for it
        if (job.generation == generation_ && state_ == State::Working && connection_) {
            connection_->send(result({job.serverId, r.evaluation}));
            ++resultsSent_;
        }
    }
    if (pool_->outstanding() == 0)
        pollTimer_.stop();
}

void Worker::watchdog() {
    if (!connection_ || state_ == State::Stopped)
        return;
    // a server that does not answer, or a connection attempt that takes too long
    if (state_ == State::Working && connection_->idleMs() > settings_.peerTimeoutMs)
        connection_->abort(
            QStringLiteral("the server was silent for %1 ms").arg(connection_->idleMs()));
    else if (state_ != State::Working && connection_->ageMs() > settings_.connectTimeoutMs)
        connection_->abort(QStringLiteral("no answer from %1:%2 within %3 ms")
                               .arg(settings_.host)
                               .arg(settings_.port)
                               .arg(settings_.connectTimeoutMs));
}

}  // namespace roombots::net
