#include "widgets/chart_support.h"

#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

namespace roombots::widgets {

SeriesBuffer::SeriesBuffer(QtCharts::QLineSeries* series, int maxPoints)
    : series_(series), maxPoints_(std::max(4, maxPoints)) {}

void SeriesBuffer::append(const QPointF& point) {
    dirty_ = true;
    if (appended_++ % stride_ != 0) {
        // thinned out, but shown as the newest until the next one comes
        newest_ = point;
        hasNewest_ = true;
        return;
    }
    hasNewest_ = false;
    points_.append(point);
    if (points_.size() <= maxPoints_)
        return;
    // full: keep every other point, and from now on every other one appended
    QVector<QPointF> thinned;
    thinned.reserve(points_.size() / 2 + 1);
    for (int i = 0; i < points_.size(); i += 2)
        thinned.append(points_[i]);
    points_ = std::move(thinned);
    stride_ *= 2;
}

void SeriesBuffer::trimBefore(double x0) {
    const auto first = std::find_if(points_.begin(), points_.end(),
                                    [x0](const QPointF& p) { return p.x() >= x0; });
    if (first == points_.begin())
        return;
    points_.erase(points_.begin(), first);
    dirty_ = true;
}

void SeriesBuffer::clear() {
    points_.clear();
    hasNewest_ = false;
    stride_ = 1;
    appended_ = 0;
    dirty_ = true;
}

QVector<QPointF> SeriesBuffer::shown() const {
    QVector<QPointF> all = points_;
    if (hasNewest_)
        all.append(newest_);
    return all;
}

bool SeriesBuffer::yRange(double* lo, double* hi) const {
    if (points_.isEmpty() && !hasNewest_)
        return false;
    double a = hasNewest_ ? newest_.y() : points_.front().y(), b = a;
    for (const QPointF& p : points_) {
        a = std::min(a, p.y());
        b = std::max(b, p.y());
    }
    *lo = a;
    *hi = b;
    return true;
}

void SeriesBuffer::flush() {
    if (!dirty_)
        return;
    series_->replace(shown());
    dirty_ = false;
}

QtCharts::QChartView* makeLineChart(const QString& title,
                                    const std::vector<QtCharts::QLineSeries*>& series,
                                    const QString& xTitle, const QString& yTitle,
                                    QtCharts::QValueAxis** x, QtCharts::QValueAxis** y,
                                    QWidget* parent) {
    using namespace QtCharts;
    // compact: the title as tool tip, the legend on the right
    auto* chart = new QChart;
    chart->setToolTip(title);
    chart->setMargins(QMargins(2, 2, 2, 2));
    chart->legend()->setAlignment(Qt::AlignRight);
    chart->legend()->setVisible(series.size() > 1);
    *x = new QValueAxis(chart);
    (*x)->setTitleText(xTitle);
    *y = new QValueAxis(chart);
    (*y)->setTitleText(yTitle);
    // (a small title fits the short charts of a docked panel)
    QFont small = (*y)->titleFont();
    small.setPointSizeF(small.pointSizeF() * 0.8);
    (*y)->setTitleFont(small);
    chart->addAxis(*x, Qt::AlignBottom);
    chart->addAxis(*y, Qt::AlignLeft);
    for (QLineSeries* s : series) {
        chart->addSeries(s);
        s->attachAxis(*x);
        s->attachAxis(*y);
    }
    auto* view = new QChartView(chart, parent);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(100);
    return view;
}

void niceAxisRange(QtCharts::QValueAxis* axis, double lo, double hi, bool integers, int intervals) {
    if (!std::isfinite(lo) || !std::isfinite(hi))
        return;
    if (hi < lo)
        std::swap(lo, hi);
    if (hi - lo < 1e-12) {
        // a flat line: a small range around it
        const double pad = integers ? 1.0 : std::max(1e-3, std::abs(hi) * 0.05);
        lo -= pad;
        hi += pad;
    }
    // a step of 1, 2 or 5 times a power of ten giving about that many intervals
    const double raw = (hi - lo) / std::max(1, intervals);
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    double step = power;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * power;
        if (step >= raw)
            break;
    }
    if (integers)
        step = std::max(1.0, std::round(step));
    // (whole numbers, e.g. iterations: from the first one, not from a multiple of the step)
    const double from = integers ? std::floor(lo) : std::floor(lo / step + 1e-9) * step;
    const double to = integers ? from + std::ceil((hi - from) / step - 1e-9) * step
                               : std::ceil(hi / step - 1e-9) * step;
    const int ticks = std::max(1, static_cast<int>(std::lround((to - from) / step))) + 1;
    const int decimals =
        integers ? 0 : std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    axis->setRange(from, to);
    axis->setTickCount(ticks);
    axis->setLabelFormat(QStringLiteral("%.%1f").arg(decimals));
}

}  // namespace roombots::widgets
