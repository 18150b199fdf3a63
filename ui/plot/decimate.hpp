// Reduction of a window of the history to what a plot can show: at most two points per pixel
// column (the minimum and the maximum of the column, in time order), so that Qt Charts never draws
// more than about twice the plot width however long the window is; and the intervals where a flag
// holds (stuck, at a stop, cavitating), merged where closer than one column.
#pragma once

#include "history.hpp"

#include <QList>
#include <QPointF>

#include <vector>

namespace hsui {

struct Interval {
    double from = 0;
    double to = 0;
};

// Intervals, each with a weight in (0, 1] (1 unless drawn as a density).
struct Shading {
    std::vector<Interval> intervals;
    std::vector<float> weights;
};

struct Range {
    double min = 0;
    double max = 0;
    bool valid = false;
};

// Samples [first, last) of the history, times in [t0, t1] mapped to `columns` pixel columns.
// Points are scaled by xFactor, yFactor for display; out is replaced. Returns the value range.
Range decimate(const History& history, std::size_t first, std::size_t last, double t0, double t1, int columns,
               double (*read)(const hs::Sample&), double xFactor, double yFactor, QList<QPointF>& out);

// Maximal runs of samples in [first, last) for which flag holds, as time intervals; runs closer
// than minGap are merged.
std::vector<Interval> flagIntervals(const History& history, std::size_t first, std::size_t last,
                                    bool (*flag)(const hs::Sample&), double minGap);

// How to shade where a flag holds: its runs, merged across gaps under one pixel column; or, when
// the runs are too many to tell apart (a long window), one interval per pixel column weighted by
// the fraction of its samples with the flag set, so a 10 % stuck run never looks 100 % stuck.
Shading flagShading(const History& history, std::size_t first, std::size_t last, double t0, double t1, int columns,
                    bool (*flag)(const hs::Sample&));

} // namespace hsui
