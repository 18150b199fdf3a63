// The four live plots (see plotpanel.hpp).
#include "plot/plotpanel.hpp"

#include "sim/eventlog.hpp"

#include "io/exporter.hpp"
#include "plot/historydigest.hpp"
#include "plot/windowdigest.hpp"
#include "units/displayunits.hpp"
#include "figurestyle.hpp"
#include "qtext.hpp"
#include "plot/staticlayer.hpp"
#include "plot/signalchart.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QTextDocument>
#include <QVBoxLayout>

#include <algorithm>

namespace hsui {

namespace {
// The plotted signals, their colours and the band colours: declared once in figurestyle.hpp, shared
// with the headless figures of hs_render.
using style::plottedKeys;
const auto& plotColors = style::signalColors;
const QColor& stuckColor = style::stuckColor;
const QColor& stopColor = style::stopColor;
const QColor& cavitationColor = style::cavitationColor;

// A colour as the legend's rich text writes it: rgb(r,g,b), or rgba(r,g,b,opacity) below 1.
QString cssColor(const QColor& c, double opacity = 1)
{
    const QString rgb = QStringLiteral("%1,%2,%3").arg(c.red()).arg(c.green()).arg(c.blue());
    return opacity < 1 ? QStringLiteral("rgba(%1,%2)").arg(rgb).arg(opacity) : QStringLiteral("rgb(%1)").arg(rgb);
}

bool isStuck(const hs::Sample& s)
{
    return s.stuck();
}
bool isAtStop(const hs::Sample& s)
{
    return s.atStop();
}
bool isCavitating1(const hs::Sample& s)
{
    return s.cavitating1;
}
bool isCavitating2(const hs::Sample& s)
{
    return s.cavitating2;
}

} // namespace

PlotPanel::PlotPanel(const DisplayUnits& units, QWidget* parent) : QWidget(parent), m_units(units)
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    // The key of the shadings, and a hint on the mouse that gives way (clipped) in a narrow window
    // and is left out of exported images (the screenOnly property, see exporter.hpp).
    auto* keyRow = new QHBoxLayout();
    keyRow->setContentsMargins(SignalChart::leftMargin, 2, SignalChart::rightMargin, 2);
    m_legend = new QLabel(this);
    m_legend->setWordWrap(true); // the family's members are listed here too
    keyRow->addWidget(m_legend, 1);
    m_hint = new QLabel(tr("wheel or right click on a plot: its value range"), this);
    m_hint->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    m_hint->setStyleSheet(QStringLiteral("color: #606060"));
    m_hint->setProperty(screenOnlyProperty, true);
    m_hint->setToolTip(tr("The mouse wheel zooms a plot's value axis; a right click sets autoscale or a fixed range"));
    keyRow->addWidget(m_hint);
    layout->addLayout(keyRow);
    for (int i = 0; i < plotCount; ++i) {
        auto* chart = new SignalChart(this);
        m_charts[static_cast<std::size_t>(i)] = chart;
        m_signals[static_cast<std::size_t>(i)] = hs::findSignal(plottedKeys[static_cast<std::size_t>(i)]);
        layout->addWidget(chart, 1);
        connect(chart, &SignalChart::cursorMoved, this,
                [this](double displayTime) { emit cursorMoved(displayTime / m_units.timeFactor()); });
        connect(chart, &SignalChart::cursorLeft, this, &PlotPanel::cursorLeft);
        connect(chart, &SignalChart::autoscaleToggled, this, [this] { emit autoscaleChanged(autoscale()); });
    }
    connect(&m_units, &DisplayUnits::changed, this, &PlotPanel::restyle);
    restyle();
}

QColor PlotPanel::liveColor(int plot) const
{
    return m_lanes > 0 ? style::liveOverFamilyColor : plotColors[static_cast<std::size_t>(plot)];
}

void PlotPanel::showLegend()
{
    // The band legend; over a family, its members, the live run and the lanes.
    QString members;
    for (const StaticLayer* layer : m_layers)
        if (layer)
            members += layer->legendHtml();
    const QString swatch = QStringLiteral("<span style='background-color:%1'>&nbsp;&nbsp;&nbsp;&nbsp;</span>");
    const QString stuck = m_lanes > 0
                              ? members +
                                    QStringLiteral("<span style='color:%1'><b>&#9644;&#9644;</b></span>")
                                        .arg(style::liveOverFamilyColor.name()) +
                                    tr(" live run (current parameters) &nbsp; <br>") +
                                    swatch.arg(style::familyColor(0, 2).name()) +
                                    tr(" stuck: one lane per member (top), the live run's last &nbsp; ")
                              : members + swatch.arg(cssColor(style::stuckShade(), 0.35)) + tr(" stuck &nbsp; ");
    // (The hint on the mouse is its own label, m_hint: left out of exported images.)
    const QString text = stuck + swatch.arg(cssColor(stopColor)) + tr(" end stop (top) &nbsp; ") +
                         swatch.arg(cssColor(cavitationColor)) + tr(" cavitation (bottom)");
    if (m_legend->text() != text) {
        m_legend->setText(text);
        fitHint();
    }
}

