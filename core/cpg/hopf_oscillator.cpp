#include "core/cpg/hopf_oscillator.h"

#include "core/cpg/neuron.h"

#include <cmath>

namespace roombots::cpg {

namespace {

// below this joint amplitude the feedback term uses 1 deg, so that it stays bounded near A = 0
constexpr double kFeedbackMinAmplitude = kPi / 180.0;  // [rad]

// 2 pi frac(0.618... * index): well-spread, deterministic initial angles
double initialAngle(int index) {
    const double golden = 0.61803398874989484820;
    const double f = index * golden;
    return 2.0 * kPi * (f - std::floor(f));
}

// 1 / (exp(-z) + 1) without overflow
double logistic(double z) {
    if (z >= 0.0)
        return 1.0 / (1.0 + std::exp(-z));
    const double e = std::exp(z);
    return e / (1.0 + e);
}

}  // namespace

QStringList HopfOscillatorModel::stateNames() const {
    return {QStringLiteral("x"),  QStringLiteral("y"), QStringLiteral("A"),
            QStringLiteral("dA"), QStringLiteral("O"), QStringLiteral("dO")};
}

const std::vector<ParamInfo>& HopfOscillatorModel::neuronParams() const {
    // the table is in NeuronParam order
    static const std::vector<ParamInfo> params = [] {
        const double inf = std::numeric_limits<double>::infinity();
        std::vector<ParamInfo> p(kNeuronParamCount);
        p[kAlpha] = ParamInfo::make(QStringLiteral("alpha"), 50.0, ParamUnit::None,
                                    QStringLiteral("radial convergence rate of x [1/s]"))
                        .above(0.0);
        p[kBeta] = ParamInfo::make(QStringLiteral("beta"), 50.0, ParamUnit::None,
                                   QStringLiteral("radial convergence rate of y [1/s]"))
                       .above(0.0);
        p[kMu] = ParamInfo::make(QStringLiteral("mu"), 1.0, ParamUnit::None,
                                 QStringLiteral("squared radius of the limit cycle"))
                     .above(0.0);
        p[kB] = ParamInfo::make(QStringLiteral("b"), 50.0, ParamUnit::None,
                                QStringLiteral("sharpness of the stance/swing frequency switch"))
                    .range(0.0, inf);
        p[kStanceFrequency] =
            ParamInfo::make(QStringLiteral("stance_frequency"), 1.0, ParamUnit::Hertz,
                            QStringLiteral("stance frequency: stance lasts 1/(2 f) [Hz]"))
                .range(0.0, inf);
        p[kSwingFrequency] =
            ParamInfo::make(QStringLiteral("swing_frequency"), 1.0, ParamUnit::Hertz,
                            QStringLiteral("swing frequency: swing lasts 1/(2 f) [Hz]"))
                .range(0.0, inf);
        p[kAmplitude] = ParamInfo::make(QStringLiteral("amplitude"), 0.0, ParamUnit::Degree,
                                        QStringLiteral("joint amplitude R [deg]"))
                            .range(0.0, inf);
        p[kOffset] = ParamInfo::make(QStringLiteral("offset"), 0.0, ParamUnit::Degree,
                                     QStringLiteral("joint offset X [deg]"));
        p[kAr] = ParamInfo::make(QStringLiteral("a_r"), 20.0, ParamUnit::None,
                                 QStringLiteral("amplitude filter gain a_r [1/s]"))
                     .above(0.0);
        p[kAx] = ParamInfo::make(QStringLiteral("a_x"), 20.0, ParamUnit::None,
                                 QStringLiteral("offset filter gain a_x [1/s]"))
                     .above(0.0);
        p[kFeedbackGain] = ParamInfo::make(QStringLiteral("feedback_gain"), 0.0, ParamUnit::None,
                                           QStringLiteral("servo feedback gain K [1/s], 0 = off"))
                               .range(0.0, inf);
        p[kGaitCoupling] =
            ParamInfo::make(QStringLiteral("gait_coupling"), 1.0, ParamUnit::None,
                            QStringLiteral("scale of the gait matrix entries k_ij [1/s]"))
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

const std::vector<ParamInfo>& HopfOscillatorModel::linkParams() const {
    // the table is in LinkParam order
    static const std::vector<ParamInfo> params = [] {
        std::vector<ParamInfo> p(kLinkParamCount);
        p[kK] = ParamInfo::make(
            QStringLiteral("k"), 1.0, ParamUnit::None,
            QStringLiteral("coupling k_ij of the parent's y into the child's y [1/s]"));
        return p;
    }();
    return params;
}

void HopfOscillatorModel::initialState(const double* param, int index, double* state) const {
    const double radius = std::sqrt(param[kMu]);
    const double angle = initialAngle(index);
    state[kX] = radius * std::cos(angle);
    state[kY] = radius * std::sin(angle);
    state[kA] = 0.0;
    state[kDa] = 0.0;
    state[kO] = 0.0;
    state[kDo] = 0.0;
}

double HopfOscillatorModel::maxStep(const StepInput& in) const {
    const double* p = in.param;
    const double mu = p[kMu];
    const double omega = std::max(p[kStanceFrequency], p[kSwingFrequency]);
    double coupling = p[kFeedbackGain];
    for (int l = 0; l < in.linkCount; ++l)
        coupling += std::abs(in.links[l].values[kK]);
    // the fastest rates of the neuron, each resolved by a step of about its inverse
    double h = std::numeric_limits<double>::infinity();
    auto limit = [&h](double rate, double factor) {
        if (rate > 0.0)
            h = std::min(h, factor / rate);
    };
    limit(2.0 * std::max(p[kAlpha], p[kBeta]) * mu, 1.0);
    if (p[kStanceFrequency] != p[kSwingFrequency])
        limit(p[kB] * omega * std::sqrt(mu), 0.5);
    limit(omega, 0.2);
    limit(std::max(p[kAr], p[kAx]), 1.0);
    limit(coupling, 1.0);
    return h;
}

void HopfOscillatorModel::derivative(const NeuronInput& in, const double* s, double* d) const {
    const double* p = in.param;
    const double x = s[kX];
    const double y = s[kY];
    const double r2 = x * x + y * y;
    const double radial = p[kMu] - r2;
    // stance/swing frequency (eq. 1.7)
    const double stance = logistic(p[kB] * y);
    const double omega = p[kStanceFrequency] * stance + p[kSwingFrequency] * (1.0 - stance);
    // Hopf oscillator with y coupling (eq. 1.5, 1.6)
    double dx = p[kAlpha] * radial * x - omega * y;
    double dy = p[kBeta] * radial * y + omega * x;
    for (int l = 0; l < in.linkCount; ++l) {
        const Link& link = in.links[l];
        dy += link.values[kK] * in.parents[link.from * kStateSize + kY];
    }
    // servo feedback: a rotation that makes the phase follow the measured angle
    const double gain = p[kFeedbackGain];
    if (gain != 0.0 && std::isfinite(in.measured) && r2 > 0.0) {
        const double theta = s[kO] + s[kA] * x / std::sqrt(p[kMu]);
        const double a = std::max(std::abs(s[kA]), kFeedbackMinAmplitude);
        const double g = -gain * (y / std::sqrt(r2)) * (in.measured - theta) / a;
        dx -= g * y;
        dy += g * x;
    }
    d[kX] = dx;
    d[kY] = dy;
    // joint amplitude and offset: critically damped second order
    d[kA] = s[kDa];
    d[kDa] = p[kAr] * (p[kAr] / 4.0 * (p[kAmplitude] - s[kA]) - s[kDa]);
    d[kO] = s[kDo];
    d[kDo] = p[kAx] * (p[kAx] / 4.0 * (p[kOffset] - s[kO]) - s[kDo]);
}

double HopfOscillatorModel::output(const double* param, const double* s) const {
    return s[kO] + s[kA] * s[kX] / std::sqrt(param[kMu]);
}

void HopfOscillatorModel::gaitLink(const double* childParam, double k, double phaseBias,
                                   double* linkValues) const {
    (void)phaseBias;
    linkValues[kK] = childParam[kGaitCoupling] * k;
}

}  // namespace roombots::cpg
