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
    if (maxLineEvaluations < 3 || maxLineEvaluations > 10000)
        settingError(kContext, QStringLiteral("max_line_evaluations"),
                     QStringLiteral("must be in [3, 10000], got %1").arg(maxLineEvaluations));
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
    s_.directions = Eigen::MatrixXd::Identity(n, n);
    s_.phase = Start;
    s_.next = x;
}

std::vector<Eigen::VectorXd> Powell::propose() {
    return {s_.next};
}

bool Powell::absorb(const std::vector<double>& values) {
    const double f = values.front();
    switch (s_.phase) {
        case Start:
            s_.x = s_.next;
            s_.fx = f;
            startSweep();
            nextLine();
            return false;
        case Line:
            brentTell(f);
            if (s_.lineEvaluations < settings_.maxLineEvaluations && brentStep()) {
                s_.next = s_.x + s_.tu * s_.direction;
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
    s_.x0 = s_.x;
    s_.f0 = s_.fx;
    s_.biggestDrop = 0.0;
    s_.biggestIndex = 0;
    s_.lineIndex = 0;
}

void Powell::nextLine() {
    // the next direction whose segment inside the box is not degenerate
    const int n = space().size();
    while (s_.lineIndex < n) {
        if (startLine(s_.directions.col(s_.lineIndex)))
            return;
        ++s_.lineIndex;
    }
    endSweep();
}

bool Powell::startLine(const Eigen::VectorXd& direction) {
    // the segment t in [a, b] where x + t direction stays in [0, 1]^n
    s_.direction = direction;
    s_.a = -std::numeric_limits<double>::infinity();
    s_.b = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < direction.size(); ++i) {
        const double di = direction[i];
        if (di == 0.0)
            continue;
        const double t0 = (0.0 - s_.x[i]) / di;
        const double t1 = (1.0 - s_.x[i]) / di;
        s_.a = std::max(s_.a, std::min(t0, t1));
        s_.b = std::min(s_.b, std::max(t0, t1));
    }
    s_.a = std::min(s_.a, 0.0);
    s_.b = std::max(s_.b, 0.0);
    if (!std::isfinite(s_.a) || !std::isfinite(s_.b) || s_.b - s_.a < 4.0 * settings_.tolX)
        return false;
    // Brent starts at the current point, whose value is known
    s_.fLineStart = s_.fx;
    s_.tx = s_.tw = s_.tv = 0.0;
    s_.fxLine = s_.fw = s_.fv = s_.fx;
    s_.step = s_.previousStep = 0.0;
    s_.lineEvaluations = 0;
    if (!brentStep())
        return false;
    s_.phase = Line;
    s_.next = s_.x + s_.tu * s_.direction;
    return true;
}

bool Powell::brentStep() {
    // Brent's localmin: the next trial point s_.tu, or false once the bracket is small enough
    const double middle = 0.5 * (s_.a + s_.b);
    const double tol1 = kSqrtEpsilon * std::abs(s_.tx) + settings_.tolX / 3.0;
    const double tol2 = 2.0 * tol1;
    if (std::abs(s_.tx - middle) <= tol2 - 0.5 * (s_.b - s_.a))
        return false;
    bool golden = true;
    if (std::abs(s_.previousStep) > tol1) {
        // parabola through x, w, v
        double r = (s_.tx - s_.tw) * (s_.fxLine - s_.fv);
        double q = (s_.tx - s_.tv) * (s_.fxLine - s_.fw);
        double p = (s_.tx - s_.tv) * q - (s_.tx - s_.tw) * r;
        q = 2.0 * (q - r);
        if (q > 0.0)
            p = -p;
        else
            q = -q;
        r = s_.previousStep;
        s_.previousStep = s_.step;
        if (std::abs(p) < std::abs(0.5 * q * r) && p > q * (s_.a - s_.tx) &&
            p < q * (s_.b - s_.tx)) {
            s_.step = p / q;
            const double u = s_.tx + s_.step;
            if (u - s_.a < tol2 || s_.b - u < tol2)
                s_.step = s_.tx < middle ? tol1 : -tol1;
            golden = false;
        }
    }
    if (golden) {
        // golden section into the larger part
        s_.previousStep = (s_.tx < middle ? s_.b : s_.a) - s_.tx;
        s_.step = kGolden * s_.previousStep;
    }
    s_.tu = s_.tx + (std::abs(s_.step) >= tol1 ? s_.step : (s_.step > 0.0 ? tol1 : -tol1));
    s_.tu = std::clamp(s_.tu, s_.a, s_.b);
    return true;
}

void Powell::brentTell(double fu) {
    ++s_.lineEvaluations;
    // keep x the best, w the second best, v the previous w
    if (fu <= s_.fxLine) {
        if (s_.tu < s_.tx)
            s_.b = s_.tx;
        else
            s_.a = s_.tx;
        s_.tv = s_.tw;
        s_.fv = s_.fw;
        s_.tw = s_.tx;
        s_.fw = s_.fxLine;
        s_.tx = s_.tu;
        s_.fxLine = fu;
    } else {
        if (s_.tu < s_.tx)
            s_.a = s_.tu;
        else
            s_.b = s_.tu;
        if (fu <= s_.fw || s_.tw == s_.tx) {
            s_.tv = s_.tw;
            s_.fv = s_.fw;
            s_.tw = s_.tu;
            s_.fw = fu;
        } else if (fu <= s_.fv || s_.tv == s_.tx || s_.tv == s_.tw) {
            s_.tv = s_.tu;
            s_.fv = fu;
        }
    }
}

void Powell::lineFinished() {
    // move to the line's minimum
    const int n = space().size();
    s_.x = (s_.x + s_.tx * s_.direction).cwiseMax(0.0).cwiseMin(1.0);
    s_.fx = s_.fxLine;
    if (s_.lineIndex < n) {
        const double drop = s_.fLineStart - s_.fx;
        if (drop > s_.biggestDrop) {
            s_.biggestDrop = drop;
            s_.biggestIndex = s_.lineIndex;
        }
        ++s_.lineIndex;
        nextLine();
    } else {
        // the line along the new direction ends the sweep
        startSweep();
        nextLine();
    }
}

void Powell::endSweep() {
    // converged: restart from a new point, or stop
    if (2.0 * (s_.f0 - s_.fx) <= settings_.tolF * (std::abs(s_.f0) + std::abs(s_.fx)) + 1e-300) {
        if (settings_.restart) {
            ++s_.restartsDone;
            Eigen::VectorXd x(space().size());
            for (int i = 0; i < space().size(); ++i)
                x[i] = random().uniform();
            restartFrom(x);
        } else {
            s_.phase = Stopped;
            s_.stopped = QStringLiteral("converged");
            s_.next = s_.x;
        }
        return;
    }
    // the extrapolated point 2 x - x0, when inside the box
    const Eigen::VectorXd xe = 2.0 * s_.x - s_.x0;
    if ((xe.array() >= 0.0).all() && (xe.array() <= 1.0).all()) {
        s_.phase = Extrapolate;
        s_.next = xe;
        return;
    }
    startSweep();
    nextLine();
}

void Powell::extrapolated(double fe) {
    // Numerical Recipes' test for replacing the direction of largest decrease
    const int n = space().size();
    if (fe < s_.f0) {
        const double a = s_.f0 - s_.fx - s_.biggestDrop;
        const double b = s_.f0 - fe;
        const double t = 2.0 * (s_.f0 - 2.0 * s_.fx + fe) * a * a - s_.biggestDrop * b * b;
        const Eigen::VectorXd d = s_.x - s_.x0;
        const double norm = d.norm();
        if (t < 0.0 && norm > 0.0) {
            s_.newDirection = d / norm;
            s_.directions.col(s_.biggestIndex) = s_.directions.col(n - 1);
            s_.directions.col(n - 1) = s_.newDirection;
            s_.lineIndex = n;
            if (startLine(s_.newDirection))
                return;
        }
    }
    startSweep();
    nextLine();
}

void Powell::saveState(QDataStream& out) const {
    out << qint32(s_.phase) << s_.next << s_.x << s_.x0 << s_.fx << s_.f0 << s_.directions
        << s_.lineIndex << s_.biggestDrop << s_.fLineStart << s_.biggestIndex << s_.newDirection
        << s_.direction << s_.a << s_.b << s_.tx << s_.tw << s_.tv << s_.tu << s_.fxLine << s_.fw
        << s_.fv << s_.step << s_.previousStep << s_.lineEvaluations << s_.restartsDone
        << s_.stopped;
}

void Powell::loadState(QDataStream& in) {
    // read into a copy, commit only when it is consistent
    State t;
    qint32 phase = 0;
    in >> phase >> t.next >> t.x >> t.x0 >> t.fx >> t.f0 >> t.directions >> t.lineIndex >>
        t.biggestDrop >> t.fLineStart >> t.biggestIndex >> t.newDirection >> t.direction >> t.a >>
        t.b >> t.tx >> t.tw >> t.tv >> t.tu >> t.fxLine >> t.fw >> t.fv >> t.step >>
        t.previousStep >> t.lineEvaluations >> t.restartsDone >> t.stopped;
    const int n = space().size();
    if (in.status() != QDataStream::Ok || phase < Start || phase > Stopped || t.next.size() != n ||
        t.directions.rows() != n || t.directions.cols() != n || t.lineIndex < 0 ||
        t.lineIndex > n || t.biggestIndex < 0 || t.biggestIndex >= n) {
        in.setStatus(QDataStream::ReadCorruptData);
        return;
    }
    t.phase = static_cast<Phase>(phase);
    s_ = t;
}

}  // namespace roombots::optim
