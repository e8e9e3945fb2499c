#pragma once
// The colours the studio gives the module roles (report Algorithm 1), shared by the 3D view and
// the symmetry dock's legend so that both say the same: body blue, effector orange, each in a
// darker and a lighter shade (the view alternates them along a module's chain of parts).

#include <QColor>

namespace roombots::widgets {

inline QColor bodyColour(int shade = 0) {
    return shade == 0 ? QColor(52, 101, 164) : QColor(114, 159, 207);
}
inline QColor effectorColour(int shade = 0) {
    return shade == 0 ? QColor(206, 92, 0) : QColor(245, 149, 60);
}

}  // namespace roombots::widgets