void PlotPanel::restyle()
{
    showLegend();
    for (int i = 0; i < plotCount; ++i) {
        const hs::SignalSpec* spec = m_signals[static_cast<std::size_t>(i)];
        SignalChart* chart = m_charts[static_cast<std::size_t>(i)];
        const bool overlaid = m_overlay && i == pressure1Plot;
        m_titles[static_cast<std::size_t>(i)] = overlaid
                                                    ? QStringLiteral("p1, p2 [%1]").arg(m_units.unit(*spec))
                                                    : QStringLiteral("%1 [%2]").arg(qs(spec->key), m_units.unit(*spec));
        chart->setValueTitle(m_titles[static_cast<std::size_t>(i)]);
        chart->setSeriesCount(overlaid ? 2 : 1);
        chart->setSeriesStyle(0, qs(spec->key), liveColor(i));
        if (overlaid)
            chart->setSeriesStyle(1, qs(m_signals[pressure2Plot]->key), liveColor(pressure2Plot));
        const bool bottom = m_only >= 0 ? i == m_only : i == plotShowing(plotCount - 1, m_overlay);
        chart->setTimeAxisVisible(bottom, QStringLiteral("t [%1]").arg(m_units.timeUnit()));
        // A unit switch changes every value: autoscale again from the data.
        chart->refitValues();
        chart->setVisible(m_only >= 0 ? i == m_only : !(m_overlay && i == pressure2Plot));
    }
}

void PlotPanel::setOnlyPlot(int index)
{
    m_only = index >= 0 && index < plotCount ? plotShowing(index, m_overlay) : -1;
    restyle();
}

void PlotPanel::setFontScale(double scale)
{
    // (The key above the plots takes the window's font.)
    for (SignalChart* chart : m_charts)
        chart->setFontScale(scale);
}

void PlotPanel::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    fitHint();
}

void PlotPanel::fitHint()
{
    // The hint only where the key keeps one line of its own (a family's key wraps: no hint).
    QTextDocument key;
    key.setDefaultFont(m_legend->font());
    key.setHtml(m_legend->text());
    const int room = width() - SignalChart::leftMargin - SignalChart::rightMargin;
    m_hint->setVisible(key.idealWidth() + m_hint->sizeHint().width() + 24 <= room);
}

void PlotPanel::setWindowLength(double length)
{
    m_window = std::max(length, 1e-6);
}

void PlotPanel::setOverlayPressures(bool on)
{
    m_overlay = on;
    restyle();
}

void PlotPanel::setAutoscale(bool on)
{
    for (SignalChart* chart : m_charts)
        chart->setAutoscale(on);
    emit autoscaleChanged(on);
}

bool PlotPanel::autoscale() const
{
    return std::all_of(m_charts.begin(), m_charts.end(), [](const SignalChart* c) { return c->autoscale(); });
}

QString PlotPanel::legendText() const
{
    return m_legend->text();
}

QString PlotPanel::valueTitle(int index) const
{
    return m_titles[static_cast<std::size_t>(index)];
}

QWidget* PlotPanel::plotViewport(int index) const
{
    return chart(index)->viewport();
}

QRect PlotPanel::plotArea(int index) const
{
    return chart(index)->plotAreaRect();
}

quint64 PlotPanel::paintCount() const
{
    return m_charts[0]->paintCount();
}

quint64 PlotPanel::framesPainted() const
{
    return m_charts[0]->framesPainted();
}

void PlotPanel::setMarkers(std::vector<Marker> markers)
{
    for (Marker& m : markers)
        m.t *= m_units.timeFactor();
    for (SignalChart* chart : m_charts)
        chart->setMarkers(markers);
}

void PlotPanel::setCursorTime(double t)
{
    m_cursorTime = t;
    for (SignalChart* chart : m_charts)
        chart->setCursorTime(t * m_units.timeFactor());
}

void PlotPanel::setMarkTimes(std::vector<double> times)
{
    m_markTimes = std::move(times);
    std::vector<double> shown = m_markTimes;
    for (double& t : shown)
        t *= m_units.timeFactor();
    for (SignalChart* chart : m_charts)
        chart->setMarkTimes(shown);
}

int PlotPanel::pointsInSeries(int index) const
{
    const auto i = static_cast<std::size_t>(index);
    return i < m_digest.points.size() ? static_cast<int>(m_digest.points[i].size()) : 0;
}

void PlotPanel::addLayer(StaticLayer* layer)
{
    m_layers.emplace_back(layer);
}

