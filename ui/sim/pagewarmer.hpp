// Memory made resident ahead of its first write, on a thread of its own. The history's ring is
// reserved as address space (92 MiB at its default capacity) and its pages come into use as samples
// arrive. A first write to a page costs far more than the write: on the virtual machines this
// project is built and tested on, 3 MiB of fresh pages (a frame's worth of samples at maximum
// speed) took the GUI thread 9 ms against 0.1 ms for the same writes into pages already used, and
// asking the guest kernel to populate them (madvise MADV_POPULATE_WRITE) did not help: the host
// backs a page at its first real write. So the warmer writes one byte into each page a little
// ahead of the samples, and the GUI thread writes into pages that are already there.
//
// It never touches a byte the writer may write: the writer claims a range before writing it, the
// warmer only writes pages wholly past the last claim, and a claim waits for the chunk (1 MiB, about
// a millisecond) the warmer may be writing inside it. Memory is made resident at most `ahead` bytes
// before it is claimed.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>

namespace hsui {

class PageWarmer {
public:
    // The region [base, base + bytes) is storage that the writer fills from its start; its first
    // `written` bytes are in use already.
    PageWarmer(void* base, std::size_t bytes, std::size_t ahead, std::size_t written = 0);
    ~PageWarmer();
    PageWarmer(const PageWarmer&) = delete;
    PageWarmer& operator=(const PageWarmer&) = delete;

    // The writer is about to write the region's first `end` bytes: from now on the warmer keeps
    // out of them, and warms up to `end + ahead`. Returns at once unless the warmer is writing a
    // chunk that overlaps the claim.
    void claim(std::size_t end);
    // Bytes of the region made resident by the warmer or claimed by the writer (for tests).
    std::size_t covered() const;
    // Block until the warmer has reached `end + ahead` of the last claim (for tests).
    void waitIdle() const;

private:
    void run();
    std::size_t nextPage() const; // the first page offset the warmer may write (under the lock)

    std::byte* m_base;
    std::size_t m_bytes;
    std::size_t m_ahead;
    std::size_t m_page;
    mutable std::mutex m_mutex;
    mutable std::condition_variable m_wake;
    std::size_t m_claimed = 0;                // the writer's bytes
    std::size_t m_target = 0;                 // where warming ends for now
    std::size_t m_warmed = 0;                 // the warmer has written the pages before this offset (or skipped them)
    std::size_t m_busyFrom = 0, m_busyTo = 0; // the chunk being written, outside the lock
    bool m_stop = false;
    std::thread m_thread;
};

} // namespace hsui
