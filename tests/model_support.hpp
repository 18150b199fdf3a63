// Test support for the model suites: one run collected into samples (hs::runScenario), and bitwise
// comparison over the signal table.
#pragma once

#include "signals.hpp"
#include "simulator.hpp"
#include "study.hpp"

#include <QtGlobal>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <string_view>
#include <cstdint>
#include <vector>

namespace hstest {

// A run of `duration` at the given output step (0: the default), through hs::runScenario; a
// failure ends the test program.
inline std::vector<hs::Sample> runSamples(const hs::Parameters& p, double duration, double outputStep = 0)
{
    hs::Scenario s;
    s.parameters = p;
    s.duration = duration;
    s.outputStep = outputStep;
    hs::RunOutcome r = hs::runScenario(s);
    if (!r.ok())
        qFatal("simulation failed: %s", r.message.c_str());
    return std::move(r.samples);
}

inline bool sameBits(double a, double b)
{
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Every signal of two samples equal bit for bit: the loop over the signal table covers every field
// of hs::Sample (t, the state, the flows, the forces, the motion as stuck / at_stop / mode, and the
// cavitation flags cav1 / cav2), so a new signal is compared without a change here.
inline bool sameSample(const hs::Sample& a, const hs::Sample& b)
{
    const auto table = hs::signalTable();
    return std::all_of(table.begin(), table.end(),
                       [&](const hs::SignalSpec& s) { return sameBits(s.read(a), s.read(b)); });
}

// A random valid parameter set: each number uniform over its range (log-uniform where the table's
// slider is logarithmic), zero one time in five where zero is allowed, any choice; then
// stiction >= coulomb, coulomb > 0 for LuGre and y_initial inside the stops, as validate() requires.
inline hs::Parameters randomValidParameters(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    hs::Parameters p;
    for (const hs::ParamSpec& spec : hs::parameterTable()) {
        if (spec.member == &hs::Parameters::area_ratio || spec.member == &hs::Parameters::volume_ratio)
            continue; // drawn below, from a copy of the generator
        // The spool's lag (docs/model.md section 13.6) stays off, its defaults kept: the sets are
        // the ones drawn before it existed (tst_valve_lag tests the lag).
        // The valve's flow gain (docs/model.md (13.17)) likewise stays at 1.
        if (spec.member == &hs::Parameters::flow_gain)
            continue;
        if (spec.key == "valve_dynamics" || spec.member == &hs::Parameters::valve_time_constant ||
            spec.member == &hs::Parameters::valve_frequency || spec.member == &hs::Parameters::valve_damping)
            continue;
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
    // The area ratio (docs/model.md section 13): half the sets double-rod, half single-rod with
    // alpha in [0.05, 1]. Drawn from a copy of the generator, so that the other parameters' sets
    // are the ones drawn before the single-rod cylinder existed (the stream does not shift).
    std::mt19937_64 side = rng;
    side.discard(3);
    p.area_ratio = unit(side) < 0.5 ? 1.0 : 0.05 + 0.95 * unit(side);
    // Chamber 2's volume ratio r > alpha stroke (it keeps oil at the upper stop), up to 3.
    const double rMin = p.area_ratio * p.stroke + 0.05;
    p.volume_ratio = unit(side) < 0.5 ? 1.0 : rMin + (3.0 - rMin) * unit(side);
    if (p.stiction < p.coulomb)
        std::swap(p.stiction, p.coulomb);
    // LuGre divides by g(v) >= f_c: f_c > 0.
    if (p.friction_model == hs::FrictionModel::LuGre && p.coulomb <= 0) {
        p.coulomb = p.stiction > 0 ? 0.5 * p.stiction : 0.05;
        p.stiction = std::max(p.stiction, p.coulomb);
    }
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

// No friction, no leakage, a critical valve and the spool held at full opening by the step input:
// u = K_R (r - y) with r = +-1000 saturates at z = +-1 all the way to the stop (|y| <= 198); the
// cylinder's area ratio alpha, the valve's flow gain k_Q (tst_single_rod, tst_flow_gain).
inline hs::Parameters fullOpening(double alpha, double direction, double flowGain = 1.0)
{
    hs::Parameters p;
    p.area_ratio = alpha;
    p.flow_gain = flowGain;
    p.coulomb = p.stiction = 0;
    p.mass = 0.01;
    p.k1 = 1000;
    p.k2 = 200;
    p.stroke = 0.99;
    p.input = hs::InputKind::Step;
    p.step = 1000 * direction;
    p.feedback_gain = 1;
    p.y_initial = -150 * direction;
    p.rtol = 1e-11; // the steady state to 1e-9: the default tolerances leave 1e-7
    p.atol = 1e-13;
    return p;
}

} // namespace hstest
