#pragma once
// The report's four libCPG objects (report section 2.1): State (what a neuron shares), Link (a
// directed parent -> child coupling), Param (a neuron's parameters) and Neuron (one oscillator
// driving one joint). States, Links and Params serialize to bytes (serialization.h) so that a
// network can be split across programs. All values are SI (radians, rad/s, seconds).

#include <QString>
#include <vector>

namespace roombots::cpg {

/// The state of one neuron at one time: what neurons exchange (report CPG::State).
struct State {
    int neuron = -1;             ///< index of the neuron in its Network
    double time = 0.0;           ///< network time of this state [s]
    std::vector<double> values;  ///< Model::stateSize() values, layout in Model::stateNames()

    friend bool operator==(const State& a, const State& b) {
        return a.neuron == b.neuron && a.time == b.time && a.values == b.values;
    }
};

/// A directed coupling from a parent neuron to a child neuron (report CPG::Link).
struct Link {
    int from = -1;               ///< index of the parent neuron
    int to = -1;                 ///< index of the child neuron (the one whose equation it enters)
    std::vector<double> values;  ///< SI values in Model::linkParams() order

    friend bool operator==(const Link& a, const Link& b) {
        return a.from == b.from && a.to == b.to && a.values == b.values;
    }
};

/// The resolved parameters of one neuron (report CPG::Param).
struct Param {
    int neuron = -1;             ///< index of the neuron in its Network
    std::vector<double> values;  ///< SI values in Model::neuronParams() order

    friend bool operator==(const Param& a, const Param& b) {
        return a.neuron == b.neuron && a.values == b.values;
    }
};

/// One oscillator of a network and the joint it drives (report CPG::Neuron). Its equations are
/// those of the network's Model; it is read-only outside Network so every change is validated.
struct Neuron {
    QString id;                ///< unique in the network, e.g. "leg_lf.j0"
    QString module;            ///< id of the module whose joint it drives
    int joint = 0;             ///< 0, 1 or 2: J0, J1, J2 of that module
    double sign = 1.0;         ///< servo target = sign * output + servoOffset (report 3.1.2)
    double servoOffset = 0.0;  ///< [rad]
    int leg = -1;              ///< 0..3 = LF, RF, LH, RH for gait templates; -1 = not a leg
    Param param;               ///< its parameters
    std::vector<Link> links;   ///< incoming links (this neuron is the child)
};

}  // namespace roombots::cpg
