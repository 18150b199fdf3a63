// The record of the model's events on the GUI side (stick, breakaway, reversal, end-stop contact and
// release, cavitation start and end): each hs::Event with its exact time and state, and the output
// sample of that state (hs::sampleAt, evaluated on the model thread with the parameters in force at
// the event), so that a cursor on an event shows the event's own instant, not the nearest sample.
// Bounded as the History is: events older than the oldest sample kept are dropped, and at most
// `capacity` events are kept (the oldest go first).
#pragma once

#include "decimate.hpp"
#include "signals.hpp"
#include "simulator.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>

namespace hsui {

struct RecordedEvent {
    hs::Event event;
    hs::Sample sample; // the sample of event.state at event.t
};

class EventLog {
public:
    // 100,000 events of about 170 bytes: 17 MB (a full history of the default preset holds about
    // 25,000).
    static constexpr std::size_t defaultCapacity = 100'000;

    explicit EventLog(std::size_t capacity = defaultCapacity) : m_capacity(capacity) {}

    std::size_t size() const { return m_events.size(); }
    bool empty() const { return m_events.empty(); }
    const RecordedEvent& at(std::size_t i) const { return m_events[i]; }
    // Events dropped by the cap or with the history's oldest samples since the last clear().
    std::uint64_t dropped() const { return m_dropped; }

    void clear();
    void append(std::span<const RecordedEvent> events);
    // Drop the events before time t (the oldest sample the history still holds).
    void dropBefore(double t);

    // Index of the first event with time > t, or with time >= t (size() when none).
    std::size_t firstAfter(double t) const;
    std::size_t firstAtOrAfter(double t) const;
    // The index of the n-th (1-based) event of a kind since the reset; none when it has not
    // happened yet or was dropped.
    std::optional<std::size_t> nth(hs::EventKind kind, std::size_t n) const;
    // Events of a kind since the reset (those dropped included).
    std::size_t count(hs::EventKind kind) const;
    // The instants the piston sticks and breaks away (render/decimate.hpp FlagEdges) in [t0, t1],
    // and the nearest of either before t0 and after t1: what snapRuns needs for a window's shading.
    FlagEdges stuckEdges(double t0, double t1) const;

private:
    std::size_t m_capacity;
    std::deque<RecordedEvent> m_events;
    std::uint64_t m_dropped = 0;
    std::array<std::size_t, static_cast<std::size_t>(hs::EventKind::Count)> m_droppedOfKind{};

    void dropFront(std::size_t n);
};

} // namespace hsui
