#pragma once
// ObjectiveView: the results of an optimization as the Optimization dock shows them: the best
// and mean objective per iteration (Qt Charts, round axis ticks) beside the best parameters.
// It draws the rows it is given, in one replace() per series.

#include "core/optim/optimizer.h"

#include <QStringList>
#include <QWidget>
#include <vector>

class QTableWidget;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace roombots::widgets {

class ObjectiveView : public QWidget {
    Q_OBJECT
public:
    explicit ObjectiveView(QWidget* parent = nullptr);

    /// Draws rows (in order) and the best point of the last one, its parameters called names.
    void showRows(const std::vector<optim::LogRow>& rows, const QStringList& names);
    /// Draws nothing.
    void clear();

    QtCharts::QLineSeries* bestSeries() const { return best_; }
    QtCharts::QLineSeries* meanSeries() const { return mean_; }
    QTableWidget* bestTable() const { return table_; }

private:
    QtCharts::QChartView* chart_ = nullptr;
    QtCharts::QLineSeries* best_ = nullptr;
    QtCharts::QLineSeries* mean_ = nullptr;
    QtCharts::QValueAxis* x_ = nullptr;
    QtCharts::QValueAxis* y_ = nullptr;
    QTableWidget* table_ = nullptr;
};

}  // namespace roombots::widgets
