#include "core/symmetry/cpg_design.h"
#include "core/model/parameters.h"

#include "core/cpg/gait.h"
#include "core/model/kinematics.h"
#include "core/util/error.h"

#include <Eigen/Eigenvalues>
#include <QRegularExpression>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace roombots::symmetry {

namespace {

using cpg::LinkSpec;
using cpg::NeuronSpec;
using cpg::ParamSpec;

// the part of module m that carries its connection with module other
int partTowards(const StructuralGraph& g, int m, int other) {
    for (const StructuralEdge& e : g.edges) {
        if (e.a == m && e.b == other)
            return model::partOfFace(e.faceA);
        if (e.b == m && e.a == other)
            return model::partOfFace(e.faceB);
    }
    return -1;
}

ParamSpec fixed(double v) {
    ParamSpec p;
    p.value = v;
    return p;
}

ParamSpec openParam(double v, double min, double max, const QString& share) {
    ParamSpec p;
    p.value = std::clamp(v, min, max);
    p.open = true;
    p.min = min;
    p.max = max;
    p.share = share;
    return p;
}

double wrapDeg(double d) {
    double w = std::fmod(d, 360.0);
    if (w <= -180.0)
        w += 360.0;
    if (w > 180.0)
        w -= 360.0;
    return w;
}

QString neuronId(const StructuralGraph& g, int m, int j) {
    return QStringLiteral("%1.j%2").arg(g.ids[static_cast<size_t>(m)]).arg(j);
}

// a driven joint of a leg or chain, in order along it
struct Slot {
    int module = 0;
    int joint = 0;
};

// the driven joints of module m in the order met when entering it from part `from`
void appendSlots(std::vector<Slot>& out, const std::vector<int>& joints, int m, int fromPart) {
    std::vector<int> js = joints;
    if (fromPart >= 2)
        std::reverse(js.begin(), js.end());
    for (int j : js)
        out.push_back({m, j});
}

// leg positions: the centre of the leg's first module at the posture
std::vector<Eigen::Vector3d> legPositions(const std::vector<model::PartPoses>& poses,
                                          const std::vector<std::vector<int>>& legs) {
    std::vector<Eigen::Vector3d> pos;
    for (const auto& leg : legs) {
        const auto c = model::cubeCentres(poses[static_cast<size_t>(leg.front())]);
        pos.push_back((c[0] + c[1]) / 2);
    }
    return pos;
}

// the principal axes of points: e1 (front-hind, largest spread) and e2 (left-right)
std::pair<Eigen::Vector3d, Eigen::Vector3d> principalAxes(const std::vector<Eigen::Vector3d>& p) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& v : p)
        mean += v;
    mean /= static_cast<double>(p.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& v : p)
        cov += (v - mean) * (v - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    // eigenvalues ascending: the last is the largest; a deterministic sign for each
    const auto orient = [](Eigen::Vector3d v) {
        for (int k = 0; k < 3; ++k)
            if (std::abs(v[k]) > 1e-9)
                return v[k] < 0 ? Eigen::Vector3d(-v) : v;
        return v;
    };
    return {orient(es.eigenvectors().col(2)), orient(es.eigenvectors().col(1))};
}

// the legs front to hind along their principal axis (ties by index), then in rows of two, left
// (larger side) first: for four legs LF, RF, LH, RH
std::vector<size_t> legOrder(const std::vector<Eigen::Vector3d>& pos) {
    const size_t n = pos.size();
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    if (n <= 1)
        return order;
    const auto axes = principalAxes(pos);
    std::vector<double> along(n), side(n);
    for (size_t i = 0; i < n; ++i) {
        along[i] = pos[i].dot(axes.first);
        side[i] = pos[i].dot(axes.second);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return along[a] > along[b] + 1e-9; });
    for (size_t r = 0; r + 1 < n; r += 2)
        if (side[order[r + 1]] > side[order[r]] + 1e-9)
            std::swap(order[r], order[r + 1]);
    return order;
}

