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
    // (no y title: the legend names the curves, the tool tip the objective)
    chart_ = makeLineChart(tr("Objective 1/(1+D) per iteration: the best so far and the mean of "
                              "the iteration"),
                           {best_, mean_}, tr("iteration"), QString(), &x_, &y_, this);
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
    niceAxisRange(x_, 1, 2, true);
    niceAxisRange(y_, 0, 1, false, 4);
}

void ObjectiveView::showRows(const std::vector<optim::LogRow>& rows, const QStringList& names) {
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
    // (a flat curve gets a range of a few percent around it: round labels that fit)
    if (lo <= hi) {
        const double pad = std::max(0.0, 0.05 * std::max(std::abs(hi), 1e-3) - (hi - lo)) / 2;
        niceAxisRange(y_, lo - pad, hi + pad, false, 4);
    }
    const double first = rows.empty() ? 1.0 : static_cast<double>(rows.front().iteration);
    const double last = rows.empty() ? 2.0 : static_cast<double>(rows.back().iteration);
    niceAxisRange(x_, first, std::max(first + 1, last), true);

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
