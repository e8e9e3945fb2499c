#pragma once
// The bridge between a robot configuration and the optimizers: the open CPG parameters of a
// design as typed references into its network (ParamRef), the search space they make
// (optim::ParameterSpace, one dimension per open parameter or share group), and the
// configuration with a point of that space set into it. Used by the simulation's objective,
// the command line and the studio alike.

#include "core/model/config.h"
#include "core/optim/parameter_space.h"
#include "core/optim/settings.h"

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace roombots::model {

/// Where an open value goes in a CPG network.
struct ParamRef {
    enum class Kind {
        Global,  ///< a model-wide setting (NetworkSpec::globals)
        Neuron,  ///< a neuron's parameter
        Link,    ///< a parameter of a link (neuron: its child, from: its parent)
    };
    Kind kind = Kind::Neuron;
    QString neuron;  ///< Neuron and Link: the neuron's id
    QString from;    ///< Link: the parent neuron's id
    QString param;   ///< the parameter's name

    /// The reference as the text a search-space dimension keeps (and a checkpoint saves):
    /// "global:<param>", "neuron:<id>:<param>" or "link:<child>:<from>:<param>".
    QString key() const;
    /// The reference of such a text, or nothing when it is not one.
    static std::optional<ParamRef> fromKey(const QString& key);

    friend bool operator==(const ParamRef& a, const ParamRef& b) {
        return a.kind == b.kind && a.neuron == b.neuron && a.from == b.from && a.param == b.param;
    }
};

/// One dimension of the search space a configuration opens: an open CPG parameter, or a
/// group of them sharing one value.
struct OpenParameter {
    QString name;  ///< the share name, or "<neuron>.<param>" / "<neuron>.<from>.<param>"
    double min = 0, max = 0;
    QString share;                  ///< share group (empty when not shared)
    std::vector<ParamRef> targets;  ///< the parameters it sets
};

/// The open parameters of a design, in file order of their first occurrence.
std::vector<OpenParameter> openParameters(const RobotDesign& design);

/// Sets the parameter ref points at to value. Throws roombots::Error naming it when the
/// network has no such parameter.
void applyParameter(cpg::NetworkSpec& network, const ParamRef& ref, double value);

/// The search space of a configuration: its open parameters (targets as ParamRef keys).
optim::ParameterSpace parameterSpace(const RobotConfig& config);

/// The configuration with its open parameters set to x (in parameterSpace() order). Throws
/// roombots::Error when x has another size or the values make the network invalid.
RobotConfig withParameters(const RobotConfig& config, const Eigen::VectorXd& x);

/// What an optimization of config's gait is bound to, so that a checkpoint is resumed only on
/// the same objective: "objective", a hash of everything the objective depends on (the robot,
/// its CPG, the ranges of the open parameters, the simulation and servo settings; not the
/// open parameters' current values, the name or the <optimizer>), and the simulation and
/// servo settings by name, readable, to say what differs.
optim::SettingsMap objectiveBinding(const RobotConfig& config);

}  // namespace roombots::model
