// One-pass min/max decimation and flag shading of a window of samples (see decimate.hpp).
#include "decimate.hpp"

#include <algorithm>
#include <cmath>

namespace hsui {

namespace {

// Extremes of one signal inside the current column, and whether it has any sample yet.
struct OpenColumn {
    ColumnExtremes e;
    bool any = false;
};

} // namespace

void digest(std::span<const std::span<const hs::Sample>> pieces, const DigestRequest& request, Digest& out)
{
    const std::size_t nSignals = request.values.size();
    const std::size_t nFlags = request.flags.size();
    const int columns = std::max(request.columns, 1);
    const double columnTime = (request.t1 - request.t0) / columns;
    const double xf = request.xFactor;
    startDigest(request, out);

    // Per flag: its runs, and its count per column for the density view.
    std::vector<std::vector<Interval>> runs(nFlags);
    std::vector<bool> inRun(nFlags, false);
    std::vector<std::vector<int>> onCount(nFlags, std::vector<int>(static_cast<std::size_t>(columns), 0));
    std::vector<int> allCount(static_cast<std::size_t>(columns), 0);

    // Few samples: every one is a point.
    std::size_t count = 0;
    for (const auto& piece : pieces)
        count += piece.size();
    const bool everyPoint = count <= 2 * static_cast<std::size_t>(columns);
    std::vector<OpenColumn> ext(nSignals);
    long column = -1;
    auto flush = [&] {
        for (std::size_t k = 0; k < nSignals; ++k) {
            if (!ext[k].any)
                continue;
            appendColumn(ext[k].e, xf, request.yFactors[k], out.points[k], out.ranges[k]);
            ext[k].any = false;
        }
    };

    std::size_t index = 0;
    for (const auto& segment : pieces) {
        for (const hs::Sample& s : segment) {
            const long c = std::clamp(static_cast<long>(std::floor((s.t - request.t0) / columnTime)), 0L,
                                      static_cast<long>(columns) - 1);
            ++allCount[static_cast<std::size_t>(c)];
            // Flags: counts and runs.
            for (std::size_t f = 0; f < nFlags; ++f) {
                const bool on = request.flags[f](s);
                if (on) {
                    ++onCount[f][static_cast<std::size_t>(c)];
                    if (inRun[f])
                        runs[f].back().to = s.t;
                    else
                        runs[f].push_back({s.t, s.t});
                }
                inRun[f] = on;
            }
            // Signals: every point, or the extremes of the column.
            if (everyPoint) {
                appendSample(s, request, out);
            } else {
                if (c != column) {
                    flush();
                    column = c;
                }
                for (std::size_t k = 0; k < nSignals; ++k) {
                    takeExtremes(ext[k].e, !ext[k].any, s.t, request.values[k](s), index);
                    ext[k].any = true;
                }
            }
            ++index;
        }
    }
    flush();

    // Shading: the runs if they are few enough to see, else the per-column density (decimate.hpp).
    for (std::size_t f = 0; f < nFlags; ++f) {
        Shading& sh = out.shadings[f];
        startShading(sh, runs[f].size(), columns);
        if (sh.runs) {
            for (const Interval& iv : runs[f])
                appendRun(sh, iv, columnTime);
            continue;
        }
        for (int c = 0; c < columns; ++c) {
            const std::size_t k = static_cast<std::size_t>(c);
            appendDensity(sh, {request.t0 + c * columnTime, request.t0 + (c + 1) * columnTime}, onCount[f][k],
                          allCount[k]);
        }
    }
}

FlagEdges stuckEdges(std::span<const hs::Event> events)
{
    FlagEdges edges;
    for (const hs::Event& e : events) {
        if (e.to == hs::Motion::Stuck && e.from != hs::Motion::Stuck)
            edges.on.push_back(e.t);
        else if (e.from == hs::Motion::Stuck && e.to != hs::Motion::Stuck)
            edges.off.push_back(e.t);
    }
    return edges;
}

void snapRuns(Shading& shading, const FlagEdges& edges, double t0, double t1)
{
    if (!shading.runs)
        return;
    const auto& on = edges.on;
    const auto& off = edges.off;
    for (Interval& iv : shading.intervals) {
        // The last on edge at or before the run's first sample, and the last off edge before that.
        const auto onIt = std::upper_bound(on.begin(), on.end(), iv.from);
        if (onIt != on.begin()) {
            const double start = *(onIt - 1);
            const auto offIt = std::upper_bound(off.begin(), off.end(), iv.from);
            if (offIt == off.begin() || *(offIt - 1) <= start)
                iv.from = std::max(start, t0);
        }
        // The first off edge at or after the run's last sample, and no on edge before it.
        const auto offAfter = std::lower_bound(off.begin(), off.end(), iv.to);
        if (offAfter != off.end()) {
            const double end = *offAfter;
            const auto onAfter = std::upper_bound(on.begin(), on.end(), iv.to);
            if (onAfter == on.end() || *onAfter >= end)
                iv.to = std::min(end, t1);
        }
    }
}

void digestRecord(std::span<const double> t, std::span<const double> values, double t0, double t1, int columns,
                  double xFactor, double yFactor, QList<QPointF>& points, Range& range)
{
    points.clear();
    range = {};
    columns = std::max(columns, 1);
    const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
    const std::size_t last = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t1) - t.begin());
    const double columnTime = (t1 - t0) / columns;
    // One column's extremes at a time, as digest() does for the samples.
    ColumnExtremes e;
    long column = -1;
    for (std::size_t i = first; i < last; ++i) {
        const double v = values[i];
        if (std::isnan(v))
            continue;
        const long c = columnTime > 0 ? static_cast<long>((t[i] - t0) / columnTime) : 0;
        if (c != column) {
            if (column >= 0)
                appendColumn(e, xFactor, yFactor, points, range);
            column = c;
            e = {t[i], v, t[i], v, i, i};
            continue;
        }
        if (v < e.vMin)
            e = {t[i], v, e.tMax, e.vMax, i, e.iMax};
        if (v > e.vMax)
            e = {e.tMin, e.vMin, t[i], v, e.iMin, i};
    }
    if (column >= 0)
        appendColumn(e, xFactor, yFactor, points, range);
}

} // namespace hsui
