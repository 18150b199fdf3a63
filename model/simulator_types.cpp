// The Simulator's small free functions (simulator.hpp): event names, counter sums, the default
// output step.
#include "simulator.hpp"

#include <numbers>

namespace hs {

std::string_view eventKindName(EventKind k)
{
    switch (k) {
    case EventKind::Stick: return "stick";
    case EventKind::Breakaway: return "breakaway";
    case EventKind::Reversal: return "reversal";
    case EventKind::StopHit: return "stop_hit";
    case EventKind::StopRelease: return "stop_release";
    case EventKind::CavitationStart: return "cavitation_start";
    case EventKind::CavitationEnd: return "cavitation_end";
    case EventKind::Count: break;
    }
    return "?";
}

std::uint64_t Counters::totalEvents() const
{
    std::uint64_t n = 0;
    for (auto e : events)
        n += e;
    return n;
}

double defaultOutputStep(const Parameters& p)
{
    if (p.input == InputKind::Sine)
        return 2.0 * std::numbers::pi / p.omega / 200.0;
    return 0.05;
}

} // namespace hs
