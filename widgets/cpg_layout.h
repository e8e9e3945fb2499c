#pragma once
// Where the CPG editor draws the neurons, as the report's figures do: the body's neurons in a
// row at the top (each over the legs it is linked to, else in module-tree order), each leg's
// neurons in a column below it (from the body outwards, its master neuron first and marked),
// the legs side by side in their gait-template order (LF, RF, LH, RH) when the masters carry
// one, else in the design's order. Legs and body come from the module roles (report Algorithm 1 on
// the elected root). Plain geometry, testable without a view.

#include "core/model/robot_design.h"

#include <QPointF>
#include <QRectF>
#include <QSet>
#include <QString>
#include <map>
#include <vector>

namespace roombots::widgets {

struct CpgLayout {
    /// A column's heading: the leg's first module (and its template place, "leg_c (LF)").
    struct Heading {
        QString text;
        QPointF at;  ///< centre of the heading [scene units]
    };
    std::map<QString, QPointF> centres;  ///< neuron id -> node centre [scene units]
    QSet<QString> masters;               ///< the first neuron of each leg
    std::vector<Heading> headings;       ///< "body" over the body row, a leg's under its column
    QRectF bounds;                       ///< every node and heading
};

/// The layout of design's CPG with nodes of radius nodeRadius.
CpgLayout layoutCpg(const model::RobotDesign& design, double nodeRadius);

}  // namespace roombots::widgets
