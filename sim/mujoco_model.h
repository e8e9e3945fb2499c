#pragma once
// The robot's MuJoCo model: its MJCF text (mjcfText(), sim/export) compiled in memory, the
// file's contact spring and damper mapped onto each contact by its effective mass, and cached
// per text, so an optimization compiles a robot once. mjModel is read-only while stepping:
// worlds in parallel threads share one.

#include "core/model/config.h"

#include <QString>
#include <map>
#include <memory>
#include <utility>

struct mjModel_;

namespace roombots::sim {

/// The stiffest contact MuJoCo's explicit step h integrates, per unit of effective mass: damping
/// b h <= 0.5 and stiffness k h^2 <= 1/4 (MuJoCo's own limit for its standard form is b h <= 1 at
/// a time constant of 2 h; with the damping there, a module of servo-held light parts sliding at
/// 1 m/s started to hop in one of 8 directions, at 1 and 2 ms; at half of it none did; see
/// docs/simulation.md, "One physical model").
constexpr double kMujocoMaxContactDamping = 0.5;
constexpr double kMujocoMaxContactStiffness = 0.25;
/// The range of a contact's impedance: MuJoCo's largest, and a floor below which a contact would
/// cancel less than half the applied force at once.
constexpr double kMujocoMaxImpedance = 0.9999;
constexpr double kMujocoMinImpedance = 0.5;

/// config's compiled MuJoCo model with its contacts mapped; throws roombots::Error when MuJoCo
/// cannot compile it.
std::shared_ptr<const mjModel_> mujocoModel(const model::RobotConfig& config);

/// One contact's MuJoCo parameters: solref in the direct form (-stiffness, -damping) and the
/// impedance d of its solimp ("d d ...").
struct MujocoContact {
    double stiffness = 0;  ///< k [1/s^2]
    double damping = 0;    ///< b [1/s]
    double impedance = 0;  ///< d
};
/// Every contact's MuJoCo parameters, by part geom name ("<module id>.P<part>") and by proxy pair
/// ("pair:<n>"). A contact of spring K [N/m], damper C [N s/m] and friction creep s [m/(s N)] on
/// effective mass 1 / w (w: MuJoCo's inverse weight of the contact, its bodies'
/// body_invweight0) is k = K w, b = C w, at most what MuJoCo's explicit contact integrates at its
/// time step h (b <= kMujocoMaxContactDamping / h, k <= kMujocoMaxContactStiffness / h^2), and
/// d = 1 - s b / w: a sticking contact under a tangential force F then creeps at (1 - d) F w / b
/// = s F, as ODE's does (within [kMujocoMinImpedance, kMujocoMaxImpedance]).
using MujocoContactMap = std::map<QString, MujocoContact>;
MujocoContactMap mujocoContactParameters(const model::RobotConfig& config);

/// The largest contact stiffness and damping MuJoCo integrates at time step h on the contacts
/// of config's robot, as the file states them [N/m], [N s/m]: the limits above divided by the
/// largest inverse weight of its contacts. validate warns when the file asks for more.
struct MujocoContactLimits {
    double stiffness = 0;
    double damping = 0;
    QString body;  ///< a part on the body that sets the limit ("<module id>.P<part>")
    /// The largest friction creep the impedance represents on every contact [m/(s N)]: (1 -
    /// kMujocoMinImpedance) w / b at the least.
    double creep = 0;
};
MujocoContactLimits mujocoContactLimits(const model::RobotConfig& config);

}  // namespace roombots::sim
