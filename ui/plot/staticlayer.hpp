// A layer of frozen runs drawn into the four live plots: a family of runs (the paper's Figs 7, 9,
// 13, 14) or a pinned reference run. A reference is its own copy of the samples (nothing is shared
// with the live history, which goes on and may be reset); a family's run draws the study's own
// samples, which never change, kept alive by a share of their owner (no copy on the GUI thread:
// 32 runs of 5,000 T_c are 98 MB). Like the live curves, each run is decimated to at most two
// points per pixel column (the one digest of render/decimate.hpp), and only when the visible
// window, the plot width, the units or the overlay of the pressures changed, not on every frame;
// the points go to each plot as its frozen curves (SignalChart::setFrozenCurves), which the plot
// paints off the GUI thread into an image (frozencurves.hpp), not as Qt Charts series. Their
// value ranges widen each plot's autoscale (extendRange). The stuck intervals of each run in the
// window are kept (stuck(run)) for a subclass that shades them (a family's lanes).
//
// The panel owns the list of layers (a layer adds itself on construction) and calls update() and
// extendRange() on refresh; what differs between a family and a reference (pens, the order of
// drawing, a legend, lanes, holding the window's end) is the subclass's.
#pragma once

#include "plot/historydigest.hpp"
#include "plot/plotpanel.hpp"
#include "plot/band.hpp"
#include "figurewindow.hpp"
#include "sim/history.hpp"

#include <QList>
#include <QObject>
#include <QPen>
#include <QPointF>
#include <QString>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace hsui {

class DisplayUnits;

class StaticLayer : public QObject {
    Q_OBJECT
public:
    StaticLayer(PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);
    ~StaticLayer() override;

    // Bring the series up to date with the plots' window [t0, t1] (nondimensional) and their width
    // in pixel columns; re-decimates only when something changed.
    virtual void update(double t0, double t1, int columns, bool overlayPressures);
    // The live range of a plot widened by the layer's values in the window (display units).
    virtual Range extendRange(int plot, Range live) const;

    int runCount() const { return static_cast<int>(m_runs.size()); }
    // The window the series were last drawn for (nondimensional).
    TimeWindow shownWindow() const { return {m_t0, m_t1}; }

    // Bands the layer adds to a plot (display time factor tf): none unless a subclass has some.
    virtual void addBands(int plot, double tf, std::vector<Band>& bands) const;
    // Stuck lanes the layer takes at the top of the plots (0: none, the live run shades the full
    // height).
    virtual int lanes() const { return 0; }
    // The time the plots' window ends at while the layer is shown (0: no such wish).
    virtual double windowEnd() const { return 0; }
    // Entries for the legend above the plots (rich text; empty: none).
    virtual QString legendHtml() const { return {}; }
    // The points on show of a run in a plot (display units), for the tests.
    QList<QPointF> points(int run, int plot) const;

protected:
    struct Run {
        QString label;
        History history{1};                 // a copy (when `owner` is null; not 92 MiB reserved)
        std::span<const hs::Sample> shared; // else the owner's samples, in time order
        std::shared_ptr<const void> owner;
        // The decimated points of each signal (display units), as last handed to the plots.
        std::array<QList<QPointF>, PlotPanel::plotCount> points;

        std::size_t size() const { return owner ? shared.size() : history.size(); }
        // The samples [first, last) that draw the window [t0, t1] (History::spanning).
        std::pair<std::size_t, std::size_t> spanning(double t0, double t1) const;
        // Samples [first, last) as at most two contiguous pieces.
        std::array<std::span<const hs::Sample>, 2> segments(std::size_t first, std::size_t last) const;
    };

    // A run: a copy of the samples in `pieces` (time order).
    Run& addRun(const QString& label, std::span<const std::span<const hs::Sample>> pieces);
    // A run drawing `samples` (time order) themselves, which `owner` keeps alive and unchanged.
    Run& addSharedRun(const QString& label, std::span<const hs::Sample> samples, std::shared_ptr<const void> owner);
    void clearRuns();
    const std::vector<Run>& runs() const { return m_runs; }
    // A run's stuck intervals in the shown window (nondimensional; none before the first update).
    const Shading& stuck(std::size_t run) const;
    PlotPanel& plots() const { return m_plots; }
    const DisplayUnits& units() const { return m_units; }
    // Whether the window, the width, the units or the overlay changed since the last redraw (or
    // markDirty() was called); notes them as drawn. factors(): the time factor, then v, y, p1, p2.
    bool needsRedraw(double t0, double t1, int columns, bool overlayPressures);
    void markDirty() { m_dirty = true; }
    const std::array<double, PlotPanel::plotCount + 1>& factors() const { return m_factors; }

    // The pen of a run's series in a plot; `overlaid` is true for P2 drawn in the P1 plot.
    virtual QPen pen(std::size_t run, int plot, bool overlaid) const = 0;
    // The order of drawing among the layers of a plot: lower first (all under the live curves).
    virtual int depth() const { return 0; }

private:
    // The runs were added or removed: the plots drop the layer's curves until the next update.
    void runsChanged();

    PlotPanel& m_plots;
    const DisplayUnits& m_units;
    std::vector<Run> m_runs;
    std::vector<Shading> m_stuck;
    std::array<Range, PlotPanel::plotCount> m_ranges{};
    // What the series were last decimated for: the window, the width, the factors of time and
    // of the four signals, and the overlay.
    double m_t0 = 0, m_t1 = 0;
    int m_columns = 0;
    std::array<double, PlotPanel::plotCount + 1> m_factors{};
    bool m_overlay = false;
    bool m_dirty = true;
    std::uint64_t m_content = 0; // counts the changes of the set of runs
    DigestRequest m_request;
    Digest m_digest;
};

} // namespace hsui
