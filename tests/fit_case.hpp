// The fit's test case, shared by tst_fit and bench/fit_accuracy: the default system with stiction
// above coulomb and some viscous friction, over 5 input cycles (10 breakaways), recorded as y, p1
// and p2 at every output sample, noiseless or with Gaussian noise of 1 % of each signal's range;
// and a start 30 % off the true values.
#pragma once

#include "fit.hpp"
#include "measurement.hpp"
#include "parameters.hpp"
#include "scenario.hpp"
#include "study.hpp"

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <vector>

namespace hs::fitcase {

inline Scenario truth()
{
    Scenario s;
    s.name = "fit truth";
    s.cycles = 5;
    s.parameters.coulomb = 0.18;
    s.parameters.stiction = 0.24;
    s.parameters.viscous = 0.3;
    s.parameters.mass = 0.5;
    s.parameters.k1 = 95.3;
    return s;
}

inline constexpr std::array<Measured, 3> kSignals{Measured::Y, Measured::P1, Measured::P2};

// seed 0: noiseless; else noise of `noise` times each signal's range, from that seed.
inline Measurement record(const Scenario& s, unsigned seed, double noise = 0.01)
{
    const RunOutcome run = runScenario(s);
    Measurement m = measurementFromSamples(run.samples, kSignals);
    if (seed == 0)
        return m;
    std::mt19937 random(seed);
    for (Measured signal : kSignals) {
        std::vector<double>& values = m.values[static_cast<std::size_t>(signal)];
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        std::normal_distribution<double> gauss(0.0, noise * (*hi - *lo));
        for (double& v : values)
            v += gauss(random);
    }
    m.source = "synthetic, noise seed " + std::to_string(seed);
    return m;
}

// The start: each key 30 % off, alternately below and above (coulomb below, stiction above, ...).
inline Scenario start(const Scenario& truth, const std::vector<std::string>& keys, double off = 0.3)
{
    Scenario s = truth;
    int sign = -1;
    for (const std::string& key : keys) {
        const ParamSpec& spec = *findParameter(key);
        setValue(s.parameters, spec, getValue(truth.parameters, spec) * (1 + sign * off));
        sign = -sign;
    }
    return s;
}

} // namespace hs::fitcase
