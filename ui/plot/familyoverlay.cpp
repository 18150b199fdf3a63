// A family of runs drawn into the four live plots (see familyoverlay.hpp).
#include "familyoverlay.hpp"

#include "displayunits.hpp"
#include "figurestyle.hpp"
#include "plotpanel.hpp"
#include "signalchart.hpp"

#include <QChart>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QPen>

#include <algorithm>

namespace hsui {

FamilyOverlay::FamilyOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : QObject(parent), m_plots(plots), m_units(units)
{
    for (const char* key : style::plottedKeys) {
        const hs::SignalSpec* spec = hs::findSignal(key);
        m_request.values.push_back(spec->read);
        m_request.yFactors.push_back(1.0);
    }
}

FamilyOverlay::~FamilyOverlay() = default;

void FamilyOverlay::removeSeries()
{
    for (Member& m : m_members)
        for (int i = 0; i < PlotPanel::plotCount; ++i)
            if (QLineSeries* s = m.series[static_cast<std::size_t>(i)]) {
                if (s->chart())
                    s->chart()->removeSeries(s);
                delete s;
            }
}

void FamilyOverlay::clear()
{
    removeSeries();
    m_members.clear();
    m_ranges = {};
    m_duration = 0;
    m_dirty = true;
}

void FamilyOverlay::setFamily(const std::vector<FamilyCurve>& curves)
{
    clear();
    m_members.resize(curves.size());
    for (std::size_t k = 0; k < curves.size(); ++k) {
        Member& m = m_members[k];
        m.label = curves[k].label;
        m.color = style::familyColor(k, curves.size());
        m.history = History(std::max<std::size_t>(1, curves[k].samples.size()));
        m.history.append(curves[k].samples);
        if (!m.history.empty())
            m_duration = std::max(m_duration, m.history.back().t);
        // One series per plot on the plot's own axes; no entry in the chart's legend.
        for (int i = 0; i < PlotPanel::plotCount; ++i) {
            QChart* chart = m_plots.chart(i)->chart();
            auto* series = new QLineSeries(chart);
            series->setName(m.label);
            QPen pen(m.color);
            pen.setWidthF(2.0);
            pen.setCosmetic(true);
            series->setPen(pen);
            chart->addSeries(series);
            for (QAbstractAxis* axis : chart->axes())
                series->attachAxis(axis);
            for (QLegendMarker* marker : chart->legend()->markers(series))
                marker->setVisible(false);
            m.series[static_cast<std::size_t>(i)] = series;
        }
    }
    m_dirty = true;
}

QStringList FamilyOverlay::labels() const
{
    QStringList out;
    for (const Member& m : m_members)
        out << m.label;
    return out;
}

QColor FamilyOverlay::color(int member) const
{
    return m_members.at(static_cast<std::size_t>(member)).color;
}

std::span<const hs::Sample> FamilyOverlay::samples(int member) const
{
    const History& h = m_members.at(static_cast<std::size_t>(member)).history;
    return h.segments(0, h.size())[0];
}

QList<QPointF> FamilyOverlay::points(int member, int plot) const
{
    const QLineSeries* s = m_members.at(static_cast<std::size_t>(member)).series[static_cast<std::size_t>(plot)];
    return s ? s->points() : QList<QPointF>{};
}

void FamilyOverlay::update(double t0, double t1, int columns, bool overlayPressures)
{
    const double tf = m_units.timeFactor();
    if (m_members.empty())
        return;
    if (!m_dirty && t0 == m_t0 && t1 == m_t1 && columns == m_columns && tf == m_timeFactor &&
        overlayPressures == m_overlay) {
        // Units may have changed the value factors: compare them too.
        bool same = true;
        for (std::size_t k = 0; k < style::plottedKeys.size(); ++k)
            same = same && m_request.yFactors[k] == m_units.factor(*hs::findSignal(style::plottedKeys[k]));
        if (same)
            return;
    }
    m_t0 = t0;
    m_t1 = t1;
    m_columns = columns;
    m_timeFactor = tf;
    m_overlay = overlayPressures;
    m_dirty = false;

    // Decimate every member over the window, all four signals in one pass.
    m_request.t0 = t0;
    m_request.t1 = t1;
    m_request.columns = columns;
    m_request.xFactor = tf;
    for (std::size_t k = 0; k < style::plottedKeys.size(); ++k)
        m_request.yFactors[k] = m_units.factor(*hs::findSignal(style::plottedKeys[k]));
    m_ranges = {};
    for (Member& m : m_members) {
        const auto [first, last] = m.history.spanning(t0, t1);
        digest(m.history, first, last, m_request, m_digest);
        for (int i = 0; i < PlotPanel::plotCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            m.series[k]->replace(m_digest.points[k]);
            const Range r = m_digest.ranges[k];
            // With the pressures overlaid, P2 shares the third plot's range.
            Range& total = m_ranges[overlayPressures && i == 3 ? 2 : k];
            if (r.valid)
                total = total.valid ? Range{std::min(total.min, r.min), std::max(total.max, r.max), true} : r;
        }
    }
    // In overlay mode the P2 family curves move into the third plot.
    for (Member& m : m_members) {
        QLineSeries* p2 = m.series[3];
        QChart* wanted = m_plots.chart(overlayPressures ? 2 : 3)->chart();
        if (p2->chart() != wanted) {
            p2->chart()->removeSeries(p2);
            wanted->addSeries(p2);
            for (QAbstractAxis* axis : wanted->axes())
                p2->attachAxis(axis);
            for (QLegendMarker* marker : wanted->legend()->markers(p2))
                marker->setVisible(false);
        }
        QPen pen = p2->pen();
        pen.setStyle(overlayPressures ? Qt::DashLine : Qt::SolidLine);
        p2->setPen(pen);
    }
}

Range FamilyOverlay::extendRange(int plot, Range live) const
{
    if (m_members.empty())
        return live;
    const Range r = m_ranges[static_cast<std::size_t>(plot)];
    if (!r.valid)
        return live;
    if (!live.valid)
        return r;
    return {std::min(live.min, r.min), std::max(live.max, r.max), true};
}

} // namespace hsui
