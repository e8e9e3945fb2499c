#include "sim/optimization_session.h"

#include "core/model/config_xml.h"
#include "core/model/parameters.h"
#include "core/optim/checkpoint.h"
#include "core/optim/factory.h"
#include "core/optim/optimization_log.h"
#include "core/optim/thread_pool_evaluator.h"
#include "core/util/error.h"
#include "sim/gait_evaluation.h"

#include <QThread>
#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace roombots::sim {

OptimizationProblem gaitProblem(const model::RobotConfig& config) {
    OptimizationProblem p;
    p.space = model::parameterSpace(config);
    if (p.space.size() == 0)
        throw Error(QStringLiteral("the configuration has no open parameters to optimize"));
    p.objective = std::make_shared<GaitCalculator>(config);
    p.config = config;
    return p;
}

bool SessionResult::hasBest() const {
    return std::isfinite(run.bestValue) && run.bestParameters.size() > 0;
}

QString sessionStateName(SessionState state) {
    switch (state) {
        case SessionState::Ready:
            return QStringLiteral("ready");
        case SessionState::Running:
            return QStringLiteral("running");
        case SessionState::Pausing:
            return QStringLiteral("pausing");
        case SessionState::Paused:
            return QStringLiteral("paused");
        case SessionState::Checking:
            return QStringLiteral("checking");
        case SessionState::Finished:
            return QStringLiteral("finished");
    }
    return QString();
}

OptimizationSession::OptimizationSession(OptimizationProblem problem, SessionSettings settings,
                                         QObject* parent)
    : QObject(parent), problem_(std::move(problem)), settings_(std::move(settings)) {
    qRegisterMetaType<SessionProgress>();
    qRegisterMetaType<SessionState>();
    qRegisterMetaType<SessionResult>();
    if (!problem_.objective)
        throw Error(QStringLiteral("the optimization has no objective"));
    if (!settings_.resumePath.isEmpty()) {
        // the run of the checkpoint, on the same space
        optimizer_ = optim::loadCheckpoint(settings_.resumePath);
        if (optimizer_->space() != problem_.space)
            throw Error(QStringLiteral("%1: the checkpoint was made for another parameter space "
                                       "(%2 dimensions: %3)")
                            .arg(settings_.resumePath)
                            .arg(optimizer_->space().size())
                            .arg(optimizer_->space().names().join(QStringLiteral(", "))));
        if (problem_.config) {
            const QStringList differences = optim::bindingDifferences(
                optimizer_->binding(), model::objectiveBinding(*problem_.config));
            if (!differences.isEmpty())
                throw Error(QStringLiteral("%1: the checkpoint's run optimized another objective; "
                                           "it differs in %2 (start a new run, or resume with "
                                           "the configuration it was made with)")
                                .arg(settings_.resumePath, differences.join(QStringLiteral("; "))));
        }
        if (settings_.resumeIterations > 0 || settings_.resumeBudget > 0)
            optimizer_->extendLimits(settings_.resumeBudget, settings_.resumeIterations);
    } else {
        optim::SettingsMap all = settings_.settings;
        if (settings_.iterations > 0)
            all[QStringLiteral("max_iterations")] = QString::number(settings_.iterations);
        all[QStringLiteral("max_evaluations")] = QString::number(settings_.budget);
        optimizer_ = optim::makeOptimizer(settings_.algorithm, problem_.space, all, settings_.seed);
        if (problem_.config)
            optimizer_->setBinding(model::objectiveBinding(*problem_.config));
    }
}

OptimizationSession::~OptimizationSession() {
    if (thread_) {
        stop();
        thread_->wait();
        delete thread_;
    }
}

bool OptimizationSession::isActive() const {
    const SessionState s = state_.load();
    return s != SessionState::Ready && s != SessionState::Finished;
}

int OptimizationSession::plannedIterations() const {
    return static_cast<int>(optimizer_->settings().maxIterations);
}

void OptimizationSession::setState(SessionState state) {
    if (state_.exchange(state) != state)
        Q_EMIT stateChanged(state);
}

void OptimizationSession::pause() {
    {
        std::lock_guard<std::mutex> lock(pauseMutex_);
        if (!isActive() || state_ == SessionState::Checking || pauseRequested_)
            return;
        pauseRequested_ = true;
    }
    setState(SessionState::Pausing);
}

void OptimizationSession::continueRun() {
    {
        std::lock_guard<std::mutex> lock(pauseMutex_);
        if (!pauseRequested_)
            return;
        pauseRequested_ = false;
        if (pausedSinceMs_ >= 0) {
            pausedMs_ += clock_.elapsed() - pausedSinceMs_;
            pausedSinceMs_ = -1;
        }
    }
    setState(SessionState::Running);
}

void OptimizationSession::stop() {
    stopRequested_ = true;
}

double OptimizationSession::activeSeconds() const {
    std::lock_guard<std::mutex> lock(pauseMutex_);
    qint64 ms = clock_.elapsed() - pausedMs_;
    if (pausedSinceMs_ >= 0)
        ms -= clock_.elapsed() - pausedSinceMs_;
    return static_cast<double>(std::max<qint64>(0, ms)) / 1000.0;
}

