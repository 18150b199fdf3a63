// One live plot: a QChartView with one or two curves against time, a fixed plot-area margin
// (so that the four plots stay time-aligned pixel for pixel), and an overlay drawn in the
// foreground: the time grid, ticks and labels, shaded bands (stuck intervals over the full height,
// cavitation and end-stop contacts as strips, a family's stuck lanes), the curves and the cursor
// line.
//
// (decision) What scrolls is painted by this class; Qt Charts draws only what stands still (the
// value axis, its grid and title), as the image of LayeredChartView. With Qt Charts' time axis
// scrolling, every frame re-laid the rich-text labels of four axes and repainted four scenes
// (docs/performance.md). The frozen runs of a family or a reference are no Qt Charts series
// either: this class paints them from an image made off the GUI thread (frozencurves.hpp).
#pragma once

#include "plot/band.hpp"
#include "plot/frozencurves.hpp"
#include "plot/historydigest.hpp"

#include "plot/layeredchartview.hpp"

#include <QColor>
#include <QFont>
#include <QList>
#include <QPointF>
#include <QPolygonF>
#include <QString>

#include <cmath>
#include <cstdint>
#include <vector>

class QLineSeries;
class QValueAxis;

namespace hsui {

class SignalChart : public LayeredChartView {
    Q_OBJECT
public:
    static constexpr int leftMargin = 84;
    static constexpr int rightMargin = 14;
    static constexpr int topMargin = 8;
    static constexpr int bottomMargin = 8;
    static constexpr int bottomMarginWithLabels = 40;
    static constexpr int minimumPlotHeight = 80;

    explicit SignalChart(QWidget* parent = nullptr);

    // Series 0 always; series 1 for the overlaid second pressure.
    void setSeriesCount(int count);
    void setSeriesStyle(int index, const QString& name, const QColor& color);
    void replaceSeries(int index, const QList<QPointF>& points);
    QList<QPointF> seriesPoints(int index) const;
    int seriesCount() const;
    void setTimeRange(double from, double to);
    void setTimeAxisVisible(bool visible, const QString& title);
    double timeMin() const { return m_t0; }
    double timeMax() const { return m_t1; }
    // The time ticks as painted: positions (display time) and labels; the labels are shown only
    // on the plot with the time axis (setTimeAxisVisible), the grid lines on every plot.
    struct TimeTick {
        double t;
        QString label;
    };
    const std::vector<TimeTick>& timeTicks() const { return m_timeTicks; }
    bool timeLabelsShown() const { return m_timeLabels; }
    QString timeTitle() const { return m_timeTitle; }
    // The rectangle of each painted time label and of the title, in view coordinates.
    std::vector<QRectF> timeLabelRects() const;
    void setValueTitle(const QString& title);
    QString valueTitle() const; // as set, one line
    // True when the plot is too low for the rotated title: it is drawn upright inside the plot.
    bool titleInPlot() const { return m_titleInPlot; }

    // Value axis: autoscale (grow at once, shrink when the data fill less than half) or fixed.
    void setAutoscale(bool on);
    bool autoscale() const { return m_autoscale; }
    void fitValues(Range range);
    void setValueRange(double min, double max);
    // Fit the value axis to the next data even if fixed (after a unit switch).
    void refitValues() { m_refit = true; }
    double valueMin() const;
    double valueMax() const;

    // The frozen runs of the static layers (a family, a reference) in this plot, painted under the
    // live curves from an image made by a thread of the plot's own (frozencurves.hpp): a layer's
    // curves in display units, `depth` its order among the layers (lower first), `content` a
    // number that changes with its runs. No curves: the layer has none here.
    void setFrozenCurves(const void* layer, int depth, std::uint64_t content, std::vector<FrozenCurve> curves);
    std::vector<FrozenCurve> frozenCurves() const { return m_frozen.curves(); }
    int frozenCurveCount() const { return m_frozen.count(); }
    // Whether the last paint showed the image of the frozen curves for its own window and value
    // range (not an older one moved, nor none while it is painted); true without frozen curves.
    bool frozenUpToDate() const { return m_frozen.upToDate(); }
    // For the tests: the image of the frozen curves over the plot area, once it is painted.
    QImage frozenImage() const { return m_frozen.image(); }

    void setBands(std::vector<Band> bands);
    const std::vector<Band>& bands() const { return m_bands; }
    // Event marks, drawn as small triangles on the time axis (on the plot that shows its labels).
    void setMarkers(std::vector<Marker> markers);
    const std::vector<Marker>& markers() const { return m_markers; }
    void setCursorTime(double t)
    {
        m_cursorTime = t;
        viewport()->update();
    }
    // Tick labels and axis titles at `scale` times their normal size (the classroom view).
    void setFontScale(double scale);
    double fontScale() const { return m_fontScale; }
    // The time cursor's marks (display time; empty: none), dashed lines in style::markColor.
    void setMarkTimes(std::vector<double> times);
    const std::vector<double>& markTimes() const { return m_markTimes; }
    int plotWidth() const;
    int valueTicks() const;
    QRect plotAreaRect() const;
    // The display time under a mouse that rests on the plot area, NaN when the mouse is elsewhere:
    // as the window scrolls under a still mouse, the cursor follows the time under it.
    double hoverTime() const;
    // Frames painted: paints that showed new curve data (a repaint of the same data, e.g. after a
    // change of Qt Charts' layer, is not a frame). The redraw-rate measurement counts these.
    quint64 framesPainted() const { return m_frames; }

signals:
    void cursorMoved(double displayTime);
    void cursorLeft();
    void autoscaleToggled(bool on);

protected:
    void resizeEvent(QResizeEvent* event) override;
    void drawForeground(QPainter* painter, const QRectF& rect) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    // Right click: autoscale this plot, or type a fixed range.
    void contextMenuEvent(QContextMenuEvent* event) override;

private:
    void layoutPlotArea();
    void drawCurves(QPainter* painter, const QRectF& area);
    void drawTimeAxis(QPainter* painter, const QRectF& area);
    void updateTimeTicks();
    void syncScene() override;
    void fitValueTitle();
    double timeAt(double x) const;
    double xAt(double t) const;

    // The live curves, in display units, painted by drawForeground (not Qt Charts series).
    struct Curve {
        QString name;
        QColor color;
        QList<QPointF> points;
    };
    std::vector<Curve> m_curves;
    FrozenCurves m_frozen;
    quint64 m_curvesVersion = 0, m_paintedVersion = 0, m_frames = 0;
    QPolygonF m_polyline; // reused between frames
    // Qt Charts' time axis draws nothing; it follows the window only while series are attached to
    // it, which Qt Charts maps through it (a measured record's markers; the frozen runs of a
    // family or a reference are painted by this class).
    QValueAxis* m_timeAxis = nullptr;
    double m_t0 = 0.0, m_t1 = 100.0;
    std::vector<TimeTick> m_timeTicks;
    QString m_timeTitle;
    QValueAxis* m_valueAxis = nullptr;
    bool m_timeLabels = false;
    bool m_autoscale = true;
    bool m_refit = true;
    std::vector<Band> m_bands;
    std::vector<Marker> m_markers;
    double m_cursorTime = std::nan("");
    std::vector<double> m_markTimes;
    double m_fontScale = 1.0;
    QFont m_labelsFont, m_titleFont; // the normal fonts, taken at the first scaling
    double m_mouseX = std::nan("");
    QString m_valueTitle;
    bool m_titleInPlot = false;
};

} // namespace hsui
