// Test support for the model suites: one run collected into samples, and bitwise comparison.
#pragma once

#include "simulator.hpp"

#include <QtGlobal>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <string_view>
#include <cstdint>
#include <vector>

namespace hstest {

// A run of `duration` at the given output step (0: the default); a failure ends the test program.
inline std::vector<hs::Sample> runSamples(const hs::Parameters& p, double duration, double outputStep = 0)
{
    hs::SimulatorOptions o;
    o.outputStep = outputStep;
    hs::Simulator sim(p, o);
    std::vector<hs::Sample> out;
    const hs::AdvanceResult r = sim.runTo(duration, out);
    if (r.status != hs::AdvanceStatus::Ok)
        qFatal("simulation failed: %s", r.message.c_str());
    return out;
}

inline bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Every field of two samples equal bit for bit.
inline bool sameSample(const hs::Sample& a, const hs::Sample& b)
{
    return sameBits(a.t, b.t) && sameBits(a.z, b.z) && sameBits(a.y, b.y) && sameBits(a.v, b.v) && sameBits(a.p1, b.p1)
           && sameBits(a.p2, b.p2) && sameBits(a.friction, b.friction) && sameBits(a.drivingForce, b.drivingForce)
           && sameBits(a.qa, b.qa) && sameBits(a.qb, b.qb) && sameBits(a.u, b.u) && a.motion == b.motion
           && a.cavitating1 == b.cavitating1 && a.cavitating2 == b.cavitating2;
}

// A random valid parameter set: each number uniform over its range (log-uniform where the table's
// slider is logarithmic), zero one time in five where zero is allowed, any choice; then
// stiction >= coulomb and y_initial inside the stops, as validate() requires.
inline hs::Parameters randomValidParameters(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    hs::Parameters p;
    for (const hs::ParamSpec& spec : hs::parameterTable()) {
        if (spec.isChoice()) {
            hs::setValue(p, spec, std::floor(unit(rng) * static_cast<double>(spec.choices.size())));
            continue;
        }
        double v = 0;
        if (spec.minimum == 0 && unit(rng) < 0.2)
            v = 0;
        else if (spec.scale == hs::SliderScale::Log && spec.minimum > 0)
            v = spec.minimum * std::pow(spec.maximum / spec.minimum, unit(rng));
        else
            v = spec.minimum + (spec.maximum - spec.minimum) * unit(rng);
        hs::setValue(p, spec, std::clamp(v, spec.minimum, spec.maximum));
    }
    if (p.stiction < p.coulomb)
        std::swap(p.stiction, p.coulomb);
    const double yStop = p.stroke * p.k2;
    if (std::abs(p.y_initial) > yStop)
        p.y_initial = (2 * unit(rng) - 1) * yStop;
    return p;
}

// Position of a parameter in the table (the GUI panel's row), or -1.
inline int specIndex(std::string_view key)
{
    const auto table = hs::parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i)
        if (table[i].key == key)
            return static_cast<int>(i);
    return -1;
}

} // namespace hstest
