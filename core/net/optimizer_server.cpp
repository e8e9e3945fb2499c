#include "core/net/optimizer_server.h"

#include "core/util/error.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QRandomGenerator>
#include <QTcpServer>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>

namespace roombots::net {

namespace {

// the ids of the checks run on the local evaluator (candidate ids stay far below)
constexpr quint64 kCheckBit = quint64(1) << 63;

// an evaluation as the server counts it: an "ok" with a non-finite value is a failure
optim::Evaluation counted(const optim::Evaluation& e) {
    if (e.ok && !std::isfinite(e.value))
        return optim::Evaluation::failure(QStringLiteral("non-finite value"));
    return e;
}

// the same evaluation to the bit: both failed, or the same value
bool sameEvaluation(const optim::Evaluation& a, const optim::Evaluation& b) {
    if (a.ok != b.ok)
        return false;
    return !a.ok || std::memcmp(&a.value, &b.value, sizeof(double)) == 0;
}

// one connected client
struct Peer {
    Connection* connection = nullptr;
    QByteArray serverNonce;
    bool authenticated = false;
    Role role = Role::Worker;
    int threads = 0;
    QString name;
    std::set<quint64> jobs;  // ids running on it
    int allowance = 1;       // jobs it may hold: one more per result returned, up to threads
    int confirmed = 0;       // results of it that matched their check
};

}  // namespace

// What the network thread hands to the driver: the results, and a nudge when signals are
// queued for the server object. The only state both threads touch.
struct OptimizerServer::Mailbox {
    std::mutex mutex;
    std::condition_variable ready;
    std::vector<optim::EvaluationResult> results;
    bool signalsQueued = false;

    void deliver(const optim::EvaluationResult& r) {
        {
            std::lock_guard<std::mutex> lock(mutex);
            results.push_back(r);
        }
        ready.notify_all();
    }
    void nudge() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            signalsQueued = true;
        }
        ready.notify_all();
    }
};

// The server proper: the listener, the connections, the jobs and the local evaluator. Lives
// in the network thread; every member function runs there.
class OptimizerServer::Hub : public QObject {
public:
    Hub(OptimizerServer* owner, Mailbox& mailbox, QByteArray config, ServerSettings settings)
        : owner_(owner),
          mailbox_(mailbox),
          config_(std::move(config)),
          configHash_(configHash(config_)),
          settings_(std::move(settings)),
          listener_(this),
          housekeepingTimer_(this),
          localPoll_(this),
          verifyDraw_(QRandomGenerator::system()->generate()) {
        clock_.start();
        connect(&listener_, &QTcpServer::newConnection, this, &Hub::onNewConnection);
        connect(&housekeepingTimer_, &QTimer::timeout, this, &Hub::housekeeping);
        localPoll_.setInterval(std::max(1, settings_.localPollMs));
        connect(&localPoll_, &QTimer::timeout, this, &Hub::pollLocal);
    }
    ~Hub() override {
        // the connections go with the peers; no callbacks while tearing down
        for (const auto& p : peers_) {
            p->connection->disconnect(this);
            delete p->connection;
        }
        peers_.clear();
    }

    // the driver's requests, run here
    QString listen();
    void setLocalEvaluator(std::unique_ptr<optim::Evaluator> local, int maxJobs, bool runsJobs);
    void submit(const std::vector<optim::Candidate>& candidates);
    std::vector<quint64> cancel();
    void publish(const optim::LogRow& row);
    void finish(const RunSummary& summary, int flushMs);
    void setRunLimits(const RunLimits& l);

    quint16 port() const { return listener_.serverPort(); }
    int workerCount() const;
    int remoteThreads() const;
    const ServerStats& stats() const { return stats_; }

private:
    struct Job {
        optim::Candidate candidate;
        Peer* peer = nullptr;  // nullptr: local
        qint64 sentMs = 0;
        qint64 deadlineMs = 0;
        bool speculated = false;  // already run again elsewhere once
    };
    // a remote result waiting for its check
    struct Held {
        optim::Evaluation evaluation;
        Peer* peer = nullptr;  // nullptr once the worker is gone
    };

