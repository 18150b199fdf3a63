// The recorded history of output samples on the GUI side: a ring buffer with a fixed capacity, so
// memory stays bounded however long the simulation runs. When full, the oldest samples are
// overwritten. Samples are kept in time order; lowerBound() finds the first sample at or after a
// time by binary search (the plots and the cursor read-out use it).
#pragma once

#include "signals.hpp"
#include "sim/pagewarmer.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace hsui {

class History {
public:
    // About 96 bytes per sample: 1,000,000 samples take about 92 MiB.
    static constexpr std::size_t defaultCapacity = 1'000'000;

    explicit History(std::size_t capacity = defaultCapacity);
    // Moved, never copied: the warmer holds the address of the storage, which a move keeps.
    History(const History&) = delete;
    History& operator=(const History&) = delete;
    History(History&&) noexcept = default;
    History& operator=(History&&) noexcept = default;

    std::size_t capacity() const { return m_capacity; }
    std::size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }
    // Samples dropped from the front because the cap was reached, since the last clear().
    std::size_t dropped() const { return m_dropped; }
    // How many times clear() was called: a cache of the samples is valid for one of these only.
    std::uint64_t clears() const { return m_clears; }

    void clear();
    void append(std::span<const hs::Sample> samples);

    // i-th sample in time order, 0 = oldest.
    const hs::Sample& at(std::size_t i) const { return m_data[(m_head + i) % m_capacity]; }
    const hs::Sample& back() const { return at(m_size - 1); }

    // Index of the first sample with t >= time (size() when none).
    std::size_t lowerBound(double time) const;
    // Samples [first, last) that draw the time window [t0, t1]: those inside it and one on either
    // side, so that a line enters and leaves the plot.
    std::pair<std::size_t, std::size_t> spanning(double t0, double t1) const;
    // The scrolling window of a given length: it ends at the newest sample, or at its own length
    // at the start of a run. Returns {t0, t1}.
    std::pair<double, double> windowEndingNow(double length) const;
    // Index of the sample nearest to time (size() when empty).
    std::size_t nearest(double time) const;

    // Samples [first, last) in time order as at most two contiguous pieces (the ring's wrap).
    std::array<std::span<const hs::Sample>, 2> segments(std::size_t first, std::size_t last) const;

    // Rotate the storage so that the samples are contiguous in time order, and return them.
    std::span<const hs::Sample> linearized();

private:
    std::size_t m_capacity;
    std::vector<hs::Sample> m_data;       // reserved once: its storage never moves
    std::unique_ptr<PageWarmer> m_warmer; // a large ring that fills batch by batch only
    std::size_t m_head = 0;
    std::size_t m_size = 0;
    std::size_t m_dropped = 0;
    std::uint64_t m_clears = 0;
};

// How many samples of the window [newest - length, newest] have a flag on, kept from frame to frame:
// each update visits the samples added since the last one and those that left the window, not the
// whole window (320,000 samples at a 50,000 T_c window). A clear, a change of length or of the
// flag, or samples that left the ring before they left the window, start it afresh.
class SlidingCount {
public:
    using Flag = bool (*)(const hs::Sample&);
    struct Result {
        std::size_t on = 0;
        std::size_t total = 0;
    };
    Result update(const History& history, double length, Flag flag);

private:
    std::uint64_t m_clears = ~std::uint64_t(0);
    double m_length = -1;
    Flag m_flag = nullptr;
    std::size_t m_front = 0; // absolute index (dropped() + i) of the oldest sample counted
    std::size_t m_end = 0;   // one past the newest counted
    std::size_t m_on = 0;
};

} // namespace hsui
