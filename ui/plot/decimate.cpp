// Min/max decimation per pixel column and flag intervals (see decimate.hpp).
#include "decimate.hpp"

#include <algorithm>
#include <cmath>

namespace hsui {

Range decimate(const History& history, std::size_t first, std::size_t last, double t0, double t1, int columns,
               double (*read)(const hs::Sample&), double xFactor, double yFactor, QList<QPointF>& out)
{
    out.clear();
    Range range;
    if (first >= last)
        return range;
    const std::size_t n = last - first;
    columns = std::max(columns, 1);
    out.reserve(static_cast<qsizetype>(std::min<std::size_t>(n, 2 * static_cast<std::size_t>(columns) + 2)));

    auto extend = [&range](double y) {
        if (!range.valid) {
            range = {y, y, true};
        } else {
            range.min = std::min(range.min, y);
            range.max = std::max(range.max, y);
        }
    };

    // Few enough samples: draw them all.
    if (n <= 2 * static_cast<std::size_t>(columns)) {
        for (std::size_t i = first; i < last; ++i) {
            const hs::Sample& s = history.at(i);
            const double y = read(s) * yFactor;
            out.append(QPointF(s.t * xFactor, y));
            extend(y);
        }
        return range;
    }

    // One column at a time: its minimum and maximum, in the order they occur.
    const double columnWidth = (t1 - t0) / columns;
    std::size_t i = first;
    while (i < last) {
        const double tStart = history.at(i).t;
        const long column = static_cast<long>(std::floor((tStart - t0) / columnWidth));
        const double columnEnd = t0 + static_cast<double>(column + 1) * columnWidth;
        std::size_t iMin = i, iMax = i;
        double vMin = read(history.at(i)), vMax = vMin;
        for (++i; i < last && history.at(i).t < columnEnd; ++i) {
            const double v = read(history.at(i));
            if (v < vMin) {
                vMin = v;
                iMin = i;
            }
            if (v > vMax) {
                vMax = v;
                iMax = i;
            }
        }
        const std::size_t a = std::min(iMin, iMax), b = std::max(iMin, iMax);
        out.append(QPointF(history.at(a).t * xFactor, read(history.at(a)) * yFactor));
        if (b != a)
            out.append(QPointF(history.at(b).t * xFactor, read(history.at(b)) * yFactor));
        extend(vMin * yFactor);
        extend(vMax * yFactor);
    }
    return range;
}

std::vector<Interval> flagIntervals(const History& history, std::size_t first, std::size_t last,
                                    bool (*flag)(const hs::Sample&), double minGap)
{
    std::vector<Interval> runs;
    bool inRun = false;
    for (std::size_t i = first; i < last; ++i) {
        const hs::Sample& s = history.at(i);
        const bool on = flag(s);
        if (on && !inRun) {
            if (!runs.empty() && s.t - runs.back().to < minGap)
                runs.back().to = s.t;
            else
                runs.push_back({s.t, s.t});
            inRun = true;
        } else if (on) {
            runs.back().to = s.t;
        } else {
            inRun = false;
        }
    }
    return runs;
}

Shading flagShading(const History& history, std::size_t first, std::size_t last, double t0, double t1, int columns,
                    bool (*flag)(const hs::Sample&))
{
    columns = std::max(columns, 1);
    const double columnTime = (t1 - t0) / columns;
    Shading shading;
    shading.intervals = flagIntervals(history, first, last, flag, 0.0);
    // Few runs: each one drawn, gaps under a column closed.
    if (shading.intervals.size() * 3 <= static_cast<std::size_t>(columns)) {
        std::vector<Interval> merged;
        for (const Interval& iv : shading.intervals) {
            if (!merged.empty() && iv.from - merged.back().to < columnTime)
                merged.back().to = iv.to;
            else
                merged.push_back(iv);
        }
        shading.intervals = std::move(merged);
        shading.weights.assign(shading.intervals.size(), 1.0f);
        return shading;
    }
    // Many runs: the flagged fraction of each pixel column.
    shading.intervals.clear();
    std::vector<int> on(static_cast<std::size_t>(columns), 0), all(static_cast<std::size_t>(columns), 0);
    for (std::size_t i = first; i < last; ++i) {
        const hs::Sample& s = history.at(i);
        const long c = static_cast<long>(std::floor((s.t - t0) / columnTime));
        if (c < 0 || c >= columns)
            continue;
        ++all[static_cast<std::size_t>(c)];
        on[static_cast<std::size_t>(c)] += flag(s) ? 1 : 0;
    }
    for (int c = 0; c < columns; ++c) {
        const std::size_t k = static_cast<std::size_t>(c);
        if (on[k] == 0)
            continue;
        shading.intervals.push_back({t0 + c * columnTime, t0 + (c + 1) * columnTime});
        shading.weights.push_back(static_cast<float>(on[k]) / static_cast<float>(all[k]));
    }
    return shading;
}

} // namespace hsui
