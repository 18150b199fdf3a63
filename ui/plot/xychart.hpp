// A small x-y plot for the friction views (friction against velocity, the phase portrait): lines
// and markers against two value axes, added in drawing order (first added is drawn lowest), each
// fed with one replace() per frame. Qt Charts draws the axes (as LayeredChartView's image); the
// lines and markers are painted here: a Qt Charts series strokes a hit-test shape on every
// replace() and strokes a wide antialiased pen through every point, which cost a third of the GUI
// thread at a long window. A line wider than 1.5 px is drawn once through each pair of grid cells
// of half its width (a trajectory that goes round the same loop a thousand times is stroked once
// per cell, looking the same); a thinner one is a one-pixel cosmetic line (the raster engine's
// fast path). The axes follow the data with the same hysteresis
// as the time plots: grow at once, shrink only when the data fill less than half of an axis. The
// API names no Qt Charts type, so the views that use it stay free of Qt Charts.
#pragma once

#include "plot/historydigest.hpp"

#include "plot/layeredchartview.hpp"

#include <QColor>
#include <QList>
#include <QPointF>
#include <QPolygonF>
#include <QString>

#include <vector>

class QValueAxis;

namespace hsui {

class XYChart : public LayeredChartView {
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
    // Where a point in axis units is drawn, in view coordinates.
    QPointF mapToView(QPointF value) const;
    // Line segments stroked in the last paint (the pixel-cell rule keeps it bounded).
    int segmentsDrawn() const { return m_segmentsDrawn; }
    // The legend of the named series as rich text for a word-wrapped label beside the chart (Qt
    // Charts' own legend cuts its names to "char..." in a narrow chart, and is not shown).
    QString legendHtml() const;

protected:
    // The tick count follows the plot's size: a narrower plot gets fewer labels, never cut ones.
    void resizeEvent(QResizeEvent* event) override;
    void drawForeground(QPainter* painter, const QRectF& rect) override;

private:
    void fitAxis(QValueAxis* axis, Range range, bool symmetric);
    void drawLine(QPainter* painter, const QList<QPointF>& points, const QPen& pen, double cell);

    struct Curve {
        QString name;
        QColor color;
        bool markers = false;
        double size = 1.0; // pen width or marker diameter, px
        Qt::PenStyle style = Qt::SolidLine;
        QList<QPointF> points;
    };
    std::vector<Curve> m_curves;
    QPolygonF m_run; // reused between paints
    int m_segmentsDrawn = 0;
    QValueAxis* m_x = nullptr;
    QValueAxis* m_y = nullptr;
};

} // namespace hsui