    // emits a signal of the server object in its own thread, and nudges a waiting collect()
    template <typename F>
    void signal(F emitter) {
        OptimizerServer* owner = owner_;
        QMetaObject::invokeMethod(
            owner, [owner, emitter] { emitter(owner); }, Qt::QueuedConnection);
        mailbox_.nudge();
    }

    void onNewConnection();
    void onMessage(Peer* peer, const Message& m);
    void onClosed(Peer* peer, const QString& reason);
    void authenticate(Peer* peer, const Message& m);
    void onResult(const optim::EvaluationResult& r, Peer* from);
    void onCheck(const optim::EvaluationResult& r);
    void deliver(const optim::EvaluationResult& r);
    bool needsCheck(const Peer* peer);
    void ban(Peer* peer, quint64 id);
    void noteDuration(qint64 ms);
    void housekeeping();
    void dispatch();
    bool requeue(quint64 id, const Peer* from);
    void pollLocal();
    Peer* freestWorker() const;
    bool spareCapacity(const Peer* except) const;

    OptimizerServer* owner_;
    Mailbox& mailbox_;
    QByteArray config_;
    QByteArray configHash_;
    RunLimits limits_;
    ServerSettings settings_;
    QTcpServer listener_;
    QTimer housekeepingTimer_;
    QTimer localPoll_;
    QElapsedTimer clock_;
    qint64 lastHeartbeatMs_ = 0;
    std::vector<std::unique_ptr<Peer>> peers_;

    // jobs: unanswered ids, the queue, the jobs out
    std::set<quint64> unanswered_;
    std::deque<optim::Candidate> queue_;
    std::map<quint64, Job> running_;
    double typicalJobMs_ = 0;  // running mean of job durations, 0 until one is known

    // verification: results held for their check, the checks to run, who is banned
    std::map<quint64, Held> held_;
    std::deque<optim::Candidate> checks_;
    std::set<QString> banned_;     // "name@address"
    QRandomGenerator verifyDraw_;  // the share's draw, seeded by the system's generator

    // local evaluation
    std::unique_ptr<optim::Evaluator> local_;
    int localSlots_ = 0;
    int localBusy_ = 0;
    bool localRunsJobs_ = true;

    std::vector<optim::LogRow> history_;
    ServerStats stats_;
    bool finished_ = false;
};

// ------------------------------------------------------------------------------------------------
// the server object: the driver's side

OptimizerServer::OptimizerServer(QByteArray config, ServerSettings settings, QObject* parent)
    : QObject(parent), settings_(settings), mailbox_(std::make_unique<Mailbox>()) {
    registerMetaTypes();
    network_ = new QThread();
    network_->setObjectName(QStringLiteral("optimizer server"));
    hub_ = new Hub(this, *mailbox_, std::move(config), std::move(settings));
    hub_->moveToThread(network_);
    network_->start();
}

OptimizerServer::~OptimizerServer() {
    // the hub goes in its own thread (its sockets and timers belong there), then the thread
    onNetwork([this] {
        delete hub_;
        hub_ = nullptr;
    });
    network_->quit();
    network_->wait();
    delete network_;
}

template <typename F>
void OptimizerServer::onNetwork(F&& f) const {
    if (QThread::currentThread() == network_)
        f();
    else
        QMetaObject::invokeMethod(hub_, std::forward<F>(f), Qt::BlockingQueuedConnection);
}

void OptimizerServer::listen() {
    QString error;
    onNetwork([&] { error = hub_->listen(); });
    if (!error.isEmpty())
        throw Error(error);
    onNetwork([&] { port_ = hub_->port(); });
}

void OptimizerServer::setLocalEvaluator(std::unique_ptr<optim::Evaluator> local, int maxJobs,
                                        bool runsJobs) {
    onNetwork([&] { hub_->setLocalEvaluator(std::move(local), maxJobs, runsJobs); });
}

