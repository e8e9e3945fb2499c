#include "core/optim/optimizer.h"

#include "core/util/error.h"

#include <cmath>
#include <cstring>

namespace roombots::optim {

namespace {

constexpr double kNoSuccessPenalty = 1e30;
constexpr qint64 kMaxStoredSize = 100000000;  // sanity bound on sizes read from a stream

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0 || (a != a && b != b);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void OptimizerSettings::validate() const {
    const QString context = QStringLiteral("optimizer");
    if (maxEvaluations <= 0 || maxEvaluations > kMaxEvaluationsLimit)
        settingError(context, QStringLiteral("max_evaluations"),
                     QStringLiteral("must be in [1, %1], got %2")
                         .arg(kMaxEvaluationsLimit)
                         .arg(maxEvaluations));
    if (maxIterations < 0 || maxIterations > kMaxEvaluationsLimit)
        settingError(context, QStringLiteral("max_iterations"),
                     QStringLiteral("must be 0 (no limit) or in [1, %1], got %2")
                         .arg(kMaxEvaluationsLimit)
                         .arg(maxIterations));
    if (std::isnan(target))
        settingError(context, QStringLiteral("target"), QStringLiteral("must be a number"));
    if (std::isinf(penalty))
        settingError(context, QStringLiteral("penalty"),
                     QStringLiteral("must be a finite number or 'auto'"));
}

void OptimizerSettings::read(SettingsReader& reader) {
    reader.read(QStringLiteral("max_evaluations"), &maxEvaluations);
    reader.read(QStringLiteral("max_iterations"), &maxIterations);
    reader.read(QStringLiteral("target"), &target);
    reader.read(QStringLiteral("penalty"), &penalty);
}

SettingsMap OptimizerSettings::toMap() const {
    SettingsMap map;
    map[QStringLiteral("max_evaluations")] = QString::number(maxEvaluations);
    map[QStringLiteral("max_iterations")] = QString::number(maxIterations);
    map[QStringLiteral("target")] = formatSetting(target);
    map[QStringLiteral("penalty")] = formatSetting(penalty);
    return map;
}

bool LogRow::operator==(const LogRow& other) const {
    if (iteration != other.iteration || evaluations != other.evaluations ||
        failures != other.failures || !sameBits(best, other.best) || !sameBits(mean, other.mean) ||
        !sameBits(spread, other.spread) || bestX.size() != other.bestX.size())
        return false;
    for (Eigen::Index i = 0; i < bestX.size(); ++i)
        if (!sameBits(bestX[i], other.bestX[i]))
            return false;
    return true;
}

// ---------------------------------------------------------------------------------------------

Optimizer::Optimizer(const ParameterSpace& space, quint64 seed, const OptimizerSettings& settings)
    : space_(space), seed_(seed), settings_(settings), random_(seed) {
    if (space.size() == 0)
        throw Error(QStringLiteral("optimizer: the parameter space has no dimension"));
    settings_.validate();
    bestX_ = space_.lower();
}

Optimizer::~Optimizer() = default;

std::vector<Candidate> Optimizer::ask() {
    if (finished_)
        return {};
    // a new batch when the last one is processed, cut to what the budget allows
    if (batch_.empty()) {
        std::vector<Eigen::VectorXd> points = propose();
        Q_ASSERT(!points.empty());
        proposedSize_ = static_cast<qint64>(points.size());
        const qint64 n = std::min<qint64>(proposedSize_, remainingEvaluations());
        batch_.resize(static_cast<size_t>(n));
        for (qint64 i = 0; i < n; ++i) {
            batch_[static_cast<size_t>(i)].id = nextId_++;
            batch_[static_cast<size_t>(i)].x = space_.toReal(points[static_cast<size_t>(i)]);
        }
        results_.assign(batch_.size(), Evaluation());
        told_.assign(batch_.size(), false);
        handedOut_.assign(batch_.size(), false);
    }
    // hand out what has not been handed out yet
    std::vector<Candidate> out;
    for (size_t i = 0; i < batch_.size(); ++i) {
        if (!handedOut_[i] && !told_[i]) {
            handedOut_[i] = true;
            out.push_back(batch_[i]);
        }
    }
    return out;
}

bool Optimizer::tell(quint64 id, const Evaluation& evaluation) {
    // ids of one batch are consecutive
    if (batch_.empty() || id < batch_.front().id || id > batch_.back().id)
        return false;
    const size_t i = static_cast<size_t>(id - batch_.front().id);
    // (a result for a candidate not handed out again since load() is welcome too)
    if (told_[i])
        return false;
    told_[i] = true;
    results_[i] = evaluation;
    if (evaluation.ok && !std::isfinite(evaluation.value))
        results_[i] =
            Evaluation::failure(QStringLiteral("the objective returned a non-finite value"));
    for (bool t : told_)
        if (!t)
            return true;
    processBatch();
    return true;
}

void Optimizer::processBatch() {
    // the worst successful value, this batch included, sets the automatic penalty
    for (const Evaluation& e : results_)
        if (e.ok)
            worstValue_ = std::max(worstValue_, e.value);
    double penalty = settings_.penalty;
    if (std::isnan(penalty))
        penalty = std::isfinite(worstValue_) ? worstValue_ + std::max(1.0, std::abs(worstValue_))
                                             : kNoSuccessPenalty;

    // values in id order; the first of equal values stays best
    std::vector<double> values(batch_.size());
    for (size_t i = 0; i < batch_.size(); ++i) {
        const Evaluation& e = results_[i];
        if (e.ok) {
            values[i] = e.value;
            iterationValues_.push_back(e.value);
            if (e.value < bestValue_) {
                bestValue_ = e.value;
                bestX_ = batch_[i].x;
            }
        } else {
            values[i] = penalty;
            ++iterationFailures_;
            lastFailure_ = e.error;
        }
    }
    evaluations_ += static_cast<qint64>(batch_.size());
    const bool cut = static_cast<qint64>(batch_.size()) < proposedSize_;
    batch_.clear();
    results_.clear();
    told_.clear();
    handedOut_.clear();

    // a batch cut by the budget ends the run without updating the algorithm
    iterationEvaluations_ += static_cast<qint64>(values.size());
    if (cut || absorb(values))
        appendLogRow();
    checkStop();
    // the last evaluations of a run always make it into the log
    if (finished_ && iterationEvaluations_ > 0)
        appendLogRow();
}

void Optimizer::appendLogRow() {
    // statistics of the evaluations since the last row
    LogRow row;
    row.iteration = iteration() + 1;
    row.evaluations = evaluations_;
    row.best = bestValue_;
    row.failures = iterationFailures_;
    row.bestX = bestX_;
    const double n = static_cast<double>(iterationValues_.size());
    if (iterationValues_.empty()) {
        row.mean = row.spread = std::numeric_limits<double>::quiet_NaN();
    } else {
        double sum = 0.0;
        for (double v : iterationValues_)
            sum += v;
        row.mean = sum / n;
        double squares = 0.0;
        for (double v : iterationValues_)
            squares += (v - row.mean) * (v - row.mean);
        row.spread = std::sqrt(squares / n);
    }
    log_.push_back(row);
    iterationValues_.clear();
    iterationFailures_ = 0;
    iterationEvaluations_ = 0;
}

void Optimizer::checkStop() {
    // the first criterion that holds names the reason
    if (bestValue_ <= settings_.target)
        stopReason_ = QStringLiteral("target");
    else if (evaluations_ >= settings_.maxEvaluations)
        stopReason_ = QStringLiteral("budget");
    else if (settings_.maxIterations > 0 && iteration() >= settings_.maxIterations)
        stopReason_ = QStringLiteral("iterations");
    else
        stopReason_ = converged();
    finished_ = !stopReason_.isEmpty();
}

std::vector<Candidate> Optimizer::pending() const {
    std::vector<Candidate> out;
    for (size_t i = 0; i < batch_.size(); ++i)
        if (!told_[i])
            out.push_back(batch_[i]);
    return out;
}

Eigen::VectorXd Optimizer::bestParameters() const {
    return bestX_;
}

// ---------------------------------------------------------------------------------------------

// evaluations and log rows in checkpoints
static QDataStream& operator<<(QDataStream& out, const Evaluation& e) {
    return out << e.ok << e.value << e.error;
}

static QDataStream& operator>>(QDataStream& in, Evaluation& e) {
    return in >> e.ok >> e.value >> e.error;
}

static QDataStream& operator<<(QDataStream& out, const LogRow& r) {
    return out << r.iteration << r.evaluations << r.best << r.mean << r.spread << r.failures
               << r.bestX;
}

static QDataStream& operator>>(QDataStream& in, LogRow& r) {
    return in >> r.iteration >> r.evaluations >> r.best >> r.mean >> r.spread >> r.failures >>
           r.bestX;
}

namespace {

constexpr quint32 kStateMagic = 0x4f505453;  // "OPTS"

// std::vector<bool> as a count and bytes
void writeFlags(QDataStream& out, const std::vector<bool>& flags) {
    out << qint64(flags.size());
    for (bool f : flags)
        out << f;
}

bool readFlags(QDataStream& in, std::vector<bool>* flags) {
    qint64 n = 0;
    in >> n;
    if (n < 0 || n > kMaxStoredSize)
        return false;
    flags->assign(static_cast<size_t>(n), false);
    for (qint64 i = 0; i < n; ++i) {
        bool f = false;
        in >> f;
        (*flags)[static_cast<size_t>(i)] = f;
    }
    return in.status() == QDataStream::Ok;
}

}  // namespace

void Optimizer::save(QDataStream& out) const {
    // identity: what must match when loading
    out << kStateMagic << algorithm() << algorithmSettings() << settings_.toMap() << space_ << seed_
        << binding_;
    // common state
    random_.save(out);
    out << qint64(batch_.size());
    for (size_t i = 0; i < batch_.size(); ++i)
        out << batch_[i].id << batch_[i].x << results_[i];
    writeFlags(out, told_);
    writeFlags(out, handedOut_);
    out << proposedSize_ << nextId_ << evaluations_ << bestValue_ << bestX_ << worstValue_;
    out << qint64(iterationValues_.size());
    for (double v : iterationValues_)
        out << v;
    out << iterationFailures_ << iterationEvaluations_ << qint64(log_.size());
    for (const LogRow& r : log_)
        out << r;
    out << finished_ << stopReason_;
    // the algorithm's part
    saveState(out);
}

void Optimizer::load(QDataStream& in) {
    auto corrupt = [&in] { in.setStatus(QDataStream::ReadCorruptData); };
    // identity
    quint32 magic = 0;
    QString name;
    SettingsMap algorithmMap, commonMap;
    ParameterSpace space;
    quint64 seed = 0;
    SettingsMap binding;
    in >> magic >> name >> algorithmMap >> commonMap >> space >> seed >> binding;
    if (in.status() != QDataStream::Ok || magic != kStateMagic || name != algorithm() ||
        algorithmMap != algorithmSettings() || commonMap != settings_.toMap() || space != space_ ||
        seed != seed_) {
        corrupt();
        return;
    }
    // common state
    Random random;
    random.load(in);
    qint64 n = 0;
    in >> n;
    if (in.status() != QDataStream::Ok || n < 0 || n > kMaxStoredSize) {
        corrupt();
        return;
    }
    std::vector<Candidate> batch(static_cast<size_t>(n));
    std::vector<Evaluation> results(static_cast<size_t>(n));
    for (qint64 i = 0; i < n; ++i)
        in >> batch[static_cast<size_t>(i)].id >> batch[static_cast<size_t>(i)].x >>
            results[static_cast<size_t>(i)];
    std::vector<bool> told, handedOut;
    if (!readFlags(in, &told) || !readFlags(in, &handedOut) || told.size() != batch.size() ||
        handedOut.size() != batch.size()) {
        corrupt();
        return;
    }
    qint64 proposedSize = 0, evaluations = 0, iterationFailures = 0, values = 0, rows = 0;
    quint64 nextId = 0;
    double bestValue = 0, worstValue = 0;
    Eigen::VectorXd bestX;
    in >> proposedSize >> nextId >> evaluations >> bestValue >> bestX >> worstValue >> values;
    if (in.status() != QDataStream::Ok || values < 0 || values > kMaxStoredSize ||
        bestX.size() != space_.size()) {
        corrupt();
        return;
    }
    std::vector<double> iterationValues(static_cast<size_t>(values));
    for (double& v : iterationValues)
        in >> v;
    qint64 iterationEvaluations = 0;
    in >> iterationFailures >> iterationEvaluations >> rows;
    if (in.status() != QDataStream::Ok || rows < 0 || rows > kMaxStoredSize) {
        corrupt();
        return;
    }
    std::vector<LogRow> log(static_cast<size_t>(rows));
    for (LogRow& r : log)
        in >> r;
    bool finished = false;
    QString stopReason;
    in >> finished >> stopReason;
    for (const Candidate& c : batch)
        if (c.x.size() != space_.size())
            corrupt();
    if (in.status() != QDataStream::Ok)
        return;
    // the algorithm's part, then commit everything at once
    loadState(in);
    if (in.status() != QDataStream::Ok)
        return;
    random_ = random;
    batch_ = batch;
    results_ = results;
    told_ = told;
    // asked but not told: hand out again
    handedOut_ = told;
    proposedSize_ = proposedSize;
    nextId_ = nextId;
    evaluations_ = evaluations;
    bestValue_ = bestValue;
    bestX_ = bestX;
    worstValue_ = worstValue;
    iterationValues_ = iterationValues;
    iterationFailures_ = iterationFailures;
    iterationEvaluations_ = iterationEvaluations;
    log_ = log;
    finished_ = finished;
    stopReason_ = stopReason;
    binding_ = binding;
}

void Optimizer::extendLimits(qint64 maxEvaluations, qint64 maxIterations) {
    OptimizerSettings s = settings_;
    if (maxEvaluations > 0) {
        if (maxEvaluations < evaluations_)
            settingError(QStringLiteral("optimizer"), QStringLiteral("max_evaluations"),
                         QStringLiteral("%1 is below the %2 evaluations the run has done")
                             .arg(maxEvaluations)
                             .arg(evaluations_));
        s.maxEvaluations = maxEvaluations;
    }
    if (maxIterations > 0) {
        if (maxIterations < iteration())
            settingError(QStringLiteral("optimizer"), QStringLiteral("max_iterations"),
                         QStringLiteral("%1 is below the %2 iterations the run has done")
                             .arg(maxIterations)
                             .arg(iteration()));
        s.maxIterations = maxIterations;
    }
    s.validate();
    settings_ = s;
    // a run stopped by a limit goes on to the new one (a converged or on-target run does not)
    if (finished_ &&
        (stopReason_ == QLatin1String("budget") || stopReason_ == QLatin1String("iterations")))
        checkStop();
}

// ---------------------------------------------------------------------------------------------

QDataStream& operator<<(QDataStream& out, const Eigen::VectorXd& v) {
    out << qint64(v.size());
    for (Eigen::Index i = 0; i < v.size(); ++i)
        out << v[i];
    return out;
}

QDataStream& operator>>(QDataStream& in, Eigen::VectorXd& v) {
    qint64 n = 0;
    in >> n;
    if (in.status() != QDataStream::Ok || n < 0 || n > kMaxStoredSize) {
        in.setStatus(QDataStream::ReadCorruptData);
        return in;
    }
    v.resize(n);
    for (qint64 i = 0; i < n; ++i)
        in >> v[i];
    return in;
}

QDataStream& operator<<(QDataStream& out, const Eigen::MatrixXd& m) {
    out << qint64(m.rows()) << qint64(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j)
        for (Eigen::Index i = 0; i < m.rows(); ++i)
            out << m(i, j);
    return out;
}

QDataStream& operator>>(QDataStream& in, Eigen::MatrixXd& m) {
    qint64 rows = 0, cols = 0;
    in >> rows >> cols;
    if (in.status() != QDataStream::Ok || rows < 0 || cols < 0 || rows * cols > kMaxStoredSize) {
        in.setStatus(QDataStream::ReadCorruptData);
        return in;
    }
    m.resize(rows, cols);
    for (qint64 j = 0; j < cols; ++j)
        for (qint64 i = 0; i < rows; ++i)
            in >> m(i, j);
    return in;
}

}  // namespace roombots::optim
