#include "sim/convergence_job.h"

#include <QThread>

namespace roombots::sim {

ConvergenceJob::ConvergenceJob(model::RobotConfig config, std::vector<SolverSetting> settings,
                               int headings, int threads, QObject* parent)
    : QObject(parent),
      config_(std::move(config)),
      settings_(std::move(settings)),
      headings_(std::max(1, headings)),
      threads_(std::max(1, threads)) {
    qRegisterMetaType<std::vector<SettingResult>>();
}

ConvergenceJob::~ConvergenceJob() {
    if (!thread_)
        return;
    stop_ = true;
    thread_->wait();
    delete thread_;
}

void ConvergenceJob::start() {
    if (thread_)
        return;
    thread_ = QThread::create([this] {
        const std::vector<SettingResult> rows = runConvergenceStudy(
            config_, settings_, headings_, threads_, 0,
            [this](int done, int total) { Q_EMIT progressed(done, total); }, &stop_);
        Q_EMIT finished(stop_ ? std::vector<SettingResult>() : rows);
    });
    thread_->setObjectName(QStringLiteral("convergence"));
    thread_->start();
}

void ConvergenceJob::stop() {
    stop_ = true;
}

bool ConvergenceJob::isRunning() const {
    return thread_ && thread_->isRunning();
}

}  // namespace roombots::sim
