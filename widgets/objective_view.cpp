#include "widgets/objective_view.h"

#include "widgets/chart_support.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QTableWidget>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <cmath>
#include <limits>

namespace roombots::widgets {

ObjectiveView::ObjectiveView(QWidget* parent) : QWidget(parent) {
    best_ = new QtCharts::QLineSeries(this);
    best_->setName(tr("best"));
    mean_ = new QtCharts::QLineSeries(this);
    mean_->setName(tr("mean"));
    chart_ = makeLineChart(tr("Objective 1/(1+D) per iteration"), {best_, mean_}, tr("iteration"),
                           tr("objective"), &x_, &y_, this);
    chart_->setMinimumSize(220, 150);
    table_ = new QTableWidget(0, 2, this);
    table_->setHorizontalHeaderLabels({tr("Parameter"), tr("Best value")});
    table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    table_->verticalHeader()->hide();
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(chart_, 2);
    layout->addWidget(table_, 1);
    clear();
}

void ObjectiveView::clear() {
    best_->clear();
    mean_->clear();
    table_->setRowCount(0);
    niceAxisRange(x_, 0, 1, true);
    niceAxisRange(y_, 0, 1, false, 4);
}

void ObjectiveView::show(const std::vector<optim::LogRow>& rows, const QStringList& names) {
    // the curves, in one replace() per series
    QVector<QPointF> best, mean;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const optim::LogRow& r : rows) {
        const double x = static_cast<double>(r.iteration);
        for (auto [v, points] : {std::pair{r.best, &best}, std::pair{r.mean, &mean}})
            if (std::isfinite(v)) {
                points->append(QPointF(x, v));
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    }
    best_->replace(best);
    mean_->replace(mean);
    if (lo <= hi)
        niceAxisRange(y_, lo, hi, false, 4);
    niceAxisRange(x_, 0, rows.empty() ? 1.0 : std::max<double>(1, rows.back().iteration), true);

    // the best parameters
    const Eigen::VectorXd x = rows.empty() ? Eigen::VectorXd() : rows.back().bestX;
    table_->setRowCount(static_cast<int>(x.size()));
    for (int i = 0; i < x.size(); ++i) {
        const QString name = i < names.size() ? names[i] : QStringLiteral("x%1").arg(i + 1);
        table_->setItem(i, 0, new QTableWidgetItem(name));
        table_->setItem(i, 1, new QTableWidgetItem(QString::number(x[i], 'g', 6)));
    }
}

}  // namespace roombots::widgets
