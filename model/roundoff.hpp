// A sum of terms that cancel (the net force at a breakaway onto f_c = f_s, the margin |F_d| - f_s
// at a breakaway instant) keeps the round-off of its terms, a few 1e-16 of their size: that is
// zero, and a read-out shows 0, not "8.47e-14". One rule for every view that shows such a sum.
#pragma once

#include <cmath>
#include <limits>

namespace hs {

// The difference, or 0 when it is within 64 ulps of `magnitude` (the sum of the terms' sizes).
inline double withoutRoundoff(double difference, double magnitude)
{
    return std::abs(difference) <= 64 * std::numeric_limits<double>::epsilon() * std::abs(magnitude) ? 0.0 : difference;
}

} // namespace hs
