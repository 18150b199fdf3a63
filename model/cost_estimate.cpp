// The expected wall time of a run or a study (see cost_estimate.hpp).
#include "cost_estimate.hpp"

#include <charconv>
#include <cmath>

namespace hs {

namespace {

// `significant` digits, locale-independent (std::to_chars: the GUI runs under the user's locale).
std::string digits(double value, int significant)
{
    char text[64];
    const auto [end, ec] = std::to_chars(text, text + sizeof text, value, std::chars_format::general, significant);
    return ec == std::errc() ? std::string(text, end) : std::string("?");
}

// A whole number with thousands separators: "82,000".
std::string grouped(double value)
{
    if (!(std::abs(value) < 1e15))
        return digits(value, 3);
    std::string plain = std::to_string(static_cast<long long>(std::llround(value)));
    for (int i = static_cast<int>(plain.size()) - 3; i > (plain[0] == '-' ? 1 : 0); i -= 3)
        plain.insert(static_cast<std::size_t>(i), ",");
    return plain;
}

// Seconds per step as "1.8 us", "0.45 ms".
std::string stepTime(double seconds)
{
    if (seconds < 1e-3)
        return digits(seconds * 1e6, 2) + " us";
    if (seconds < 1)
        return digits(seconds * 1e3, 2) + " ms";
    return digits(seconds, 2) + " s";
}

// Simulated time as "10,000,000" or "3.14".
std::string timeUnits(double t)
{
    return t >= 1000 ? grouped(t) : digits(t, 3);
}

} // namespace

CostEstimate estimateCost(double elapsedSeconds, double done, double total, std::uint64_t steps, double warmup)
{
    CostEstimate e;
    e.elapsed = elapsedSeconds;
    e.done = done;
    e.total = total;
    e.steps = steps;
    if (!(elapsedSeconds >= warmup) || !(done > 0) || steps == 0)
        return e;
    e.ready = true;
    e.stepsPerTime = static_cast<double>(steps) / done;
    e.secondsPerStep = elapsedSeconds / static_cast<double>(steps);
    e.remainingSeconds = std::max(0.0, total - done) * e.stepsPerTime * e.secondsPerStep;
    return e;
}

std::string formatWallTime(double seconds)
{
    if (!std::isfinite(seconds))
        return "for ever";
    if (seconds < 90)
        return digits(std::max(0.0, std::round(seconds)), 3) + " s";
    if (seconds < 90 * 60)
        return digits(std::round(seconds / 60), 3) + " min";
    if (seconds < 48 * 3600)
        return digits(seconds / 3600, 2) + " h";
    if (seconds < 365.25 * 86400 * 2)
        return grouped(std::round(seconds / 86400)) + " days";
    return digits(seconds / (365.25 * 86400), 3) + " years";
}

std::string costWarning(std::string_view what, const CostEstimate& e)
{
    return std::string(what) + " will take about " + formatWallTime(e.totalSeconds()) + " (" + grouped(e.stepsPerTime) +
           " steps per time unit over the first " + digits(e.elapsed, 2) + " s, " + stepTime(e.secondsPerStep) +
           " a step, " + timeUnits(std::max(0.0, e.total - e.done)) + " time units to go); Ctrl+C to stop";
}

std::string costProgressText(const CostEstimate& e)
{
    if (!e.ready)
        return {};
    return "about " + formatWallTime(e.remainingSeconds) + " left (" + grouped(e.stepsPerTime) +
           " steps per time unit)";
}

std::optional<CostEstimate> CostWatch::observe(double elapsedSeconds, double done, std::uint64_t steps)
{
    if (m_decided)
        return std::nullopt;
    const CostEstimate e = estimateCost(elapsedSeconds, done, m_total, steps, m_warmup);
    if (!e.ready)
        return std::nullopt;
    m_decided = true;
    if (!(e.totalSeconds() > m_threshold))
        return std::nullopt;
    return e;
}

} // namespace hs
