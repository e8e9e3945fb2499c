#include "core/optim/powell.h"

#include <algorithm>
#include <cmath>

namespace roombots::optim {

namespace {

const QString kContext = QStringLiteral("powell");
const double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
const double kSqrtEpsilon = 1.4901161193847656e-08;

}  // namespace

void PowellSettings::validate() const {
    if (!(tolF >= 0.0 && tolF < 1.0))
        settingError(kContext, QStringLiteral("tol_f"),
                     QStringLiteral("must be in [0, 1), got %1").arg(tolF));
    if (!(tolX > 0.0 && tolX < 1.0))
        settingError(kContext, QStringLiteral("tol_x"),
                     QStringLiteral("must be in (0, 1), got %1").arg(tolX));
    if (maxLineEvaluations < 3)
        settingError(kContext, QStringLiteral("max_line_evaluations"),
                     QStringLiteral("must be at least 3, got %1").arg(maxLineEvaluations));
}

void PowellSettings::read(SettingsReader& reader) {
    reader.read(QStringLiteral("tol_f"), &tolF);
    reader.read(QStringLiteral("tol_x"), &tolX);
    reader.read(QStringLiteral("max_line_evaluations"), &maxLineEvaluations);
    reader.read(QStringLiteral("restart"), &restart);
}

SettingsMap PowellSettings::toMap() const {
    SettingsMap m;
    m[QStringLiteral("tol_f")] = formatSetting(tolF);
    m[QStringLiteral("tol_x")] = formatSetting(tolX);
    m[QStringLiteral("max_line_evaluations")] = QString::number(maxLineEvaluations);
    m[QStringLiteral("restart")] = formatSetting(restart);
    return m;
}

// ---------------------------------------------------------------------------------------------

Powell::Powell(const ParameterSpace& space, quint64 seed, const PowellSettings& settings,
               const OptimizerSettings& common)
    : Optimizer(space, seed, common), settings_(settings) {
    settings_.validate();
    Eigen::VectorXd x(space.size());
    for (int i = 0; i < space.size(); ++i)
        x[i] = random().uniform();
    restartFrom(x);
}

void Powell::restartFrom(const Eigen::VectorXd& x) {
    // the coordinate axes as directions; first evaluate the start point
    const int n = space().size();
    directions_ = Eigen::MatrixXd::Identity(n, n);
    phase_ = Start;
    next_ = x;
}

std::vector<Eigen::VectorXd> Powell::propose() {
    return {next_};
}

bool Powell::absorb(const std::vector<double>& values) {
    const double f = values.front();
    switch (phase_) {
        case Start:
            x_ = next_;
            fx_ = f;
            startSweep();
            nextLine();
            return false;
        case Line:
            brentTell(f);
            if (lineEvaluations_ < settings_.maxLineEvaluations && brentStep()) {
                next_ = x_ + tu_ * direction_;
                return false;
            }
            lineFinished();
            return true;
        case Extrapolate:
            extrapolated(f);
            return false;
        case Stopped:
            break;
    }
    return false;
}

void Powell::startSweep() {
    x0_ = x_;
    f0_ = fx_;
    biggestDrop_ = 0.0;
    biggestIndex_ = 0;
    lineIndex_ = 0;
}

void Powell::nextLine() {
    // the next direction whose segment inside the box is not degenerate
    const int n = space().size();
    while (lineIndex_ < n) {
        if (startLine(directions_.col(lineIndex_)))
            return;
        ++lineIndex_;
    }
    endSweep();
}

bool Powell::startLine(const Eigen::VectorXd& direction) {
    // the segment t in [a, b] where x + t direction stays in [0, 1]^n
    direction_ = direction;
    a_ = -std::numeric_limits<double>::infinity();
    b_ = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < direction.size(); ++i) {
        const double di = direction[i];
        if (di == 0.0)
            continue;
        const double t0 = (0.0 - x_[i]) / di;
        const double t1 = (1.0 - x_[i]) / di;
        a_ = std::max(a_, std::min(t0, t1));
        b_ = std::min(b_, std::max(t0, t1));
    }
    a_ = std::min(a_, 0.0);
    b_ = std::max(b_, 0.0);
    if (!std::isfinite(a_) || !std::isfinite(b_) || b_ - a_ < 4.0 * settings_.tolX)
        return false;
    // Brent starts at the current point, whose value is known
    fLineStart_ = fx_;
    tx_ = tw_ = tv_ = 0.0;
    fxLine_ = fw_ = fv_ = fx_;
    step_ = previousStep_ = 0.0;
    lineEvaluations_ = 0;
    if (!brentStep())
        return false;
    phase_ = Line;
    next_ = x_ + tu_ * direction_;
    return true;
}

