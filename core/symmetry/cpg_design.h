#pragma once
// Heuristic CPG design (report section 4.2.3): from the structure analysis, which joints get a
// neuron, legs as chains with a master neuron nearest the body, inter-leg couplings from a
// gait template chosen by the number of legs, body neurons in a chain tied to one leg master,
// body offsets fixed at the most symmetric posture, symmetric legs sharing parameters. The
// result is a phase-oscillator network with a small vector of open parameters. With four legs
// the masters carry the neuron parameter "leg" (0..3 = LF, RF, LH, RH: front to hind along
// the legs' principal axis, left first), so the gait templates apply to the result.

#include "core/model/config.h"
#include "core/symmetry/analysis.h"

#include <QString>
#include <QStringList>
#include <vector>

namespace roombots::symmetry {

/// Settings of the CPG design. Angles in degrees, frequencies in hertz.
struct CpgDesignSettings {
    /// "auto", "walk", "trot", "pace", "bound" (4 legs), "tripod" (an even number of legs,
    /// at least 4), or "wave" (a travelling wave: along a chain robot, or along the legs).
    QString gait = QStringLiteral("auto");
    double frequency = 0.5;     ///< start value of the shared frequency [Hz]
    double minFrequency = 0.1;  ///< its bounds [Hz]
    double maxFrequency = 1.0;
    double legAmplitude = 30;      ///< start value of leg amplitudes [deg]
    double maxLegAmplitude = 60;   ///< leg amplitudes are open in [0, this] [deg]
    double legOffsetRange = 45;    ///< leg offsets are open in [-this, this] [deg]
    double bodyAmplitude = 10;     ///< start value of body amplitudes [deg]
    double maxBodyAmplitude = 30;  ///< body amplitudes are open in [0, this] [deg]
    PostureSettings posture;       ///< for the analysis (the symmetric posture)
    /// At most this many open parameters (0: no limit): what symmetry cannot tie is reduced
    /// step by step (reductionSteps()) until the design fits. The report kept <= 10 for its
    /// runs: a search space small enough for online learning.
    int maxOpenParameters = 10;
};

/// The reductions designCpg() makes, in order, when a design has more open parameters than
/// CpgDesignSettings::maxOpenParameters: the k-th is made only after the ones before it did
/// not suffice. With all of them a design has at most 4 open parameters (frequency, one leg
/// amplitude, one leg phase lag, one body amplitude or a chain's wave parameters).
QStringList reductionSteps();

/// The gait names designCpg() accepts.
QStringList cpgGaitNames();

/// The joints that get a neuron by the two rules of report Fig. 4.3, for module index m of the
/// rooted tree: a joint flanked by connections on both sides (parts up to it and parts after
/// it both carry a connection) is driven; a module with no child drives only the joint next
/// to the part that connects it to its parent, when that is an extremal part (P0: J0,
/// P3: J2). A lone module drives its three joints. Ascending.
std::vector<int> drivenJoints(const StructuralGraph& graph, const RootedTree& tree, int m);

/// A generated CPG with what it was made from.
struct CpgDesign {
    StructureAnalysis analysis;
    /// Legs: module indices from the body outwards (modules of a path robot: one chain).
    std::vector<std::vector<int>> legs;
    /// Leg index groups that share parameters (morphologically symmetric legs).
    std::vector<std::vector<int>> legGroups;
    QString gait;                ///< the template used ("trot", "tripod", "wave", "alternate", ...)
    bool chain = false;          ///< true when the robot is a path driven by one travelling wave
    model::RobotDesign design;   ///< the input with the symmetric posture and the network
    int openParameterCount = 0;  ///< dimensions of model::openParameters(design)
    int reduction = 0;           ///< how many of reductionSteps() were made
};

/// Designs a CPG for design. Throws roombots::Error with a message naming the problem when the
/// gait does not fit the robot (e.g. "trot" without 4 legs) or no joint qualifies.
CpgDesign designCpg(const model::RobotDesign& design, const CpgDesignSettings& settings = {});

/// config with its network replaced by a designed one (and the posture set); see designCpg().
model::RobotConfig withDesignedCpg(const model::RobotConfig& config,
                                   const CpgDesignSettings& settings = {},
                                   CpgDesign* designOut = nullptr);

}  // namespace roombots::symmetry
