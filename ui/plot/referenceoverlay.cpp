// A pinned reference run drawn under the live curves (see referenceoverlay.hpp).
#include "referenceoverlay.hpp"

#include "displayunits.hpp"
#include "figurestyle.hpp"
#include "plotpanel.hpp"
#include "signalchart.hpp"

#include <QChart>
#include <QFont>
#include <QGraphicsSimpleTextItem>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPen>

#include <algorithm>

namespace hsui {

namespace {
// Light, thin and dashed: the signal's own colour, mostly transparent.
QPen referencePen(int plot)
{
    QColor color = style::signalColors[static_cast<std::size_t>(plot)];
    color.setAlpha(120);
    QPen pen(color);
    pen.setWidthF(1.4);
    pen.setCosmetic(true);
    pen.setStyle(Qt::DashLine);
    return pen;
}

// Add a series to a chart on its axes, without a legend entry.
void attach(QChart* chart, QLineSeries* series)
{
    chart->addSeries(series);
    for (QAbstractAxis* axis : chart->axes())
        series->attachAxis(axis);
    for (QLegendMarker* marker : chart->legend()->markers(series))
        marker->setVisible(false);
}

// Qt Charts draws series in the order they were added and has no z order for them: take the
// chart's other series off and put them back, so that they are drawn over `below`.
void raiseAllBut(QChart* chart, QLineSeries* below)
{
    const QList<QAbstractSeries*> all = chart->series();
    for (QAbstractSeries* series : all) {
        if (series == below)
            continue;
        const QList<QAbstractAxis*> axes = series->attachedAxes();
        const QList<QLegendMarker*> markers = chart->legend()->markers(series);
        const bool inLegend = !markers.isEmpty() && markers.front()->isVisible();
        chart->removeSeries(series);
        chart->addSeries(series);
        for (QAbstractAxis* axis : axes)
            series->attachAxis(axis);
        for (QLegendMarker* marker : chart->legend()->markers(series))
            marker->setVisible(inLegend);
    }
}
} // namespace

ReferenceOverlay::ReferenceOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : QObject(parent), m_plots(plots), m_units(units)
{
    for (const char* key : style::plottedKeys) {
        const hs::SignalSpec* spec = hs::findSignal(key);
        m_request.values.push_back(spec->read);
        m_request.yFactors.push_back(1.0);
    }
    connect(m_plots.chart(0)->chart(), &QChart::plotAreaChanged, this, &ReferenceOverlay::placeLegend);
}

ReferenceOverlay::~ReferenceOverlay() = default;

void ReferenceOverlay::removeSeries()
{
    for (QLineSeries*& series : m_series) {
        if (series && series->chart())
            series->chart()->removeSeries(series);
        delete series;
        series = nullptr;
    }
    delete m_legend;
    m_legend = nullptr;
}

void ReferenceOverlay::clear()
{
    removeSeries();
    m_history.reset();
    m_label.clear();
    m_ranges = {};
    m_dirty = true;
}

void ReferenceOverlay::pin(const History& history, const QString& label)
{
    clear();
    // The snapshot: a copy of the samples in time order, sized to them.
    auto copy = std::make_unique<History>(std::max<std::size_t>(1, history.size()));
    for (const auto& segment : history.segments(0, history.size()))
        copy->append(segment);
    m_history = std::move(copy);

    // One series per plot, under the live curves.
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        QChart* chart = m_plots.chart(i)->chart();
        auto* series = new QLineSeries(chart);
        series->setPen(referencePen(i));
        attach(chart, series);
        raiseAllBut(chart, series);
        m_series[static_cast<std::size_t>(i)] = series;
    }
    // The legend entry, in the top plot's corner.
    QChart* top = m_plots.chart(0)->chart();
    m_legend = new QGraphicsSimpleTextItem(top);
    m_legend->setBrush(style::textColor);
    m_legend->setZValue(100);
    setLabel(label);
    m_dirty = true;
}

void ReferenceOverlay::setLabel(const QString& label)
{
    m_label = label;
    if (!m_legend)
        return;
    m_legend->setText(QStringLiteral("- - - reference (%1)").arg(label));
    placeLegend();
}

void ReferenceOverlay::placeLegend()
{
    if (!m_legend)
        return;
    const QRectF area = m_plots.chart(0)->chart()->plotArea();
    const QRectF box = m_legend->boundingRect();
    m_legend->setPos(area.right() - box.width() - 6, area.top() + 2);
}

QList<QPointF> ReferenceOverlay::points(int plot) const
{
    const QLineSeries* s = m_series[static_cast<std::size_t>(plot)];
    return s ? s->points() : QList<QPointF>{};
}

void ReferenceOverlay::update(double t0, double t1, int columns, bool overlayPressures)
{
    if (!m_history)
        return;
    const double tf = m_units.timeFactor();
    std::array<double, 5> factors{tf};
    for (std::size_t k = 0; k < style::plottedKeys.size(); ++k)
        factors[k + 1] = m_units.factor(*hs::findSignal(style::plottedKeys[k]));
    if (!m_dirty && t0 == m_t0 && t1 == m_t1 && columns == m_columns && factors == m_factors &&
        overlayPressures == m_overlay)
        return;
    m_t0 = t0;
    m_t1 = t1;
    m_columns = columns;
    m_factors = factors;
    m_overlay = overlayPressures;
    m_dirty = false;

    // Decimate the window of the snapshot, all four signals in one pass.
    m_request.t0 = t0;
    m_request.t1 = t1;
    m_request.columns = columns;
    m_request.xFactor = tf;
    for (std::size_t k = 0; k < style::plottedKeys.size(); ++k)
        m_request.yFactors[k] = factors[k + 1];
    const auto [first, last] = m_history->spanning(t0, t1);
    digest(*m_history, first, last, m_request, m_digest);
    m_ranges = {};
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        const auto k = static_cast<std::size_t>(i);
        m_series[k]->replace(m_digest.points[k]);
        const Range r = m_digest.ranges[k];
        // With the pressures overlaid, P2 shares the third plot's range.
        Range& total = m_ranges[overlayPressures && i == 3 ? 2 : k];
        if (r.valid)
            total = total.valid ? Range{std::min(total.min, r.min), std::max(total.max, r.max), true} : r;
    }
    // In overlay mode the P2 reference moves into the third plot.
    QLineSeries* p2 = m_series[3];
    QChart* wanted = m_plots.chart(overlayPressures ? 2 : 3)->chart();
    if (p2->chart() != wanted) {
        p2->chart()->removeSeries(p2);
        attach(wanted, p2);
        raiseAllBut(wanted, p2);
    }
}

Range ReferenceOverlay::extendRange(int plot, Range live) const
{
    if (!m_history)
        return live;
    const Range r = m_ranges[static_cast<std::size_t>(plot)];
    if (!r.valid)
        return live;
    if (!live.valid)
        return r;
    return {std::min(live.min, r.min), std::max(live.max, r.max), true};
}

} // namespace hsui