void OptimizerServer::submit(const std::vector<optim::Candidate>& candidates) {
    std::vector<optim::Candidate> fresh;
    for (const optim::Candidate& c : candidates)
        if (pending_.insert(c.id).second)  // (an id already in the server is not run twice)
            fresh.push_back(c);
    if (fresh.empty())
        return;
    Hub* hub = hub_;
    QMetaObject::invokeMethod(
        hub, [hub, fresh] { hub->submit(fresh); }, Qt::QueuedConnection);
}

std::vector<optim::EvaluationResult> OptimizerServer::collect(int timeoutMs) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(std::max(0, timeoutMs));
    std::vector<optim::EvaluationResult> out;
    for (;;) {
        deliverSignals();
        std::unique_lock<std::mutex> lock(mailbox_->mutex);
        mailbox_->ready.wait_until(lock, deadline, [this] {
            return !mailbox_->results.empty() || mailbox_->signalsQueued || pending_.empty();
        });
        const bool signalsQueued = std::exchange(mailbox_->signalsQueued, false);
        out.swap(mailbox_->results);
        lock.unlock();
        if (!out.empty() || pending_.empty() || std::chrono::steady_clock::now() >= deadline ||
            !signalsQueued)
            break;
    }
    deliverSignals();
    for (const optim::EvaluationResult& r : out)
        pending_.erase(r.id);
    return out;
}

void OptimizerServer::deliverSignals() {
    if (QThread::currentThread() == thread())
        QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
}

int OptimizerServer::outstanding() const {
    return static_cast<int>(pending_.size());
}

int OptimizerServer::cancel() {
    std::vector<quint64> dropped;
    onNetwork([&] { dropped = hub_->cancel(); });
    for (quint64 id : dropped)
        pending_.erase(id);
    return static_cast<int>(dropped.size());
}

void OptimizerServer::publish(const optim::LogRow& row) {
    Hub* hub = hub_;
    QMetaObject::invokeMethod(
        hub, [hub, row] { hub->publish(row); }, Qt::QueuedConnection);
}

void OptimizerServer::setRunLimits(const RunLimits& limits) {
    onNetwork([&] { hub_->setRunLimits(limits); });
}

void OptimizerServer::finish(const RunSummary& summary, int flushMs) {
    finished_ = true;
    onNetwork([&] { hub_->finish(summary, flushMs); });
    deliverSignals();
}

int OptimizerServer::workerCount() const {
    int n = 0;
    onNetwork([&] { n = hub_->workerCount(); });
    return n;
}

int OptimizerServer::remoteThreads() const {
    int n = 0;
    onNetwork([&] { n = hub_->remoteThreads(); });
    return n;
}

ServerStats OptimizerServer::stats() const {
    ServerStats s;
    onNetwork([&] { s = hub_->stats(); });
    return s;
}

// ------------------------------------------------------------------------------------------------
// the hub: requests from the driver

QString OptimizerServer::Hub::listen() {
    // no secret only where no other machine can reach the server
    if (settings_.secret.isEmpty() && !settings_.bindAddress.isLoopback())
        return QStringLiteral(
                   "refusing to listen on %1 without a shared secret (give a "
                   "token file)")
            .arg(settings_.bindAddress.toString());
    if (settings_.verifyFraction > 0 && !local_)
        return QStringLiteral("verification needs a local evaluator to run its checks");
    if (!listener_.listen(settings_.bindAddress, settings_.port))
        return QStringLiteral("cannot listen on %1:%2: %3")
            .arg(settings_.bindAddress.toString())
            .arg(settings_.port)
            .arg(listener_.errorString());
    housekeepingTimer_.start(std::max(1, settings_.housekeepingMs));
    return QString();
}

void OptimizerServer::Hub::setLocalEvaluator(std::unique_ptr<optim::Evaluator> local, int maxJobs,
                                             bool runsJobs) {
    local_ = std::move(local);
    localSlots_ = local_ ? std::max(1, maxJobs) : 0;
    localRunsJobs_ = runsJobs;
}

void OptimizerServer::Hub::submit(const std::vector<optim::Candidate>& candidates) {
    for (const optim::Candidate& c : candidates) {
        if (!unanswered_.insert(c.id).second)
            continue;  // already in the server
        queue_.push_back(c);
    }
    dispatch();
}

