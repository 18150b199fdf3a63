// A layer of frozen runs in the live plots (see staticlayer.hpp).
#include "plot/staticlayer.hpp"

#include "figurestyle.hpp"
#include "plot/signalchart.hpp"
#include "units/displayunits.hpp"

#include <algorithm>

namespace hsui {

StaticLayer::StaticLayer(PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : QObject(parent), m_plots(plots), m_units(units)
{
    for (const char* key : style::plottedKeys) {
        m_request.values.push_back(hs::findSignal(key)->read);
        m_request.yFactors.push_back(1.0);
    }
    m_request.flags = {[](const hs::Sample& x) { return x.stuck(); }};
    m_plots.addLayer(this);
}

StaticLayer::~StaticLayer() = default;

void StaticLayer::addBands(int, double, std::vector<Band>&) const {}

const Shading& StaticLayer::stuck(std::size_t run) const
{
    static const Shading none;
    return run < m_stuck.size() ? m_stuck[run] : none;
}

std::pair<std::size_t, std::size_t> StaticLayer::Run::spanning(double t0, double t1) const
{
    if (!owner)
        return history.spanning(t0, t1);
    const auto lower = [&](double time) {
        return static_cast<std::size_t>(std::lower_bound(shared.begin(), shared.end(), time,
                                                         [](const hs::Sample& s, double t) { return s.t < t; }) -
                                        shared.begin());
    };
    std::size_t first = lower(t0);
    if (first > 0)
        --first;
    std::size_t last = lower(t1);
    if (last < shared.size())
        ++last;
    return {first, last};
}

std::array<std::span<const hs::Sample>, 2> StaticLayer::Run::segments(std::size_t first, std::size_t last) const
{
    if (!owner)
        return history.segments(first, last);
    return {shared.subspan(first, last - first), std::span<const hs::Sample>()};
}

StaticLayer::Run& StaticLayer::addSharedRun(const QString& label, std::span<const hs::Sample> samples,
                                            std::shared_ptr<const void> owner)
{
    Run& run = m_runs.emplace_back();
    run.label = label;
    run.shared = samples;
    run.owner = std::move(owner);
    runsChanged();
    return run;
}

StaticLayer::Run& StaticLayer::addRun(const QString& label, std::span<const std::span<const hs::Sample>> pieces)
{
    std::size_t count = 0;
    for (const auto& piece : pieces)
        count += piece.size();
    Run& run = m_runs.emplace_back();
    run.label = label;
    run.history = History(std::max<std::size_t>(1, count));
    for (const auto& piece : pieces)
        run.history.append(piece);
    runsChanged();
    return run;
}

void StaticLayer::runsChanged()
{
    ++m_content;
    m_dirty = true;
    for (int i = 0; i < PlotPanel::plotCount; ++i)
        m_plots.chart(i)->setFrozenCurves(this, depth(), m_content, {});
}

void StaticLayer::clearRuns()
{
    m_runs.clear();
    m_stuck.clear();
    m_ranges = {};
    runsChanged();
}

QList<QPointF> StaticLayer::points(int run, int plot) const
{
    return m_runs.at(static_cast<std::size_t>(run)).points.at(static_cast<std::size_t>(plot));
}

void StaticLayer::update(double t0, double t1, int columns, bool overlayPressures)
{
    if (m_runs.empty())
        return;
    if (!needsRedraw(t0, t1, columns, overlayPressures))
        return;

    // Decimate every run over the window, all four signals in one pass.
    m_request.t0 = t0;
    m_request.t1 = t1;
    m_request.columns = columns;
    m_request.xFactor = m_factors[0];
    for (std::size_t k = 0; k < style::plottedKeys.size(); ++k)
        m_request.yFactors[k] = m_factors[k + 1];
    m_ranges = {};
    m_stuck.resize(m_runs.size());
    for (std::size_t r = 0; r < m_runs.size(); ++r) {
        Run& run = m_runs[r];
        const auto [first, last] = run.spanning(t0, t1);
        const auto pieces = run.segments(first, last);
        digest(std::span<const std::span<const hs::Sample>>(pieces), m_request, m_digest);
        m_stuck[r] = m_digest.shadings[0];
        for (int i = 0; i < PlotPanel::plotCount; ++i) {
            const auto k = static_cast<std::size_t>(i);
            run.points[k] = m_digest.points[k];
            // The plot that shows this signal now (P2 joins P1's plot when they are overlaid).
            const Range range = m_digest.ranges[k];
            Range& total = m_ranges[static_cast<std::size_t>(PlotPanel::plotShowing(i, overlayPressures))];
            if (range.valid)
                total =
                    total.valid ? Range{std::min(total.min, range.min), std::max(total.max, range.max), true} : range;
        }
    }
    // Each plot's curves in the order Qt Charts drew the series before: the plot's own signal,
    // run by run, then P2's when it is overlaid on P1's plot.
    std::array<std::vector<FrozenCurve>, PlotPanel::plotCount> curves;
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        const int shown = PlotPanel::plotShowing(i, overlayPressures);
        for (std::size_t r = 0; r < m_runs.size(); ++r)
            curves[static_cast<std::size_t>(shown)].push_back(
                {pen(r, i, shown != i), m_runs[r].points[static_cast<std::size_t>(i)]});
    }
    for (int i = 0; i < PlotPanel::plotCount; ++i)
        m_plots.chart(i)->setFrozenCurves(this, depth(), m_content, std::move(curves[static_cast<std::size_t>(i)]));
}

bool StaticLayer::needsRedraw(double t0, double t1, int columns, bool overlayPressures)
{
    std::array<double, PlotPanel::plotCount + 1> factors{m_units.timeFactor()};
    for (std::size_t k = 0; k < style::plottedKeys.size(); ++k)
        factors[k + 1] = m_units.factor(*hs::findSignal(style::plottedKeys[k]));
    if (!m_dirty && t0 == m_t0 && t1 == m_t1 && columns == m_columns && factors == m_factors &&
        overlayPressures == m_overlay)
        return false;
    m_t0 = t0;
    m_t1 = t1;
    m_columns = columns;
    m_factors = factors;
    m_overlay = overlayPressures;
    m_dirty = false;
    return true;
}

Range StaticLayer::extendRange(int plot, Range live) const
{
    if (m_runs.empty())
        return live;
    const Range r = m_ranges[static_cast<std::size_t>(plot)];
    if (!r.valid)
        return live;
    if (!live.valid)
        return r;
    return {std::min(live.min, r.min), std::max(live.max, r.max), true};
}

} // namespace hsui
