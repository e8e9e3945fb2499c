#include "core/optim/cmaes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace roombots::optim {

namespace {

const QString kContext = QStringLiteral("cmaes");

// mirror t into [0, 1] as often as needed (the fold is periodic with period 2)
double mirror(double t) {
    if (t >= 0.0 && t <= 1.0)
        return t;
    double r = std::fmod(std::abs(t), 2.0);
    if (r > 1.0)
        r = 2.0 - r;
    return r;
}

}  // namespace

void CmaesSettings::validate() const {
    if (populationSize != 0 && (populationSize < 2 || populationSize > kMaxPopulationSize))
        settingError(kContext, QStringLiteral("population_size"),
                     QStringLiteral("must be 0 (automatic) or in [2, %1], got %2")
                         .arg(kMaxPopulationSize)
                         .arg(populationSize));
    if (!(sigma0 > 0.0 && sigma0 <= 1.0))
        settingError(
            kContext, QStringLiteral("sigma0"),
            QStringLiteral("must be in (0, 1] (a fraction of the range), got %1").arg(sigma0));
    if (restarts < 0 || restarts > kMaxRestarts)
        settingError(kContext, QStringLiteral("restarts"),
                     QStringLiteral("must be in [0, %1], got %2").arg(kMaxRestarts).arg(restarts));
    if (!(populationIncrease >= 1.0 && populationIncrease <= 100.0))
        settingError(kContext, QStringLiteral("population_increase"),
                     QStringLiteral("must be in [1, 100], got %1").arg(populationIncrease));
    if (!(tolFun >= 0.0) || std::isinf(tolFun))
        settingError(kContext, QStringLiteral("tol_fun"),
                     QStringLiteral("must be a finite number >= 0, got %1").arg(tolFun));
    if (!(tolX >= 0.0) || std::isinf(tolX))
        settingError(kContext, QStringLiteral("tol_x"),
                     QStringLiteral("must be a finite number >= 0, got %1").arg(tolX));
}

void CmaesSettings::read(SettingsReader& reader) {
    reader.read(QStringLiteral("population_size"), &populationSize);
    reader.read(QStringLiteral("sigma0"), &sigma0);
    reader.read(QStringLiteral("restarts"), &restarts);
    reader.read(QStringLiteral("population_increase"), &populationIncrease);
    reader.read(QStringLiteral("tol_fun"), &tolFun);
    reader.read(QStringLiteral("tol_x"), &tolX);
}

SettingsMap CmaesSettings::toMap() const {
    SettingsMap m;
    m[QStringLiteral("population_size")] = QString::number(populationSize);
    m[QStringLiteral("sigma0")] = formatSetting(sigma0);
    m[QStringLiteral("restarts")] = QString::number(restarts);
    m[QStringLiteral("population_increase")] = formatSetting(populationIncrease);
    m[QStringLiteral("tol_fun")] = formatSetting(tolFun);
    m[QStringLiteral("tol_x")] = formatSetting(tolX);
    return m;
}

// ---------------------------------------------------------------------------------------------

int Cmaes::defaultPopulationSize(int n) {
    return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n))));
}

Cmaes::Cmaes(const ParameterSpace& space, quint64 seed, const CmaesSettings& settings,
             const OptimizerSettings& common)
    : Optimizer(space, seed, common), settings_(settings) {
    settings_.validate();
    start(settings_.populationSize > 0 ? settings_.populationSize
                                       : defaultPopulationSize(space.size()));
}

namespace {

// the strategy parameters of the tutorial's table 1 for lambda offspring in n dimensions
struct Strategy {
    int mu;
    Eigen::VectorXd weights;
    double muEff, cSigma, dSigma, cc, c1, cMu, chiN;
};

Strategy strategy(int lambda, int dimensions) {
    Strategy s;
    const double n = dimensions;
    s.mu = lambda / 2;
    s.weights.resize(s.mu);
    for (int i = 0; i < s.mu; ++i)
        s.weights[i] = std::log(lambda / 2.0 + 0.5) - std::log(i + 1.0);
    s.weights /= s.weights.sum();
    s.muEff = 1.0 / s.weights.squaredNorm();
    s.cSigma = (s.muEff + 2.0) / (n + s.muEff + 5.0);
    s.dSigma = 1.0 + 2.0 * std::max(0.0, std::sqrt((s.muEff - 1.0) / (n + 1.0)) - 1.0) + s.cSigma;
    s.cc = (4.0 + s.muEff / n) / (n + 4.0 + 2.0 * s.muEff / n);
    s.c1 = 2.0 / ((n + 1.3) * (n + 1.3) + s.muEff);
    s.cMu = std::min(1.0 - s.c1,
                     2.0 * (s.muEff - 2.0 + 1.0 / s.muEff) / ((n + 2.0) * (n + 2.0) + s.muEff));
    s.chiN = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
    return s;
}

}  // namespace

