// The time window of a figure, declared once for `hydroservo-cli figures`, the GUI's family view
// and its Export figure: a sine run shows its last figurePeriods input periods (the steady state
// the paper's figures show), a step run or periods = 0 the whole run. A family shares one window:
// the one of its base scenario (its input and omega), ending where the longest member ends.
#pragma once

#include "parameters.hpp"
#include "signals.hpp"

#include <span>

namespace hsui {

// Input periods a figure shows by default (`hydroservo-cli figures --last-cycles`).
inline constexpr double figurePeriods = 3;

// A time window, nondimensional.
struct TimeWindow {
    double t0 = 0, t1 = 0;
    double length() const { return t1 - t0; }
    bool operator==(const TimeWindow&) const = default;
};

// The window of a run (or a family) of parameters p that spans [start, end]: its last `periods`
// periods of the sine input, not before start; all of it for a step input or periods <= 0.
TimeWindow figureWindow(const hs::Parameters& p, double start, double end, double periods = figurePeriods);

// The samples inside the window: from the first at t0 (within rounding) to the last at or before t1.
std::span<const hs::Sample> samplesIn(std::span<const hs::Sample> samples, TimeWindow window);

} // namespace hsui