std::vector<quint64> OptimizerServer::Hub::cancel() {
    // the jobs nobody runs now
    std::vector<quint64> dropped;
    for (const optim::Candidate& c : queue_) {
        unanswered_.erase(c.id);
        dropped.push_back(c.id);
    }
    queue_.clear();
    return dropped;
}

void OptimizerServer::Hub::setRunLimits(const RunLimits& l) {
    limits_ = l;
    const Message m = limits(l);
    for (const auto& p : peers_)
        if (p->authenticated && p->role == Role::Observer)
            p->connection->send(m);
}

void OptimizerServer::Hub::publish(const optim::LogRow& row) {
    history_.push_back(row);
    const Message m = progress(row);
    for (const auto& p : peers_)
        if (p->authenticated && p->role == Role::Observer)
            p->connection->send(m);
}

void OptimizerServer::Hub::finish(const RunSummary& summary, int flushMs) {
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
    }
    // then close every connection
    std::vector<Connection*> connections;
    for (const auto& p : peers_)
        connections.push_back(p->connection);
    for (Connection* c : connections)
        c->close(QStringLiteral("run finished"));
}

int OptimizerServer::Hub::workerCount() const {
    return static_cast<int>(std::count_if(peers_.begin(), peers_.end(), [](const auto& p) {
        return p->authenticated && p->role == Role::Worker;
    }));
}

int OptimizerServer::Hub::remoteThreads() const {
    int n = 0;
    for (const auto& p : peers_)
        if (p->authenticated && p->role == Role::Worker)
            n += p->threads;
    return n;
}

// ------------------------------------------------------------------------------------------------
// the hub: connections