void Cmaes::setStrategy(int lambda) {
    const Strategy s = strategy(lambda, space().size());
    lambda_ = lambda;
    mu_ = s.mu;
    weights_ = s.weights;
    muEff_ = s.muEff;
    cSigma_ = s.cSigma;
    dSigma_ = s.dSigma;
    cc_ = s.cc;
    c1_ = s.c1;
    cMu_ = s.cMu;
    chiN_ = s.chiN;
}

void Cmaes::start(int lambda) {
    // strategy parameters for this population size
    const int n = space().size();
    setStrategy(lambda);
    // a fresh distribution around a uniform mean
    mean_.resize(n);
    for (int i = 0; i < n; ++i)
        mean_[i] = random().uniform();
    sigma_ = settings_.sigma0;
    pSigma_ = Eigen::VectorXd::Zero(n);
    pc_ = Eigen::VectorXd::Zero(n);
    c_ = Eigen::MatrixXd::Identity(n, n);
    b_ = Eigen::MatrixXd::Identity(n, n);
    d_ = Eigen::VectorXd::Ones(n);
    generation_ = 0;
    eigenGeneration_ = 0;
    history_.clear();
}

std::vector<Eigen::VectorXd> Cmaes::propose() {
    // x = m + sigma B D z, mirrored into the cube
    const int n = space().size();
    samples_.resize(n, lambda_);
    std::vector<Eigen::VectorXd> points(static_cast<size_t>(lambda_));
    Eigen::VectorXd z(n);
    for (int k = 0; k < lambda_; ++k) {
        for (int i = 0; i < n; ++i)
            z[i] = random().normal();
        Eigen::VectorXd x = mean_ + sigma_ * (b_ * d_.cwiseProduct(z));
        for (int i = 0; i < n; ++i)
            x[i] = mirror(x[i]);
        samples_.col(k) = x;
        points[static_cast<size_t>(k)] = x;
    }
    return points;
}

void Cmaes::decompose() {
    // C = B diag(D^2) B^T, C kept exactly symmetric
    const int n = space().size();
    Eigen::MatrixXd sym = c_.triangularView<Eigen::Upper>();
    sym.triangularView<Eigen::StrictlyLower>() = sym.transpose();
    c_ = sym;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c_);
    b_ = solver.eigenvectors();
    d_.resize(n);
    for (int i = 0; i < n; ++i)
        d_[i] = std::sqrt(std::max(solver.eigenvalues()[i], 1e-300));
    eigenGeneration_ = generation_;
}

bool Cmaes::absorb(const std::vector<double>& values) {
    const int n = space().size();
    // ranking: by value, then by position in the batch
    std::vector<int> order(static_cast<size_t>(lambda_));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return values[static_cast<size_t>(a)] < values[static_cast<size_t>(b)];
    });

    // recombination of the mu best steps
    Eigen::MatrixXd y(n, mu_);
    for (int i = 0; i < mu_; ++i)
        y.col(i) = (samples_.col(order[static_cast<size_t>(i)]) - mean_) / sigma_;
    const Eigen::VectorXd yw = y * weights_;
    mean_ += sigma_ * yw;

    // evolution paths
    const Eigen::VectorXd invSqrtCyw = b_ * (b_.transpose() * yw).cwiseQuotient(d_);
    pSigma_ =
        (1.0 - cSigma_) * pSigma_ + std::sqrt(cSigma_ * (2.0 - cSigma_) * muEff_) * invSqrtCyw;
    const double norm = pSigma_.norm();
    const double decay = 1.0 - std::pow(1.0 - cSigma_, 2.0 * static_cast<double>(generation_ + 1));
    const bool hSigma = norm / std::sqrt(decay) < (1.4 + 2.0 / (n + 1.0)) * chiN_;
    pc_ = (1.0 - cc_) * pc_;
    if (hSigma)
        pc_ += std::sqrt(cc_ * (2.0 - cc_) * muEff_) * yw;

    // covariance: rank-one and rank-mu updates
    const double keep = 1.0 - c1_ - cMu_ + (hSigma ? 0.0 : c1_ * cc_ * (2.0 - cc_));
    c_ = keep * c_ + c1_ * pc_ * pc_.transpose() + cMu_ * y * weights_.asDiagonal() * y.transpose();

    // step size, and a kick when the best values are flat
    sigma_ *= std::exp((cSigma_ / dSigma_) * (norm / chiN_ - 1.0));
    const double best = values[static_cast<size_t>(order.front())];
    const double nearWorst =
        values[static_cast<size_t>(order[static_cast<size_t>(std::ceil(0.7 * (lambda_ - 1)))])];
    if (best == nearWorst)
        sigma_ *= std::exp(0.2 + cSigma_ / dSigma_);
    sigma_ = std::min(sigma_, 1e3);
    ++generation_;
    history_.push_back(best);

    // a new decomposition every 1 / (10 n (c1 + cmu)) generations
    const double gap = 1.0 / ((c1_ + cMu_) * n * 10.0);
    if (static_cast<double>(generation_ - eigenGeneration_) >= gap)
        decompose();

    // converged: restart with a larger population, or stop
    const QString reason = stagnation();
    if (!reason.isEmpty()) {
        if (restartsDone_ < settings_.restarts) {
            ++restartsDone_;
            // (the population grows, but never past the largest population_size)
            start(static_cast<int>(std::min<double>(
                kMaxPopulationSize, std::round(lambda_ * settings_.populationIncrease))));
        } else {
            stopped_ = QStringLiteral("converged (%1)").arg(reason);
        }
    }
    return true;
}

