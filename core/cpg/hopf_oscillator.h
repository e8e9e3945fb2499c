#pragma once
// Model "hopf": Hopf oscillators with separate stance and swing frequencies (report eq. 1.5-1.7;
// Righetti & Ijspeert 2008), with a smooth mapping to the joint and servo feedback:
//
//   dx_i/dt = alpha (mu - r_i^2) x_i - omega_i y_i                   - g_i y_i     (1.5)
//   dy_i/dt = beta  (mu - r_i^2) y_i + omega_i x_i + sum_j k_ij y_j  + g_i x_i     (1.6)
//   omega_i = omega_stance / (exp(-b y_i) + 1) + omega_swing / (exp(b y_i) + 1)    (1.7)
//   d2A_i/dt2 = a_r (a_r / 4 (R_i - A_i) - dA_i/dt),  d2O_i/dt2 = a_x (a_x / 4 (X_i - O_i) -
//   dO_i/dt) Theta_i   = O_i + A_i x_i / sqrt(mu)
//
// r_i^2 = x_i^2 + y_i^2; the limit cycle has radius sqrt(mu). omega_stance = 2 pi
// stance_frequency and omega_swing = 2 pi swing_frequency [rad/s]: y > 0 is the stance phase,
// where x (and so the joint) moves backwards from +sqrt(mu) to -sqrt(mu) in about
// 1 / (2 stance_frequency) seconds; y < 0 is the swing phase (1 / (2 swing_frequency) s). b sets
// how sharp the switch is. k_ij is dimensionless times 1/s; the gait templates (gait.h) use
// k_ij = gait_coupling * K[i][j]. R = amplitude and X = offset [rad] are filtered like the
// phase model's (critically damped), so changing them while running is smooth.
//
// Servo feedback g_i: the published feedback (Righetti & Ijspeert 2008) blocks the oscillator at
// the stance/swing transitions from foot-load sensors, which Roombots do not have. Here the
// measured angle theta_m (neuron frame) drives the same phase-tracking term as the phase model,
// written as a rotation of the (x, y) plane so that it changes the phase and not the radius:
//
//   g_i = -K sin(theta_i) (theta_m - Theta_i) / max(A_i, 1 deg),   sin(theta_i) = y_i / r_i
//
// with K = feedback_gain [1/s]. It slows the oscillator while its servo lags and vanishes when
// the servo tracks exactly. K = 0 (default) or an unknown theta_m turns it off.
//
// State layout: [x, y, A, dA/dt, O, dO/dt]. Initial state: on the limit cycle at angle
// 2 pi frac(0.618... * index), A = O = 0 (zero output, at rest).
//
// Stiffness: the radial dynamics have rate 2 max(alpha, beta) mu, and b makes omega switch
// from swing to stance while y crosses a band of width ~4 / b, in ~4 / (b omega sqrt(mu)) s.
// Fixed-step RK4 at the 10-ms control step is unstable or wrong past those (alpha = beta = 50,
// mu = 4 oscillated at 0.021 s instead of 1.5 s): maxStep() gives the step that resolves them
// (h <= 1 / (2 max(alpha, beta) mu), 0.5 / (b omega_max sqrt(mu)), 0.2 / omega_max,
// 1 / max(a_r, a_x), 1 / (sum |k| + K)) and Network sub-steps the control step to it.

#include "core/cpg/model.h"

namespace roombots::cpg {

/// Hopf oscillator with stance/swing frequencies (model name "hopf"); equations above.
class HopfOscillatorModel final : public Model {
public:
    /// Indices of the neuron parameters in Param::values.
    enum NeuronParam {
        kAlpha,            ///< "alpha": radial convergence of x [1/s], default 50
        kBeta,             ///< "beta": radial convergence of y [1/s], default 50
        kMu,               ///< "mu": squared radius of the limit cycle, default 1
        kB,                ///< "b": sharpness of the stance/swing switch, default 50
        kStanceFrequency,  ///< "stance_frequency": Hz in the file, rad/s (omega_stance)
        kSwingFrequency,   ///< "swing_frequency": Hz in the file, rad/s (omega_swing)
        kAmplitude,        ///< "amplitude": R, joint amplitude, deg in the file, rad
        kOffset,           ///< "offset": X, joint offset, deg in the file, rad
        kAr,               ///< "a_r": amplitude filter gain [1/s], default 20
        kAx,               ///< "a_x": offset filter gain [1/s], default 20
        kFeedbackGain,     ///< "feedback_gain": K [1/s], default 0 (off)
        kGaitCoupling,     ///< "gait_coupling": scale of the gait matrix entries [1/s], default 1
        kLeg,              ///< "leg": 0..3 = LF, RF, LH, RH for gait templates, -1 = none
        kNeuronParamCount
    };
    /// Indices of the link parameters in Link::values.
    enum LinkParam {
        kK,  ///< "k": coupling k_ij [1/s], default 1
        kLinkParamCount
    };
    /// Indices of the state variables in State::values.
    enum StateVar { kX, kY, kA, kDa, kO, kDo, kStateSize };

    QString name() const override { return QStringLiteral("hopf"); }
    int stateSize() const override { return kStateSize; }
    QStringList stateNames() const override;
    const std::vector<ParamInfo>& neuronParams() const override;
    const std::vector<ParamInfo>& linkParams() const override;
    void initialState(const double* param, int index, double* state) const override;
    void derivative(const NeuronInput& in, const double* state, double* dstate) const override;
    double maxStep(const StepInput& in) const override;
    double output(const double* param, const double* state) const override;
    int linkStrengthIndex() const override { return kK; }
    void gaitLink(const double* childParam, double k, double phaseBias,
                  double* linkValues) const override;
};

}  // namespace roombots::cpg
