#include "core/cpg/phase_oscillator.h"

#include "core/cpg/neuron.h"

#include <algorithm>
#include <cmath>

namespace roombots::cpg {

namespace {

// below this amplitude the feedback term uses 1 deg, so that it stays bounded near r = 0
constexpr double kFeedbackMinAmplitude = kPi / 180.0;  // [rad]

// the rates of a neuron that set its step [1/s] (see the header): h times each at most 1
struct Rates {
    double amplitude = 0;  // a_r: twice the double pole of (1.2)
    double offset = 0;     // a_x: twice the double pole of (1.3)
    double coupling = 0;   // 2 sum_j |w_ij| R_j + K: the phase's slope, with its parents'
    double omega = 0;      // omega: how fast the phases turn relative to each other
    double largest() const { return std::max({amplitude, offset, coupling, omega}); }
};

// 2 |w_ij| R_j of link l: its share of the coupling rate [1/s]
double linkRate(const StepInput& in, int l) {
    return 2.0 * std::abs(in.links[l].values[PhaseOscillatorModel::kWeight]) *
           in.parentParams[l][PhaseOscillatorModel::kAmplitude];
}

Rates rates(const StepInput& in) {
    const double* p = in.param;
    Rates r;
    r.amplitude = p[PhaseOscillatorModel::kAr];
    r.offset = p[PhaseOscillatorModel::kAx];
    r.coupling = p[PhaseOscillatorModel::kFeedbackGain];
    for (int l = 0; l < in.linkCount; ++l)
        r.coupling += linkRate(in, l);
    r.omega = p[PhaseOscillatorModel::kFrequency];
    return r;
}

// 2 pi frac(0.618... * index): well-spread, deterministic initial phases
double initialPhase(int index) {
    const double golden = 0.61803398874989484820;
    const double f = index * golden;
    return 2.0 * kPi * (f - std::floor(f));
}

}  // namespace

QStringList PhaseOscillatorModel::stateNames() const {
    return {QStringLiteral("phi"), QStringLiteral("r"), QStringLiteral("dr"), QStringLiteral("x"),
            QStringLiteral("dx")};
}

const std::vector<ParamInfo>& PhaseOscillatorModel::neuronParams() const {
    // the table is in NeuronParam order
    static const std::vector<ParamInfo> params = [] {
        const double inf = std::numeric_limits<double>::infinity();
        std::vector<ParamInfo> p(kNeuronParamCount);
        p[kFrequency] = ParamInfo::make(QStringLiteral("frequency"), 1.0, ParamUnit::Hertz,
                                        QStringLiteral("intrinsic frequency [Hz]"))
                            .range(0.0, inf);
        p[kAmplitude] = ParamInfo::make(QStringLiteral("amplitude"), 0.0, ParamUnit::Degree,
                                        QStringLiteral("amplitude R of the output [deg]"))
                            .range(0.0, inf);
        p[kOffset] = ParamInfo::make(QStringLiteral("offset"), 0.0, ParamUnit::Degree,
                                     QStringLiteral("offset X of the output [deg]"));
        p[kAr] = ParamInfo::make(QStringLiteral("a_r"), 20.0, ParamUnit::None,
                                 QStringLiteral("amplitude convergence gain a_r [1/s]"))
                     .above(0.0);
        p[kAx] = ParamInfo::make(QStringLiteral("a_x"), 20.0, ParamUnit::None,
                                 QStringLiteral("offset convergence gain a_x [1/s]"))
                     .above(0.0);
        p[kFeedbackGain] = ParamInfo::make(QStringLiteral("feedback_gain"), 0.0, ParamUnit::None,
                                           QStringLiteral("servo feedback gain K [1/s], 0 = off"))
                               .range(0.0, inf);
        p[kGaitCoupling] =
            ParamInfo::make(QStringLiteral("gait_coupling"), 1.0, ParamUnit::None,
                            QStringLiteral("weight of gait template links into it [1/(s rad)]"))
                .range(0.0, inf);
        p[kLeg] = ParamInfo::make(
                      QStringLiteral("leg"), -1.0, ParamUnit::None,
                      QStringLiteral("leg for gait templates: 0 LF, 1 RF, 2 LH, 3 RH, -1 none"))
                      .range(-1.0, 3.0)
                      .whole()
                      .perNeuron();
        return p;
    }();
    return params;
}

const std::vector<ParamInfo>& PhaseOscillatorModel::linkParams() const {
    // the table is in LinkParam order
    static const std::vector<ParamInfo> params = [] {
        std::vector<ParamInfo> p(kLinkParamCount);
        p[kWeight] = ParamInfo::make(QStringLiteral("weight"), 1.0, ParamUnit::None,
                                     QStringLiteral("coupling weight w [1/(s rad)]"));
        p[kPhaseBias] = ParamInfo::make(
            QStringLiteral("phase_bias"), 0.0, ParamUnit::Degree,
            QStringLiteral("phase bias psi: the child lags its parent by psi [deg]"));
        return p;
    }();
    return params;
}

void PhaseOscillatorModel::initialState(const double* param, int index, double* state) const {
    (void)param;
    state[kPhi] = initialPhase(index);
    state[kR] = 0.0;
    state[kDr] = 0.0;
    state[kX] = 0.0;
    state[kDx] = 0.0;
}

void PhaseOscillatorModel::derivative(const NeuronInput& in, const double* s, double* d) const {
    const double* p = in.param;
    const double phi = s[kPhi];
    // phase: intrinsic frequency plus couplings (eq. 1.1)
    double dphi = p[kFrequency];
    for (int l = 0; l < in.linkCount; ++l) {
        const Link& link = in.links[l];
        const double* parent = in.parents + link.from * kStateSize;
        const double* w = link.values.data();
        dphi += w[kWeight] * parent[kR] * std::sin(parent[kPhi] - phi - w[kPhaseBias]);
    }
    // servo feedback: the phase follows the measured angle
    const double gain = p[kFeedbackGain];
    if (gain != 0.0 && std::isfinite(in.measured)) {
        const double theta = s[kX] + s[kR] * std::cos(phi);
        const double r = std::max(std::abs(s[kR]), kFeedbackMinAmplitude);
        dphi -= gain * std::sin(phi) * (in.measured - theta) / r;
    }
    d[kPhi] = dphi;
    // amplitude and offset: critically damped second order (eq. 1.2, 1.3)
    d[kR] = s[kDr];
    d[kDr] = p[kAr] * (p[kAr] / 4.0 * (p[kAmplitude] - s[kR]) - s[kDr]);
    d[kX] = s[kDx];
    d[kDx] = p[kAx] * (p[kAx] / 4.0 * (p[kOffset] - s[kX]) - s[kDx]);
}

double PhaseOscillatorModel::maxStep(const StepInput& in) const {
    const double rate = rates(in).largest();
    return rate > 0.0 ? 1.0 / rate : std::numeric_limits<double>::infinity();
}

std::optional<StiffSetting> PhaseOscillatorModel::stiffest(const StepInput& in, double step) const {
    const Rates r = rates(in);
    const double budget = 1.0 / step;  // the largest rate that allows `step` [1/s]
    const double rate = r.largest();
    if (!(rate > budget))
        return std::nullopt;
    StiffSetting s;
    if (rate == r.amplitude || rate == r.offset) {
        const bool amplitude = rate == r.amplitude;
        s.name = amplitude ? QStringLiteral("a_r") : QStringLiteral("a_x");
        s.value = in.param[amplitude ? kAr : kAx];
        s.largest = budget;
    } else if (rate == r.omega) {
        s.name = QStringLiteral("frequency");
        s.value = r.omega / (2.0 * kPi);
        s.largest = budget / (2.0 * kPi);
        s.unit = QStringLiteral("Hz");
        s.excess = QStringLiteral("fast");
    } else {
        // the largest share of the coupling rate, if lowering it alone can do
        int link = -1;
        double share = in.param[kFeedbackGain];
        for (int l = 0; l < in.linkCount; ++l)
            if (linkRate(in, l) > share) {
                share = linkRate(in, l);
                link = l;
            }
        const double room = budget - (r.coupling - share);  // [1/s]
        if (!(room > 0.0)) {
            s.name = QStringLiteral(
                "coupling rate (2 sum |weight| x parent amplitude [rad], plus "
                "feedback_gain)");
            s.value = r.coupling;
            s.largest = budget;
            s.unit = QStringLiteral("1/s");
        } else if (link < 0) {
            s.name = QStringLiteral("feedback_gain");
            s.value = in.param[kFeedbackGain];
            s.largest = room;
        } else {
            s.name = QStringLiteral("weight");
            s.link = link;
            s.value = in.links[link].values[kWeight];
            s.largest = room / (2.0 * in.parentParams[link][kAmplitude]);
        }
    }
    return s;
}

double PhaseOscillatorModel::output(const double* param, const double* s) const {
    (void)param;
    return s[kX] + s[kR] * std::cos(s[kPhi]);
}

void PhaseOscillatorModel::normalize(double* s) const {
    // keep phi in [0, 2 pi) so long runs keep their precision
    const double twoPi = 2.0 * kPi;
    if (s[kPhi] >= twoPi || s[kPhi] < 0.0)
        s[kPhi] -= twoPi * std::floor(s[kPhi] / twoPi);
}

void PhaseOscillatorModel::gaitLink(const double* childParam, double k, double phaseBias,
                                    double* linkValues) const {
    (void)k;
    linkValues[kWeight] = childParam[kGaitCoupling];
    linkValues[kPhaseBias] = phaseBias;
}

}  // namespace roombots::cpg
