#pragma once
// CPG edits of a RobotDesign, as the studio's CPG editor makes them: neurons and links added
// and removed, a neuron's or a link's parameter set with its open flag, bounds and share group,
// the model switched, a gait template applied, the whole network replaced. Each edit checks its
// result the way the configuration reader does (the network builds for its model, an open
// parameter has min < max and its value between them, a share group has one pair of bounds)
// and refuses, with a reason a user can act on, what could not be saved and read back; a
// refused edit leaves the design as it was. Neurons are kept in file order (grouped by module,
// modules in the order the file nests them), so a design saved and read back equals the edited
// one. Units follow the configuration file: degrees, hertz.

#include "core/cpg/model.h"
#include "core/model/robot_design.h"

#include <QString>

namespace roombots::model {

/// The neuron driving joint 0..2 of module in network, or nullptr when there is none.
const cpg::NeuronSpec* neuronOnJoint(const cpg::NetworkSpec& network, const QString& module,
                                     int joint);

/// The id a new neuron on joint of module gets: "<module>.j<joint>" (as in generated CPGs),
/// with "_2", "_3", ... appended while a neuron or a module of design already has it.
QString newNeuronId(const RobotDesign& design, const QString& module, int joint);

/// A neuron's parameter as it acts: the neuron's own (with its open flag, bounds and share
/// group), else the network's global value, else the model's default (both fixed).
cpg::ParamSpec neuronParam(const cpg::NetworkSpec& network, const cpg::NeuronSpec& neuron,
                           const cpg::ParamInfo& info);

/// Adds neuron id on joint 0..2 of module. Its servo offset is the joint's position, so the
/// posture stays; its frequency parameters (unit Hz) are those of the first neuron that has
/// them (in its share group when that one is shared), its amplitude and offset the model's
/// defaults (at rest). Refuses an unknown module, a bad joint, a joint that already has a
/// neuron and an id that a neuron or module already uses.
EditResult addNeuron(RobotDesign& design, const QString& id, const QString& module, int joint);

/// Removes neuron id and the links from it.
EditResult removeNeuron(RobotDesign& design, const QString& id);

/// Adds the link from -> child with the model's default link parameters (phase: weight 1,
/// phase bias 0 deg; hopf: k 1). Refuses unknown neurons, a self link, a second link between
/// the same neurons and a link between two legs when a gait template couples them.
EditResult addLink(RobotDesign& design, const QString& child, const QString& from);

/// Removes the link from -> child.
EditResult removeLink(RobotDesign& design, const QString& child, const QString& from);

/// Sets parameter name of neuron id to spec (configuration units). A closed parameter keeps no
/// bounds or share group. The bounds of an open, shared parameter are those of its whole share
/// group (one optimization dimension): the other members take them, their values clamped into
/// them. Refuses an unknown neuron or parameter, a value the model does not accept, an open
/// parameter without min < max or with its value outside them, and opening a whole-number
/// parameter ("leg").
EditResult setNeuronParam(RobotDesign& design, const QString& id, const QString& name,
                          const cpg::ParamSpec& spec);

/// Sets how neuron id drives its joint: servo target = sign * output + servoOffset (sign 1 or
/// -1, report section 3.1.2; offset in degrees). Refuses another sign or an offset that is not
/// a finite number of at most 1e5 degrees.
EditResult setNeuronServo(RobotDesign& design, const QString& id, double sign, double servoOffset);

/// Sets parameter name of the link from -> child to spec; as setNeuronParam().
EditResult setLinkParam(RobotDesign& design, const QString& child, const QString& from,
                        const QString& name, const cpg::ParamSpec& spec);

/// Switches the network to the model called name ("phase" or "hopf"), converting what has a
/// counterpart: a phase frequency becomes the Hopf stance and swing frequencies (and their
/// harmonic mean, the frequency of the same period, the other way), a phase weight the Hopf
/// coupling k and back. Parameters the new model does not have (the phase bias, the Hopf
/// alpha, beta, mu and b) are dropped. Refuses an unknown model.
EditResult setCpgModel(RobotDesign& design, const QString& name);

/// Applies the gait template called gait ("walk", "trot", "pace" or "bound", cpg/gait.h) to the
/// four leg neurons (neuron parameter "leg" 0..3 = LF, RF, LH, RH): the links between legs are
/// removed, the template couples them when the network is built. An empty gait removes the
/// template. Refuses an unknown gait and a network without its four legs.
EditResult setCpgGait(RobotDesign& design, const QString& gait);

/// Replaces the network with network (e.g. a generated one), checked and in file order.
EditResult setCpgNetwork(RobotDesign& design, const cpg::NetworkSpec& network);

/// Whether network could be the CPG of design, saved and read back: its neurons drive
/// existing joints with ids no module uses, it builds for its model, its open parameters have
/// min < max and their value between them, and each share group one pair of bounds.
EditResult checkCpg(const RobotDesign& design, const cpg::NetworkSpec& network);

}  // namespace roombots::model
