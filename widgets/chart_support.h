#pragma once
// Helpers of the studio's charts (Qt Charts). A QLineSeries redraws its chart for every point
// appended, so the views never append to a series directly: a SeriesBuffer collects the
// points, keeps them within a window and a bound (decimating), and hands them to the series in
// one replace() when the view refreshes at display rate. niceAxisRange() gives an axis round
// ticks and labels with just the decimals their step needs (no "..." and no repeated labels).

#include <QPointF>
#include <QString>
#include <QVector>
#include <vector>

class QWidget;

namespace QtCharts {
class QChartView;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace roombots::widgets {

/// The points of one line series, kept off the chart until flush().
class SeriesBuffer {
public:
    /// Points for series, at most maxPoints of them (older ones are thinned out by halving).
    explicit SeriesBuffer(QtCharts::QLineSeries* series, int maxPoints = 1000);

    /// Adds a point (x increasing). Once the buffer is full every other point is dropped and
    /// from then on only every second point is kept (then every fourth, ...); the newest point
    /// is always shown.
    void append(const QPointF& point);
    /// Drops the points with x < x0 (a sliding window).
    void trimBefore(double x0);
    /// Drops every point (the series empties at the next flush).
    void clear();

    /// Whether points changed since the last flush().
    bool isDirty() const { return dirty_; }
    /// Hands the points to the series (one replace()) when they changed.
    void flush();

    /// The points as the series will show them after flush().
    QVector<QPointF> shown() const;
    /// Lowest and highest y of the shown points; false when there are none.
    bool yRange(double* lo, double* hi) const;
    /// The series.
    QtCharts::QLineSeries* series() const { return series_; }

private:
    QtCharts::QLineSeries* series_;
    int maxPoints_;
    QVector<QPointF> points_;  // kept points, every stride_-th of those appended
    QPointF newest_;
    bool hasNewest_ = false;  // newest_ was appended and is not among points_
    int stride_ = 1;
    qint64 appended_ = 0;
    bool dirty_ = false;
};

/// A compact chart for a docked panel: series against two value axes (*x, *y), the title as
/// its tool tip, the legend on the right when there are several series, a small y title.
QtCharts::QChartView* makeLineChart(const QString& title,
                                    const std::vector<QtCharts::QLineSeries*>& series,
                                    const QString& xTitle, const QString& yTitle,
                                    QtCharts::QValueAxis** x, QtCharts::QValueAxis** y,
                                    QWidget* parent);

/// Sets axis to a range covering [lo, hi] with round ticks (steps of 1, 2 or 5 times a power
/// of ten, at most about `intervals` of them) and a label format with the decimals the step
/// needs; integers: steps of at least 1 and no decimals (e.g. iterations).
void niceAxisRange(QtCharts::QValueAxis* axis, double lo, double hi, bool integers = false,
                   int intervals = 5);

}  // namespace roombots::widgets
