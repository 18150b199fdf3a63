// One live plot with overlay bands and a cursor (see signalchart.hpp).
#include "plot/signalchart.hpp"

#include "plot/axisticks.hpp"
#include "io/exporter.hpp"
#include "figurestyle.hpp"

#include <QChart>
#include <QGraphicsLayout>
#include <QLegend>
#include <QFontMetricsF>
#include <QImage>
#include <QMouseEvent>
#include <QPainter>
#include <QValueAxis>

#include <algorithm>
#include <utility>

namespace hsui {

SignalChart::SignalChart(QWidget* parent)
    : LayeredChartView(parent),
      // An image of the frozen curves is done (on the raster's thread): repaint on the GUI thread.
      m_frozen([this] {
          QMetaObject::invokeMethod(
              this, [this] { viewport()->update(); }, Qt::QueuedConnection);
      })
{
    auto* chart = new QChart();
    chart->legend()->hide();
    chart->setMargins(QMargins(0, 0, 0, 0));
    // With a fixed plot area Qt Charts does not resize its background item: paint the view instead.
    chart->setBackgroundVisible(false);
    setBackgroundBrush(Qt::white);
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    m_timeAxis = new QValueAxis(chart);
    m_valueAxis = new QValueAxis(chart);
    // Qt Charts' time axis stands still and draws nothing: the time grid, ticks and labels
    // scroll with the window and are painted in drawForeground.
    // Its labels and title keep their room in Qt Charts' layout (hidden, Qt Charts 6.4 lays the
    // value axis' grid out against a different height than the plot area it reports), unseen.
    m_timeAxis->setLabelsVisible(false);
    m_timeAxis->setLabelsBrush(Qt::transparent);
    m_timeAxis->setTitleBrush(Qt::transparent);
    m_timeAxis->setGridLineVisible(false);
    m_timeAxis->setMinorGridLineVisible(false);
    m_timeAxis->setLineVisible(false);
    m_timeAxis->setTickType(QValueAxis::TicksFixed);
    m_timeAxis->setTickCount(2);
    m_timeAxis->setRange(m_t0, m_t1);
    setAxisTicks(chart, m_valueAxis, -1.0, 1.0, 4);
    chart->addAxis(m_timeAxis, Qt::AlignBottom);
    chart->addAxis(m_valueAxis, Qt::AlignLeft);
    setChart(chart);
    watchChart();
    watchAxis(m_valueAxis);
    setRenderHint(QPainter::Antialiasing, false);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // On the viewport, which receives the mouse: Qt Charts' series used to turn it on as a side
    // effect of their hover handling, and the curves are no longer series.
    setMouseTracking(true);
    viewport()->setMouseTracking(true);
    // Low enough that four plots and the friction views fit a 1280x720 screen.
    setMinimumHeight(minimumPlotHeight);
    setSeriesCount(1); // lays out the plot area and its time ticks
}

void SignalChart::setSeriesCount(int count)
{
    m_curves.resize(static_cast<std::size_t>(std::max(0, count)));
    // Qt Charts' legend does not follow a fixed plot area: drawForeground draws its own.
    chart()->legend()->setVisible(false);
    layoutPlotArea();
    viewport()->update();
}

void SignalChart::setSeriesStyle(int index, const QString& name, const QColor& color)
{
    if (index < 0 || static_cast<std::size_t>(index) >= m_curves.size())
        return;
    m_curves[static_cast<std::size_t>(index)].name = name;
    m_curves[static_cast<std::size_t>(index)].color = color;
    viewport()->update();
}

void SignalChart::replaceSeries(int index, const QList<QPointF>& points)
{
    if (index < 0 || static_cast<std::size_t>(index) >= m_curves.size())
        return;
    m_curves[static_cast<std::size_t>(index)].points = points;
    ++m_curvesVersion;
    viewport()->update();
}

QList<QPointF> SignalChart::seriesPoints(int index) const
{
    return index >= 0 && static_cast<std::size_t>(index) < m_curves.size()
               ? m_curves[static_cast<std::size_t>(index)].points
               : QList<QPointF>{};
}

int SignalChart::seriesCount() const
{
    return static_cast<int>(m_curves.size());
}

void SignalChart::setFrozenCurves(const void* layer, int depth, std::uint64_t content, std::vector<FrozenCurve> curves)
{
    if (curves.empty() && m_frozen.count() == 0)
        return;
    m_frozen.set(layer, depth, content, std::move(curves));
    viewport()->update();
}

void SignalChart::drawCurves(QPainter* painter, const QRectF& area)
{
    // The live curves are painted here rather than as QLineSeries: Qt Charts rebuilds and strokes
    // a hit-test shape for every series on every replace(), which cost most of a frame at a long
    // window. The same mapping as the grid's (plot area and axis ranges) puts every point, and
    // the threshold lines, exactly at their values; a cosmetic one-pixel pen without antialiasing
    // takes the raster engine's fast line path.
    const double t0 = m_t0, t1 = m_t1;
    const double v0 = m_valueAxis->min(), v1 = m_valueAxis->max();
    if (!(t1 > t0) || !(v1 > v0))
        return;
    const double sx = area.width() / (t1 - t0), sy = area.height() / (v1 - v0);
    for (const Curve& curve : m_curves) {
        if (curve.points.size() < 2)
            continue;
        m_polyline.resize(curve.points.size());
        for (qsizetype i = 0; i < curve.points.size(); ++i) {
            const QPointF& p = curve.points[i];
            // Far outside the plot (a zoomed value axis) is clamped: the raster engine clips the rest.
            m_polyline[i] = QPointF(area.left() + (p.x() - t0) * sx,
                                    std::clamp(area.top() + (v1 - p.y()) * sy, area.top() - 1e4, area.bottom() + 1e4));
        }
        QPen pen(curve.color);
        pen.setWidth(1);
        pen.setCosmetic(true);
        painter->setPen(pen);
        painter->setBrush(Qt::NoBrush);
        painter->drawPolyline(m_polyline);
    }
}

void SignalChart::setTimeRange(double from, double to)
{
    if (!(to > from) || !std::isfinite(from) || !std::isfinite(to))
        return;
    if (from == m_t0 && to == m_t1)
        return;
    m_t0 = from;
    m_t1 = to;
    updateTimeTicks();
    syncScene();
    viewport()->update();
}

void SignalChart::updateTimeTicks()
{
    // The tick rule of every value axis (axisticks.hpp): about ten intervals, fewer in a narrow
    // plot (room for labels such as "-0.110"), round multiples of the interval.
    m_timeTicks.clear();
    const double interval = style::tickInterval(m_t0, m_t1, ticksForLength(plotWidth(), 75, 10));
    if (!(interval > 0) || !std::isfinite(interval))
        return;
    const int decimals = style::tickDecimals(interval);
    const double first = std::ceil(m_t0 / interval - 1e-9);
    const int count = style::ticksInside(m_t0, m_t1, interval);
    for (int k = 0; k < count && k < 1000; ++k) {
        const double t = (first + k) * interval;
        // + 0.0: never "-0.000"
        m_timeTicks.push_back({t, QString::number(t + 0.0, 'f', decimals)});
    }
}

void SignalChart::syncScene()
{
    // Qt Charts series (a measured record's markers and residuals) are mapped through its time
    // axis; the frozen runs of a family or a reference are painted by this class (frozencurves.hpp).
    if (chart()->series().isEmpty() || (m_timeAxis->min() == m_t0 && m_timeAxis->max() == m_t1))
        return;
    m_timeAxis->setRange(m_t0, m_t1);
}

void SignalChart::setTimeAxisVisible(bool visible, const QString& title)
{
    m_timeLabels = visible;
    m_timeTitle = title;
    // The plot with the time labels keeps the same room for its curve as the others.
    setMinimumHeight(minimumPlotHeight + (visible ? bottomMarginWithLabels - bottomMargin : 0));
    m_timeAxis->setLabelsVisible(visible);
    m_timeAxis->setTitleVisible(visible);
    m_timeAxis->setTitleText(title);
    layoutPlotArea();
    viewport()->update();
}

void SignalChart::setValueTitle(const QString& title)
{
    m_valueTitle = title;
    fitValueTitle();
}

void SignalChart::fitValueTitle()
{
    // The rotated title must fit the plot's height: "v [Z_max/T_c]" on one line where it does,
    // the unit on a second line where it does not (Qt Charts would cut it to "v [Z_ma...").
    // A plot too low for it shows the title upright in its top left corner instead.
    const QFontMetricsF fm(m_valueAxis->titleFont());
    const double room = chart()->plotArea().height() - 4;
    m_titleInPlot = fm.horizontalAdvance(m_valueTitle) > room;
    if (m_valueAxis->isTitleVisible() != !m_titleInPlot || m_valueAxis->titleText() != m_valueTitle)
        markSceneStale();
    m_valueAxis->setTitleVisible(!m_titleInPlot);
    if (m_valueAxis->titleText() != m_valueTitle)
        m_valueAxis->setTitleText(m_valueTitle);
}

QString SignalChart::valueTitle() const
{
    return m_valueTitle;
}

void SignalChart::setAutoscale(bool on)
{
    m_autoscale = on;
    m_refit = m_refit || on;
}

void SignalChart::fitValues(Range range)
{
    if ((!m_autoscale && !m_refit) || !range.valid)
        return;
    double span = range.max - range.min;
    if (span <= 1e-12 * std::max(1.0, std::abs(range.max)))
        span = std::max(1e-3, std::abs(range.max) * 0.1);
    const double lo = range.min - 0.06 * span;
    const double hi = range.max + 0.06 * span;
    const double curLo = m_valueAxis->min(), curHi = m_valueAxis->max();
    // Grow at once; shrink only when the data use less than half of the axis (no jitter).
    const bool outside = lo < curLo || hi > curHi;
    const bool tooLoose = (hi - lo) < 0.5 * (curHi - curLo);
    if (outside || tooLoose || m_refit)
        setAxisTicks(chart(), m_valueAxis, lo, hi, valueTicks());
    m_refit = false;
}

void SignalChart::setValueRange(double min, double max)
{
    if (max > min)
        setAxisTicks(chart(), m_valueAxis, min, max, valueTicks());
}

double SignalChart::valueMin() const
{
    return m_valueAxis->min();
}
double SignalChart::valueMax() const
{
    return m_valueAxis->max();
}

void SignalChart::setBands(std::vector<Band> bands)
{
    m_bands = std::move(bands);
    viewport()->update();
}

// About four value intervals, fewer in a low plot: Qt Charts elides labels ("...") that are
// closer than their height.
int SignalChart::valueTicks() const
{
    return ticksForLength(chart()->plotArea().height(), 40, 4);
}

int SignalChart::plotWidth() const
{
    return std::max(1, static_cast<int>(chart()->plotArea().width()));
}

QRect SignalChart::plotAreaRect() const
{
    return chart()->plotArea().toRect();
}

void SignalChart::layoutPlotArea()
{
    // No room is taken above the plot for the legend of overlaid series: with the plot area moved
    // down, Qt Charts 6.4 maps the series against a different height than the grid (threshold
    // lines at +-0.18 were drawn at +0.20 and -0.13). The legend is drawn inside the plot instead.
    const int legend = 0;
    // (The room for the time labels and title grows with their fonts.)
    const double bottom = m_timeLabels ? bottomMarginWithLabels * m_fontScale : bottomMargin;
    const QSizeF size = chart()->size();
    chart()->setPlotArea(QRectF(leftMargin, topMargin + legend, std::max(10.0, size.width() - leftMargin - rightMargin),
                                std::max(10.0, size.height() - topMargin - legend - bottom)));
    // Qt Charts 6.4 keeps the axes laid out for the previous plot area until something else
    // changes (the time axis used to change on every frame, now nothing does), and a range set
    // before the next layout pass is laid out against the old area: lay out at once.
    chart()->layout()->invalidate();
    chart()->layout()->activate();
    fitValueTitle();
    updateTimeTicks();
}

void SignalChart::resizeEvent(QResizeEvent* event)
{
    LayeredChartView::resizeEvent(event);
    layoutPlotArea();
}

double SignalChart::timeAt(double x) const
{
    const QRectF area = chart()->plotArea();
    return m_t0 + (x - area.left()) / area.width() * (m_t1 - m_t0);
}

double SignalChart::xAt(double t) const
{
    const QRectF area = chart()->plotArea();
    const double span = m_t1 - m_t0;
    return area.left() + (span > 0 ? (t - m_t0) / span : 0.0) * area.width();
}

std::vector<QRectF> SignalChart::timeLabelRects() const
{
    std::vector<QRectF> rects;
    if (!m_timeLabels)
        return rects;
    const QRectF area = chart()->plotArea();
    const QFontMetricsF labels(m_valueAxis->labelsFont());
    for (const TimeTick& tick : m_timeTicks) {
        const double w = labels.horizontalAdvance(tick.label);
        rects.emplace_back(xAt(tick.t) - w / 2, area.bottom() + 5, w, labels.height());
    }
    if (!m_timeTitle.isEmpty()) {
        const QFontMetricsF title(m_valueAxis->titleFont());
        const double w = title.horizontalAdvance(m_timeTitle);
        rects.emplace_back(area.center().x() - w / 2, area.bottom() + 5 + labels.height() + 2, w, title.height());
    }
    return rects;
}

void SignalChart::drawTimeAxis(QPainter* painter, const QRectF& area)
{
    // The grid in the value axis' grid pen, the axis line and tick marks in its line pen, the
    // labels and title in its fonts: the same look as Qt Charts' axes.
    painter->save();
    QPen grid = m_valueAxis->gridLinePen();
    grid.setCosmetic(true);
    painter->setPen(grid);
    for (const TimeTick& tick : m_timeTicks) {
        const double x = std::round(xAt(tick.t)) + 0.5;
        painter->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    }
    QPen line = m_valueAxis->linePen();
    line.setCosmetic(true);
    painter->setPen(line);
    painter->drawLine(area.bottomLeft(), area.bottomRight());
    if (m_timeLabels) {
        for (const TimeTick& tick : m_timeTicks) {
            const double x = std::round(xAt(tick.t)) + 0.5;
            painter->drawLine(QPointF(x, area.bottom()), QPointF(x, area.bottom() + 4));
        }
        const std::vector<QRectF> rects = timeLabelRects();
        painter->setFont(m_valueAxis->labelsFont());
        painter->setPen(m_valueAxis->labelsBrush().color());
        for (std::size_t k = 0; k < m_timeTicks.size() && k < rects.size(); ++k)
            painter->drawText(rects[k], Qt::AlignCenter, m_timeTicks[k].label);
        if (!m_timeTitle.isEmpty() && rects.size() > m_timeTicks.size()) {
            painter->setFont(m_valueAxis->titleFont());
            painter->setPen(m_valueAxis->titleBrush().color());
            painter->drawText(rects.back(), Qt::AlignCenter, m_timeTitle);
        }
    }
    painter->restore();
}

void SignalChart::setMarkers(std::vector<Marker> markers)
{
    m_markers = std::move(markers);
    viewport()->update();
}

void SignalChart::drawForeground(QPainter* painter, const QRectF& rect)
{
    LayeredChartView::drawForeground(painter, rect);
    if (m_paintedVersion != m_curvesVersion) {
        m_paintedVersion = m_curvesVersion;
        ++m_frames;
    }
    const QRectF area = chart()->plotArea();
    // The frozen runs first (under the time grid, as Qt Charts' series were).
    m_frozen.paint(*painter, {m_t0, m_t1, m_valueAxis->min(), m_valueAxis->max(), area},
                   painter->device()->devicePixelRatioF(), renderingToFile());
    drawTimeAxis(painter, area);
    painter->save();
    painter->setClipRect(area);
    painter->setPen(Qt::NoPen);
    // Bands: full height (stuck) or a strip at the top or bottom (stops, cavitation). Full-height
    // bands go through a one-pixel-high image stretched over the plot: Qt's raster engine farms
    // every tall translucent rectangle out to its thread pool, which costs far more than the fill.
    const double strip = style::bandStripHeight(1.0, area.height());
    const int width = std::max(1, static_cast<int>(std::ceil(area.width())));
    for (const Band& band : m_bands) {
        QImage row;
        if (band.place == Band::Place::Full) {
            row = QImage(width, 1, QImage::Format_ARGB32_Premultiplied);
            row.fill(Qt::transparent);
        }
        painter->setBrush(band.color);
        for (std::size_t k = 0; k < band.intervals.size(); ++k) {
            const Interval& iv = band.intervals[k];
            QColor color = band.color;
            if (k < band.weights.size())
                color.setAlphaF(color.alphaF() * band.weights[k]);
            const double x0 = xAt(iv.from);
            const double x1 = std::max(xAt(iv.to), x0 + 1.5);
            if (x1 < area.left() || x0 > area.right())
                continue;
            if (band.place == Band::Place::Full) {
                const int c0 = std::clamp(static_cast<int>(std::floor(x0 - area.left())), 0, width - 1);
                const int c1 = std::clamp(static_cast<int>(std::ceil(x1 - area.left())), c0 + 1, width);
                const QRgb rgba = color.rgba();
                const QRgb premultiplied = qPremultiply(rgba);
                auto* pixels = reinterpret_cast<QRgb*>(row.scanLine(0));
                for (int c = c0; c < c1; ++c)
                    if (qAlpha(pixels[c]) < qAlpha(premultiplied))
                        pixels[c] = premultiplied;
                continue;
            }
            painter->setBrush(color);
            QRectF r(x0, area.top(), x1 - x0, area.height());
            if (band.place == Band::Place::Top) {
                r.setHeight(strip);
            } else if (band.place == Band::Place::Lane) {
                const double lane = style::laneHeight(1.0, area.height(), static_cast<std::size_t>(band.lanes));
                r = QRectF(x0, area.top() + strip + band.lane * lane, x1 - x0, lane);
            } else {
                r.setTop(area.bottom() - strip);
            }
            painter->drawRect(r);
        }
        if (band.place == Band::Place::Full)
            painter->drawImage(QRectF(area.left(), area.top(), width, area.height()), row);
    }
    drawCurves(painter, area);
    // The event marks, on the time axis of the plot that labels it.
    if (m_timeLabels) {
        painter->setPen(Qt::NoPen);
        // One mark per pixel column and colour: a fast stick-slip puts thousands of events into a
        // window, and marks closer than a pixel look the same as one.
        std::vector<std::pair<QRgb, int>> lastColumn; // per colour, the column of its last mark
        for (const Marker& m : m_markers) {
            const double x = xAt(m.t);
            if (x < area.left() || x > area.right())
                continue;
            const QRgb rgb = m.color.rgba();
            const int column = static_cast<int>(std::floor(x));
            auto last =
                std::find_if(lastColumn.begin(), lastColumn.end(), [rgb](const auto& c) { return c.first == rgb; });
            if (last == lastColumn.end())
                lastColumn.emplace_back(rgb, column);
            else if (last->second == column)
                continue;
            else
                last->second = column;
            painter->setBrush(m.color);
            painter->drawPolygon(QPolygonF(
                {QPointF(x - 3.5, area.bottom()), QPointF(x + 3.5, area.bottom()), QPointF(x, area.bottom() - 6)}));
        }
    }
    // The title of a low plot, upright in its top left corner on a light backing.
    double legendLeft = area.left() + 2;
    const double row = std::max(18.0, painter->fontMetrics().height() + 4.0);
    if (m_titleInPlot) {
        const double w = painter->fontMetrics().horizontalAdvance(m_valueTitle) + 10;
        painter->setPen(Qt::NoPen);
        painter->setBrush(QColor(255, 255, 255, 210));
        painter->drawRect(QRectF(legendLeft, area.top() + 2, w, row));
        painter->setPen(QColor(40, 40, 40));
        painter->drawText(QRectF(legendLeft + 5, area.top() + 2, w, row), Qt::AlignLeft | Qt::AlignVCenter,
                          m_valueTitle);
        legendLeft += w + 4;
    }
    // The legend of overlaid series, beside it on the same backing.
    if (std::any_of(m_curves.begin(), m_curves.end(), [](const Curve& c) { return !c.name.isEmpty(); }) &&
        m_curves.size() > 1) {
        double legendWidth = 8;
        for (const Curve& series : m_curves)
            if (!series.name.isEmpty())
                legendWidth += 22 + painter->fontMetrics().horizontalAdvance(series.name) + 16;
        painter->setPen(Qt::NoPen);
        painter->setBrush(QColor(255, 255, 255, 210));
        painter->drawRect(QRectF(legendLeft, area.top() + 2, legendWidth, row));
        double x = legendLeft + 4;
        const double y = area.top() + 2 + row / 2;
        for (const Curve& series : m_curves) {
            if (series.name.isEmpty())
                continue; // drawn, not in the legend (the second of two threshold lines)
            painter->setPen(QPen(series.color, 2));
            painter->drawLine(QPointF(x, y), QPointF(x + 18, y));
            painter->setPen(QColor(40, 40, 40));
            const QRectF text(x + 22, y - row / 2, 120 * m_fontScale, row);
            painter->drawText(text, Qt::AlignLeft | Qt::AlignVCenter, series.name);
            x += 22 + painter->fontMetrics().horizontalAdvance(series.name) + 16;
        }
    }
    // The marks and the cursor.
    painter->setPen(QPen(style::markColor, 1.5, Qt::DashLine));
    for (double t : m_markTimes)
        if (const double x = xAt(t); x >= area.left() && x <= area.right())
            painter->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    if (std::isfinite(m_cursorTime)) {
        const double x = xAt(m_cursorTime);
        painter->setPen(QPen(QColor(40, 40, 40), 1, Qt::DashLine));
        painter->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    }
    painter->restore();
}

void SignalChart::setFontScale(double scale)
{
    if (scale == m_fontScale)
        return;
    if (m_fontScale == 1.0) {
        m_labelsFont = m_valueAxis->labelsFont();
        m_titleFont = m_valueAxis->titleFont();
    }
    m_fontScale = scale;
    QFont labels = m_labelsFont, title = m_titleFont;
    labels.setPointSizeF(m_labelsFont.pointSizeF() * scale);
    title.setPointSizeF(m_titleFont.pointSizeF() * scale);
    for (QValueAxis* axis : {m_valueAxis, m_timeAxis}) {
        axis->setLabelsFont(labels);
        axis->setTitleFont(title);
    }
    QFont own = font();
    own.setPointSizeF(QFont().pointSizeF() * scale);
    setFont(own); // the in-plot title and the legend
    layoutPlotArea();
    viewport()->update();
}

void SignalChart::setMarkTimes(std::vector<double> times)
{
    if (times == m_markTimes)
        return;
    m_markTimes = std::move(times);
    viewport()->update();
}

void SignalChart::mouseMoveEvent(QMouseEvent* event)
{
    const QRectF area = chart()->plotArea();
    const QPointF pos = event->position();
    if (pos.x() >= area.left() && pos.x() <= area.right()) {
        m_mouseX = pos.x();
        emit cursorMoved(timeAt(pos.x()));
    } else {
        m_mouseX = std::nan("");
        emit cursorLeft();
    }
    LayeredChartView::mouseMoveEvent(event);
}

double SignalChart::hoverTime() const
{
    return std::isfinite(m_mouseX) ? timeAt(m_mouseX) : std::nan("");
}

void SignalChart::leaveEvent(QEvent* event)
{
    m_mouseX = std::nan("");
    emit cursorLeft();
    LayeredChartView::leaveEvent(event);
}

} // namespace hsui
