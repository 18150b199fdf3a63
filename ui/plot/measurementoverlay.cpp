// A measured record in the live plots, with its residuals on demand (see measurementoverlay.hpp).
#include "plot/measurementoverlay.hpp"

#include "figurestyle.hpp"
#include "plot/signalchart.hpp"
#include "units/displayunits.hpp"

#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>

#include <algorithm>

namespace hsui {

namespace {

// The measured signal a plot shows (plots: v, y, p1, p2; hs::Measured: y, v, p1, p2).
std::size_t measuredIndex(int plot)
{
    return static_cast<std::size_t>(*hs::findMeasured(style::plottedKeys[static_cast<std::size_t>(plot)]));
}

void attachTo(QChart* chart, QAbstractSeries* series)
{
    if (series->chart() == chart)
        return;
    if (series->chart())
        series->chart()->removeSeries(series);
    chart->addSeries(series);
    for (QAbstractAxis* axis : chart->axes())
        series->attachAxis(axis);
    for (QLegendMarker* marker : chart->legend()->markers(series))
        marker->setVisible(false);
}

void widen(Range& total, const Range& r)
{
    if (r.valid)
        total = total.valid ? Range{std::min(total.min, r.min), std::max(total.max, r.max), true} : r;
}

} // namespace

const QColor& MeasurementOverlay::color()
{
    // Near black with a touch of magenta: apart from the four signal colours and the family's.
    static const QColor c(150, 20, 120);
    return c;
}

MeasurementOverlay::MeasurementOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : StaticLayer(plots, units, parent)
{
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        auto* markers = new QScatterSeries;
        markers->setName(tr("measured"));
        markers->setMarkerShape(QScatterSeries::MarkerShapeCircle);
        markers->setMarkerSize(4.0);
        QColor fill = color();
        fill.setAlpha(170);
        markers->setColor(fill);
        markers->setBorderColor(Qt::transparent);
        m_markers[static_cast<std::size_t>(i)] = markers;
        auto* residual = new QLineSeries;
        residual->setName(tr("residual"));
        QPen pen(color());
        pen.setWidthF(1.0);
        pen.setCosmetic(true);
        residual->setPen(pen);
        m_residualLines[static_cast<std::size_t>(i)] = residual;
    }
    attachAll(false);
}

MeasurementOverlay::~MeasurementOverlay()
{
    // Series whose chart has gone went with it; the others are taken out and deleted here.
    const auto release = [](QAbstractSeries* s) {
        if (!s)
            return;
        if (s->chart())
            s->chart()->removeSeries(s);
        delete s;
    };
    for (std::size_t i = 0; i < m_markers.size(); ++i) {
        release(m_markers[i].data());
        release(m_residualLines[i].data());
    }
}

QPen MeasurementOverlay::pen(std::size_t, int, bool) const
{
    return QPen(color());
}

void MeasurementOverlay::setMeasurement(std::shared_ptr<const hs::Measurement> measurement)
{
    m_measurement = std::move(measurement);
    m_residuals = nullptr;
    markDirty();
    plots().refreshLegend();
}

void MeasurementOverlay::setResiduals(const std::array<std::vector<double>, hs::measuredCount>* residuals)
{
    m_residuals = residuals;
    if (m_showResiduals)
        markDirty();
}

void MeasurementOverlay::setShowResiduals(bool on)
{
    m_showResiduals = on;
    markDirty();
}

QString MeasurementOverlay::legendHtml() const
{
    if (!m_measurement)
        return {};
    QString html =
        QStringLiteral("<span style='color:%1'><b>&#9679;&#9679;</b></span>&nbsp;").arg(color().name()) +
        tr("measured (%1)")
            .arg(QString::fromStdString(m_measurement->source).section(QLatin1Char('/'), -1).toHtmlEscaped());
    if (m_showResiduals)
        html += QStringLiteral(" <span style='color:%1'><b>&#9472;&#9472;</b></span>&nbsp;").arg(color().name()) +
                tr("residual (model - measured)");
    return html + QStringLiteral(" &nbsp; ");
}

void MeasurementOverlay::attachAll(bool overlayPressures)
{
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        QChart* chart = plots().chart(PlotPanel::plotShowing(i, overlayPressures))->chart();
        attachTo(chart, m_markers[static_cast<std::size_t>(i)]);
        attachTo(chart, m_residualLines[static_cast<std::size_t>(i)]);
    }
}

void MeasurementOverlay::update(double t0, double t1, int columns, bool overlayPressures)
{
    if (!needsRedraw(t0, t1, columns, overlayPressures))
        return;
    const auto& factors = this->factors();
    attachAll(overlayPressures);

    m_ranges = {};
    QList<QPointF> points;
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const std::size_t signal = measuredIndex(i);
        const int shown = PlotPanel::plotShowing(i, overlayPressures);
        Range range;
        points.clear();
        if (m_measurement && m_measurement->has(static_cast<hs::Measured>(signal)))
            digestRecord(m_measurement->t, m_measurement->values[signal], t0, t1, columns, factors[0], factors[k + 1],
                         points, range);
        m_markers[k]->replace(points);
        widen(m_ranges[static_cast<std::size_t>(shown)], range);
        points.clear();
        if (m_measurement && m_showResiduals && m_residuals && (*m_residuals)[signal].size() == m_measurement->size())
            digestRecord(m_measurement->t, (*m_residuals)[signal], t0, t1, columns, factors[0], factors[k + 1], points,
                         range);
        m_residualLines[k]->replace(points);
        widen(m_ranges[static_cast<std::size_t>(shown)], range);
    }
}

Range MeasurementOverlay::extendRange(int plot, Range live) const
{
    widen(live, m_ranges[static_cast<std::size_t>(plot)]);
    return live;
}

QList<QPointF> MeasurementOverlay::measuredPoints(int plot) const
{
    return m_markers.at(static_cast<std::size_t>(plot))->points();
}

QList<QPointF> MeasurementOverlay::residualPoints(int plot) const
{
    return m_residualLines.at(static_cast<std::size_t>(plot))->points();
}

} // namespace hsui
