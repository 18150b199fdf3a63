// An x-y plot with line and marker series (see xychart.hpp).
#include "plot/xychart.hpp"

#include "plot/axisticks.hpp"

#include <QChart>
#include <QFont>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLegendMarker>
#include <QPainter>
#include <QStringList>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace hsui {

XYChart::XYChart(QWidget* parent) : LayeredChartView(parent)
{
    auto* chart = new QChart();
    chart->setMargins(QMargins(4, 4, 8, 4));
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    chart->setBackgroundRoundness(0);
    chart->legend()->setAlignment(Qt::AlignTop);
    chart->legend()->setVisible(false);
    QFont small = chart->legend()->font();
    small.setPointSizeF(small.pointSizeF() * 0.85);
    chart->legend()->setFont(small);
    m_x = new QValueAxis(chart);
    m_y = new QValueAxis(chart);
    for (QValueAxis* axis : {m_x, m_y}) {
        setAxisTicks(chart, axis, -1.0, 1.0, 4);
        QFont title = axis->titleFont();
        title.setPointSizeF(title.pointSizeF() * 0.85);
        title.setBold(false);
        axis->setTitleFont(title);
    }
    chart->addAxis(m_x, Qt::AlignBottom);
    chart->addAxis(m_y, Qt::AlignLeft);
    setChart(chart);
    watchChart();
    watchAxis(m_x);
    watchAxis(m_y);
    setRenderHint(QPainter::Antialiasing, true);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setMinimumSize(160, 120);
}

int XYChart::addLine(const QString& name, const QColor& color, double width, Qt::PenStyle style)
{
    m_curves.push_back({name, color, false, width, style, {}});
    return static_cast<int>(m_curves.size()) - 1;
}

int XYChart::addMarkers(const QString& name, const QColor& color, double size)
{
    m_curves.push_back({name, color, true, size, Qt::SolidLine, {}});
    return static_cast<int>(m_curves.size()) - 1;
}

void XYChart::replace(int index, const QList<QPointF>& points)
{
    if (index < 0 || static_cast<std::size_t>(index) >= m_curves.size())
        return;
    m_curves[static_cast<std::size_t>(index)].points = points;
    viewport()->update();
}

QList<QPointF> XYChart::points(int index) const
{
    if (index < 0 || static_cast<std::size_t>(index) >= m_curves.size())
        return {};
    return m_curves[static_cast<std::size_t>(index)].points;
}

QPointF XYChart::mapToView(QPointF value) const
{
    const QRectF area = chart()->plotArea();
    const double sx = area.width() / std::max(1e-300, m_x->max() - m_x->min());
    const double sy = area.height() / std::max(1e-300, m_y->max() - m_y->min());
    return {area.left() + (value.x() - m_x->min()) * sx, area.top() + (m_y->max() - value.y()) * sy};
}

void XYChart::drawLine(QPainter* painter, const QList<QPointF>& points, const QPen& pen, double cell)
{
    painter->setPen(pen);
    painter->setBrush(Qt::NoBrush);
    if (cell <= 0) {
        m_run.resize(points.size());
        for (qsizetype i = 0; i < points.size(); ++i)
            m_run[i] = mapToView(points[i]);
        painter->drawPolyline(m_run);
        m_segmentsDrawn += static_cast<int>(std::max<qsizetype>(0, points.size() - 1));
        return;
    }
    // Each pair of neighbouring cells is stroked once; runs of new segments are one polyline.
    const QRectF area = chart()->plotArea();
    const auto cellOf = [&](QPointF p) {
        const auto cx = static_cast<std::uint64_t>(std::clamp((p.x() - area.left()) / cell + 1024.0, 0.0, 65535.0));
        const auto cy = static_cast<std::uint64_t>(std::clamp((p.y() - area.top()) / cell + 1024.0, 0.0, 65535.0));
        return (cx << 16) | cy;
    };
    std::unordered_set<std::uint64_t> drawn;
    m_run.clear();
    std::uint64_t last = 0;
    QPointF previous;
    bool have = false;
    const auto flush = [&] {
        if (m_run.size() >= 2) {
            painter->drawPolyline(m_run);
            m_segmentsDrawn += static_cast<int>(m_run.size() - 1);
        }
        m_run.clear();
    };
    for (const QPointF& value : points) {
        const QPointF p = mapToView(value);
        const std::uint64_t c = cellOf(p);
        if (have && c == last)
            continue; // within the cell of the previous point
        if (have) {
            const std::uint64_t key = c < last ? (c << 32) | last : (last << 32) | c;
            if (drawn.insert(key).second) {
                if (m_run.isEmpty())
                    m_run.append(previous);
                m_run.append(p);
            } else {
                flush(); // drawn before: a new run may start at p
            }
        }
        previous = p;
        last = c;
        have = true;
    }
    flush();
}

