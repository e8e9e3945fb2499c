#include "sim/remote_worker.h"

#include "sim/gait_evaluation.h"

#include <QThread>
#include <QTimer>

namespace roombots::sim {

// the worker's thread: the net::Worker lives and dies in it, with its event loop
class RemoteWorker::Thread : public QThread {
public:
    explicit Thread(RemoteWorker* owner) : owner_(owner) {}

protected:
    void run() override {
        const QString origin = QStringLiteral("config of %1").arg(owner_->address());
        net::Worker worker(owner_->settings_, [origin](const QByteArray& bytes) {
            return sim::makeCalculatorFromConfigBytes(bytes, origin);
        });
        // its signals, queued to the owner's thread
        connect(&worker, &net::Worker::connected, owner_, &RemoteWorker::connected);
        connect(&worker, &net::Worker::disconnected, owner_, &RemoteWorker::disconnected);
        connect(&worker, &net::Worker::finished, owner_, &RemoteWorker::finished);
        connect(&worker, &net::Worker::failed, owner_, &RemoteWorker::failed);
        // it stops by itself at the end of the run or on a fatal problem
        connect(&worker, &net::Worker::finished, &worker, [this] { quit(); });
        connect(&worker, &net::Worker::failed, &worker, [this] { quit(); });
        // the results sent, reported as they change
        QTimer counter;
        connect(&counter, &QTimer::timeout, &worker, [this, &worker] { report(worker); });
        counter.start(100);

        // (a stop() before the loop started makes exec() return at once)
        worker.start();
        exec();
        counter.stop();
        worker.stop();
        report(worker);
    }

private:
    void report(const net::Worker& worker) {
        const qint64 n = worker.resultsSent();
        if (owner_->resultsSent_.exchange(n) != n)
            Q_EMIT owner_->resultsSentChanged(n);
    }

    RemoteWorker* owner_;
};

RemoteWorker::RemoteWorker(net::WorkerSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)) {
    net::registerMetaTypes();
    if (settings_.threads <= 0)
        settings_.threads = std::max(1, QThread::idealThreadCount());
}

RemoteWorker::~RemoteWorker() {
    if (!thread_)
        return;
    thread_->quit();
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
}

QString RemoteWorker::address() const {
    return QStringLiteral("%1:%2").arg(settings_.host).arg(settings_.port);
}

void RemoteWorker::start() {
    if (thread_)
        return;
    resultsSent_ = 0;
    thread_ = new Thread(this);
    thread_->setObjectName(QStringLiteral("remote worker"));
    connect(thread_, &QThread::finished, this, &RemoteWorker::onThreadFinished);
    thread_->start();
}

void RemoteWorker::stop() {
    if (thread_)
        thread_->quit();
}

void RemoteWorker::onThreadFinished() {
    if (!thread_)
        return;
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
    Q_EMIT stopped();
}

}  // namespace roombots::sim
