#pragma once
// A CPG model: the equations one neuron integrates, its state layout and its parameter tables.
// Models are stateless and shared by every network that uses them; they are looked up by name
// at run time (model_registry.h), so a new model is one new class plus one registry line.

#include <QString>
#include <QStringList>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace roombots::cpg {

struct Link;

/// pi, for the unit conversions and the equations.
inline constexpr double kPi = 3.14159265358979323846;

/// Unit of a parameter in the configuration file. The network works in SI units.
enum class ParamUnit {
    None,    ///< dimensionless, or already SI (1/s, ...): no conversion
    Degree,  ///< degrees in the file, radians in the network
    Hertz,   ///< Hz in the file, rad/s in the network (factor 2*pi)
};

/// Factor converting a value in configuration units to SI (deg -> rad, Hz -> rad/s).
double toSiFactor(ParamUnit unit);

/// The unit's symbol in the configuration file ("deg", "Hz", "").
QString unitSymbol(ParamUnit unit);

/// Description of one parameter of a neuron or of a link.
struct ParamInfo {
    QString name;               ///< name in the configuration ("frequency", "phase_bias", ...)
    double defaultValue = 0.0;  ///< in configuration units
    ParamUnit unit = ParamUnit::None;
    double min = -std::numeric_limits<double>::infinity();  ///< configuration units
    double max = std::numeric_limits<double>::infinity();   ///< configuration units
    bool minExclusive = false;   ///< the value must be > min (else >= min)
    bool integer = false;        ///< the value must be a whole number
    bool perNeuronOnly = false;  ///< may not be given in NetworkSpec::globals
    QString description;         ///< one line with the unit, for tooltips and messages

    /// A parameter by name, default (configuration units), unit and description, any value
    /// allowed; the builders below narrow it, e.g.
    /// ParamInfo::make("leg", -1, ParamUnit::None, "...").range(-1, 3).whole().perNeuron().
    static ParamInfo make(QString name, double defaultValue, ParamUnit unit, QString description) {
        ParamInfo p;
        p.name = std::move(name);
        p.defaultValue = defaultValue;
        p.unit = unit;
        p.description = std::move(description);
        return p;
    }
    /// Values in [lo, hi].
    ParamInfo range(double lo, double hi) const {
        ParamInfo p = *this;
        p.min = lo;
        p.max = hi;
        p.minExclusive = false;
        return p;
    }
    /// Values above lo (lo itself excluded).
    ParamInfo above(double lo) const {
        ParamInfo p = *this;
        p.min = lo;
        p.minExclusive = true;
        return p;
    }
    /// Whole numbers only.
    ParamInfo whole() const {
        ParamInfo p = *this;
        p.integer = true;
        return p;
    }
    /// Only on neurons, never in NetworkSpec::globals.
    ParamInfo perNeuron() const {
        ParamInfo p = *this;
        p.perNeuronOnly = true;
        return p;
    }
};

/// What a neuron's derivative reads besides its own state.
struct NeuronInput {
    const double* param = nullptr;  ///< resolved parameters, SI, in Model::neuronParams() order
    const Link* links = nullptr;    ///< incoming links of the neuron
    int linkCount = 0;              ///< number of incoming links
    /// States of all neurons of the network, Model::stateSize() doubles apart; a link reads
    /// its parent's state at parents + link.from * stateSize().
    const double* parents = nullptr;
    /// Measured joint angle in the neuron's frame (output units) [rad]; NaN when unknown.
    double measured = std::numeric_limits<double>::quiet_NaN();
};

/// What Model::maxStep() reads about one neuron.
struct StepInput {
    const double* param = nullptr;  ///< the neuron's resolved parameters, SI
    const Link* links = nullptr;    ///< its incoming links
    int linkCount = 0;              ///< number of incoming links
    /// The resolved SI parameters of each link's parent, linkCount pointers.
    const double* const* parentParams = nullptr;
};

