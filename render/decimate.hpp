// Reduction of a window of samples to what a plot can show, in one pass over the samples; the one
// decimator of the live plots, the overlays, the friction views and the rendered figures:
//   - each signal to at most two points per pixel column (the minimum and the maximum of the
//     column, in time order), so Qt Charts never draws more than about twice the plot width;
//   - each flag (stuck, at a stop, cavitating) to shading: its runs, merged across gaps under one
//     column; or, when the runs are too many to tell apart (a long window), one interval per
//     column weighted by the flagged fraction of its samples, so 10 % stuck never looks 100 %.
// One pass matters: a long window holds hundreds of thousands of 96-byte samples, and memory
// traffic, not arithmetic, sets the cost.
#pragma once

#include "signals.hpp"
#include "simulator.hpp"

#include <QList>
#include <QPointF>

#include <cstdint>
#include <span>
#include <vector>

namespace hsui {

struct Interval {
    double from = 0;
    double to = 0;
};

// Intervals (nondimensional time), each with a weight in (0, 1].
struct Shading {
    std::vector<Interval> intervals;
    std::vector<float> weights;
    bool runs = false; // the intervals are the flag's runs (not the per-column density)
};

// The exact instants a flag turns on and off (the model's events), each list in time order.
struct FlagEdges {
    std::vector<double> on, off;
};
// The stuck edges of a run's events: on = a transition into Motion::Stuck, off = one out of it.
FlagEdges stuckEdges(std::span<const hs::Event> events);
// A flag's runs reach from its first to its last flagged sample; the flag really turned on and off
// between samples, at the events. Move each run's start to the last `on` edge at or before it (when
// no `off` edge lies between) and its end to the first `off` edge at or after it (when no `on` edge
// lies between), clipped to [t0, t1]: stuck shading from the exact stick to the exact breakaway.
// Nothing changes on a density shading (runs = false) or for a run without its edge.
void snapRuns(Shading& shading, const FlagEdges& edges, double t0, double t1);

struct Range {
    double min = 0;
    double max = 0;
    bool valid = false;
};

using SignalRead = double (*)(const hs::Sample&);
using FlagRead = bool (*)(const hs::Sample&);

struct DigestRequest {
    double t0 = 0, t1 = 1; // the window, nondimensional
    int columns = 1;       // pixel columns of the plot area
    double xFactor = 1;    // display factor of time
    std::vector<SignalRead> values;
    std::vector<double> yFactors; // display factor per signal
    std::vector<FlagRead> flags;
};

struct Digest {
    std::vector<QList<QPointF>> points; // per signal, display units
    std::vector<Range> ranges;          // per signal, display units
    std::vector<Shading> shadings;      // per flag
};

// Widen r to hold v.
inline void extendRange(Range& r, double v)
{
    if (!r.valid)
        r = {v, v, true};
    r.min = v < r.min ? v : r.min;
    r.max = v > r.max ? v : r.max;
}

// The points of one column of one signal: its minimum and its maximum in the order they came
// (one point when they are the same sample), in display units; the range grows to hold both.
struct ColumnExtremes {
    double tMin = 0, vMin = 0, tMax = 0, vMax = 0;
    std::uint64_t iMin = 0, iMax = 0; // sample order
};
// Take a sample's value v at time t (sample order i) into its column's extremes; `first`: the
// column's first sample.
inline void takeExtremes(ColumnExtremes& e, bool first, double t, double v, std::uint64_t i)
{
    if (first) {
        e = {t, v, t, v, i, i};
        return;
    }
    if (v < e.vMin)
        e.vMin = v, e.tMin = t, e.iMin = i;
    if (v > e.vMax)
        e.vMax = v, e.tMax = t, e.iMax = i;
}

// The shading rule of both decimators (digest() and WindowDigest): a flag's runs are drawn as
// intervals if they are few enough to see (at most one per three columns), merged across gaps
// shorter than a column; otherwise each column is shaded by the fraction of its samples that
// have the flag on.
inline bool shadeAsRuns(std::size_t runs, int columns)
{
    return runs * 3 <= static_cast<std::size_t>(std::max(columns, 0));
}

// Empty a shading (its allocations kept) for a window of `runs` runs over `columns` columns.
inline void startShading(Shading& sh, std::size_t runs, int columns)
{
    sh.intervals.clear();
    sh.weights.clear();
    sh.runs = shadeAsRuns(runs, columns);
}

// Add a run (weight 1), merged into the previous one across a gap shorter than a column.
inline void appendRun(Shading& sh, Interval run, double columnTime)
{
    if (!sh.intervals.empty() && run.from - sh.intervals.back().to < columnTime) {
        sh.intervals.back().to = run.to;
        return;
    }
    sh.intervals.push_back(run);
    sh.weights.push_back(1.0f);
}

// Add a column shaded by the fraction of its samples with the flag on (nothing when none is).
inline void appendDensity(Shading& sh, Interval column, std::size_t on, std::size_t all)
{
    if (on == 0 || all == 0)
        return;
    sh.intervals.push_back(column);
    sh.weights.push_back(static_cast<float>(on) / static_cast<float>(all));
}

inline void appendColumn(const ColumnExtremes& e, double xf, double yf, QList<QPointF>& points, Range& range)
{
    const bool minFirst = e.iMin <= e.iMax;
    points.append(QPointF((minFirst ? e.tMin : e.tMax) * xf, (minFirst ? e.vMin : e.vMax) * yf));
    if (e.iMin != e.iMax)
        points.append(QPointF((minFirst ? e.tMax : e.tMin) * xf, (minFirst ? e.vMax : e.vMin) * yf));
    extendRange(range, e.vMin * yf);
    extendRange(range, e.vMax * yf);
}

// Empty `out` for the request's signals and flags, its allocations kept.
inline void startDigest(const DigestRequest& request, Digest& out)
{
    out.points.resize(request.values.size());
    out.ranges.assign(request.values.size(), Range{});
    out.shadings.resize(request.flags.size());
    for (auto& p : out.points)
        p.clear();
}

// A sample as one point of every signal (few samples: each is drawn), in display units.
inline void appendSample(const hs::Sample& s, const DigestRequest& request, Digest& out)
{
    for (std::size_t k = 0; k < request.values.size(); ++k) {
        const double y = request.values[k](s) * request.yFactors[k];
        out.points[k].append(QPointF(s.t * request.xFactor, y));
        extendRange(out.ranges[k], y);
    }
}

// A record (a measurement) as the plots show it: the values whose times fall in [t0, t1] (time
// order; NaN values skipped), at most two points per pixel column, in display units.
void digestRecord(std::span<const double> t, std::span<const double> values, double t0, double t1, int columns,
                  double xFactor, double yFactor, QList<QPointF>& points, Range& range);

// The samples in `pieces`, in time order (a ring buffer's window comes in two pieces); `out` keeps
// its allocations from frame to frame.
void digest(std::span<const std::span<const hs::Sample>> pieces, const DigestRequest& request, Digest& out);

} // namespace hsui
