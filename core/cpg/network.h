#pragma once
// A runnable CPG: built ("compiled") from a NetworkSpec, then stepped with fixed-step RK4 at the
// control rate. Holds the neurons, their links and parameters (SI units) and the state of every
// neuron. Building validates the whole spec and is cheap enough to do once per optimizer
// evaluation.
//
// Units: the spec is in configuration units (degrees, Hz); the network converts on building and
// works in radians, rad/s and seconds. Outputs and servo targets are radians:
//   servo target_i = sign_i * Theta_i + servoOffset_i.
//
// Use from a simulator, every control step:
//   net.setMeasuredServoAngle(i, servoAngle_i);   // only needed with feedback_gain > 0
//   net.step(dt);
//   servo_i.setTarget(net.servoTarget(i));
//
// Splitting (report section 2.1): several Networks built from the same spec can each integrate a
// subset of the neurons (setLocalNeurons) and exchange serialized States (serialization.h) once
// per step (DistributedNetwork does it over a bus of modules, with delay and loss). The other
// parts' neurons are then held at their start-of-step states during a step.
// With Coupling::StartOfStep the whole network reads every parent that way too, so a split
// network follows bit-for-bit the trajectory of the whole one. Coupling::Stagewise (default) is
// the classic RK4 of the whole system (4th order). StartOfStep is 1st order in the couplings:
// e.g. a pair with amplitudes r_a, r_b locks at psi + (omega dt / 2) (r_a - r_b) / (r_a + r_b)
// instead of psi (1.3e-3 rad at dt = 2 ms, 1 Hz, 30/20 deg), and the locked frequency shifts by
// O(dt); the neurons' own dynamics stay 4th order.
//
// Threads: a Network is used by one thread at a time; different Networks (even of the same
// model) can step in parallel, models are stateless.

#include "core/cpg/gait.h"
#include "core/cpg/model.h"
#include "core/cpg/network_spec.h"
#include "core/cpg/neuron.h"

#include <QHash>
#include <array>
#include <memory>

namespace roombots::cpg {

/// Most RK4 sub-steps of one Network::step(); a neuron stiffer than that is refused.
constexpr int kMaxSubsteps = 1000;

/// How links read their parents' states inside one RK4 step.
enum class Coupling {
    /// Classic RK4 of the whole network: each stage reads the parents' stage states.
    Stagewise,
    /// Each link reads its parent's state at the start of the step, held over the step (what a
    /// network split across programs sees); the neuron's own equation is still RK4.
    StartOfStep,
};

/// How a Network integrates.
struct NetworkSettings {
    Coupling coupling = Coupling::Stagewise;  ///< see Coupling
    /// RK4 sub-steps of every step(); 0: as many as the stiffest local neuron needs. Parts of
    /// a split network use the whole network's count to follow it bit for bit.
    int substeps = 0;
};

/// A runnable network of coupled oscillators (see the file comment).
class Network {
public:
    /// Builds the network from `spec`; throws Error naming the neuron (and the parameter) when
    /// the spec is invalid: unknown model or parameter, NaN/inf, out-of-range values (negative
    /// frequency or amplitude, ...), duplicate or empty neuron ids, links from unknown neurons
    /// or from the neuron itself, duplicate links, bad joint index or sign, bad gait settings.
    explicit Network(const NetworkSpec& spec, const NetworkSettings& settings = {});

    /// The model whose equations the neurons integrate.
    const Model& model() const { return *model_; }
    /// The settings the network was built with.
    const NetworkSettings& settings() const { return settings_; }
    /// Number of neurons; neuron indices are 0 .. neuronCount()-1 in NetworkSpec order.
    int neuronCount() const { return int(neurons_.size()); }
    /// Neuron `i`: id, module id and joint index it drives, sign, servo offset, params, links.
    const Neuron& neuron(int i) const { return neurons_[size_t(i)]; }
    /// Index of the neuron with this id, -1 when there is none.
    int indexOf(const QString& id) const { return index_.value(id, -1); }
    /// Index of the neuron driving joint `joint` of module `module`, -1 when there is none.
    int indexOf(const QString& module, int joint) const;
    /// Index of the neuron with this id; throws Error when there is none.
    int neuronIndex(const QString& id) const;
    /// Leg neurons in the order LF, RF, LH, RH (-1 where a leg has no neuron).
    const std::array<int, 4>& legs() const { return legs_; }

    /// Network time [s]: the sum of the steps since building or reset().
    double time() const { return time_; }
    /// Advances the local neurons by `dt` seconds: RK4 in as many equal sub-steps as the
    /// stiffest local neuron needs (Model::maxStep(); one for the usual parameters at the
    /// usual control steps). Throws Error if dt <= 0; naming the neuron (as the subject) when
    /// it would need more than kMaxSubsteps, before stepping; and naming the neuron when a
    /// local neuron's state or servo target is no longer a finite number after the step (the
    /// state is then kept as it is, for a look).
    void step(double dt);
    /// The RK4 sub-steps step(dt) takes (NetworkSettings::substeps when set). Throws Error
    /// naming the neuron when one would need more than kMaxSubsteps, with the setting to
    /// change and its largest value that works when the model can say (Model::stiffest()).
    int substeps(double dt) const;
    /// Back to the initial state (zero output), time 0, no measured angles.
    void reset();