bool Powell::brentStep() {
    // Brent's localmin: the next trial point tu_, or false once the bracket is small enough
    const double middle = 0.5 * (a_ + b_);
    const double tol1 = kSqrtEpsilon * std::abs(tx_) + settings_.tolX / 3.0;
    const double tol2 = 2.0 * tol1;
    if (std::abs(tx_ - middle) <= tol2 - 0.5 * (b_ - a_))
        return false;
    bool golden = true;
    if (std::abs(previousStep_) > tol1) {
        // parabola through x, w, v
        double r = (tx_ - tw_) * (fxLine_ - fv_);
        double q = (tx_ - tv_) * (fxLine_ - fw_);
        double p = (tx_ - tv_) * q - (tx_ - tw_) * r;
        q = 2.0 * (q - r);
        if (q > 0.0)
            p = -p;
        else
            q = -q;
        r = previousStep_;
        previousStep_ = step_;
        if (std::abs(p) < std::abs(0.5 * q * r) && p > q * (a_ - tx_) && p < q * (b_ - tx_)) {
            step_ = p / q;
            const double u = tx_ + step_;
            if (u - a_ < tol2 || b_ - u < tol2)
                step_ = tx_ < middle ? tol1 : -tol1;
            golden = false;
        }
    }
    if (golden) {
        // golden section into the larger part
        previousStep_ = (tx_ < middle ? b_ : a_) - tx_;
        step_ = kGolden * previousStep_;
    }
    tu_ = tx_ + (std::abs(step_) >= tol1 ? step_ : (step_ > 0.0 ? tol1 : -tol1));
    tu_ = std::clamp(tu_, a_, b_);
    return true;
}

void Powell::brentTell(double fu) {
    ++lineEvaluations_;
    // keep x the best, w the second best, v the previous w
    if (fu <= fxLine_) {
        if (tu_ < tx_)
            b_ = tx_;
        else
            a_ = tx_;
        tv_ = tw_;
        fv_ = fw_;
        tw_ = tx_;
        fw_ = fxLine_;
        tx_ = tu_;
        fxLine_ = fu;
    } else {
        if (tu_ < tx_)
            a_ = tu_;
        else
            b_ = tu_;
        if (fu <= fw_ || tw_ == tx_) {
            tv_ = tw_;
            fv_ = fw_;
            tw_ = tu_;
            fw_ = fu;
        } else if (fu <= fv_ || tv_ == tx_ || tv_ == tw_) {
            tv_ = tu_;
            fv_ = fu;
        }
    }
}

void Powell::lineFinished() {
    // move to the line's minimum
    const int n = space().size();
    x_ = (x_ + tx_ * direction_).cwiseMax(0.0).cwiseMin(1.0);
    fx_ = fxLine_;
    if (lineIndex_ < n) {
        const double drop = fLineStart_ - fx_;
        if (drop > biggestDrop_) {
            biggestDrop_ = drop;
            biggestIndex_ = lineIndex_;
        }
        ++lineIndex_;
        nextLine();
    } else {
        // the line along the new direction ends the sweep
        startSweep();
        nextLine();
    }
}

void Powell::endSweep() {
    // converged: restart from a new point, or stop
    if (2.0 * (f0_ - fx_) <= settings_.tolF * (std::abs(f0_) + std::abs(fx_)) + 1e-300) {
        if (settings_.restart) {
            ++restartsDone_;
            Eigen::VectorXd x(space().size());
            for (int i = 0; i < space().size(); ++i)
                x[i] = random().uniform();
            restartFrom(x);
        } else {
            phase_ = Stopped;
            stopped_ = QStringLiteral("converged");
            next_ = x_;
        }
        return;
    }
    // the extrapolated point 2 x - x0, when inside the box
    const Eigen::VectorXd xe = 2.0 * x_ - x0_;
    if ((xe.array() >= 0.0).all() && (xe.array() <= 1.0).all()) {
        phase_ = Extrapolate;
        next_ = xe;
        return;
    }
    startSweep();
    nextLine();
}

