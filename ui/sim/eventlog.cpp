// The GUI's bounded record of the model's events (see eventlog.hpp).
#include "sim/eventlog.hpp"

#include <algorithm>

namespace hsui {

void EventLog::clear()
{
    m_events.clear();
    m_dropped = 0;
    m_droppedOfKind.fill(0);
}

void EventLog::dropFront(std::size_t n)
{
    for (std::size_t i = 0; i < n; ++i)
        ++m_droppedOfKind[static_cast<std::size_t>(m_events[i].event.kind)];
    m_events.erase(m_events.begin(), m_events.begin() + static_cast<std::ptrdiff_t>(n));
    m_dropped += n;
}

void EventLog::append(std::span<const RecordedEvent> events)
{
    m_events.insert(m_events.end(), events.begin(), events.end());
    if (m_events.size() > m_capacity)
        dropFront(m_events.size() - m_capacity);
}

void EventLog::dropBefore(double t)
{
    dropFront(firstAtOrAfter(t));
}

std::size_t EventLog::firstAfter(double t) const
{
    const auto it = std::upper_bound(m_events.begin(), m_events.end(), t,
                                     [](double time, const RecordedEvent& e) { return time < e.event.t; });
    return static_cast<std::size_t>(it - m_events.begin());
}

std::size_t EventLog::firstAtOrAfter(double t) const
{
    const auto it = std::lower_bound(m_events.begin(), m_events.end(), t,
                                     [](const RecordedEvent& e, double time) { return e.event.t < time; });
    return static_cast<std::size_t>(it - m_events.begin());
}

std::optional<std::size_t> EventLog::nth(hs::EventKind kind, std::size_t n) const
{
    std::size_t seen = m_droppedOfKind[static_cast<std::size_t>(kind)];
    if (n <= seen)
        return std::nullopt;
    for (std::size_t i = 0; i < m_events.size(); ++i)
        if (m_events[i].event.kind == kind && ++seen == n)
            return i;
    return std::nullopt;
}

std::size_t EventLog::count(hs::EventKind kind) const
{
    return m_droppedOfKind[static_cast<std::size_t>(kind)] +
           static_cast<std::size_t>(std::count_if(m_events.begin(), m_events.end(),
                                                  [kind](const RecordedEvent& e) { return e.event.kind == kind; }));
}

FlagEdges EventLog::stuckEdges(double t0, double t1) const
{
    const auto touchesStuck = [](const hs::Event& e) {
        return (e.from == hs::Motion::Stuck) != (e.to == hs::Motion::Stuck);
    };
    std::size_t first = firstAtOrAfter(t0);
    while (first > 0 && !touchesStuck(m_events[first - 1].event))
        --first;
    if (first > 0)
        --first;
    std::size_t last = firstAfter(t1);
    while (last < m_events.size() && !touchesStuck(m_events[last].event))
        ++last;
    if (last < m_events.size())
        ++last;
    std::vector<hs::Event> window;
    window.reserve(last - first);
    for (std::size_t i = first; i < last; ++i)
        if (touchesStuck(m_events[i].event))
            window.push_back(m_events[i].event);
    return hsui::stuckEdges(window);
}

} // namespace hsui
