// Bounded buffer from the model thread to the GUI thread (see samplechannel.hpp).
#include "sim/samplechannel.hpp"

#include <algorithm>

namespace hsui {

std::size_t SampleChannel::freeSpace() const
{
    std::lock_guard lock(m_mutex);
    return m_capacity - std::min(m_capacity, m_pending.size());
}

void SampleChannel::publish(std::vector<hs::Sample>& batch, std::vector<RecordedEvent>& events,
                            const ModelStatus& status, std::uint64_t generation)
{
    std::lock_guard lock(m_mutex);
    if (generation != m_generation) {
        batch.clear();
        events.clear();
        return;
    }
    const std::size_t eventRoom = eventCapacity - std::min(eventCapacity, m_pendingEvents.size());
    const std::size_t taken = std::min(eventRoom, events.size());
    m_pendingEvents.insert(m_pendingEvents.end(), events.begin(), events.begin() + static_cast<std::ptrdiff_t>(taken));
    m_eventsDropped += events.size() - taken;
    events.clear();
    const std::size_t room = m_capacity - std::min(m_capacity, m_pending.size());
    const std::size_t n = std::min(room, batch.size());
    m_pending.insert(m_pending.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    batch.clear();
    m_status = status;
    m_statusFresh = true;
}

void SampleChannel::restart(std::uint64_t generation)
{
    std::lock_guard lock(m_mutex);
    m_pending.clear();
    m_pendingEvents.clear();
    m_eventsDropped = 0;
    m_generation = generation;
    m_statusFresh = false;
}

void SampleChannel::drain(Drained& out, std::size_t limit)
{
    std::lock_guard lock(m_mutex);
    out.generation = m_generation;
    if (m_pending.size() > limit) {
        // A frame's worth from the front; the rest moves up and waits.
        const auto end = m_pending.begin() + static_cast<std::ptrdiff_t>(limit);
        out.samples.insert(out.samples.end(), m_pending.begin(), end);
        m_pending.erase(m_pending.begin(), end);
    } else if (out.samples.empty()) {
        // Swap rather than copy: the two buffers trade places, and both keep their capacity.
        out.samples.swap(m_pending);
        m_pending.clear();
    } else {
        out.samples.insert(out.samples.end(), m_pending.begin(), m_pending.end());
        m_pending.clear();
    }
    out.events.insert(out.events.end(), m_pendingEvents.begin(), m_pendingEvents.end());
    m_pendingEvents.clear();
    out.eventsDropped = m_eventsDropped;
    out.hasStatus = m_statusFresh;
    if (m_statusFresh)
        out.status = m_status;
    m_statusFresh = false;
}

} // namespace hsui
