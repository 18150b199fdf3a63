// Pages made resident ahead of their first write (see pagewarmer.hpp).
#include "sim/pagewarmer.hpp"

#include <algorithm>
#include <cstdint>

#if defined(__unix__)
#include <unistd.h>
#endif

namespace hsui {

namespace {
constexpr std::size_t chunk = std::size_t(1) << 20;

std::size_t pageSize()
{
#if defined(__unix__)
    const long size = sysconf(_SC_PAGESIZE);
    return size > 0 ? static_cast<std::size_t>(size) : 4096;
#else
    return 4096;
#endif
}
} // namespace

PageWarmer::PageWarmer(void* base, std::size_t bytes, std::size_t ahead, std::size_t written)
    : m_base(static_cast<std::byte*>(base)), m_bytes(bytes), m_ahead(ahead), m_page(pageSize())
{
    m_claimed = std::min(written, m_bytes);
    m_target = std::min(m_bytes, m_claimed + m_ahead);
    m_thread = std::thread([this] { run(); });
}

PageWarmer::~PageWarmer()
{
    {
        const std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_wake.notify_all();
    m_thread.join();
}

void PageWarmer::claim(std::size_t end)
{
    end = std::min(end, m_bytes);
    {
        std::unique_lock lock(m_mutex);
        if (end <= m_claimed)
            return;
        // The chunk in work may reach into the claim: the writer waits for it (a millisecond).
        m_wake.wait(lock, [&] { return m_busyTo <= m_busyFrom || m_busyTo <= m_claimed || m_busyFrom >= end; });
        m_claimed = end;
        m_target = std::max(m_target, std::min(m_bytes, end + m_ahead));
    }
    m_wake.notify_all();
}

std::size_t PageWarmer::covered() const
{
    const std::lock_guard lock(m_mutex);
    return std::max(m_warmed, m_claimed);
}

void PageWarmer::waitIdle() const
{
    std::unique_lock lock(m_mutex);
    m_wake.wait(lock, [this] { return m_stop || nextPage() >= m_target; });
}

std::size_t PageWarmer::nextPage() const
{
    // The first page start at or past both the warmed part and the claim (offsets from m_base).
    const auto base = reinterpret_cast<std::uintptr_t>(m_base);
    const std::uintptr_t from = base + std::max(m_warmed, m_claimed);
    return static_cast<std::size_t>((from + m_page - 1) / m_page * m_page - base);
}

void PageWarmer::run()
{
    std::unique_lock lock(m_mutex);
    for (;;) {
        m_wake.wait(lock, [this] { return m_stop || nextPage() < m_target; });
        if (m_stop)
            return;
        m_busyFrom = nextPage();
        m_busyTo = std::min(m_target, m_busyFrom + chunk);
        const std::size_t from = m_busyFrom, to = m_busyTo;
        lock.unlock();
        // One byte per page: the storage is raw (no object lives there yet) and the writer keeps
        // out of [from, to) until the chunk is done.
        for (std::size_t offset = from; offset < to; offset += m_page)
            *static_cast<volatile std::byte*>(m_base + offset) = std::byte{0};
        lock.lock();
        m_warmed = to;
        m_busyFrom = m_busyTo = 0;
        m_wake.notify_all();
    }
}

} // namespace hsui
