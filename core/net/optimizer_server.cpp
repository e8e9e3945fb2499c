#include "core/net/optimizer_server.h"

#include "core/util/error.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <algorithm>
#include <cmath>

namespace roombots::net {

// one connected client
struct OptimizerServer::Peer {
    Connection* connection = nullptr;
    QByteArray serverNonce;
    bool authenticated = false;
    Role role = Role::Worker;
    int threads = 0;
    QString name;
    std::set<quint64> jobs;  // ids running on it
};

OptimizerServer::OptimizerServer(QByteArray config, ServerSettings settings, QObject* parent)
    : QObject(parent),
      config_(std::move(config)),
      configHash_(configHash(config_)),
      settings_(std::move(settings)) {
    registerMetaTypes();
    clock_.start();
    connect(&listener_, &QTcpServer::newConnection, this, &OptimizerServer::onNewConnection);
    connect(&housekeepingTimer_, &QTimer::timeout, this, &OptimizerServer::housekeeping);
}

OptimizerServer::~OptimizerServer() {
    // the connections go with the peers; no callbacks while tearing down
    for (const auto& p : peers_) {
        p->connection->disconnect(this);
        delete p->connection;
    }
    peers_.clear();
}

void OptimizerServer::listen() {
    // no secret only where no other machine can reach the server
    if (settings_.secret.isEmpty() && !settings_.bindAddress.isLoopback())
        throw Error(QStringLiteral("refusing to listen on %1 without a shared secret (give a "
                                   "token file)")
                        .arg(settings_.bindAddress.toString()));
    if (!listener_.listen(settings_.bindAddress, settings_.port))
        throw Error(QStringLiteral("cannot listen on %1:%2: %3")
                        .arg(settings_.bindAddress.toString())
                        .arg(settings_.port)
                        .arg(listener_.errorString()));
    housekeepingTimer_.start(std::max(1, settings_.housekeepingMs));
}

quint16 OptimizerServer::port() const {
    return listener_.serverPort();
}

void OptimizerServer::setLocalEvaluator(std::unique_ptr<optim::Evaluator> local, int maxJobs) {
    local_ = std::move(local);
    localSlots_ = local_ ? std::max(1, maxJobs) : 0;
}

// ------------------------------------------------------------------------------------------------
// the Evaluator interface

void OptimizerServer::submit(const std::vector<optim::Candidate>& candidates) {
    for (const optim::Candidate& c : candidates) {
        if (!unanswered_.insert(c.id).second)
            continue;  // already in the server
        queue_.push_back(c);
    }
    dispatch();
}

std::vector<optim::EvaluationResult> OptimizerServer::collect(int timeoutMs) {
    dispatch();
    // what is ready now, network included
    pollLocal(0);
    QCoreApplication::processEvents();
    // then wait for a result, serving the network meanwhile
    QElapsedTimer waited;
    waited.start();
    while (results_.empty() && !unanswered_.empty() && waited.elapsed() < timeoutMs) {
        const int left = static_cast<int>(std::max<qint64>(1, timeoutMs - waited.elapsed()));
        if (localBusy_ > 0) {
            pollLocal(std::min(left, std::max(1, settings_.localPollMs)));
            QCoreApplication::processEvents();
        } else {
            QEventLoop loop;
            waiting_ = &loop;
            QTimer::singleShot(left, &loop, &QEventLoop::quit);
            loop.exec();
            waiting_ = nullptr;
        }
    }
    std::vector<optim::EvaluationResult> out;
    out.swap(results_);
    return out;
}

int OptimizerServer::outstanding() const {
    return static_cast<int>(unanswered_.size() + results_.size());
}

int OptimizerServer::cancel() {
    // the jobs nobody runs now
    const int dropped = static_cast<int>(queue_.size());
    for (const optim::Candidate& c : queue_)
        unanswered_.erase(c.id);
    queue_.clear();
    return dropped;
}

void OptimizerServer::processEventsFor(int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
        if (localBusy_ > 0) {
            pollLocal(std::max(1, settings_.localPollMs));
            QCoreApplication::processEvents();
        } else {
            QEventLoop loop;
            QTimer::singleShot(static_cast<int>(std::max<qint64>(1, ms - t.elapsed())), &loop,
                               &QEventLoop::quit);
            loop.exec();
        }
    }
}

// ------------------------------------------------------------------------------------------------
// progress and the end of the run

void OptimizerServer::publish(const optim::LogRow& row) {
    history_.push_back(row);
    const Message m = progress(row);
    for (const auto& p : peers_)
        if (p->authenticated && p->role == Role::Observer)
            p->connection->send(m);
}