// lags (fractions of a period) of the legs for a gait, legs given with positions
std::vector<double> legLags(const QString& gait, const std::vector<Eigen::Vector3d>& pos) {
    const size_t n = pos.size();
    std::vector<double> lag(n, 0.0);
    if (n <= 1)
        return lag;
    const std::vector<size_t> order = legOrder(pos);
    const size_t rows = (n + 1) / 2;
    if (gait == QLatin1String("walk") || gait == QLatin1String("trot") ||
        gait == QLatin1String("pace") || gait == QLatin1String("bound")) {
        // LF, RF, LH, RH = order[0..3]
        const cpg::Gait& g = cpg::gaitByName(gait);
        for (size_t k = 0; k < 4; ++k)
            lag[order[k]] = g.lag[k];
    } else if (gait == QLatin1String("tripod") || gait == QLatin1String("alternate")) {
        // alternating groups: left of even rows with right of odd rows
        for (size_t k = 0; k < n; ++k)
            lag[order[k]] = ((k / 2) + (k % 2)) % 2 == 0 ? 0.0 : 0.5;
    } else if (gait == QLatin1String("anti-phase")) {
        lag[order[1]] = 0.5;
    } else if (gait == QLatin1String("ripple")) {
        for (size_t k = 0; k < n; ++k)
            lag[order[k]] = static_cast<double>(k) / static_cast<double>(n);
    } else {
        // wave: a metachronal wave front to hind, right side half a period behind the left
        for (size_t k = 0; k < n; ++k)
            lag[order[k]] = std::fmod(
                static_cast<double>(k / 2) / static_cast<double>(rows) + ((k % 2) ? 0.5 : 0.0),
                1.0);
    }
    // the front-left leg is the reference: lag 0
    const double ref = lag[order[0]];
    for (double& l : lag)
        l = std::fmod(l - ref + 1.0, 1.0);
    return lag;
}

// the gait template for n legs under the user's choice
QString chooseGait(const QString& wanted, int n) {
    if (wanted == QLatin1String("auto")) {
        switch (n) {
            case 0:
            case 1:
                return QStringLiteral("wave");
            case 2:
                return QStringLiteral("anti-phase");
            case 3:
                return QStringLiteral("ripple");
            case 4:
                return QStringLiteral("trot");
            case 6:
                return QStringLiteral("tripod");
            case 8:
                return QStringLiteral("alternate");
            default:
                return QStringLiteral("wave");
        }
    }
    if (wanted == QLatin1String("walk") || wanted == QLatin1String("trot") ||
        wanted == QLatin1String("pace") || wanted == QLatin1String("bound")) {
        if (n != 4)
            throw Error(QStringLiteral("gait '%1' needs 4 legs, this robot has %2; use --gait "
                                       "auto or wave")
                            .arg(wanted)
                            .arg(n));
        return wanted;
    }
    if (wanted == QLatin1String("tripod")) {
        if (n < 4 || n % 2 != 0)
            throw Error(QStringLiteral("gait 'tripod' needs an even number of legs (at least 4), "
                                       "this robot has %1; use --gait auto or wave")
                            .arg(n));
        return wanted;
    }
    if (wanted == QLatin1String("wave"))
        return wanted;
    throw Error(QStringLiteral("unknown gait '%1' (known: %2)")
                    .arg(wanted, cpgGaitNames().join(QStringLiteral(", "))));
}

}  // namespace

QStringList cpgGaitNames() {
    return {QStringLiteral("auto"),  QStringLiteral("walk"),  QStringLiteral("trot"),
            QStringLiteral("pace"),  QStringLiteral("bound"), QStringLiteral("wave"),
            QStringLiteral("tripod")};
}

