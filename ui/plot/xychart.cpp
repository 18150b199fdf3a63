// An x-y plot with line and marker series (see xychart.hpp).
#include "plot/xychart.hpp"

#include "plot/axisticks.hpp"

#include <QChart>
#include <QFont>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QStringList>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace hsui {

XYChart::XYChart(QWidget* parent) : QChartView(parent)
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
        setAxisTicks(axis, -1.0, 1.0, 4);
        QFont title = axis->titleFont();
        title.setPointSizeF(title.pointSizeF() * 0.85);
        title.setBold(false);
        axis->setTitleFont(title);
    }
    chart->addAxis(m_x, Qt::AlignBottom);
    chart->addAxis(m_y, Qt::AlignLeft);
    setChart(chart);
    // Few points per series: antialiased curves cost little here.
    setRenderHint(QPainter::Antialiasing, true);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setMinimumSize(160, 120);
}

int XYChart::adopt(QXYSeries* series)
{
    chart()->addSeries(series);
    series->attachAxis(m_x);
    series->attachAxis(m_y);
    m_series.append(series);
    return static_cast<int>(m_series.size()) - 1;
}

int XYChart::addLine(const QString& name, const QColor& color, double width, Qt::PenStyle style)
{
    auto* series = new QLineSeries(chart());
    series->setName(name);
    QPen pen(color, width, style, Qt::RoundCap, Qt::RoundJoin);
    series->setPen(pen);
    return adopt(series);
}

int XYChart::addMarkers(const QString& name, const QColor& color, double size)
{
    auto* series = new QScatterSeries(chart());
    series->setName(name);
    series->setMarkerShape(QScatterSeries::MarkerShapeCircle);
    series->setMarkerSize(size);
    series->setColor(color);
    series->setBorderColor(color.darker(140));
    return adopt(series);
}

void XYChart::replace(int index, const QList<QPointF>& points)
{
    if (QXYSeries* series = m_series.value(index))
        series->replace(points);
}

QList<QPointF> XYChart::points(int index) const
{
    if (const QXYSeries* series = m_series.value(index))
        return series->points();
    return {};
}

void XYChart::setAxisTitles(const QString& x, const QString& y)
{
    m_x->setTitleText(x);
    m_y->setTitleText(y);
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
    const bool horizontal = axis == m_x;
    setAxisTicks(axis, lo, hi, horizontal ? ticksForLength(size.width(), 60, 5) : ticksForLength(size.height(), 30, 5));
}

void XYChart::fit(Range x, Range y, bool symmetricX, bool symmetricY)
{
    fitAxis(m_x, x, symmetricX);
    fitAxis(m_y, y, symmetricY);
}

double XYChart::xMin() const { return m_x->min(); }
double XYChart::xMax() const { return m_x->max(); }
double XYChart::yMin() const { return m_y->min(); }
double XYChart::yMax() const { return m_y->max(); }

void XYChart::resizeEvent(QResizeEvent* event)
{
    QChartView::resizeEvent(event);
    const QSizeF size = plotSize();
    setAxisTicks(m_x, m_x->min(), m_x->max(), ticksForLength(size.width(), 60, 5));
    setAxisTicks(m_y, m_y->min(), m_y->max(), ticksForLength(size.height(), 30, 5));
}

QString XYChart::legendHtml() const
{
    QStringList items;
    for (const QXYSeries* series : m_series)
        if (!series->name().isEmpty()) {
            const QColor c = series->type() == QAbstractSeries::SeriesTypeScatter ? series->color() : series->pen().color();
            items << QStringLiteral("<span style='color:%1'>&#9632;</span>&nbsp;%2").arg(c.name(), series->name().toHtmlEscaped());
        }
    return items.join(QStringLiteral(" &nbsp; "));
}

QSizeF XYChart::plotSize() const
{
    const QRectF area = chart()->plotArea();
    return {std::max(1.0, area.width()), std::max(1.0, area.height())};
}

} // namespace hsui