void XYChart::drawForeground(QPainter* painter, const QRectF& rect)
{
    LayeredChartView::drawForeground(painter, rect);
    m_segmentsDrawn = 0;
    const QRectF area = chart()->plotArea();
    if (!(m_x->max() > m_x->min()) || !(m_y->max() > m_y->min()))
        return;
    painter->save();
    painter->setClipRect(area.adjusted(-1, -1, 1, 1));
    painter->setRenderHint(QPainter::Antialiasing, true);
    for (const Curve& c : m_curves) {
        if (c.points.isEmpty())
            continue;
        if (c.markers) {
            painter->setPen(QPen(c.color.darker(140), 1.0));
            painter->setBrush(c.color);
            const double r = 0.5 * c.size;
            for (const QPointF& value : c.points)
                painter->drawEllipse(mapToView(value), r, r);
            continue;
        }
        if (c.points.size() < 2)
            continue;
        if (c.size > 1.5) {
            drawLine(painter, c.points, QPen(c.color, c.size, c.style, Qt::RoundCap, Qt::RoundJoin), 0.5 * c.size);
        } else {
            QPen pen(c.color, 1.0, c.style, Qt::RoundCap, Qt::RoundJoin);
            pen.setCosmetic(true);
            drawLine(painter, c.points, pen, 0.0);
        }
    }
    painter->restore();
}

void XYChart::setAxisTitles(const QString& x, const QString& y)
{
    m_x->setTitleText(x);
    m_y->setTitleText(y);
    markSceneStale();
}

void XYChart::fitAxis(QValueAxis* axis, Range range, bool symmetric)
{
    if (!range.valid || !std::isfinite(range.min) || !std::isfinite(range.max))
        return;
    if (symmetric) {
        const double m = std::max(std::abs(range.min), std::abs(range.max));
        range = {-m, m, true};
    }
    double span = range.max - range.min;
    if (span <= 1e-12 * std::max(1.0, std::abs(range.max)))
        span = std::max(1.0, std::abs(range.max) * 0.2); // one unit around a point at rest, not +-0.0005
    const double mid = 0.5 * (range.min + range.max);
    const double lo = std::min(range.min, mid - 0.5 * span) - 0.08 * span;
    const double hi = std::max(range.max, mid + 0.5 * span) + 0.08 * span;
    // Grow at once; shrink only when the data use less than half of the axis (no jitter).
    const double curLo = axis->min(), curHi = axis->max();
    const bool outside = lo < curLo || hi > curHi;
    const bool tooLoose = (hi - lo) < 0.5 * (curHi - curLo);
    if (!outside && !tooLoose)
        return;
    // Labels ("-2000", "0.15") need about 60 px across and 30 px up the axis.
    const QSizeF size = plotSize();
    if (axis == m_x) {
        double left = lo, right = hi;
        const double every = fitHorizontalLabels(left, right, ticksForLength(size.width(), 60, 5), size.width(),
                                                 QFontMetricsF(axis->labelsFont()));
        setAxisTicksEvery(chart(), axis, left, right, every);
    } else {
        setAxisTicks(chart(), axis, lo, hi, ticksForLength(size.height(), 30, 5));
    }
}

void XYChart::fit(Range x, Range y, bool symmetricX, bool symmetricY)
{
    fitAxis(m_x, x, symmetricX);
    fitAxis(m_y, y, symmetricY);
}

double XYChart::xMin() const
{
    return m_x->min();
}
double XYChart::xMax() const
{
    return m_x->max();
}
double XYChart::yMin() const
{
    return m_y->min();
}
double XYChart::yMax() const
{
    return m_y->max();
}

void XYChart::resizeEvent(QResizeEvent* event)
{
    LayeredChartView::resizeEvent(event);
    const QSizeF size = plotSize();
    double left = m_x->min(), right = m_x->max();
    const double every = fitHorizontalLabels(left, right, ticksForLength(size.width(), 60, 5), size.width(),
                                             QFontMetricsF(m_x->labelsFont()));
    setAxisTicksEvery(chart(), m_x, left, right, every);
    setAxisTicks(chart(), m_y, m_y->min(), m_y->max(), ticksForLength(size.height(), 30, 5));
}

QString XYChart::legendHtml() const
{
    QStringList items;
    for (const Curve& c : m_curves)
        if (!c.name.isEmpty())
            items << QStringLiteral("<span style='color:%1'>&#9632;</span>&nbsp;%2")
                         .arg(c.color.name(), c.name.toHtmlEscaped());
    return items.join(QStringLiteral(" &nbsp; "));
}

QSizeF XYChart::plotSize() const
{
    const QRectF area = chart()->plotArea();
    return {std::max(1.0, area.width()), std::max(1.0, area.height())};
}

} // namespace hsui
