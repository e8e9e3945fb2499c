#include "core/cpg/gait.h"

#include "core/cpg/model.h"
#include "core/util/error.h"

#include <vector>

namespace roombots::cpg {

namespace {

const std::vector<Gait>& gaits() {
    // the matrices of Righetti & Ijspeert 2008, rows = child leg, columns = parent leg
    static const std::vector<Gait> all = {
        {QStringLiteral("walk"),
         {{{0, -1, 1, -1}, {-1, 0, -1, 1}, {-1, 1, 0, -1}, {1, -1, -1, 0}}},
         {0.0, 0.5, 0.75, 0.25}},
        {QStringLiteral("trot"),
         {{{0, -1, -1, 1}, {-1, 0, 1, -1}, {-1, 1, 0, -1}, {1, -1, -1, 0}}},
         {0.0, 0.5, 0.5, 0.0}},
        {QStringLiteral("pace"),
         {{{0, -1, 1, -1}, {-1, 0, -1, 1}, {1, -1, 0, -1}, {-1, 1, -1, 0}}},
         {0.0, 0.5, 0.0, 0.5}},
        {QStringLiteral("bound"),
         {{{0, 1, -1, -1}, {1, 0, -1, -1}, {-1, -1, 0, 1}, {-1, -1, 1, 0}}},
         {0.0, 0.0, 0.5, 0.5}},
    };
    return all;
}

}  // namespace

const Gait& gaitByName(const QString& name) {
    for (const Gait& g : gaits())
        if (g.name == name)
            return g;
    throw Error(QStringLiteral("unknown gait '%1' (known gaits: %2)")
                    .arg(name, gaitNames().join(QStringLiteral(", "))));
}

GaitMatrix gaitMatrix(const QString& name) {
    return gaitByName(name).coupling;
}

QStringList gaitNames() {
    QStringList names;
    for (const Gait& g : gaits())
        names << g.name;
    return names;
}

double gaitPhaseBias(const Gait& gait, Leg child, Leg parent) {
    // phi_leg = phi_LF - 2 pi lag_leg
    return 2.0 * kPi * (gait.lag[size_t(child)] - gait.lag[size_t(parent)]);
}

}  // namespace roombots::cpg