void Powell::extrapolated(double fe) {
    // Numerical Recipes' test for replacing the direction of largest decrease
    const int n = space().size();
    if (fe < f0_) {
        const double a = f0_ - fx_ - biggestDrop_;
        const double b = f0_ - fe;
        const double t = 2.0 * (f0_ - 2.0 * fx_ + fe) * a * a - biggestDrop_ * b * b;
        const Eigen::VectorXd d = x_ - x0_;
        const double norm = d.norm();
        if (t < 0.0 && norm > 0.0) {
            newDirection_ = d / norm;
            directions_.col(biggestIndex_) = directions_.col(n - 1);
            directions_.col(n - 1) = newDirection_;
            lineIndex_ = n;
            if (startLine(newDirection_))
                return;
        }
    }
    startSweep();
    nextLine();
}

void Powell::saveState(QDataStream& out) const {
    out << qint32(phase_) << next_ << x_ << x0_ << fx_ << f0_ << directions_ << lineIndex_
        << biggestDrop_ << fLineStart_ << biggestIndex_ << newDirection_ << direction_ << a_ << b_
        << tx_ << tw_ << tv_ << tu_ << fxLine_ << fw_ << fv_ << step_ << previousStep_
        << lineEvaluations_ << restartsDone_ << stopped_;
}

void Powell::loadState(QDataStream& in) {
    qint32 phase = 0;
    Powell copy(space(), seed(), settings_, settings());
    in >> phase >> copy.next_ >> copy.x_ >> copy.x0_ >> copy.fx_ >> copy.f0_ >> copy.directions_ >>
        copy.lineIndex_ >> copy.biggestDrop_ >> copy.fLineStart_ >> copy.biggestIndex_ >>
        copy.newDirection_ >> copy.direction_ >> copy.a_ >> copy.b_ >> copy.tx_ >> copy.tw_ >>
        copy.tv_ >> copy.tu_ >> copy.fxLine_ >> copy.fw_ >> copy.fv_ >> copy.step_ >>
        copy.previousStep_ >> copy.lineEvaluations_ >> copy.restartsDone_ >> copy.stopped_;
    const int n = space().size();
    if (in.status() != QDataStream::Ok || phase < Start || phase > Stopped ||
        copy.next_.size() != n || copy.directions_.rows() != n || copy.directions_.cols() != n ||
        copy.lineIndex_ < 0 || copy.lineIndex_ > n || copy.biggestIndex_ < 0 ||
        copy.biggestIndex_ >= n) {
        in.setStatus(QDataStream::ReadCorruptData);
        return;
    }
    // commit
    phase_ = static_cast<Phase>(phase);
    next_ = copy.next_;
    x_ = copy.x_;
    x0_ = copy.x0_;
    fx_ = copy.fx_;
    f0_ = copy.f0_;
    directions_ = copy.directions_;
    lineIndex_ = copy.lineIndex_;
    biggestDrop_ = copy.biggestDrop_;
    fLineStart_ = copy.fLineStart_;
    biggestIndex_ = copy.biggestIndex_;
    newDirection_ = copy.newDirection_;
    direction_ = copy.direction_;
    a_ = copy.a_;
    b_ = copy.b_;
    tx_ = copy.tx_;
    tw_ = copy.tw_;
    tv_ = copy.tv_;
    tu_ = copy.tu_;
    fxLine_ = copy.fxLine_;
    fw_ = copy.fw_;
    fv_ = copy.fv_;
    step_ = copy.step_;
    previousStep_ = copy.previousStep_;
    lineEvaluations_ = copy.lineEvaluations_;
    restartsDone_ = copy.restartsDone_;
    stopped_ = copy.stopped_;
}

}  // namespace roombots::optim