std::vector<int> drivenJoints(const StructuralGraph& graph, const RootedTree& tree, int m) {
    const auto& nb = graph.neighbours[static_cast<size_t>(m)];
    if (nb.empty())
        return {0, 1, 2};
    // a module with no child: the extremal joint next to the part that connects it
    if (tree.children[static_cast<size_t>(m)].empty()) {
        const int part = partTowards(graph, m, tree.parent[static_cast<size_t>(m)]);
        if (part == 0)
            return {0};
        if (part == model::kPartCount - 1)
            return {model::kJointCount - 1};
        return {};
    }
    // other modules: the joints with connected parts on both sides
    std::vector<bool> used(model::kPartCount, false);
    for (int other : nb)
        used[static_cast<size_t>(partTowards(graph, m, other))] = true;
    std::vector<int> joints;
    for (int j = 0; j < model::kJointCount; ++j) {
        bool before = false, after = false;
        for (int p = 0; p < model::kPartCount; ++p)
            (p <= j ? before : after) = (p <= j ? before : after) || used[static_cast<size_t>(p)];
        if (before && after)
            joints.push_back(j);
    }
    return joints;
}

namespace {

// the reductions of the open parameters, in the order they are made (see reductionSteps)
enum Reduction {
    kFullDesign = 0,
    kLegOffsetsFixed = 1,    // leg offsets fixed at the symmetric posture
    kOnePerLegChain = 2,     // one amplitude and one phase lag per leg group
    kOneForAllLegs = 3,      // every leg group shares them
    kOneBodyAmplitude = 4,   // one body amplitude, body chain biases fixed
    kBodyAmplitudeFixed = 5  // the body's amplitude fixed at its start value
};

CpgDesign designAt(const model::RobotDesign& input, const CpgDesignSettings& s, int level);

}  // namespace

QStringList reductionSteps() {
    return {QStringLiteral("leg offsets fixed at the most symmetric posture"),
            QStringLiteral("one amplitude and one phase lag per leg group"),
            QStringLiteral("one amplitude and one phase lag for all legs"),
            QStringLiteral("one body amplitude, the biases along the body fixed"),
            QStringLiteral("the body amplitude fixed")};
}

CpgDesign designCpg(const model::RobotDesign& input, const CpgDesignSettings& s) {
    if (s.maxOpenParameters < 0)
        throw Error(QStringLiteral("CPG design: the most open parameters must be >= 0 (0: no "
                                   "limit), got %1")
                        .arg(s.maxOpenParameters));
    CpgDesign out = designAt(input, s, kFullDesign);
    for (int level = kLegOffsetsFixed;
         s.maxOpenParameters > 0 && out.openParameterCount > s.maxOpenParameters &&
         level <= kBodyAmplitudeFixed;
         ++level)
        out = designAt(input, s, level);
    return out;
}