void OptimizerServer::finish(const RunSummary& summary, int flushMs) {
    finished_ = true;
    listener_.close();
    housekeepingTimer_.stop();
    const Message m = finished(summary);
    for (const auto& p : peers_)
        if (p->authenticated)
            p->connection->send(m);
    // let the last frames leave
    QElapsedTimer t;
    t.start();
    auto pending = [this] {
        for (const auto& p : peers_)
            if (p->connection->isOpen() && p->connection->socket()->bytesToWrite() > 0)
                return true;
        return false;
    };
    while (pending() && t.elapsed() < flushMs) {
        for (const auto& p : peers_)
            p->connection->socket()->waitForBytesWritten(10);
        QCoreApplication::processEvents();
    }
    // then close every connection
    std::vector<Connection*> connections;
    for (const auto& p : peers_)
        connections.push_back(p->connection);
    for (Connection* c : connections)
        c->close(QStringLiteral("run finished"));
}

int OptimizerServer::workerCount() const {
    return static_cast<int>(std::count_if(peers_.begin(), peers_.end(), [](const auto& p) {
        return p->authenticated && p->role == Role::Worker;
    }));
}

int OptimizerServer::remoteThreads() const {
    int n = 0;
    for (const auto& p : peers_)
        if (p->authenticated && p->role == Role::Worker)
            n += p->threads;
    return n;
}

// ------------------------------------------------------------------------------------------------
// connections

void OptimizerServer::onNewConnection() {
    while (QTcpSocket* socket = listener_.nextPendingConnection()) {
        auto peer = std::make_unique<Peer>();
        Peer* p = peer.get();
        // small frames until it has authenticated
        p->connection = new Connection(
            socket, std::min(settings_.maxFrameBytes, kHandshakeMaxFrameBytes), this);
        p->serverNonce = makeNonce();
        connect(p->connection, &Connection::messageReceived, this,
                [this, p](const Message& m) { onMessage(p, m); });
        connect(p->connection, &Connection::closed, this,
                [this, p](const QString& reason) { onClosed(p, reason); });
        peers_.push_back(std::move(peer));
        // the challenge
        p->connection->send(serverHello(p->serverNonce));
    }
}

void OptimizerServer::onMessage(Peer* peer, const Message& m) {
    if (!peer->authenticated) {
        authenticate(peer, m);
        return;
    }
    switch (m.type) {
        case MessageType::Result:
            if (peer->role != Role::Worker) {
                peer->connection->abort(QStringLiteral("result from an observer"));
                return;
            }
            onResult({m.id, m.evaluation}, peer);
            break;
        case MessageType::Pong:
            break;  // the connection noted the activity
        default:
            peer->connection->abort(
                QStringLiteral("unexpected frame type %1").arg(static_cast<int>(m.type)));
    }
}

void OptimizerServer::authenticate(Peer* peer, const Message& m) {
    auto refuse = [peer](const QString& reason) {
        peer->connection->send(refused(reason));
        peer->connection->close(reason);
    };
    if (m.type != MessageType::Hello) {
        peer->connection->abort(QStringLiteral("expected a Hello frame"));
        return;
    }
    // the proof of the secret on our challenge
    if (m.nonce.size() != kNonceBytes ||
        !sameProof(m.proof, clientProof(settings_.secret, m.role, peer->serverNonce, m.nonce))) {
        refuse(QStringLiteral("authentication failed"));
        return;
    }
    if (m.role == Role::Worker && (m.threads < 1 || m.threads > 4096)) {
        refuse(QStringLiteral("invalid number of threads %1").arg(m.threads));
        return;
    }
    peer->authenticated = true;
    peer->connection->setMaxFrameBytes(settings_.maxFrameBytes);
    peer->role = m.role;
    peer->threads = m.role == Role::Worker ? m.threads : 0;
    peer->name = m.name.left(200);
    // our proof, and the config unless the client has it already
    const bool cached = m.configHash == configHash_;
    peer->connection->send(welcome(serverProof(settings_.secret, peer->serverNonce, m.nonce),
                                   configHash_, cached ? QByteArray() : config_,
                                   settings_.heartbeatMs));
    if (peer->role == Role::Observer) {
        ++stats_.observersJoined;
        for (const optim::LogRow& row : history_)
            peer->connection->send(progress(row));
    }
    Q_EMIT clientJoined(peer->name, peer->role, peer->threads);
    dispatch();
}

void OptimizerServer::onClosed(Peer* peer, const QString& reason) {
    // its jobs go back to the front of the queue, in id order
    const std::vector<quint64> jobs(peer->jobs.rbegin(), peer->jobs.rend());
    int requeued = 0;
    for (quint64 id : jobs)
        if (requeue(id, peer))
            ++requeued;
    if (peer->authenticated) {
        if (peer->role == Role::Worker && !finished_)
            ++stats_.workersLost;
        Q_EMIT clientLeft(peer->name, reason, requeued);
    } else {
        ++stats_.clientsRejected;
        Q_EMIT clientRejected(peer->connection->peerText(), reason);
    }
    // forget it (the connection object may be the caller: delete it later)
    peer->connection->disconnect(this);
    peer->connection->deleteLater();
    peers_.erase(std::find_if(peers_.begin(), peers_.end(),
                              [peer](const auto& p) { return p.get() == peer; }));
    dispatch();
}

// ------------------------------------------------------------------------------------------------
// jobs

