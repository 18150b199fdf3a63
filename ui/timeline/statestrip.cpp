// The timeline's state strip and time mapping (see statestrip.hpp).
#include "timeline/statestrip.hpp"

#include "sim/eventlog.hpp"

#include <algorithm>
#include <cmath>

namespace hsui {

StripState stripState(const hs::Sample& s)
{
    if (s.cavitating1 || s.cavitating2)
        return StripState::Cavitating;
    switch (s.motion) {
    case hs::Motion::SlipForward: return StripState::SlipForward;
    case hs::Motion::SlipBackward: return StripState::SlipBackward;
    case hs::Motion::Stuck: return StripState::Stuck;
    case hs::Motion::StopHigh:
    case hs::Motion::StopLow: return StripState::AtStop;
    }
    return StripState::Stuck;
}

std::string_view stripStateName(StripState state)
{
    switch (state) {
    // The motions' names from the mode table; both stops are one state here.
    case StripState::SlipForward: return hs::motionName(hs::Motion::SlipForward);
    case StripState::SlipBackward: return hs::motionName(hs::Motion::SlipBackward);
    case StripState::Stuck: return hs::motionName(hs::Motion::Stuck);
    case StripState::AtStop: return "at an end stop";
    case StripState::Cavitating: return "cavitating";
    }
    return "?";
}

double TimeAxisMap::t(double x) const
{
    if (!(x1 > x0))
        return t0;
    return std::clamp(t0 + (x - x0) / (x1 - x0) * (t1 - t0), t0, t1);
}

TimeAxisMap timelineSpan(const History& history, double x0, double x1, double minimum)
{
    const double t0 = history.empty() ? 0.0 : history.at(0).t;
    const double t1 = history.empty() ? minimum : history.back().t;
    return {t0, std::max(t1, t0 + minimum), x0, x1};
}

void StateRuns::update(const History& history, const EventLog* events)
{
    // A clear, or samples that left the ring before they were visited: start afresh.
    const std::size_t front = history.dropped();
    if (history.clears() != m_clears || m_end < front) {
        m_clears = history.clears();
        m_runs.clear();
        m_end = front;
    }
    const std::size_t end = front + history.size();
    for (; m_end < end; ++m_end) {
        const hs::Sample& s = history.at(m_end - front);
        const StripState state = stripState(s);
        if (!m_runs.empty())
            m_runs.back().to = s.t;
        if (m_runs.empty() || m_runs.back().state != state) {
            // The state changed at an event between the previous sample and this one: the runs
            // meet at the event's exact time (the last event there, the one that left this state).
            double from = s.t;
            if (events && !m_runs.empty() && m_end > front) {
                const double previous = history.at(m_end - front - 1).t;
                const std::size_t after = events->firstAfter(s.t);
                if (after > 0 && events->at(after - 1).event.t > previous)
                    from = events->at(after - 1).event.t;
                m_runs.back().to = from;
            }
            m_runs.push_back({state, from, s.t});
        }
    }
    // Runs that ended before the oldest sample kept.
    if (!history.empty()) {
        const double oldest = history.at(0).t;
        while (m_runs.size() > 1 && m_runs.front().to <= oldest)
            m_runs.pop_front();
        if (!m_runs.empty())
            m_runs.front().from = std::max(m_runs.front().from, oldest);
    }
}

void StateRuns::columns(const TimeAxisMap& map, int columns, std::vector<std::array<float, kStripStates>>& out) const
{
    out.assign(static_cast<std::size_t>(std::max(columns, 0)), {});
    if (columns <= 0 || !(map.t1 > map.t0))
        return;
    const double width = (map.t1 - map.t0) / columns;
    for (const Run& run : m_runs) {
        // A run of one sample (from == to) still takes its column.
        const double from = std::max(run.from, map.t0), to = std::min(run.to, map.t1);
        if (to < from)
            continue;
        const auto state = static_cast<std::size_t>(run.state);
        const int first = std::clamp(static_cast<int>((from - map.t0) / width), 0, columns - 1);
        const int last = std::clamp(static_cast<int>((to - map.t0) / width), 0, columns - 1);
        for (int k = first; k <= last; ++k) {
            const double c0 = map.t0 + k * width, c1 = c0 + width;
            const double overlap = to > from ? std::min(to, c1) - std::max(from, c0) : width * 1e-3;
            out[static_cast<std::size_t>(k)][state] += static_cast<float>(std::max(overlap, 0.0) / width);
        }
    }
}

double followWindowEnd(double t0, double t1, double cursor, double newestEnd)
{
    if (!std::isfinite(cursor) || (cursor >= t0 && cursor <= t1))
        return t1;
    const double length = t1 - t0;
    return std::min(cursor + 0.5 * length, std::max(newestEnd, length));
}

} // namespace hsui