    /// Output Theta of neuron `i` [rad].
    double output(int i) const;
    /// Output Theta of the neuron with this id [rad]; throws Error for an unknown id.
    double output(const QString& id) const { return output(neuronIndex(id)); }
    /// Servo target of neuron `i`: sign * Theta + servoOffset [rad].
    double servoTarget(int i) const;
    /// Servo target of the neuron with this id [rad]; throws Error for an unknown id.
    double servoTarget(const QString& id) const { return servoTarget(neuronIndex(id)); }
    /// Outputs of all neurons by index [rad].
    std::vector<double> outputs() const;
    /// Servo targets of all neurons by index [rad].
    std::vector<double> servoTargets() const;

    /// Feeds the measured angle of neuron `i`'s servo [rad, same frame as servoTarget()]; used
    /// by the feedback term (feedback_gain > 0) from the next step on, until changed. A
    /// non-finite value means "unknown" and turns the feedback off for that neuron.
    void setMeasuredServoAngle(int i, double servoAngle);
    /// Measured servo angles of all neurons by index [rad]; throws Error on a size mismatch.
    void setMeasuredServoAngles(const std::vector<double>& servoAngles);
    /// Forgets all measured angles (feedback off until new ones are given).
    void clearMeasuredServoAngles();

    /// State of neuron `i` at time().
    State state(int i) const;
    /// States of all neurons.
    std::vector<State> states() const;
    /// States of the local neurons: what a part of a split network sends to the others.
    std::vector<State> localStates() const;
    /// Sets a neuron's state (a remote neuron's received state, or an initial condition); throws
    /// Error for a bad index, a wrong number of values or non-finite values. State::time is
    /// not used.
    void setState(const State& state);
    /// setState() for each state.
    void setStates(const std::vector<State>& states);
    /// The neurons this network integrates (default: all); the others are remote and keep the
    /// last state given with setState(). Throws Error for an index out of range.
    void setLocalNeurons(const std::vector<int>& indices);
    /// Whether neuron `i` is integrated by this network.
    bool isLocal(int i) const { return isLocal_[size_t(i)] != 0; }

    /// Parameters of neuron `i` (SI, Model::neuronParams() order).
    const Param& param(int i) const { return neurons_[size_t(i)].param; }
    /// Parameters of all neurons.
    std::vector<Param> params() const;
    /// Value of parameter `name` of neuron `i` in configuration units (deg, Hz); throws Error for
    /// an unknown name.
    double paramValue(int i, const QString& name) const;
    /// Changes parameter `name` of neuron `i`, value in configuration units (deg, Hz), while
    /// running: the state is kept, so amplitude and offset changes are smooth. Throws Error for
    /// an unknown name, a bad value, or "leg" (fixed when building).
    void setParam(int i, const QString& name, double configValue);
    /// Replaces the parameters of neuron param.neuron (SI values, e.g. deserialized); throws
    /// Error like setParam(i, name, value).
    void setParam(const Param& param);
    /// All links, child by child.
    std::vector<Link> links() const;
    /// Replaces the link link.from -> link.to (SI values), or adds it; the state is kept. Throws
    /// Error for bad indices, a self link or bad values.
    void setLink(const Link& link);

    /// Name of the gait template last applied to the leg neurons, empty when none (or when a
    /// link between two legs was changed since).
    const QString& gait() const { return gait_; }
    /// Applies the template `name` (gait.h) to the four leg neurons while running: the links
    /// between legs are replaced, the state is kept, so the output does not jump. With
    /// `transition` > 0 [s] the link values move from the old to the new ones along a smoothstep
    /// over that time (a missing old link fades in from zero strength), so that the output's
    /// slope does not jump either. In a split network call it on every part at the same time.
    /// Throws Error for an unknown name or when the four legs are not all assigned.
    void setGait(const QString& name, double transition = 0.0) {
        setGait(gaitByName(name), transition);
    }
    /// Applies a gait template (possibly a custom one); see setGait(const QString&, double).
    void setGait(const Gait& gait, double transition = 0.0);
    /// Whether a gait transition is still in progress.
    bool inGaitTransition() const { return !blends_.empty(); }

private:
    void checkIndex(int i, const char* what) const;
    StepInput stepInput(int i, std::vector<const double*>& parents) const;
    QString stiffnessMessage(int i, double dt, double substeps) const;
    void checkFinite() const;
    void checkParamValues(int i, const std::vector<double>& values) const;
    void checkLinkValues(const Link& link) const;
    void updateGaitTransition();

    // a link moving from one set of values to another during a gait transition
    struct LinkBlend {
        int child = -1;
        size_t link = 0;  // index in the child's links
        std::vector<double> from, to;
    };

    std::shared_ptr<const Model> model_;
    NetworkSettings settings_;
    int stride_ = 0;  // doubles per neuron state
    std::vector<Neuron> neurons_;
    QHash<QString, int> index_;
    std::array<int, 4> legs_ = {-1, -1, -1, -1};
    QString gait_;
    double time_ = 0.0;
    std::vector<LinkBlend> blends_;
    double blendStart_ = 0.0, blendDuration_ = 0.0;  // [s]

    // neuron states, stride_ apart, and RK4 work arrays
    void rk4(double h);

    std::vector<double> state_, start_, stage_, slope_, sum_;
    std::vector<double> frozen_;  // the states at the start of step(), read by StartOfStep
    // measured angles in the neurons' frames [rad], NaN when unknown
    std::vector<double> measured_;
    // indices of the local neurons and a flag per neuron
    std::vector<int> local_;
    std::vector<char> isLocal_;
};

}  // namespace roombots::cpg
