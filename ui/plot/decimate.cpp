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

} // namespace hsui
