#pragma once
// The editable description of a CPG network, as stored in a configuration's <neuron_list>s.
// Plain data: the XML reader fills it, the GUI edits it, cpg::Network is built from it.
// Units follow the configuration file: angles in degrees, frequencies in Hz.

#include <QString>
#include <map>
#include <vector>

namespace roombots::cpg {

/// A numeric parameter of a neuron or a link, optionally open for optimization.
struct ParamSpec {
    double value = 0.0;
    bool open = false;  ///< optimized by the optimizer
    double min = 0.0;   ///< lower bound when open
    double max = 0.0;   ///< upper bound when open
    QString share;      ///< open parameters with the same non-empty share name are one dimension

    friend bool operator==(const ParamSpec& a, const ParamSpec& b) {
        return a.value == b.value && a.open == b.open && a.min == b.min && a.max == b.max &&
               a.share == b.share;
    }
};

/// Parameters by name ("frequency", "amplitude", "offset", "weight", "phase_bias", ...).
using ParamMap = std::map<QString, ParamSpec>;

/// A directed coupling parent (from) -> child (the neuron that owns the link).
struct LinkSpec {
    QString from;  ///< id of the parent neuron
    ParamMap params;

    friend bool operator==(const LinkSpec& a, const LinkSpec& b) {
        return a.from == b.from && a.params == b.params;
    }
};

/// A neuron (oscillator) driving one joint of one module.
struct NeuronSpec {
    QString id;                ///< unique in the robot, e.g. "leg_lf.j0"
    QString module;            ///< id of the module whose joint it drives
    int joint = 0;             ///< 0, 1 or 2: J0, J1, J2 of that module
    double sign = 1.0;         ///< servo target = sign * output + servo_offset (report 3.1.2)
    double servoOffset = 0.0;  ///< degrees
    ParamMap params;
    std::vector<LinkSpec> links;  ///< incoming links (this neuron is the child)

    friend bool operator==(const NeuronSpec& a, const NeuronSpec& b) {
        return a.id == b.id && a.module == b.module && a.joint == b.joint && a.sign == b.sign &&
               a.servoOffset == b.servoOffset && a.params == b.params && a.links == b.links;
    }
};

/// The whole network: the model name chooses the equations at run time.
struct NetworkSpec {
    QString model = QStringLiteral("phase");  ///< "phase" or "hopf"
    ParamMap globals;  ///< model-wide settings: a_r, a_x (phase); alpha, beta, mu, b (hopf); ...
    QString gait;      ///< optional gait template name for hopf ("walk", "trot", "pace", "bound")
    std::vector<NeuronSpec> neurons;

    friend bool operator==(const NetworkSpec& a, const NetworkSpec& b) {
        return a.model == b.model && a.globals == b.globals && a.gait == b.gait &&
               a.neurons == b.neurons;
    }
};

}  // namespace roombots::cpg