void OptimizerServer::Hub::onNewConnection() {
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

void OptimizerServer::Hub::onMessage(Peer* peer, const Message& m) {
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

void OptimizerServer::Hub::authenticate(Peer* peer, const Message& m) {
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
    if (banned_.count(m.name.left(200) + QLatin1Char('@') + peer->connection->peerAddress())) {
        refuse(QStringLiteral("banned from this run: a result differed from its check"));
        return;
    }
    // from here on every frame is sealed, the Welcome (with the config) first
    peer->connection->startSealing(
        sessionKeys(settings_.secret, peer->serverNonce, m.nonce, /*forServer=*/true));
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
        peer->connection->send(limits(limits_));
        for (const optim::LogRow& row : history_)
            peer->connection->send(progress(row));
    }
    signal([name = peer->name, role = peer->role, threads = peer->threads](OptimizerServer* s) {
        Q_EMIT s->clientJoined(name, role, threads);
    });
    dispatch();
}

void OptimizerServer::Hub::onClosed(Peer* peer, const QString& reason) {
    // its jobs go back to the front of the queue, in id order
    const std::vector<quint64> jobs(peer->jobs.rbegin(), peer->jobs.rend());
    for (auto& [id, held] : held_)
        if (held.peer == peer)
            held.peer = nullptr;
    int requeued = 0;
    for (quint64 id : jobs)
        if (requeue(id, peer))
            ++requeued;
    if (peer->authenticated) {
        if (peer->role == Role::Worker && !finished_)
            ++stats_.workersLost;
        signal([name = peer->name, reason, requeued](OptimizerServer* s) {
            Q_EMIT s->clientLeft(name, reason, requeued);
        });
    } else {
        ++stats_.clientsRejected;
        signal([address = peer->connection->peerText(), reason](OptimizerServer* s) {
            Q_EMIT s->clientRejected(address, reason);
        });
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

void OptimizerServer::Hub::onResult(const optim::EvaluationResult& r, Peer* from) {
    if (from) {
        // only for a job it holds
        if (from->jobs.erase(r.id) == 0) {
            ++stats_.resultsRejected;
            from->connection->abort(
                QStringLiteral("result for job %1, which it was not given").arg(r.id));
            return;
        }
        // it has shown it answers: one job more, up to its threads
        from->allowance = std::min(from->threads, from->allowance + 1);
    }
    // the first result of a job wins (one held for its check counts); later ones are ignored
    if (unanswered_.count(r.id) == 0 || held_.count(r.id) != 0) {
        ++stats_.resultsIgnored;
        dispatch();
        return;
    }
    const optim::EvaluationResult checked{r.id, counted(r.evaluation)};
    const auto job = running_.find(r.id);
    if (job != running_.end())
        noteDuration(clock_.elapsed() - job->second.sentMs);
    if (from && needsCheck(from)) {
        // held until the same job has run here; nobody else runs it meanwhile
        optim::Candidate candidate;
        if (job != running_.end()) {
            candidate = job->second.candidate;
        } else {
            const auto queued =
                std::find_if(queue_.begin(), queue_.end(),
                             [&r](const optim::Candidate& c) { return c.id == r.id; });
            if (queued == queue_.end()) {
                deliver(checked);  // (cannot happen: an unanswered job is running or queued)
                return;
            }
            candidate = *queued;
        }
        running_.erase(r.id);
        queue_.erase(std::remove_if(queue_.begin(), queue_.end(),
                                    [&r](const optim::Candidate& c) { return c.id == r.id; }),
                     queue_.end());
        held_[r.id] = {checked.evaluation, from};
        candidate.id = r.id | kCheckBit;
        checks_.push_back(std::move(candidate));
        dispatch();
        return;
    }
    deliver(checked);
}

void OptimizerServer::Hub::onCheck(const optim::EvaluationResult& check) {
    ++stats_.resultsChecked;
    const quint64 id = check.id & ~kCheckBit;
    const optim::EvaluationResult trusted{id, counted(check.evaluation)};
    const auto held = held_.find(id);
    if (held != held_.end()) {
        Peer* peer = held->second.peer;
        const bool same = sameEvaluation(held->second.evaluation, trusted.evaluation);
        held_.erase(held);
        if (peer && same)
            ++peer->confirmed;
        else if (peer)
            ban(peer, id);
    }
    // the checked value is the job's result
    if (unanswered_.count(id) != 0)
        deliver(trusted);
    else
        dispatch();
}

void OptimizerServer::Hub::deliver(const optim::EvaluationResult& r) {
    unanswered_.erase(r.id);
    // (a worker that still runs it keeps it on its count until it answers too)
    running_.erase(r.id);
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(),
                                [&r](const optim::Candidate& c) { return c.id == r.id; }),
                 queue_.end());
    mailbox_.deliver(r);
    dispatch();
}

bool OptimizerServer::Hub::needsCheck(const Peer* peer) {
    if (settings_.verifyFraction <= 0 || !local_)
        return false;
    if (peer->confirmed < settings_.probationResults)
        return true;
    // a share the worker cannot predict
    return verifyDraw_.generateDouble() < settings_.verifyFraction;
}

void OptimizerServer::Hub::ban(Peer* peer, quint64 id) {
    ++stats_.workersBanned;
    banned_.insert(peer->name + QLatin1Char('@') + peer->connection->peerAddress());
    // its other results waiting for their checks are not believed either: the checks decide
    for (auto& [heldId, held] : held_)
        if (held.peer == peer)
            held.peer = nullptr;
    signal([name = peer->name, address = peer->connection->peerText(), id](OptimizerServer* s) {
        Q_EMIT s->workerBanned(name, address, id);
    });
    peer->connection->abort(
        QStringLiteral("banned: its result for job %1 differs from the check").arg(id));
}

void OptimizerServer::Hub::noteDuration(qint64 ms) {
    const double d = static_cast<double>(std::max<qint64>(0, ms));
    typicalJobMs_ = typicalJobMs_ > 0 ? 0.8 * typicalJobMs_ + 0.2 * d : std::max(1.0, d);
}

bool OptimizerServer::Hub::requeue(quint64 id, const Peer* from) {
    auto running = running_.find(id);
    if (running == running_.end() || (from && running->second.peer != from))
        return false;
    queue_.push_front(running->second.candidate);
    if (Peer* late = running->second.peer)
        late->allowance = 1;  // it did not answer in time: one job at a time again
    running_.erase(running);
    ++stats_.jobsRequeued;
    return true;
}

Peer* OptimizerServer::Hub::freestWorker() const {
    Peer* best = nullptr;
    int bestFree = 0;
    for (const auto& p : peers_) {
        if (!p->authenticated || p->role != Role::Worker || !p->connection->isOpen())
            continue;
        const int free = std::min(p->threads, p->allowance) - static_cast<int>(p->jobs.size());
        if (free > bestFree) {
            best = p.get();
            bestFree = free;
        }
    }
    return best;
}

bool OptimizerServer::Hub::spareCapacity(const Peer* except) const {
    if (local_ && localRunsJobs_ && localBusy_ < localSlots_)
        return true;
    const Peer* p = freestWorker();
    return p && p != except;
}

void OptimizerServer::Hub::dispatch() {
    // the checks first: results wait for them
    while (!checks_.empty() && local_ && localBusy_ < localSlots_) {
        ++localBusy_;
        local_->submit({checks_.front()});
        checks_.pop_front();
        localPoll_.start();
    }
    while (!queue_.empty()) {
        const optim::Candidate c = queue_.front();
        // local threads first, then the worker with the most free threads
        if (local_ && localRunsJobs_ && localBusy_ < localSlots_) {
            queue_.pop_front();
            running_[c.id] = {c, nullptr, clock_.elapsed(), 0, false};
            ++localBusy_;
            ++stats_.jobsLocal;
            local_->submit({c});
            localPoll_.start();
            continue;
        }
        Peer* peer = freestWorker();
        if (!peer)
            return;
        queue_.pop_front();
        const qint64 now = clock_.elapsed();
        running_[c.id] = {c, peer, now, now + settings_.jobTimeoutMs, false};
        peer->jobs.insert(c.id);
        ++stats_.jobsSent;
        peer->connection->send(job(c));
    }
}

void OptimizerServer::Hub::pollLocal() {
    if (!local_ || localBusy_ == 0) {
        localPoll_.stop();
        return;
    }
    for (const optim::EvaluationResult& r : local_->collect(0)) {
        --localBusy_;
        if (r.id & kCheckBit)
            onCheck(r);
        else
            onResult(r, nullptr);
    }
    if (localBusy_ == 0)
        localPoll_.stop();
}

void OptimizerServer::Hub::housekeeping() {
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
        signal([id = it->first, worker = it->second](OptimizerServer* s) {
            Q_EMIT s->jobTimedOut(id, worker);
        });
    }
    // nothing else to do: a job that runs far longer than usual runs again elsewhere
    if (queue_.empty() && typicalJobMs_ > 0) {
        const qint64 slow =
            std::max<qint64>(settings_.minSpeculationMs,
                             static_cast<qint64>(settings_.speculationFactor * typicalJobMs_));
        std::vector<quint64> stalled;
        for (const auto& [id, j] : running_)
            if (j.peer && !j.speculated && now - j.sentMs > slow)
                stalled.push_back(id);
        for (quint64 id : stalled) {
            const auto job = running_.find(id);
            if (job == running_.end())
                continue;
            if (!spareCapacity(job->second.peer))
                break;
            requeue(id, nullptr);
            ++stats_.jobsSpeculated;
            dispatch();
            // (marked so that it is not run a third time)
            if (auto again = running_.find(id); again != running_.end())
                again->second.speculated = true;
        }
    }
    dispatch();
}

// ------------------------------------------------------------------------------------------------

optim::RunResult serveOptimization(optim::Optimizer& optimizer, OptimizerServer& server,
                                   const optim::RunCallbacks& callbacks,
                                   const optim::RunOptions& options) {
    // observers learn how long the run goes, and those joining a resumed run see its earlier
    // rows too
    const optim::OptimizerSettings& limits = optimizer.settings();
    server.setRunLimits({limits.maxIterations, limits.maxEvaluations < optim::kMaxEvaluationsLimit
                                                   ? limits.maxEvaluations
                                                   : 0});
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
