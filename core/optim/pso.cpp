#include "core/optim/pso.h"

#include <algorithm>
#include <cmath>

namespace roombots::optim {

namespace {

const QString kContext = QStringLiteral("pso");

QString variantName(PsoVariant v) {
    return v == PsoVariant::Constriction ? QStringLiteral("constriction")
                                         : QStringLiteral("inertia");
}

QString topologyName(PsoTopology t) {
    switch (t) {
        case PsoTopology::Global:
            return QStringLiteral("global");
        case PsoTopology::Ring:
            return QStringLiteral("ring");
        case PsoTopology::Adaptive:
            return QStringLiteral("adaptive");
    }
    return QString();
}

QString boundaryName(PsoBoundary b) {
    switch (b) {
        case PsoBoundary::Absorb:
            return QStringLiteral("absorb");
        case PsoBoundary::Reflect:
            return QStringLiteral("reflect");
        case PsoBoundary::Random:
            return QStringLiteral("random");
    }
    return QString();
}

void checkRange(const QString& name, double v, double low, double high, bool openLow,
                bool openHigh) {
    const bool ok =
        std::isfinite(v) && (openLow ? v > low : v >= low) && (openHigh ? v < high : v <= high);
    if (!ok)
        settingError(kContext, name,
                     QStringLiteral("must be in %1%2, %3%4, got %5")
                         .arg(openLow ? "(" : "[")
                         .arg(low)
                         .arg(std::isinf(high) ? QStringLiteral("inf") : QString::number(high))
                         .arg(openHigh ? ")" : "]")
                         .arg(v));
}

}  // namespace

void PsoSettings::validate() const {
    const double inf = std::numeric_limits<double>::infinity();
    if (swarmSize < 2 || swarmSize > kMaxSwarmSize)
        settingError(
            kContext, QStringLiteral("swarm_size"),
            QStringLiteral("must be in [2, %1], got %2").arg(kMaxSwarmSize).arg(swarmSize));
    checkRange(QStringLiteral("chi"), chi, 0.0, 1.0, true, true);
    checkRange(QStringLiteral("c1"), c1, 0.0, inf, false, true);
    checkRange(QStringLiteral("c2"), c2, 0.0, inf, false, true);
    checkRange(QStringLiteral("inertia_start"), inertiaStart, 0.0, 1.0, false, false);
    checkRange(QStringLiteral("inertia_end"), inertiaEnd, 0.0, 1.0, false, false);
    if (c1 + c2 <= 0.0)
        settingError(kContext, QStringLiteral("c1"), QStringLiteral("and c2 must not both be 0"));
    if (ringNeighbours < 1 || 2 * ringNeighbours + 1 > std::max(swarmSize, 3))
        settingError(
            kContext, QStringLiteral("ring_neighbours"),
            QStringLiteral("must be in [1, (swarm_size - 1) / 2], got %1").arg(ringNeighbours));
    if (informants < 1 || informants > std::min(kMaxInformants, swarmSize))
        settingError(kContext, QStringLiteral("informants"),
                     QStringLiteral("must be in [1, %1] (at most swarm_size), got %2")
                         .arg(std::min(kMaxInformants, swarmSize))
                         .arg(informants));
    checkRange(QStringLiteral("max_velocity"), maxVelocity, 0.0, inf, true, true);
}

void PsoSettings::read(SettingsReader& reader) {
    reader.read(QStringLiteral("swarm_size"), &swarmSize);
    // names of the enumerations
    QString text = variantName(variant);
    reader.read(QStringLiteral("variant"), &text);
    if (text == QLatin1String("constriction"))
        variant = PsoVariant::Constriction;
    else if (text == QLatin1String("inertia"))
        variant = PsoVariant::Inertia;
    else
        settingError(kContext, QStringLiteral("variant"),
                     QStringLiteral("must be constriction or inertia, got '%1'").arg(text));
    reader.read(QStringLiteral("chi"), &chi);
    reader.read(QStringLiteral("c1"), &c1);
    reader.read(QStringLiteral("c2"), &c2);
    reader.read(QStringLiteral("inertia_start"), &inertiaStart);
    reader.read(QStringLiteral("inertia_end"), &inertiaEnd);
    text = topologyName(topology);
    reader.read(QStringLiteral("topology"), &text);
    if (text == QLatin1String("global"))
        topology = PsoTopology::Global;
    else if (text == QLatin1String("ring"))
        topology = PsoTopology::Ring;
    else if (text == QLatin1String("adaptive"))
        topology = PsoTopology::Adaptive;
    else
        settingError(kContext, QStringLiteral("topology"),
                     QStringLiteral("must be global, ring or adaptive, got '%1'").arg(text));
    reader.read(QStringLiteral("ring_neighbours"), &ringNeighbours);
    reader.read(QStringLiteral("informants"), &informants);
    reader.read(QStringLiteral("max_velocity"), &maxVelocity);
    text = boundaryName(boundary);
    reader.read(QStringLiteral("boundary"), &text);
    if (text == QLatin1String("absorb"))
        boundary = PsoBoundary::Absorb;
    else if (text == QLatin1String("reflect"))
        boundary = PsoBoundary::Reflect;
    else if (text == QLatin1String("random"))
        boundary = PsoBoundary::Random;
    else
        settingError(kContext, QStringLiteral("boundary"),
                     QStringLiteral("must be absorb, reflect or random, got '%1'").arg(text));
}

SettingsMap PsoSettings::toMap() const {
    SettingsMap m;
    m[QStringLiteral("swarm_size")] = QString::number(swarmSize);
    m[QStringLiteral("variant")] = variantName(variant);
    m[QStringLiteral("chi")] = formatSetting(chi);
    m[QStringLiteral("c1")] = formatSetting(c1);
    m[QStringLiteral("c2")] = formatSetting(c2);
    m[QStringLiteral("inertia_start")] = formatSetting(inertiaStart);
    m[QStringLiteral("inertia_end")] = formatSetting(inertiaEnd);
    m[QStringLiteral("topology")] = topologyName(topology);
    m[QStringLiteral("ring_neighbours")] = QString::number(ringNeighbours);
    m[QStringLiteral("informants")] = QString::number(informants);
    m[QStringLiteral("max_velocity")] = formatSetting(maxVelocity);
    m[QStringLiteral("boundary")] = boundaryName(boundary);
    return m;
}

// ---------------------------------------------------------------------------------------------

Pso::Pso(const ParameterSpace& space, quint64 seed, const PsoSettings& settings,
         const OptimizerSettings& common)
    : Optimizer(space, seed, common), settings_(settings) {
    settings_.validate();
    const int n = space.size();
    const int s = settings_.swarmSize;
    x_.resize(n, s);
    v_.resize(n, s);
    informedBy_.assign(static_cast<size_t>(s), {});
    scatter();
}

void Pso::scatter() {
    // uniform positions and velocities, no memory
    const int n = space().size();
    const int s = settings_.swarmSize;
    const double vmax = std::min(settings_.maxVelocity, 1.0);
    for (int i = 0; i < s; ++i)
        for (int d = 0; d < n; ++d) {
            x_(d, i) = random().uniform();
            v_(d, i) = random().uniform(-vmax, vmax);
        }
    p_ = x_;
    pValue_ = Eigen::VectorXd::Constant(s, std::numeric_limits<double>::infinity());
    if (settings_.topology == PsoTopology::Adaptive)
        drawInformants();
}

void Pso::drawInformants() {
    // every particle informs itself and K random particles
    const int s = settings_.swarmSize;
    for (std::vector<int>& list : informedBy_)
        list.clear();
    for (int j = 0; j < s; ++j) {
        informedBy_[static_cast<size_t>(j)].push_back(j);
        for (int k = 0; k < settings_.informants; ++k)
            informedBy_[random().below(static_cast<quint64>(s))].push_back(j);
    }
}

int Pso::bestInformant(int i) const {
    // lowest best value among the informants of i; the lower index wins ties
    const int s = settings_.swarmSize;
    int best = i;
    auto consider = [&](int j) {
        if (pValue_[j] < pValue_[best] || (pValue_[j] == pValue_[best] && j < best))
            best = j;
    };
    switch (settings_.topology) {
        case PsoTopology::Global:
            for (int j = 0; j < s; ++j)
                consider(j);
            break;
        case PsoTopology::Ring:
            // lbest-k: the k neighbours on each side, the particle itself excluded
            best = (i + 1) % s;
            for (int k = 1; k <= settings_.ringNeighbours; ++k) {
                consider((i + k) % s);
                consider((i - k % s + s) % s);
            }
            break;
        case PsoTopology::Adaptive:
            for (int j : informedBy_[static_cast<size_t>(i)])
                consider(j);
            break;
    }
    return best;
}

std::vector<Eigen::VectorXd> Pso::propose() {
    std::vector<Eigen::VectorXd> points(static_cast<size_t>(settings_.swarmSize));
    for (int i = 0; i < settings_.swarmSize; ++i)
        points[static_cast<size_t>(i)] = x_.col(i);
    return points;
}

bool Pso::absorb(const std::vector<double>& values) {
    // personal bests
    for (int i = 0; i < settings_.swarmSize; ++i) {
        if (values[static_cast<size_t>(i)] < pValue_[i]) {
            pValue_[i] = values[static_cast<size_t>(i)];
            p_.col(i) = x_.col(i);
        }
    }
    // adaptive topology: new informants after a generation without improvement
    const double best = pValue_.minCoeff();
    if (settings_.topology == PsoTopology::Adaptive && generation_ > 0 && !(best < bestKnown_))
        drawInformants();
    bestKnown_ = std::min(bestKnown_, best);
    ++generation_;
    move();
    return true;
}

void Pso::move() {
    const int n = space().size();
    const int s = settings_.swarmSize;
    // the momentum factor of this generation
    double w = settings_.chi;
    if (settings_.variant == PsoVariant::Inertia) {
        const qint64 total = settings().maxIterations > 0
                                 ? settings().maxIterations
                                 : std::max<qint64>(1, settings().maxEvaluations / s);
        const double t =
            std::min(1.0, static_cast<double>(generation_) / static_cast<double>(total));
        w = settings_.inertiaStart + (settings_.inertiaEnd - settings_.inertiaStart) * t;
    }
    // the informants' bests of the generation just evaluated, before anybody moves
    std::vector<int> leader(static_cast<size_t>(s));
    for (int i = 0; i < s; ++i)
        leader[static_cast<size_t>(i)] = bestInformant(i);
    const double vmax = settings_.maxVelocity;
    for (int i = 0; i < s; ++i) {
        const int l = leader[static_cast<size_t>(i)];
        for (int d = 0; d < n; ++d) {
            // velocity, clamped
            const double r1 = random().uniform();
            const double r2 = random().uniform();
            double v = w * v_(d, i) + settings_.c1 * r1 * (p_(d, i) - x_(d, i)) +
                       settings_.c2 * r2 * (p_(d, l) - x_(d, i));
            v = std::clamp(v, -vmax, vmax);
            double x = x_(d, i) + v;
            // confinement to [0, 1]
            if (x < 0.0 || x > 1.0) {
                switch (settings_.boundary) {
                    case PsoBoundary::Absorb:
                        x = std::clamp(x, 0.0, 1.0);
                        v = 0.0;
                        break;
                    case PsoBoundary::Reflect:
                        x = x < 0.0 ? -x : 2.0 - x;
                        x = std::clamp(x, 0.0, 1.0);
                        v = -v;
                        break;
                    case PsoBoundary::Random:
                        x = random().uniform();
                        v = 0.0;
                        break;
                }
            }
            x_(d, i) = x;
            v_(d, i) = v;
        }
    }
}

void Pso::saveState(QDataStream& out) const {
    out << x_ << v_ << p_ << pValue_;
    // who informs whom: per particle, the count then the indices
    for (const std::vector<int>& list : informedBy_) {
        out << static_cast<qint32>(list.size());
        for (int j : list)
            out << static_cast<qint32>(j);
    }
    out << generation_ << bestKnown_;
}

void Pso::loadState(QDataStream& in) {
    Eigen::MatrixXd x, v, p;
    Eigen::VectorXd pValue;
    in >> x >> v >> p >> pValue;
    const int n = space().size();
    const int s = settings_.swarmSize;
    if (in.status() != QDataStream::Ok || x.rows() != n || x.cols() != s || v.rows() != n ||
        v.cols() != s || p.rows() != n || p.cols() != s || pValue.size() != s) {
        in.setStatus(QDataStream::ReadCorruptData);
        return;
    }
    // a particle informs itself and at most K others
    std::vector<std::vector<int>> informedBy(static_cast<size_t>(s));
    for (std::vector<int>& list : informedBy) {
        qint32 count = 0;
        in >> count;
        if (in.status() != QDataStream::Ok || count < 0 || count > s * (settings_.informants + 1)) {
            in.setStatus(QDataStream::ReadCorruptData);
            return;
        }
        list.resize(static_cast<size_t>(count));
        for (int& j : list) {
            qint32 index = -1;
            in >> index;
            if (in.status() != QDataStream::Ok || index < 0 || index >= s) {
                in.setStatus(QDataStream::ReadCorruptData);
                return;
            }
            j = index;
        }
    }
    qint64 generation = 0;
    double bestKnown = 0;
    in >> generation >> bestKnown;
    if (in.status() != QDataStream::Ok)
        return;
    x_ = x;
    v_ = v;
    p_ = p;
    pValue_ = pValue;
    informedBy_ = std::move(informedBy);
    generation_ = generation;
    bestKnown_ = bestKnown;
}

}  // namespace roombots::optim