SessionProgress OptimizationSession::progressOf(const optim::LogRow& row) const {
    SessionProgress p;
    p.row = row;
    p.seconds = activeSeconds();
    p.plannedIterations = plannedIterations();
    if (p.seconds > 0)
        p.evaluationsPerSecond =
            static_cast<double>(row.evaluations - evaluationsBefore_) / p.seconds;
    const qint64 done = row.iteration - iterationsBefore_;
    if (p.plannedIterations > 0 && done > 0) {
        p.secondsLeft =
            p.seconds / static_cast<double>(done) *
            static_cast<double>(std::max<qint64>(0, p.plannedIterations - row.iteration));
    } else if (p.evaluationsPerSecond > 0 &&
               optimizer_->settings().maxEvaluations < std::numeric_limits<int>::max()) {
        // no iteration limit: the evaluation budget tells when it ends
        const qint64 left =
            std::max<qint64>(0, optimizer_->settings().maxEvaluations - row.evaluations);
        p.secondsLeft = static_cast<double>(left) / p.evaluationsPerSecond;
    }
    return p;
}

int OptimizationSession::checkThreads() const {
    return settings_.threads > 0 ? settings_.threads
                                 : std::max(1, int(std::thread::hardware_concurrency()));
}

std::unique_ptr<optim::Evaluator> OptimizationSession::makeEvaluator() {
    if (makeEvaluator_)
        return makeEvaluator_(problem_);
    if (settings_.threads == 1)
        return std::make_unique<optim::SerialEvaluator>(*problem_.objective);
    return std::make_unique<optim::ThreadPoolEvaluator>(*problem_.objective, settings_.threads);
}

SessionResult OptimizationSession::run() {
    SessionResult result;
    if (state_ != SessionState::Ready && !thread_)
        throw std::logic_error("an OptimizationSession runs once");
    {
        std::lock_guard<std::mutex> lock(pauseMutex_);
        clock_.start();
        pausedMs_ = 0;
        pausedSinceMs_ = -1;
    }
    evaluationsBefore_ = optimizer_->evaluations();
    iterationsBefore_ = static_cast<int>(optimizer_->iteration());
    setState(pauseRequested_ ? SessionState::Pausing : SessionState::Running);
    try {
        std::unique_ptr<optim::LogWriter> log;
        if (!settings_.logPath.isEmpty())
            log = std::make_unique<optim::LogWriter>(
                settings_.logPath, optim::LogWriter::formatForPath(settings_.logPath),
                problem_.space);
        std::unique_ptr<optim::Evaluator> evaluator = makeEvaluator();

        optim::RunCallbacks callbacks;
        callbacks.onIteration = [&](const optim::LogRow& row) {
            if (log)
                log->write(row);
            Q_EMIT iterationCompleted(progressOf(row));
        };
        callbacks.cancelRequested = [this] { return stopRequested_.load(); };
        callbacks.pauseRequested = [this] { return pauseRequested_.load(); };
        callbacks.onPaused = [this] {
            // (a pause continued in between does not take hold)
            {
                std::lock_guard<std::mutex> lock(pauseMutex_);
                if (!pauseRequested_ || pausedSinceMs_ >= 0)
                    return;
                pausedSinceMs_ = clock_.elapsed();
            }
            setState(SessionState::Paused);
        };
        optim::RunOptions options;
        options.checkpointPath = settings_.checkpointPath;
        result.run = driver_ ? driver_(*optimizer_, *evaluator, callbacks, options)
                             : optim::runOptimization(*optimizer_, *evaluator, callbacks, options);
        result.wallTime = activeSeconds();
        evaluator.reset();
        // a run without one successful evaluation has no best to report
        if (!result.hasBest() && !result.run.cancelled && !stopRequested_) {
            const QString& why = optimizer_->lastFailure();
            throw Error(QStringLiteral("every evaluation failed (%1 evaluations)%2; there is no "
                                       "best gait")
                            .arg(result.run.evaluations)
                            .arg(why.isEmpty() ? QString() : QStringLiteral(", the last: ") + why));
        }

        // the best gait: as a configuration file, and from K starts
        const bool gait = problem_.config && result.hasBest() &&
                          result.run.bestParameters.size() == problem_.space.size();
        if (gait && !settings_.outputPath.isEmpty()) {
            const model::RobotConfig best =
                model::withParameters(*problem_.config, result.run.bestParameters);
            QString error;
            if (!model::saveConfigFile(best, settings_.outputPath, &error))
                throw Error(error);
        }
        if (gait && settings_.checkStarts > 0 && !result.run.cancelled && !stopRequested_) {
            {
                std::lock_guard<std::mutex> lock(pauseMutex_);
                pauseRequested_ = false;
            }
            setState(SessionState::Checking);
            const model::RobotConfig best =
                model::withParameters(*problem_.config, result.run.bestParameters);
            result.starts =
                checkFromStarts(best, settings_.checkStarts, checkThreads(), &stopRequested_);
            if (settings_.checkOtherEngine && !stopRequested_)
                result.otherEngine = checkFromStarts(otherEngine(best), settings_.checkStarts,
                                                     checkThreads(), &stopRequested_);
        }
    } catch (const Error& e) {
        result.error = e.message();
    } catch (const std::exception& e) {
        result.error = QString::fromLocal8Bit(e.what());
    }
    if (result.wallTime == 0)
        result.wallTime = activeSeconds();
    if (result.run.stopReason.isEmpty())
        result.run.stopReason =
            result.error.isEmpty() ? QStringLiteral("cancelled") : QStringLiteral("error");
    result_ = result;
    {
        std::lock_guard<std::mutex> lock(pauseMutex_);
        pauseRequested_ = false;
    }
    setState(SessionState::Finished);
    Q_EMIT finished(result);
    return result;
}

void OptimizationSession::start() {
    if (thread_ || state_ != SessionState::Ready)
        return;
    thread_ = QThread::create([this] { run(); });
    thread_->setObjectName(QStringLiteral("optimization"));
    // (active from now on, so that pause() and isActive() hold before the thread runs)
    setState(SessionState::Running);
    thread_->start();
}

void OptimizationSession::wait() {
    if (thread_)
        thread_->wait();
}

}  // namespace roombots::sim
