// The decimator (render/decimate.hpp) over a window of the GUI's history.
#pragma once

#include "decimate.hpp"
#include "sim/history.hpp"

namespace hsui {

// Samples [first, last) of the history; `out` keeps its allocations from frame to frame.
inline void digest(const History& history, std::size_t first, std::size_t last, const DigestRequest& request,
                   Digest& out)
{
    const auto pieces = history.segments(first, last);
    digest(std::span<const std::span<const hs::Sample>>(pieces), request, out);
}

} // namespace hsui
