// A small x-y plot for the friction views (friction against velocity, the phase portrait): line
// series and marker series against two value axes, added in drawing order (first added is drawn
// lowest), each fed with one replace() per frame. The axes follow the data with the same hysteresis
// as the time plots: grow at once, shrink only when the data fill less than half of an axis. The
// API names no Qt Charts type, so the views that use it stay free of Qt Charts.
#pragma once

#include "plot/decimate.hpp"

#include <QChartView>
#include <QColor>
#include <QList>
#include <QPointF>

class QXYSeries;
class QValueAxis;

namespace hsui {

class XYChart : public QChartView {
    Q_OBJECT
public:
    explicit XYChart(QWidget* parent = nullptr);

    // A polyline (width in pixels; alpha of the colour for faint curves) or a set of round markers
    // (size in pixels); returns the index for replace(). An empty name keeps it out of the legend.
    int addLine(const QString& name, const QColor& color, double width, Qt::PenStyle style = Qt::SolidLine);
    int addMarkers(const QString& name, const QColor& color, double size);
    void replace(int index, const QList<QPointF>& points);
    QList<QPointF> points(int index) const;

    void setAxisTitles(const QString& x, const QString& y);
    // Fit the axes to these data ranges (with hysteresis); symmetric ranges stay centred on zero.
    void fit(Range x, Range y, bool symmetricX = false, bool symmetricY = false);
    double xMin() const;
    double xMax() const;
    double yMin() const;
    double yMax() const;
    // Plot-area size in pixels (the trajectory decimation uses it).
    QSizeF plotSize() const;
    // The legend of the named series as rich text for a word-wrapped label beside the chart (Qt
    // Charts' own legend cuts its names to "char..." in a narrow chart, and is not shown).
    QString legendHtml() const;

protected:
    // The tick count follows the plot's size: a narrower plot gets fewer labels, never cut ones.
    void resizeEvent(QResizeEvent* event) override;

private:
    // Attach a new series to the axes and the legend; its index.
    int adopt(QXYSeries* series);
    void fitAxis(QValueAxis* axis, Range range, bool symmetric);

    QList<QXYSeries*> m_series;
    QValueAxis* m_x = nullptr;
    QValueAxis* m_y = nullptr;
};

} // namespace hsui
