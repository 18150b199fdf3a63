// A shaded band of a live plot (no Qt Charts include, so that the layers and the study panel can
// hand bands over without pulling Qt Charts into their users).
#pragma once

#include "decimate.hpp"

#include <QColor>

#include <vector>

namespace hsui {

// Shading: over the full height (stuck), a strip at the top (end stop) or the bottom (cavitation),
// or one of `lanes` family lanes under the top strip (style::laneHeight, the renderer's rule).
struct Band {
    enum class Place { Full, Top, Bottom, Lane };
    std::vector<Interval> intervals; // in display time units
    std::vector<float> weights;      // opacity factor per interval (empty: all 1)
    QColor color;
    Place place = Place::Full;
    int lane = 0;
    int lanes = 1;
};

// A mark on the time axis (a recorded event): its time in display units and its colour.
struct Marker {
    double t = 0;
    QColor color;
};

} // namespace hsui
