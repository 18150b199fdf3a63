// The time window of a figure (see figurewindow.hpp).
#include "figurewindow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsui {

TimeWindow figureWindow(const hs::Parameters& p, double start, double end, double periods)
{
    if (periods <= 0 || p.input != hs::InputKind::Sine || !(p.omega > 0))
        return {start, end};
    return {std::max(start, end - periods * 2.0 * std::numbers::pi / p.omega), end};
}

std::span<const hs::Sample> samplesIn(std::span<const hs::Sample> samples, TimeWindow window)
{
    // A sample within rounding of t0 belongs to the window (t0 comes from a sum of periods).
    const auto first = std::lower_bound(samples.begin(), samples.end(), window.t0, [](const hs::Sample& s, double t) {
        return s.t < t - 1e-9 * std::max(1.0, std::abs(t));
    });
    const auto last =
        std::upper_bound(first, samples.end(), window.t1, [](double t, const hs::Sample& s) { return t < s.t; });
    return {first, last};
}

} // namespace hsui
