#include "sim/remote_run.h"

#include "core/model/config_xml.h"
#include "core/net/observer_client.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"
#include "sim/remote_worker.h"

#include <algorithm>

namespace roombots::sim {

namespace {
// rows arriving this soon after the one before come in a burst (the server's history sent to
// an observer that joins), not as live progress [ms]
constexpr qint64 kBurstMs = 20;
}  // namespace

bool parseServerAddress(const QString& text, QString* host, quint16* port) {
    const int colon = text.lastIndexOf(QLatin1Char(':'));
    bool ok = false;
    const int p = colon > 0 ? text.mid(colon + 1).toInt(&ok) : 0;
    if (!ok || p < 1 || p > 65535)
        return false;
    QString h = text.left(colon).trimmed();
    if (h.startsWith(QLatin1Char('[')) && h.endsWith(QLatin1Char(']')))
        h = h.mid(1, h.size() - 2);
    if (h.isEmpty())
        return false;
    *host = h;
    *port = static_cast<quint16>(p);
    return true;
}

RemoteRun::RemoteRun(QObject* parent) : QObject(parent) {
    qRegisterMetaType<RemoteProgress>();
    qRegisterMetaType<Contribution>();
}

RemoteRun::~RemoteRun() {
    shutDown();
}

void RemoteRun::shutDown() {
    if (observer_) {
        observer_->disconnect(this);
        delete observer_;
        observer_ = nullptr;
    }
    // (each waits for its evaluations)
    contributing_ = nullptr;
    workers_.clear();
    for (RemoteWorker* w : findChildren<RemoteWorker*>(QString(), Qt::FindDirectChildrenOnly)) {
        w->disconnect(this);
        delete w;
    }
    if (contribution_.state != ContributionState::Ended &&
        contribution_.state != ContributionState::Refused)
        contribution_.state = ContributionState::Off;
}

bool RemoteRun::isWatching() const {
    return observer_ && observer_->isConnected();
}

void RemoteRun::connectToServer(const QString& host, quint16 port, const QByteArray& secret,
                                int threads) {
    disconnectFromServer();
    host_ = host;
    port_ = port;
    secret_ = secret;
    address_ = QStringLiteral("%1:%2").arg(host).arg(port);
    config_.reset();
    names_.clear();
    rows_.clear();
    summary_.reset();
    connectedMs_ = -1;
    rateReference_.reset();
    lastRowMs_ = -kBurstMs;
    // (workers of an earlier connection still stopping count no more)
    workers_.clear();
    jobsOfStoppedWorkers_ = 0;
    contribution_ = Contribution();

    net::ObserverSettings settings;
    settings.host = host;
    settings.port = port;
    settings.secret = secret;
    observer_ = new net::ObserverClient(settings, this);
    connect(observer_, &net::ObserverClient::connected, this, &RemoteRun::onConnected);
    connect(observer_, &net::ObserverClient::rowReceived, this, &RemoteRun::onRow);
    connect(observer_, &net::ObserverClient::runFinished, this, &RemoteRun::onFinished);
    connect(observer_, &net::ObserverClient::failed, this, &RemoteRun::onFailed);
    clock_.start();
    observer_->connectToServer();
    if (threads > 0)
        startContributing(threads);
}

void RemoteRun::disconnectFromServer() {
    closeObserver();
}

void RemoteRun::closeObserver() {
    // (called from the observer's signals: it goes later)
    if (observer_) {
        observer_->disconnect(this);
        observer_->disconnectFromServer();
        observer_->deleteLater();
        observer_ = nullptr;
    }
    stopContributing();
}

std::optional<QString> RemoteRun::unusableFor(const model::RobotConfig& design) const {
    if (!config_)
        return tr(
            "The server's config could not be read here: its best parameters cannot be "
            "used.");
    try {
        const optim::ParameterSpace remote = model::parameterSpace(*config_);
        const optim::ParameterSpace local = model::parameterSpace(design);
        if (remote == local)
            return std::nullopt;
        const QString none = tr("none");
        return tr("The server's run optimizes other open parameters (%1) than the design (%2); "
                  "open the server's file to use its best parameters.")
            .arg(remote.size() ? remote.names().join(QStringLiteral(", ")) : none,
                 local.size() ? local.names().join(QStringLiteral(", ")) : none);
    } catch (const Error& e) {
        return e.message();
    }
}

namespace {

// the same modules connected the same way (their names, joint positions, the pose and the CPG
// aside: what `roombots learn` keeps of a robot)
bool sameAssembly(const model::RobotDesign& a, const model::RobotDesign& b) {
    return std::equal(a.modules().begin(), a.modules().end(), b.modules().begin(),
                      b.modules().end(), [](const model::Module& x, const model::Module& y) {
                          return x.id == y.id && x.connection == y.connection;
                      });
}

}  // namespace

bool RemoteRun::learnsGaitOf(const model::RobotConfig& design) const {
    return config_ && sameAssembly(config_->design, design.design) &&
           unusableFor(design).has_value();
}

void RemoteRun::onConnected() {
    connectedMs_ = clock_.elapsed();
    // the run's open parameters, from the config the server sent
    const model::ConfigReadResult r =
        model::parseConfig(observer_->config(), QStringLiteral("config of %1").arg(address_));
    try {
        if (r.config) {
            names_ = model::parameterSpace(*r.config).names();
            config_ = *r.config;
        }
    } catch (const Error&) {
        config_.reset();
        names_.clear();
    }
    Q_EMIT connected();
}

void RemoteRun::onRow(const optim::LogRow& row) {
    rows_.push_back(row);
    RemoteProgress p;
    p.row = row;
    const net::RunLimits limits = observer_ ? observer_->limits() : net::RunLimits();
    p.plannedIterations = static_cast<int>(limits.iterations);
    p.plannedEvaluations = limits.evaluations;
    const qint64 now = clock_.elapsed();
    const bool burst = now - lastRowMs_ < kBurstMs;
    lastRowMs_ = now;
    // the run's history comes at once: the rate starts after it
    if (!rateReference_ || burst) {
        rateReference_ = row;
        rateReferenceMs_ = now;
    } else {
        p.live = true;
        const double seconds = static_cast<double>(now - rateReferenceMs_) / 1000.0;
        const qint64 done = row.iteration - rateReference_->iteration;
        if (seconds > 0) {
            p.evaluationsPerSecond =
                static_cast<double>(row.evaluations - rateReference_->evaluations) / seconds;
            if (p.plannedIterations > 0 && done > 0)
                p.secondsLeft =
                    seconds / static_cast<double>(done) *
                    static_cast<double>(std::max<qint64>(0, p.plannedIterations - row.iteration));
            else if (p.plannedEvaluations > 0 && p.evaluationsPerSecond > 0)
                p.secondsLeft = static_cast<double>(
                                    std::max<qint64>(0, p.plannedEvaluations - row.evaluations)) /
                                p.evaluationsPerSecond;
        }
    }
    Q_EMIT progressed(p);
}

void RemoteRun::onFinished(const net::RunSummary& summary) {
    summary_ = summary;
    closeObserver();
    Q_EMIT finished(summary);
}

void RemoteRun::onFailed(const QString& reason) {
    const QString message =
        connectedMs_ >= 0 ? tr("Lost the server at %1: %2.").arg(address_, reason)
                          : tr("Cannot watch the run of %1: %2.").arg(address_, reason) +
                                (reason.contains(QStringLiteral("refused"), Qt::CaseInsensitive)
                                     ? tr(" Is 'roombots serve' (or 'roombots learn "
                                          "--serve') running there, on that port?")
                                     : QString());
    closeObserver();
    Q_EMIT failed(message);
}

void RemoteRun::setContribution(ContributionState state, const QString& reason, int retryMs) {
    contribution_.state = state;
    contribution_.reason = reason;
    contribution_.retryMs = retryMs;
    updateJobs();
}

void RemoteRun::updateJobs() {
    qint64 n = jobsOfStoppedWorkers_;
    for (const RemoteWorker* w : workers_)
        n += w->resultsSent();
    contribution_.jobs = n;
    Q_EMIT contributionChanged(contribution_);
}

void RemoteRun::startContributing(int threads) {
    if (contributing_ || !isOpen() || threads <= 0)
        return;
    net::WorkerSettings settings;
    settings.host = host_;
    settings.port = port_;
    settings.secret = secret_;
    settings.threads = threads;
    auto* w = new RemoteWorker(settings, this);
    contributing_ = w;
    workers_.push_back(w);
    contribution_.threads = w->threads();
    contribution_.address = address_;
    // what it does, while it is the contributing worker of this connection
    auto current = [this, w] { return w == contributing_; };
    auto ofThisConnection = [this, w] {
        return std::find(workers_.begin(), workers_.end(), w) != workers_.end();
    };
    connect(w, &RemoteWorker::connected, this, [this, current](const QString& at) {
        if (current()) {
            contribution_.address = at;
            setContribution(ContributionState::Contributing);
        }
    });
    connect(w, &RemoteWorker::disconnected, this,
            [this, current](const QString& reason, int retryMs) {
                if (current())
                    setContribution(ContributionState::Retrying, reason, retryMs);
            });
    connect(w, &RemoteWorker::finished, this, [this, ofThisConnection] {
        if (ofThisConnection())
            setContribution(ContributionState::Ended);
    });
    connect(w, &RemoteWorker::failed, this, [this, ofThisConnection](const QString& message) {
        if (ofThisConnection())
            setContribution(ContributionState::Refused, message);
    });
    connect(w, &RemoteWorker::resultsSentChanged, this, [this, ofThisConnection] {
        if (ofThisConnection())
            updateJobs();
    });
    connect(w, &RemoteWorker::stopped, this, [this, w] {
        // its jobs stay counted for this connection
        auto it = std::find(workers_.begin(), workers_.end(), w);
        if (it != workers_.end()) {
            jobsOfStoppedWorkers_ += w->resultsSent();
            workers_.erase(it);
        }
        if (contributing_ == w)
            contributing_ = nullptr;
        w->deleteLater();
        updateJobs();
    });
    setContribution(ContributionState::Connecting);
    w->start();
}

void RemoteRun::stopContributing() {
    if (!contributing_)
        return;
    // it stops once its running evaluations are done (stopped())
    RemoteWorker* w = contributing_;
    contributing_ = nullptr;
    if (contribution_.state != ContributionState::Ended &&
        contribution_.state != ContributionState::Refused)
        setContribution(ContributionState::Off);
    w->stop();
}

}  // namespace roombots::sim