void OptimizerServer::onResult(const optim::EvaluationResult& r, Peer* from) {
    // the sender has a thread free again
    if (from)
        from->jobs.erase(r.id);
    // the first result of a job wins; later ones are ignored
    if (unanswered_.erase(r.id) == 0) {
        ++stats_.resultsIgnored;
        return;
    }
    // (a worker that still runs it keeps it on its count until it answers too)
    running_.erase(r.id);
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(),
                                [&r](const optim::Candidate& c) { return c.id == r.id; }),
                 queue_.end());
    optim::EvaluationResult checked = r;
    if (checked.evaluation.ok && !std::isfinite(checked.evaluation.value))
        checked.evaluation = optim::Evaluation::failure(QStringLiteral("non-finite value"));
    results_.push_back(std::move(checked));
    wake();
    dispatch();
}

bool OptimizerServer::requeue(quint64 id, const Peer* from) {
    auto running = running_.find(id);
    if (running == running_.end() || (from && running->second.peer != from))
        return false;
    queue_.push_front(running->second.candidate);
    running_.erase(running);
    ++stats_.jobsRequeued;
    return true;
}

OptimizerServer::Peer* OptimizerServer::freestWorker() const {
    Peer* best = nullptr;
    int bestFree = 0;
    for (const auto& p : peers_) {
        if (!p->authenticated || p->role != Role::Worker || !p->connection->isOpen())
            continue;
        const int free = p->threads - static_cast<int>(p->jobs.size());
        if (free > bestFree) {
            best = p.get();
            bestFree = free;
        }
    }
    return best;
}

void OptimizerServer::dispatch() {
    while (!queue_.empty()) {
        const optim::Candidate c = queue_.front();
        // local threads first, then the worker with the most free threads
        if (local_ && localBusy_ < localSlots_) {
            queue_.pop_front();
            running_[c.id] = {c, nullptr, 0};
            ++localBusy_;
            ++stats_.jobsLocal;
            local_->submit({c});
            wake();
            continue;
        }
        Peer* peer = freestWorker();
        if (!peer)
            return;
        queue_.pop_front();
        running_[c.id] = {c, peer, clock_.elapsed() + settings_.jobTimeoutMs};
        peer->jobs.insert(c.id);
        ++stats_.jobsSent;
        peer->connection->send(job(c));
    }
}

void OptimizerServer::pollLocal(int timeoutMs) {
    if (!local_ || localBusy_ == 0)
        return;
    for (const optim::EvaluationResult& r : local_->collect(timeoutMs)) {
        --localBusy_;
        onResult(r, nullptr);
    }
}

void OptimizerServer::wake() {
    if (waiting_)
        waiting_->quit();
}

void OptimizerServer::housekeeping() {
    const qint64 now = clock_.elapsed();
    // clients that do not authenticate in time, or fall silent
    std::vector<std::pair<Connection*, QString>> drop;
    for (const auto& p : peers_) {
        if (!p->connection->isOpen())
            continue;
        if (!p->authenticated && p->connection->ageMs() > settings_.handshakeTimeoutMs)
            drop.push_back(
                {p->connection,
                 QStringLiteral("no handshake within %1 ms").arg(settings_.handshakeTimeoutMs)});
        else if (p->authenticated && p->connection->idleMs() > settings_.peerTimeoutMs)
            drop.push_back(
                {p->connection, QStringLiteral("silent for %1 ms").arg(p->connection->idleMs())});
    }
    for (auto& [connection, reason] : drop)
        connection->abort(reason);
    // heartbeats
    if (now - lastHeartbeatMs_ >= settings_.heartbeatMs) {
        lastHeartbeatMs_ = now;
        for (const auto& p : peers_)
            if (p->authenticated)
                p->connection->send(ping());
    }
    // jobs past their time-out are handed out again
    std::vector<std::pair<quint64, QString>> late;
    for (const auto& [id, j] : running_)
        if (j.peer && now > j.deadlineMs)
            late.push_back({id, j.peer->name});
    // (the late worker keeps the job on its count until it answers: it is busy with it)
    for (auto it = late.rbegin(); it != late.rend(); ++it) {
        requeue(it->first, nullptr);
        Q_EMIT jobTimedOut(it->first, it->second);
    }
    dispatch();
}

// ------------------------------------------------------------------------------------------------

optim::RunResult serveOptimization(optim::Optimizer& optimizer, OptimizerServer& server,
                                   const optim::RunCallbacks& callbacks,
                                   const optim::RunOptions& options) {
    // observers joining a resumed run see its earlier rows too
    for (const optim::LogRow& row : optimizer.log())
        server.publish(row);
    optim::RunCallbacks withProgress = callbacks;
    withProgress.onIteration = [&server, &callbacks](const optim::LogRow& row) {
        server.publish(row);
        if (callbacks.onIteration)
            callbacks.onIteration(row);
    };
    optim::RunResult r;
    try {
        r = optim::runOptimization(optimizer, server, withProgress, options);
    } catch (...) {
        server.finish({QStringLiteral("error"), optimizer.evaluations(), optimizer.bestValue()});
        throw;
    }
    server.finish({r.stopReason, r.evaluations, r.bestValue});
    return r;
}

}  // namespace roombots::net
