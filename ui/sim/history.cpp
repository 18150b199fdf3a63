// Ring buffer of output samples with a fixed capacity (see history.hpp).
#include "sim/history.hpp"

#include <algorithm>

namespace hsui {

namespace {
constexpr std::size_t warmFrom = std::size_t(8) << 20;
constexpr std::size_t warmAhead = std::size_t(16) << 20;
} // namespace

History::History(std::size_t capacity) : m_capacity(std::max<std::size_t>(capacity, 1))
{
    // The whole capacity at once, as address space only: the pages are touched as samples arrive.
    // Growing by doubling instead copied the whole history in one frame (the step from 524,288 to
    // 1,000,000 samples moved 48 MiB and faulted in 92 MiB: a GUI stall of several hundred ms).
    m_data.reserve(m_capacity);
}

void History::clear()
{
    m_head = 0;
    m_size = 0;
    m_dropped = 0;
    ++m_clears;
    m_data.clear();
}

void History::append(std::span<const hs::Sample> samples)
{
    // Only the last `capacity` samples of a huge batch can survive.
    if (samples.size() > m_capacity) {
        m_dropped += m_size + samples.size() - m_capacity;
        samples = samples.subspan(samples.size() - m_capacity);
        m_head = 0;
        m_size = 0;
        m_data.clear();
    }
    // A large ring that is going to fill batch by batch (the live history, not a run recorded in
    // one go) has its pages made resident a little ahead of the samples, off the GUI thread
    // (pagewarmer.hpp): 16 MiB ahead, five frames at the most a frame drains.
    if (!m_warmer && m_capacity * sizeof(hs::Sample) >= warmFrom && m_data.size() + samples.size() < m_capacity)
        m_warmer = std::make_unique<PageWarmer>(m_data.data(), m_capacity * sizeof(hs::Sample), warmAhead,
                                                m_data.size() * sizeof(hs::Sample));
    if (m_warmer && m_data.size() < m_capacity)
        m_warmer->claim(std::min(m_capacity, m_data.size() + samples.size()) * sizeof(hs::Sample));
    for (const hs::Sample& s : samples) {
        // Fill up to the cap (within the reserved storage), then overwrite the oldest.
        if (m_data.size() < m_capacity) {
            m_data.push_back(s);
            ++m_size;
        } else if (m_size < m_capacity) {
            m_data[(m_head + m_size) % m_capacity] = s;
            ++m_size;
        } else {
            m_data[m_head] = s;
            m_head = (m_head + 1) % m_capacity;
            ++m_dropped;
        }
    }
}

std::size_t History::lowerBound(double time) const
{
    std::size_t lo = 0;
    std::size_t hi = m_size;
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (at(mid).t < time)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

std::pair<std::size_t, std::size_t> History::spanning(double t0, double t1) const
{
    std::size_t first = lowerBound(t0);
    if (first > 0)
        --first;
    std::size_t last = lowerBound(t1);
    if (last < m_size)
        ++last;
    return {first, last};
}

std::pair<double, double> History::windowEndingNow(double length) const
{
    const double tEnd = empty() ? 0.0 : back().t;
    const double t1 = std::max(length, tEnd);
    return {t1 - length, t1};
}

std::size_t History::nearest(double time) const
{
    if (m_size == 0)
        return 0;
    const std::size_t i = lowerBound(time);
    if (i == 0)
        return 0;
    if (i == m_size)
        return m_size - 1;
    return (time - at(i - 1).t <= at(i).t - time) ? i - 1 : i;
}

std::array<std::span<const hs::Sample>, 2> History::segments(std::size_t first, std::size_t last) const
{
    last = std::min(last, m_size);
    if (first >= last)
        return {};
    const std::size_t begin = (m_head + first) % m_capacity;
    const std::size_t count = last - first;
    const std::size_t head = std::min(count, m_data.size() - begin);
    return {std::span<const hs::Sample>(m_data.data() + begin, head),
            std::span<const hs::Sample>(m_data.data(), count - head)};
}

std::span<const hs::Sample> History::linearized()
{
    if (m_head != 0) {
        std::rotate(m_data.begin(), m_data.begin() + static_cast<std::ptrdiff_t>(m_head), m_data.end());
        m_head = 0;
    }
    return {m_data.data(), m_size};
}

SlidingCount::Result SlidingCount::update(const History& history, double length, Flag flag)
{
    if (history.empty()) {
        m_clears = ~std::uint64_t(0);
        return {};
    }
    const std::size_t base = history.dropped(); // absolute index of at(0)
    const std::size_t start = base + history.lowerBound(history.back().t - length);
    const std::size_t end = base + history.size();
    if (history.clears() != m_clears || length != m_length || flag != m_flag || m_front < base || start < m_front ||
        end < m_end) {
        m_clears = history.clears();
        m_length = length;
        m_flag = flag;
        m_front = m_end = start;
        m_on = 0;
    }
    for (std::size_t a = m_end; a < end; ++a)
        m_on += flag(history.at(a - base)) ? 1 : 0;
    m_end = end;
    for (std::size_t a = m_front; a < start; ++a)
        m_on -= flag(history.at(a - base)) ? 1 : 0;
    m_front = start;
    return {m_on, m_end - m_front};
}

} // namespace hsui
