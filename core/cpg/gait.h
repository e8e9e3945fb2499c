#pragma once
// Quadruped gait templates (Righetti & Ijspeert 2008): the coupling matrix
// K of the Hopf model and the phase lags it produces. Leg order LF, RF, LH, RH everywhere.
// A Network applies a template to its four "leg" neurons (NeuronSpec param "leg" = 0..3).

#include <QString>
#include <QStringList>
#include <array>

namespace roombots::cpg {

/// Legs of a quadruped, in the order of the gait matrices.
enum class Leg {
    LF = 0,  ///< left front
    RF = 1,  ///< right front
    LH = 2,  ///< left hind
    RH = 3,  ///< right hind
};

/// Coupling matrix: entry [i][j] couples leg j (parent) into leg i (child).
using GaitMatrix = std::array<std::array<double, 4>, 4>;

/// A quadruped gait template.
struct Gait {
    QString name;         ///< "walk", "trot", "pace" or "bound"
    GaitMatrix coupling;  ///< Hopf k_ij in units of gait_coupling (entries -1, 0, 1)
    /// Phase lag of each leg behind LF in fractions of a period, in [0, 1): the pattern the
    /// matrix produces (walk: LF 0, RH 1/4, RF 1/2, LH 3/4). The phase model uses it directly.
    std::array<double, 4> lag;
};

/// The template called `name`; throws Error naming the known gaits when there is none.
const Gait& gaitByName(const QString& name);

/// The coupling matrix of the template called `name`; throws Error for an unknown name.
GaitMatrix gaitMatrix(const QString& name);

/// Names of the templates: "walk", "trot", "pace", "bound".
QStringList gaitNames();

/// Wanted phase difference phi_parent - phi_child [rad] for a link between two legs of `gait`.
double gaitPhaseBias(const Gait& gait, Leg child, Leg parent);

}  // namespace roombots::cpg