QString Cmaes::stagnation() const {
    const int n = space().size();
    // best values flat over the recent generations
    const size_t window = 10 + static_cast<size_t>(std::ceil(30.0 * n / lambda_));
    if (history_.size() >= window) {
        const auto first = history_.end() - static_cast<std::ptrdiff_t>(window);
        const auto [lo, hi] = std::minmax_element(first, history_.end());
        if (*hi - *lo < settings_.tolFun * std::max(std::abs(*lo), std::abs(*hi)))
            return QStringLiteral("tol_fun");
    }
    // the distribution is tiny
    const double maxAxis = c_.diagonal().cwiseSqrt().maxCoeff();
    if (sigma_ * maxAxis < settings_.tolX && sigma_ * pc_.cwiseAbs().maxCoeff() < settings_.tolX)
        return QStringLiteral("tol_x");
    // the covariance is ill-conditioned
    if (d_.maxCoeff() > 1e7 * d_.minCoeff())
        return QStringLiteral("condition");
    // a step along one axis or one coordinate no longer changes the mean
    const int axis = static_cast<int>(generation_ % n);
    const Eigen::VectorXd shifted = mean_ + 0.1 * sigma_ * d_[axis] * b_.col(axis);
    if (shifted == mean_)
        return QStringLiteral("no_effect_axis");
    for (int i = 0; i < n; ++i)
        if (mean_[i] + 0.2 * sigma_ * std::sqrt(c_(i, i)) == mean_[i])
            return QStringLiteral("no_effect_coordinate");
    // the step size exploded
    if (sigma_ * d_.maxCoeff() > 1e4 * settings_.sigma0)
        return QStringLiteral("sigma_up");
    return QString();
}

QString Cmaes::converged() const {
    return stopped_;
}

void Cmaes::saveState(QDataStream& out) const {
    out << qint32(lambda_) << qint32(restartsDone_) << mean_ << pSigma_ << pc_ << c_ << b_ << d_
        << sigma_ << generation_ << eigenGeneration_ << samples_ << qint64(history_.size());
    for (double h : history_)
        out << h;
    out << stopped_;
}

void Cmaes::loadState(QDataStream& in) {
    qint32 lambda = 0, restartsDone = 0;
    Eigen::VectorXd mean, pSigma, pc, d;
    Eigen::MatrixXd c, b, samples;
    double sigma = 0;
    qint64 generation = 0, eigenGeneration = 0, historySize = 0;
    in >> lambda >> restartsDone >> mean >> pSigma >> pc >> c >> b >> d >> sigma >> generation >>
        eigenGeneration >> samples >> historySize;
    const int n = space().size();
    if (in.status() != QDataStream::Ok || lambda < 2 || lambda > 100000000 || restartsDone < 0 ||
        mean.size() != n || pSigma.size() != n || pc.size() != n || d.size() != n ||
        c.rows() != n || c.cols() != n || b.rows() != n || b.cols() != n ||
        (samples.size() != 0 && (samples.rows() != n || samples.cols() != lambda)) ||
        historySize < 0 || historySize > 100000000) {
        in.setStatus(QDataStream::ReadCorruptData);
        return;
    }
    std::vector<double> history(static_cast<size_t>(historySize));
    for (double& h : history)
        in >> h;
    QString stopped;
    in >> stopped;
    if (in.status() != QDataStream::Ok)
        return;
    // strategy parameters follow from lambda; then the state
    setStrategy(lambda);
    restartsDone_ = restartsDone;
    mean_ = mean;
    pSigma_ = pSigma;
    pc_ = pc;
    c_ = c;
    b_ = b;
    d_ = d;
    sigma_ = sigma;
    generation_ = generation;
    eigenGeneration_ = eigenGeneration;
    samples_ = samples;
    history_ = history;
    stopped_ = stopped;
}

}  // namespace roombots::optim
