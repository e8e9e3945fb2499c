#pragma once
// Powell's direction-set method (the earlier BIRG choice), as in Numerical Recipes' powell():
// a sweep minimizes along each direction in turn; the sweep's overall displacement may then
// replace the direction of largest decrease. Each line minimization is Brent's method
// (parabolic interpolation with golden-section safeguard) over the whole segment of the line
// that lies inside the box, started from the current point: the bounds are never left and a
// line search never returns a worse point. When a sweep gains less than tol_f, the run restarts
// from a new uniform point (or stops, with restart = false).
//
// One point is asked at a time. An iteration is one line minimization; the first evaluation
// of a start and the extrapolation point of a sweep count into the following iteration.

#include "core/optim/optimizer.h"

#include <Eigen/Core>

namespace roombots::optim {

/// Settings of Powell.
struct PowellSettings {
    /// A sweep converged when 2 (f0 - f) <= tol_f (|f0| + |f|) + 1e-300, in [0, 1).
    double tolF = 1e-10;
    /// Line search absolute tolerance on the step (normalized units), > 0.
    double tolX = 1e-10;
    /// Evaluations at most per line search, [3, 10000].
    int maxLineEvaluations = 100;
    /// Restart from a uniform point after convergence (otherwise stop).
    bool restart = true;

    /// Throws roombots::Error naming the first invalid setting.
    void validate() const;
    /// Reads tol_f, tol_x, max_line_evaluations, restart.
    void read(SettingsReader& reader);
    /// All settings as text.
    SettingsMap toMap() const;
};

/// Powell's method with a bounded Brent line search.
class Powell : public Optimizer {
public:
    /// Throws roombots::Error on invalid settings.
    Powell(const ParameterSpace& space, quint64 seed, const PowellSettings& settings = {},
           const OptimizerSettings& common = {});

    QString algorithm() const override { return QStringLiteral("powell"); }
    SettingsMap algorithmSettings() const override { return settings_.toMap(); }
    /// Restarts done so far.
    int restartCount() const { return s_.restartsDone; }

protected:
    std::vector<Eigen::VectorXd> propose() override;
    bool absorb(const std::vector<double>& values) override;
    QString converged() const override { return s_.stopped; }
    void saveState(QDataStream& out) const override;
    void loadState(QDataStream& in) override;

private:
    enum Phase : qint32 { Start = 0, Line = 1, Extrapolate = 2, Stopped = 3 };

    void restartFrom(const Eigen::VectorXd& x);
    void startSweep();
    void nextLine();
    bool startLine(const Eigen::VectorXd& direction);
    bool brentStep();
    void brentTell(double fu);
    void lineFinished();
    void endSweep();
    void extrapolated(double fe);

    PowellSettings settings_;
    // everything that changes during a run (saved in checkpoints)
    struct State {
        Phase phase = Start;
        Eigen::VectorXd next;  // the point proposed next
        // the method: current point, sweep start, direction set
        Eigen::VectorXd x, x0;
        double fx = 0, f0 = 0;
        Eigen::MatrixXd directions;
        qint32 lineIndex = 0;  // direction of the current line search; n: the new direction
        double biggestDrop = 0, fLineStart = 0;
        qint32 biggestIndex = 0;
        Eigen::VectorXd newDirection;
        // Brent's state on the line x + t direction, t in [a, b]
        Eigen::VectorXd direction;
        double a = 0, b = 0, tx = 0, tw = 0, tv = 0, tu = 0;
        double fxLine = 0, fw = 0, fv = 0, step = 0, previousStep = 0;
        qint32 lineEvaluations = 0;
        qint32 restartsDone = 0;
        QString stopped;
    };
    State s_;
};

}  // namespace roombots::optim
