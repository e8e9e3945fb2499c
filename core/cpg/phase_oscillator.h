#pragma once
// Model "phase": the amplitude-controlled phase oscillator with direct phase coupling
// (report eq. 1.1-1.4; Ijspeert & Crespi 2007), plus servo feedback. In SI units:
//
//   dphi_i/dt = omega_i + sum_j w_ij r_j sin(phi_j - phi_i - psi_ij) + f_i        (1.1)
//   d2r_i/dt2 = a_r (a_r / 4 (R_i - r_i) - dr_i/dt)                              (1.2)
//   d2x_i/dt2 = a_x (a_x / 4 (X_i - x_i) - dx_i/dt)                              (1.3)
//   Theta_i   = x_i + r_i cos(phi_i)                                             (1.4)
//
// omega = 2 pi frequency [rad/s]; R, X, r, x, Theta [rad]; w_ij [1/(s rad)] (it multiplies the
// parent's amplitude r_j in radians); psi_ij [rad]: a locked pair has phi_j - phi_i = psi_ij,
// i.e. the child lags its parent by psi_ij. (1.2) and (1.3) are critically damped (double pole
// at -a/2): r and x reach R and X without overshoot.
//
// Servo feedback (report section 3.2.2). With theta_m the measured joint angle in the neuron's
// frame and K = feedback_gain [1/s]:
//
//   f_i = -K sin(phi_i) (theta_m - Theta_i) / max(r_i, 1 deg)
//
// This is K times the gradient of -(theta_m - Theta_i)^2 / 2 with respect to phi_i, normalized
// by r_i^2: when the servo lags behind a rising or falling output the phase slows down until the
// servo catches up, and it speeds up when the servo is ahead. It vanishes when the servo tracks
// exactly (theta_m = Theta), so a servo that can follow changes nothing; a saturated servo
// (speed limit) makes the oscillator wait for it, so neuron and servo stay synchronized at the
// price of a lower effective frequency. K = 0 (default) or an unknown theta_m turns it off.
//
// State layout: [phi, r, dr/dt, x, dx/dt]. Initial state: r = x = 0 (zero output, at rest),
// phi = 2 pi frac(0.618... * index) to break the symmetry of identical neurons.
//
// Stiffness: the rates of neuron i are those of the filters (1.2), (1.3), a double pole at
// -a_r / 2 and -a_x / 2; the slope of (1.1) in the phases, whose eigenvalues are at most
// 2 sum_j |w_ij| R_j + K in magnitude (Gershgorin: its own sum_j w_ij r_j cos(.) and as much
// again from its parents' rows; r_j <= R_j as the filters do not overshoot; K is the
// feedback's while its servo follows, K |theta_m - Theta| / max(r, 1 deg) more while it is
// off, which no setting bounds); and omega, at which the couplings and the feedback see the
// phases turn (a lone phase is integrated exactly). Like the Hopf model's, the RK4 step h
// keeps each rate times h about 1 or less:
//
//   h <= 1 / max(a_r, a_x, 2 sum_j |w_ij| R_j + K, omega)                                (1.5)
//
// which holds the filters' transient within 0.1% of R and X (z = h a / 2 <= 0.5) and a locking
// pair's within 0.01 rad (RK4's factor per step 0.375 for e^-1 = 0.368). One 10-ms step
// meets it up to a_r = a_x = 100, sum_j |w_ij| R_j = 50/s (K = 0) or 15.9 Hz. Past h lambda =
// 1.6 the filters overshoot, past 2.785 RK4 is unstable: at 10 ms a_r = 600 grew to 1e10, then
// NaN, and a pair with w = 300 locked 16 to 86 deg off its bias (at the RK4 map's spurious fixed
// points, 2 w R = 314 to 942/s). maxStep() gives (1.5) and Network sub-steps the control step dt
// to it; it refuses a neuron that would need more than kMaxSubsteps = 1000 sub-steps, naming
// the setting and its largest value that works: a_r, a_x and 2 sum_j |w_ij| R_j + K at most
// 1000 / dt, frequency at most 159 / dt Hz.

#include "core/cpg/model.h"

namespace roombots::cpg {

/// Amplitude-controlled phase oscillator (model name "phase"); equations above.
class PhaseOscillatorModel final : public Model {
public:
    /// Indices of the neuron parameters in Param::values.
    enum NeuronParam {
        kFrequency,     ///< "frequency": intrinsic frequency, Hz in the file, rad/s (omega)
        kAmplitude,     ///< "amplitude": R, deg in the file, rad
        kOffset,        ///< "offset": X, deg in the file, rad
        kAr,            ///< "a_r": amplitude gain [1/s], default 20
        kAx,            ///< "a_x": offset gain [1/s], default 20
        kFeedbackGain,  ///< "feedback_gain": K [1/s], default 0 (off)
        kGaitCoupling,  ///< "gait_coupling": weight of gait links into this neuron [1/(s rad)]
        kLeg,           ///< "leg": 0..3 = LF, RF, LH, RH for gait templates, -1 = none
        kNeuronParamCount
    };
    /// Indices of the link parameters in Link::values.
    enum LinkParam {
        kWeight,     ///< "weight": w_ij [1/(s rad)], default 1
        kPhaseBias,  ///< "phase_bias": psi_ij, deg in the file, rad
        kLinkParamCount
    };
    /// Indices of the state variables in State::values.
    enum StateVar { kPhi, kR, kDr, kX, kDx, kStateSize };

    QString name() const override { return QStringLiteral("phase"); }
    int stateSize() const override { return kStateSize; }
    QStringList stateNames() const override;
    const std::vector<ParamInfo>& neuronParams() const override;
    const std::vector<ParamInfo>& linkParams() const override;
    void initialState(const double* param, int index, double* state) const override;
    void derivative(const NeuronInput& in, const double* state, double* dstate) const override;
    double maxStep(const StepInput& in) const override;
    std::optional<StiffSetting> stiffest(const StepInput& in, double step) const override;
    double output(const double* param, const double* state) const override;
    void normalize(double* state) const override;
    int linkStrengthIndex() const override { return kWeight; }
    void gaitLink(const double* childParam, double k, double phaseBias,
                  double* linkValues) const override;
};

}  // namespace roombots::cpg