/// The setting that limits a neuron's RK4 step, and the value it would need
/// (Model::stiffest()), so that a refusal can say what to change.
struct StiffSetting {
    /// What to change, as the configuration names it ("a_r", "weight", "frequency"), or a
    /// description of a sum of settings when none of them alone can be changed enough.
    QString name;
    int link = -1;       ///< the link the setting belongs to (index in the links), -1: none
    double value = 0;    ///< its value [configuration units]
    double largest = 0;  ///< the largest value (magnitude) that allows the step asked for
    QString unit;        ///< unit of value and largest ("Hz", "1/s"), empty when none
    /// How it is too much: "stiff" (a gain or weight), "fast" (a frequency).
    QString excess = QStringLiteral("stiff");
};

/// The equations of one kind of neuron (report section 2.1: what a CPG::Neuron computes).
class Model {
public:
    virtual ~Model() = default;

    /// Name used in NetworkSpec::model ("phase", "hopf").
    virtual QString name() const = 0;
    /// Number of doubles in one neuron's state.
    virtual int stateSize() const = 0;
    /// Name of each state variable, e.g. "phi" (for plots and debugging).
    virtual QStringList stateNames() const = 0;
    /// Parameters of a neuron (may also be given globally unless perNeuronOnly).
    virtual const std::vector<ParamInfo>& neuronParams() const = 0;
    /// Parameters of a link.
    virtual const std::vector<ParamInfo>& linkParams() const = 0;

    /// Initial state of neuron `index` (at rest: zero output) given its SI parameters.
    virtual void initialState(const double* param, int index, double* state) const = 0;
    /// Time derivative of one neuron's state [state units per second].
    virtual void derivative(const NeuronInput& in, const double* state, double* dstate) const = 0;
    /// Output Theta of the neuron [rad] (before servo sign and offset).
    virtual double output(const double* param, const double* state) const = 0;
    /// The largest RK4 step [s] that keeps a neuron with these SI parameters, incoming links
    /// and parents accurate (its fastest rate times the step about 1 or less); the network
    /// sub-steps a control step that is longer. Infinite when any step will do.
    virtual double maxStep(const StepInput& in) const {
        (void)in;
        return std::numeric_limits<double>::infinity();
    }
    /// When maxStep(in) is below `step` [s]: the setting to lower and the largest value of it
    /// that allows `step`, the others unchanged. Nothing when the model cannot say (the
    /// refusal then names the neuron only).
    virtual std::optional<StiffSetting> stiffest(const StepInput& in, double step) const {
        (void)in;
        (void)step;
        return std::nullopt;
    }
    /// Brings a state back into its canonical range after a step (e.g. wraps a phase).
    virtual void normalize(double* state) const { (void)state; }
    /// Index of the link parameter that scales the coupling (0 means no coupling): a gait
    /// transition fades a new link in from there.
    virtual int linkStrengthIndex() const { return 0; }
    /// SI values of a gait link from leg `j` into leg `i`: `k` is the entry K[i][j] of the gait
    /// coupling matrix, `phaseBias` the wanted phase difference phi_j - phi_i [rad].
    virtual void gaitLink(const double* childParam, double k, double phaseBias,
                          double* linkValues) const = 0;

    /// Index of a neuron parameter by name, -1 when the model has none.
    int neuronParamIndex(const QString& name) const;
    /// Index of a link parameter by name, -1 when the model has none.
    int linkParamIndex(const QString& name) const;
    /// Comma-separated neuron parameter names, for error messages.
    QString neuronParamList() const;
    /// Comma-separated link parameter names, for error messages.
    QString linkParamList() const;
};

/// Checks one value in configuration units against its ParamInfo; returns an empty string when
/// valid, else what is wrong ("must be >= 0, got -1").
QString checkParamValue(const ParamInfo& info, double configValue);

}  // namespace roombots::cpg
