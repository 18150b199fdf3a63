// The state strip of the timeline: what the load is doing at each recorded instant, in one of five
// states, and the runs of those states over the whole history, kept from frame to frame (each
// update visits only the samples added since the last one), plus the mapping between time and the
// timeline's pixels. Pure functions and plain data: no widget, so the tests build samples by hand.
#pragma once

#include "sim/history.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string_view>
#include <vector>

namespace hsui {

class EventLog;

// (decision) A cavitating chamber is named before the motion: it is the rarer and the more
// important thing to see (the motion goes on in the plots), and a strip has one state per instant.
enum class StripState { SlipForward, SlipBackward, Stuck, AtStop, Cavitating };
inline constexpr std::size_t kStripStates = 5;

StripState stripState(const hs::Sample& s);
std::string_view stripStateName(StripState state);

// Time <-> x over the timeline's span: [t0, t1] onto the pixels [x0, x1].
struct TimeAxisMap {
    double t0 = 0, t1 = 1;
    double x0 = 0, x1 = 1;

    double x(double t) const { return t1 > t0 ? x0 + (t - t0) / (t1 - t0) * (x1 - x0) : x0; }
    // The time at pixel x, clamped to the span.
    double t(double x) const;
};

// The timeline's span: the whole history, from its oldest to its newest sample (at least a
// length of `minimum`, so that a run just started does not fill the strip with one sample).
TimeAxisMap timelineSpan(const History& history, double x0, double x1, double minimum = 1.0);

class StateRuns {
public:
    struct Run {
        StripState state;
        double from, to; // a run lasts until the next one starts
    };
    // With the events, two runs meet at the exact time of the event between their samples (a
    // stick or a breakaway as the model located it), not at the later sample.
    void update(const History& history, const EventLog* events = nullptr);
    const std::deque<Run>& runs() const { return m_runs; }
    // The share of each state in each of `columns` equal columns of the span of `map`.
    void columns(const TimeAxisMap& map, int columns, std::vector<std::array<float, kStripStates>>& out) const;

private:
    std::uint64_t m_clears = ~std::uint64_t(0);
    std::size_t m_end = 0; // absolute index (dropped() + i) of the next sample to visit
    std::deque<Run> m_runs;
};

// Where the plots' window ends so that the cursor is on show: where it ends now while the cursor is
// inside [t0, t1], else centred on the cursor (not past the newest sample's window end).
double followWindowEnd(double t0, double t1, double cursor, double newestEnd);

} // namespace hsui