void PlotPanel::refresh(const History& history)
{
    // The window ends now, or at the end of a layer that holds it there (a family), and the live
    // run's look follows whether a family is on show.
    // A scrolling window moves in whole pixel columns (WindowDigest keeps its columns).
    const int columns = m_charts[0]->plotWidth();
    auto [t0, t1] = WindowDigest::window(history, m_window, columns);
    int lanes = 0;
    bool held = false;
    if (std::isfinite(m_windowEnd)) {
        t1 = m_windowEnd;
        t0 = t1 - m_window;
        held = true;
    }
    for (const StaticLayer* layer : m_layers)
        if (layer) {
            lanes += layer->lanes();
            if (layer->windowEnd() > 0) {
                t1 = layer->windowEnd();
                t0 = t1 - m_window;
                held = true;
            }
        }
    m_shown = {t0, t1};
    if (lanes != m_lanes) {
        m_lanes = lanes;
        restyle();
    } else if (m_lanes > 0) {
        showLegend();
    }
    const double tf = m_units.timeFactor();

    // The decimated signals and the flag shadings: of the new samples only while the window
    // scrolls, of the whole window when a layer holds it still.
    m_request.t0 = t0;
    m_request.t1 = t1;
    m_request.columns = columns;
    m_request.xFactor = tf;
    m_request.values.clear();
    m_request.yFactors.clear();
    for (const hs::SignalSpec* spec : m_signals) {
        m_request.values.push_back(spec->read);
        m_request.yFactors.push_back(m_units.factor(*spec));
    }
    m_request.flags = {isStuck, isAtStop, isCavitating1, isCavitating2};
    if (held) {
        const auto [first, last] = history.spanning(t0, t1);
        digest(history, first, last, m_request, m_digest);
    } else {
        m_windowDigest.update(history, m_window, m_request, m_digest);
    }
    for (StaticLayer* layer : m_layers)
        if (layer)
            layer->update(t0, t1, m_request.columns, m_overlay);
    // (The live run is painted in each chart's foreground, over a family's members.)

    auto band = [tf](Shading sh, const QColor& color, Band::Place place) {
        for (Interval& iv : sh.intervals) {
            iv.from *= tf;
            iv.to *= tf;
        }
        return Band{std::move(sh.intervals), std::move(sh.weights), color, place, 0, 1};
    };
    if (m_events && m_digest.shadings[0].runs)
        snapRuns(m_digest.shadings[0], m_events->stuckEdges(t0, t1), t0, t1);
    const Shading& stuck = m_digest.shadings[0];
    const Shading& stops = m_digest.shadings[1];
    const Shading& cav1 = m_digest.shadings[2];
    const Shading& cav2 = m_digest.shadings[3];

    for (int i = 0; i < plotCount; ++i) {
        const auto k = static_cast<std::size_t>(i);
        SignalChart* chart = m_charts[k];
        if (plotShowing(i, m_overlay) != i)
            continue;
        std::vector<Band> bands;
        for (const StaticLayer* layer : m_layers)
            if (layer)
                layer->addBands(i, tf, bands);
        if (m_lanes > 0) {
            QColor live = style::liveOverFamilyColor;
            live.setAlpha(style::laneAlpha);
            Band lane = band(stuck, live, Band::Place::Lane);
            lane.lane = m_lanes;
            lane.lanes = m_lanes + 1;
            bands.push_back(std::move(lane));
        } else {
            bands.push_back(band(stuck, stuckColor, Band::Place::Full));
        }
        bands.push_back(band(stops, stopColor, Band::Place::Top));
        Range range = m_digest.ranges[k];
        if (i == pressure1Plot) {
            bands.push_back(band(cav1, cavitationColor, Band::Place::Bottom));
            if (m_overlay) {
                bands.push_back(band(cav2, cavitationColor, Band::Place::Bottom));
                const Range r2 = m_digest.ranges[pressure2Plot];
                if (r2.valid && range.valid)
                    range = {std::min(range.min, r2.min), std::max(range.max, r2.max), true};
            }
        }
        if (i == pressure2Plot)
            bands.push_back(band(cav2, cavitationColor, Band::Place::Bottom));
        chart->setTimeRange(t0 * tf, t1 * tf);
        chart->replaceSeries(0, m_digest.points[k]);
        if (m_overlay && i == pressure1Plot)
            chart->replaceSeries(1, m_digest.points[pressure2Plot]);
        for (const StaticLayer* layer : m_layers)
            if (layer)
                range = layer->extendRange(i, range);
        chart->fitValues(range);
        chart->setBands(std::move(bands));
    }
    // The window moved under a still mouse: the cursor is the time now under it.
    for (const SignalChart* chart : m_charts)
        if (const double t = chart->hoverTime(); std::isfinite(t) && chart->isVisible()) {
            emit cursorMoved(t / tf);
            break;
        }
}

} // namespace hsui