namespace {

CpgDesign designAt(const model::RobotDesign& input, const CpgDesignSettings& s, int level) {
    if (!cpgGaitNames().contains(s.gait))
        throw Error(QStringLiteral("unknown gait '%1' (known: %2)")
                        .arg(s.gait, cpgGaitNames().join(QStringLiteral(", "))));
    if (!(s.minFrequency > 0) || !(s.maxFrequency >= s.minFrequency) || !(s.maxLegAmplitude > 0) ||
        !(s.legOffsetRange >= 0) || !(s.maxBodyAmplitude >= 0))
        throw Error(
            QStringLiteral("CPG design: frequency bounds must be 0 < min <= max, "
                           "amplitude bounds and offset range >= 0"));
    CpgDesign out;
    out.reduction = level;
    out.analysis = analyzeStructure(input, s.posture);
    const StructureAnalysis& a = out.analysis;
    const StructuralGraph& g = a.graph;
    const RootedTree& t = a.tree;
    const int n = g.moduleCount;

    // the design at the symmetric posture
    std::vector<model::Module> modules = input.modules();
    for (int i = 0; i < n; ++i)
        modules[static_cast<size_t>(i)].joints = a.posture.joints[static_cast<size_t>(i)];
    QString why;
    auto posed = model::RobotDesign::fromModules(modules, input.rootPose(), {}, &why);
    if (!posed)
        throw Error(QStringLiteral("the most symmetric posture is not valid: %1").arg(why));
    const auto poses = model::forwardKinematics(*posed);

    // driven joints of every module
    std::vector<std::vector<int>> driven(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
        driven[static_cast<size_t>(i)] = drivenJoints(g, t, i);

    cpg::NetworkSpec net;
    net.model = QStringLiteral("phase");
    net.globals[QStringLiteral("a_r")] = fixed(20);
    net.globals[QStringLiteral("a_x")] = fixed(20);
    const ParamSpec frequency =
        openParam(s.frequency, s.minFrequency, s.maxFrequency, QStringLiteral("frequency"));
    const auto neuron = [&](int m, int j, double sign) {
        NeuronSpec ns;
        ns.module = g.ids[static_cast<size_t>(m)];
        ns.joint = j;
        ns.id = neuronId(g, m, j);
        ns.sign = sign;
        ns.params[QStringLiteral("frequency")] = frequency;
        return ns;
    };
    const auto makeLink = [](const QString& from, const ParamSpec& bias) {
        LinkSpec l;
        l.from = from;
        l.params[QStringLiteral("weight")] = fixed(1);
        l.params[QStringLiteral("phase_bias")] = bias;
        return l;
    };

    out.chain = g.isPath() && (s.gait == QLatin1String("auto") || s.gait == QLatin1String("wave"));
    if (out.chain) {
        // a chain robot: one travelling wave from one end to the other
        out.gait = QStringLiteral("wave");
        std::vector<int> order;
        int end = 0;
        for (int i = 0; i < n; ++i)
            if (g.neighbours[static_cast<size_t>(i)].size() <= 1) {
                end = i;
                break;
            }
        for (int prev = -1, cur = end; cur >= 0;) {
            order.push_back(cur);
            int next = -1;
            for (int w : g.neighbours[static_cast<size_t>(cur)])
                if (w != prev)
                    next = w;
            prev = cur;
            cur = next;
        }
        out.legs = {order};
        out.legGroups = {{0}};
        std::vector<Slot> joints_;
        for (size_t k = 0; k < order.size(); ++k) {
            const int m = order[k];
            int from = 0;
            if (k > 0)
                from = partTowards(g, m, order[k - 1]);
            else if (order.size() > 1)
                from = model::kPartCount - 1 - partTowards(g, m, order[1]);
            appendSlots(joints_, driven[static_cast<size_t>(m)], m, from);
        }
        for (size_t k = 0; k < joints_.size(); ++k) {
            NeuronSpec ns = neuron(joints_[k].module, joints_[k].joint, 1.0);
            const bool centre = joints_[k].joint == 1;
            ns.params[QStringLiteral("amplitude")] = openParam(
                s.legAmplitude, 0, s.maxLegAmplitude,
                centre ? QStringLiteral("amplitude_centre") : QStringLiteral("amplitude"));
            ns.params[QStringLiteral("offset")] = fixed(0);
            ns.servoOffset = a.posture.joints[static_cast<size_t>(joints_[k].module)]
                                             [static_cast<size_t>(joints_[k].joint)];
            if (k > 0)
                ns.links.push_back(
                    makeLink(neuronId(g, joints_[k - 1].module, joints_[k - 1].joint),
                             openParam(60, -180, 180, QStringLiteral("wave_bias"))));
            net.neurons.push_back(ns);
        }
    } else {
        // legs: effector chains hanging from body modules, nearest the body first
        for (int m : t.preorder) {
            const int p = t.parent[static_cast<size_t>(m)];
            if (t.role[static_cast<size_t>(m)] != Role::Effector || p < 0 ||
                t.role[static_cast<size_t>(p)] != Role::Body)
                continue;
            std::vector<int> leg;
            for (int c = m; c >= 0;) {
                leg.push_back(c);
                const auto& ch = t.children[static_cast<size_t>(c)];
                c = ch.empty() ? -1 : ch.front();
            }
            out.legs.push_back(leg);
        }
        // each leg's driven joints in order from the body
        std::vector<std::vector<Slot>> legSlots;
        std::vector<std::vector<int>> legs;
        for (const auto& leg : out.legs) {
            std::vector<Slot> joints_;
            for (size_t k = 0; k < leg.size(); ++k) {
                const int up = k == 0 ? t.parent[static_cast<size_t>(leg[0])] : leg[k - 1];
                appendSlots(joints_, driven[static_cast<size_t>(leg[k])], leg[k],
                            partTowards(g, leg[k], up));
            }
            if (joints_.empty())
                continue;  // a leg with no driven joint takes no part in the gait
            legSlots.push_back(joints_);
            legs.push_back(leg);
        }
        out.legs = legs;
        const int legCount = static_cast<int>(legs.size());
        out.gait = chooseGait(s.gait, legCount);

        // the plain module graph's orbits, by module
        std::vector<int> plainOrbit(static_cast<size_t>(n), -1);
        for (size_t o = 0; o < a.plain.orbits.size(); ++o)
            for (int m : a.plain.orbits[o])
                plainOrbit[static_cast<size_t>(m)] = static_cast<int>(o);
        // symmetric legs: same length, every module symmetric to the representative's
        std::vector<std::vector<bool>> turned(legs.size());
        for (int l = 0; l < legCount; ++l) {
            bool joined = false;
            for (size_t gi = 0; gi < out.legGroups.size() && !joined; ++gi) {
                const int r = out.legGroups[gi].front();
                const auto& lr = legs[static_cast<size_t>(r)];
                const auto& ll = legs[static_cast<size_t>(l)];
                if (lr.size() != ll.size() || legSlots[static_cast<size_t>(r)].size() !=
                                                  legSlots[static_cast<size_t>(l)].size())
                    continue;
                std::vector<bool> tk;
                bool ok = true;
                for (size_t k = 0; k < lr.size() && ok; ++k) {
                    const PairSymmetry ps = pairSymmetry(poses, lr[k], ll[k]);
                    ok = ps.distance <= s.posture.tolerance;
                    tk.push_back(ps.turned);
                }
                // the driven joints must correspond (J1 onto J1, J0/J2 swapped when turned)
                const auto slotsCorrespond = [&](const std::vector<bool>& turnedModules) {
                    for (size_t k = 0; k < legSlots[static_cast<size_t>(r)].size(); ++k) {
                        const Slot& sr = legSlots[static_cast<size_t>(r)][k];
                        const Slot& sl = legSlots[static_cast<size_t>(l)][k];
                        const size_t pos = static_cast<size_t>(
                            std::find(lr.begin(), lr.end(), sr.module) - lr.begin());
                        const int want = turnedModules[pos] ? 2 - sr.joint : sr.joint;
                        if (sl.module != ll[pos] || sl.joint != want)
                            return false;
                    }
                    return true;
                };
                ok = ok && slotsCorrespond(tk);
                // or equivalent in the plain module graph (the report's sharing) with the same
                // shape: each module at the same joint angles (J0/J2 swapped when turned)
                if (!ok && plainOrbit[static_cast<size_t>(lr[0])] ==
                               plainOrbit[static_cast<size_t>(ll[0])]) {
                    ok = true;
                    tk.clear();
                    for (size_t k = 0; k < lr.size() && ok; ++k) {
                        const auto& jr = a.posture.joints[static_cast<size_t>(lr[k])];
                        const auto& jl = a.posture.joints[static_cast<size_t>(ll[k])];
                        const auto same = [](double x, double y) { return std::abs(x - y) < 1e-6; };
                        const bool straight =
                            same(jr[0], jl[0]) && same(jr[1], jl[1]) && same(jr[2], jl[2]);
                        const bool reversed =
                            same(jr[0], jl[2]) && same(jr[1], jl[1]) && same(jr[2], jl[0]);
                        ok = straight || reversed;
                        tk.push_back(!straight && reversed);
                    }
                    ok = ok && slotsCorrespond(tk);
                }
                if (ok) {
                    out.legGroups[gi].push_back(l);
                    turned[static_cast<size_t>(l)] = tk;
                    joined = true;
                }
            }
            if (!joined) {
                out.legGroups.push_back({l});
                turned[static_cast<size_t>(l)] =
                    std::vector<bool>(legs[static_cast<size_t>(l)].size(), false);
            }
        }
        std::vector<int> groupOf(legs.size(), 0);
        for (size_t gi = 0; gi < out.legGroups.size(); ++gi)
            for (int l : out.legGroups[gi])
                groupOf[static_cast<size_t>(l)] = static_cast<int>(gi);

        // leg neurons: a chain from the master, parameters shared by the leg group; with four
        // legs the masters carry their place for the gait templates (leg 0..3 = LF, RF, LH, RH)
        const auto positions = legPositions(poses, legs);
        const auto lags = legLags(out.gait, positions);
        std::vector<int> legIndex(legs.size(), -1);
        if (legCount == 4) {
            const std::vector<size_t> order = legOrder(positions);
            for (size_t k = 0; k < order.size(); ++k)
                legIndex[order[k]] = static_cast<int>(k);
        }
        std::vector<QString> masters;
        int reference = -1;
        for (int l = 0; l < legCount; ++l) {
            const auto& joints_ = legSlots[static_cast<size_t>(l)];
            const auto& leg = legs[static_cast<size_t>(l)];
            const QString group = QStringLiteral("leg%1").arg(groupOf[static_cast<size_t>(l)] + 1);
            for (size_t k = 0; k < joints_.size(); ++k) {
                const size_t pos = static_cast<size_t>(
                    std::find(leg.begin(), leg.end(), joints_[k].module) - leg.begin());
                const bool flip = turned[static_cast<size_t>(l)][pos] && joints_[k].joint != 1;
                NeuronSpec ns = neuron(joints_[k].module, joints_[k].joint, flip ? -1.0 : 1.0);
                // a parameter per joint of the group, or (reduced) one per group or leg
                const QString base = level >= kOneForAllLegs ? QStringLiteral("leg") : group;
                const QString key =
                    level >= kOnePerLegChain
                        ? base
                        : (k == 0 ? group : group + QStringLiteral(".n%1").arg(k + 1));
                ns.params[QStringLiteral("amplitude")] = openParam(
                    s.legAmplitude, 0, s.maxLegAmplitude, key + QStringLiteral(".amplitude"));
                ns.params[QStringLiteral("offset")] =
                    level >= kLegOffsetsFixed ? fixed(0)
                                              : openParam(0, -s.legOffsetRange, s.legOffsetRange,
                                                          key + QStringLiteral(".offset"));
                if (k > 0)
                    ns.links.push_back(
                        makeLink(neuronId(g, joints_[k - 1].module, joints_[k - 1].joint),
                                 openParam(60, -180, 180, key + QStringLiteral(".phase_bias"))));
                else if (legIndex[static_cast<size_t>(l)] >= 0)
                    ns.params[QStringLiteral("leg")] = fixed(legIndex[static_cast<size_t>(l)]);
                net.neurons.push_back(ns);
            }
            masters.push_back(neuronId(g, joints_[0].module, joints_[0].joint));
            if (lags[static_cast<size_t>(l)] == 0.0 && reference < 0)
                reference = l;
        }
        // inter-leg couplings between masters with the template's phase lags
        for (int i = 0; i < legCount; ++i) {
            auto it = std::find_if(
                net.neurons.begin(), net.neurons.end(),
                [&](const NeuronSpec& x) { return x.id == masters[static_cast<size_t>(i)]; });
            for (int j = 0; j < legCount; ++j) {
                if (i == j || (legCount > 8 && std::abs(i - j) != 1))
                    continue;
                const double bias =
                    wrapDeg(360.0 * (lags[static_cast<size_t>(i)] - lags[static_cast<size_t>(j)]));
                it->links.push_back(makeLink(masters[static_cast<size_t>(j)], fixed(bias)));
            }
        }
        // body neurons: a chain in preorder, tied to the reference leg's master
        QString previous;
        if (reference >= 0)
            previous = masters[static_cast<size_t>(reference)];
        bool firstBody = true;
        std::map<std::pair<int, int>, double> bodySign;
        for (const PairSymmetry& ps : a.symmetricPairs) {
            if (t.role[static_cast<size_t>(ps.a)] != Role::Body || !ps.turned)
                continue;
            bodySign[{ps.b, 2}] = -1.0;  // the partner's (or the module's own) J2 mirrors J0
            if (ps.a != ps.b)
                bodySign[{ps.b, 0}] = -1.0;
        }
        for (int m : t.preorder) {
            if (t.role[static_cast<size_t>(m)] != Role::Body)
                continue;
            for (int j : driven[static_cast<size_t>(m)]) {
                const auto sign = bodySign.find({m, j});
                NeuronSpec ns = neuron(m, j, sign == bodySign.end() ? 1.0 : sign->second);
                ns.params[QStringLiteral("amplitude")] =
                    level >= kBodyAmplitudeFixed
                        ? fixed(s.bodyAmplitude)
                        : openParam(s.bodyAmplitude, 0, s.maxBodyAmplitude,
                                    j == 1 && level < kOneBodyAmplitude
                                        ? QStringLiteral("body.amplitude_centre")
                                        : QStringLiteral("body.amplitude"));
                ns.params[QStringLiteral("offset")] = fixed(0);
                ns.servoOffset = a.posture.joints[static_cast<size_t>(m)][static_cast<size_t>(j)];
                // (the body follows the legs a quarter period behind, fixed, as the report's
                // hand design holds its legs a quarter period from the hips; the biases
                // along the body chain are open)
                if (!previous.isEmpty())
                    ns.links.push_back(makeLink(
                        previous, firstBody || level >= kOneBodyAmplitude
                                      ? fixed(90)
                                      : openParam(90, -180, 180, QStringLiteral("body_bias"))));
                firstBody = false;
                previous = ns.id;
                net.neurons.push_back(ns);
            }
        }
    }
    if (net.neurons.empty())
        throw Error(
            QStringLiteral("no joint of this robot qualifies for a neuron (report Fig. "
                           "4.3 rules): connect at least two modules"));
    // neurons in the file's order: by module, as the module tree lists them
    std::stable_sort(net.neurons.begin(), net.neurons.end(),
                     [&](const NeuronSpec& x, const NeuronSpec& y) {
                         return posed->indexOf(x.module) < posed->indexOf(y.module);
                     });
    const model::EditResult r = posed->setNetwork(net);
    if (!r.ok())
        throw Error(QStringLiteral("the designed CPG is invalid: %1").arg(r.reason()));
    out.design = *posed;
    out.openParameterCount = static_cast<int>(model::openParameters(out.design).size());
    return out;
}

}  // namespace

namespace {

// description without the sentence an earlier withDesignedCpg() put first (the CPG it
// describes is replaced)
QString withoutGeneratedNote(const QString& description) {
    static const QRegularExpression note(
        QStringLiteral("^Generated CPG \\(report section 4\\.2\\.3\\):.*?open parameters"
                       "( \\([^)]*\\))?\\.\\s*"));
    return QString(description).remove(note);
}

}  // namespace

model::RobotConfig withDesignedCpg(const model::RobotConfig& config,
                                   const CpgDesignSettings& settings, CpgDesign* designOut) {
    CpgDesign d = designCpg(config.design, settings);
    model::RobotConfig c = config;
    c.design = d.design;
    const QString reduced =
        d.reduction > 0
            ? QStringLiteral(" (") +
                  reductionSteps().mid(0, d.reduction).join(QStringLiteral("; ")) + QLatin1Char(')')
            : QString();
    c.description = (QStringLiteral("Generated CPG (report section 4.2.3): %1 neurons, %2 %3, "
                                    "gait %4, body at the most symmetric posture, %5 open "
                                    "parameters")
                         .arg(c.design.network().neurons.size())
                         .arg(d.legs.size())
                         .arg(d.chain ? QStringLiteral("chain") : QStringLiteral("legs"))
                         .arg(d.gait)
                         .arg(d.openParameterCount) +
                     reduced + QStringLiteral(". ") + withoutGeneratedNote(config.description))
                        .trimmed();
    if (designOut)
        *designOut = std::move(d);
    return c;
}

}  // namespace roombots::symmetry
