#pragma once
// CMA-ES (Hansen's covariance matrix adaptation evolution strategy, as in "The CMA Evolution
// Strategy: A Tutorial", 2016): weighted recombination, cumulative step-size adaptation,
// rank-one and rank-mu covariance updates, with IPOP restarts (the population doubles at each
// restart, from a new uniform mean). Runs on the normalized cube; a sample outside [0, 1] is
// mirrored back into it at the bound and the mirrored point is the one evaluated and used in
// the update. One population = one batch = one iteration.

#include "core/optim/optimizer.h"

#include <Eigen/Core>

namespace roombots::optim {

/// Largest population_size (restarts never grow the population past it) and restarts.
inline constexpr int kMaxPopulationSize = 10000;
inline constexpr int kMaxRestarts = 1000;

/// Settings of Cmaes.
struct CmaesSettings {
    /// lambda, offspring per generation; 0 means 4 + floor(3 ln n). Otherwise [2, 10000].
    int populationSize = 0;
    /// Initial step size, as a fraction of each parameter's range, in (0, 1].
    double sigma0 = 0.3;
    /// Restarts after convergence, [0, 1000] (0: none, the run then stops with reason
    /// "converged").
    int restarts = 9;
    /// Factor applied to lambda at each restart, >= 1 (2 is IPOP-CMA-ES).
    double populationIncrease = 2.0;
    /// Converged when the best values of the last 10 + 30 n / lambda generations span less
    /// than tol_fun times their magnitude (a relative tolerance), >= 0.
    double tolFun = 1e-12;
    /// Converged when sigma times every axis length is below this (normalized units), >= 0.
    /// The default 0 leaves it to the tests that always apply: the step no longer changes the
    /// mean in double precision (along an axis or a coordinate), the covariance condition
    /// number exceeds 1e14, or sigma grows 1e4-fold.
    double tolX = 0.0;

    /// Throws roombots::Error naming the first invalid setting.
    void validate() const;
    /// Reads population_size, sigma0, restarts, population_increase, tol_fun, tol_x.
    void read(SettingsReader& reader);
    /// All settings as text.
    SettingsMap toMap() const;
};

/// The CMA-ES optimizer.
class Cmaes : public Optimizer {
public:
    /// Throws roombots::Error on invalid settings.
    Cmaes(const ParameterSpace& space, quint64 seed, const CmaesSettings& settings = {},
          const OptimizerSettings& common = {});

    QString algorithm() const override { return QStringLiteral("cmaes"); }
    SettingsMap algorithmSettings() const override { return settings_.toMap(); }

    /// The default population size for n dimensions: 4 + floor(3 ln n).
    static int defaultPopulationSize(int n);
    /// The current population size (grows at restarts).
    int populationSize() const { return lambda_; }
    /// The current step size (normalized units).
    double sigma() const { return sigma_; }
    /// Restarts done so far.
    int restartCount() const { return restartsDone_; }

protected:
    std::vector<Eigen::VectorXd> propose() override;
    bool absorb(const std::vector<double>& values) override;
    QString converged() const override;
    void saveState(QDataStream& out) const override;
    void loadState(QDataStream& in) override;

private:
    void setStrategy(int lambda);
    void start(int lambda);
    void decompose();
    QString stagnation() const;

    CmaesSettings settings_;
    // strategy parameters of the current population size
    int lambda_ = 0, mu_ = 0;
    Eigen::VectorXd weights_;
    double muEff_ = 0, cSigma_ = 0, dSigma_ = 0, cc_ = 0, c1_ = 0, cMu_ = 0, chiN_ = 0;
    // state
    Eigen::VectorXd mean_, pSigma_, pc_;
    Eigen::MatrixXd c_, b_;
    Eigen::VectorXd d_;  // axis lengths: sqrt of the eigenvalues of c_
    double sigma_ = 0;
    qint64 generation_ = 0;        // since the last (re)start
    qint64 eigenGeneration_ = 0;   // generation of the last decomposition
    Eigen::MatrixXd samples_;      // this generation's points (columns)
    std::vector<double> history_;  // best value of each generation since the last start
    int restartsDone_ = 0;
    QString stopped_;  // why the last start converged, once no restart is left
};

}  // namespace roombots::optim
