// The one channel from the model thread to the GUI thread: a bounded buffer of output samples, a
// bounded buffer of the events recorded with them, plus the latest status of the model thread. The worker publishes a batch once per tick; the GUI
// drains once per frame, at most a frame's worth (see drain). Nothing else is shared between the two threads.
//
// The generation number tells the GUI that the run restarted (reset, preset): samples of an older
// generation still in the buffer are discarded, and the GUI clears its history.
#pragma once

#include "parameters.hpp"
#include "sim/eventlog.hpp"
#include "signals.hpp"
#include "simulator.hpp"

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace hsui {

// What the model thread reports with each batch.
struct ModelStatus {
    double time = 0; // simulated (nondimensional) time of the last sample
    double outputStep = 0;
    double achievedSpeed = 0; // simulated physical seconds per wall second, recent average
    double targetSpeed = 0;   // the speed asked for (times real time); 0 at max speed
    // What held the achieved speed below the target over the same recent window, if anything.
    enum class Limit { None, Machine, Display };
    Limit limit = Limit::None;
    bool running = false; // as seen by the model thread
    hs::Counters counters;
    std::vector<std::string> warnings;
    hs::Parameters parameters; // the parameter set the simulator runs with
    std::uint64_t parameterVersion = 0;
};

class SampleChannel {
public:
    // Events in flight at most: far more than a frame makes outside a chattering burst (which the
    // simulator's guard cuts off); beyond it the newest are dropped and counted.
    static constexpr std::size_t eventCapacity = 16'384;

    explicit SampleChannel(std::size_t capacity) : m_capacity(capacity) {}

    std::size_t capacity() const { return m_capacity; }
    std::size_t freeSpace() const;

    // Worker side: move a batch and its events in (beyond the free space the samples are cut, the
    // caller limits production to freeSpace()) and replace the status. Samples and events of a
    // generation other than the current are dropped.
    void publish(std::vector<hs::Sample>& batch, std::vector<RecordedEvent>& events, const ModelStatus& status,
                 std::uint64_t generation);
    // Worker side: start a new generation, discarding samples not yet drained.
    void restart(std::uint64_t generation);

    // GUI side: take the oldest pending samples, at most `limit` (appended to out, in time order),
    // and the latest status. Samples beyond the limit wait for the next frame, and the model thread
    // waits while the channel is full: the GUI's work per frame is bounded, and no sample is lost.
    struct Drained {
        std::vector<hs::Sample> samples;
        std::vector<RecordedEvent> events; // all pending (bounded by eventCapacity)
        std::uint64_t eventsDropped = 0;   // by the channel's cap, since the generation started
        ModelStatus status;
        bool hasStatus = false;
        std::uint64_t generation = 0;
    };
    void drain(Drained& out, std::size_t limit = static_cast<std::size_t>(-1));

private:
    mutable std::mutex m_mutex;
    std::size_t m_capacity;
    std::vector<hs::Sample> m_pending;
    std::vector<RecordedEvent> m_pendingEvents;
    std::uint64_t m_eventsDropped = 0;
    ModelStatus m_status;
    bool m_statusFresh = false;
    std::uint64_t m_generation = 0;
};

} // namespace hsui
