// The parameter table and the generic access, parsing and validation that loop over it.
#include "parameters.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace hs {

namespace {

using P = Parameters;
using S = SliderScale;
using D = PhysicalDim;

const std::vector<ParamSpec>& table()
{
    // key, symbol, unit, group, description, default, min, max, slider, dimension, member
    static const std::vector<ParamSpec> specs = {
        {"mass", "M", "-", "Load", "Inertia of the load and piston, M_bar = M Z_max / (P_s A_p T_c^2)",
         0.5, 0.01, 100.0, S::Log, D::Mass, &P::mass, {}},
        {"viscous", "B", "-", "Load", "Viscous friction coefficient, B_bar = B Z_max / (P_s A_p T_c)",
         0.0, 0.0, 50.0, S::Linear, D::Viscous, &P::viscous, {}},
        {"spring", "K", "-", "Load", "Spring stiffness of the load, K_bar = K Z_max / (P_s A_p)",
         0.0, 0.0, 10.0, S::Linear, D::Spring, &P::spring, {}},
        {"coulomb", "f_c", "-", "Friction", "Coulomb (sliding) friction force, f_c = F_c / (P_s A_p)",
         0.18, 0.0, 1.0, S::Linear, D::Force, &P::coulomb, {}},
        {"stiction", "f_s", "-", "Friction",
         "Static friction (stiction) force, f_s = F_s / (P_s A_p); must be >= f_c",
         0.18, 0.0, 1.0, S::Linear, D::Force, &P::stiction, {}},
        {"underlap", "Y", "-", "Valve",
         "Lap of all four spool edges, Y_bar = Y / Z_max: > 0 underlap (open centre), 0 critical, < 0 overlap",
         0.0, -0.5, 0.5, S::Linear, D::SpoolLength, &P::underlap, {}},
        {"k1", "K1", "-", "Cylinder", "Oil stiffness group K1 = beta / P_s (95.3, 47.6, 31.8 at 70, 140, 210 bar)",
         95.3, 1.0, 1000.0, S::Log, D::None, &P::k1, {}},
        {"k2", "K2", "-", "Cylinder", "Volume group K2 = V_t / (2 A_p Z_max): half the oil volume over the swept volume per Z_max",
         200.0, 10.0, 10000.0, S::Log, D::None, &P::k2, {}},
        {"stroke", "y_stop/K2", "-", "Cylinder", "End-stop position as a fraction of K2 (the chamber volume vanishes at |y| = K2)",
         0.9, 0.1, 0.99, S::Linear, D::None, &P::stroke, {}},
        {"leak_internal", "C_i", "-", "Cylinder", "Laminar leakage across the piston, C_i_bar = C_i P_s / Q_max",
         0.0, 0.0, 1.0, S::Linear, D::Leakage, &P::leak_internal, {}},
        {"leak_external", "C_o", "-", "Cylinder", "Laminar leakage from each chamber to outside, C_o_bar = C_o P_s / Q_max",
         0.0, 0.0, 1.0, S::Linear, D::Leakage, &P::leak_external, {}},
        {"input", "input", "-", "Input", "Input: sine (open loop spool command) or step (position feedback)",
         0.0, 0.0, 1.0, S::Linear, D::None, nullptr, {"sine", "step"}},
        {"amplitude", "A", "-", "Input", "Amplitude of the sine spool command, in Z_max (the spool saturates at 1)",
         1.0, 0.0, 5.0, S::Linear, D::SpoolLength, &P::amplitude, {}},
        {"omega", "w", "-", "Input", "Frequency of the sine input, w_bar = w T_c",
         0.2, 1e-3, 100.0, S::Log, D::Frequency, &P::omega, {}},
        {"step", "r", "-", "Input", "Target position of the step input, in Z_max (applied at t = 0)",
         20.0, -1000.0, 1000.0, S::Linear, D::Displacement, &P::step, {}},
        {"feedback_gain", "K_R", "-", "Input", "Position feedback gain of the step input: u = K_R (r - y)",
         1.0, 0.0, 20.0, S::Linear, D::FeedbackGain, &P::feedback_gain, {}},
        {"dither_amplitude", "A_d", "-", "Input", "Amplitude of the dither added to the spool command, in Z_max",
         0.0, 0.0, 1.0, S::Linear, D::SpoolLength, &P::dither_amplitude, {}},
        {"dither_omega", "w_d", "-", "Input", "Frequency of the dither, w_d_bar = w_d T_c",
         5.0, 0.01, 1000.0, S::Log, D::Frequency, &P::dither_omega, {}},
        {"p1_initial", "p1(0)", "-", "Initial state", "Initial pressure of chamber 1, in P_s",
         0.5, 0.0, 1.5, S::Linear, D::Pressure, &P::p1_initial, {}},
        {"p2_initial", "p2(0)", "-", "Initial state", "Initial pressure of chamber 2, in P_s",
         0.5, 0.0, 1.5, S::Linear, D::Pressure, &P::p2_initial, {}},
        {"y_initial", "y(0)", "-", "Initial state", "Initial piston position from mid-stroke, in Z_max (inside the end stops)",
         0.0, -9900.0, 9900.0, S::Linear, D::Displacement, &P::y_initial, {}},
        {"rtol", "rtol", "-", "Solver", "Relative error tolerance of the Dormand-Prince integrator",
         1e-8, 1e-12, 1e-3, S::Log, D::None, &P::rtol, {}},
        {"atol", "atol", "-", "Solver", "Absolute error tolerance of the Dormand-Prince integrator",
         1e-10, 1e-14, 1e-3, S::Log, D::None, &P::atol, {}},
    };
    return specs;
}

std::string rangeText(const ParamSpec& spec)
{
    if (spec.isChoice()) {
        std::string s = "one of ";
        for (size_t i = 0; i < spec.choices.size(); ++i)
            s += (i ? "|" : "") + std::string(spec.choices[i]);
        return s;
    }
    return "[" + formatNumber(spec.minimum) + ", " + formatNumber(spec.maximum) + "] (" + std::string(spec.unit) + ")";
}

} // namespace

std::span<const ParamSpec> parameterTable() { return table(); }

const ParamSpec* findParameter(std::string_view key)
{
    for (const auto& s : table())
        if (s.key == key)
            return &s;
    return nullptr;
}

double getValue(const Parameters& p, const ParamSpec& spec)
{
    if (spec.isChoice())
        return static_cast<double>(static_cast<int>(p.input));
    return p.*spec.member;
}

void setValue(Parameters& p, const ParamSpec& spec, double value)
{
    if (spec.isChoice()) {
        p.input = value >= 0.5 ? InputKind::Step : InputKind::Sine;
        return;
    }
    p.*spec.member = value;
}

std::string formatNumber(double value)
{
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
    if (ec != std::errc())
        return "nan";
    return std::string(buf, end);
}

std::string formatValue(const Parameters& p, const ParamSpec& spec)
{
    if (spec.isChoice())
        return std::string(spec.choices[static_cast<size_t>(getValue(p, spec))]);
    return formatNumber(getValue(p, spec));
}

std::string checkRange(const ParamSpec& spec, double value)
{
    if (!std::isfinite(value))
        return std::string(spec.key) + " must be a finite number in " + rangeText(spec) + ", got " + formatNumber(value);
    if (value < spec.minimum || value > spec.maximum)
        return std::string(spec.key) + " must be in " + rangeText(spec) + ", got " + formatNumber(value);
    return {};
}

ParseResult parseValue(const ParamSpec& spec, std::string_view text)
{
    ParseResult r;
    if (spec.isChoice()) {
        for (size_t i = 0; i < spec.choices.size(); ++i)
            if (spec.choices[i] == text) {
                r.value = static_cast<double>(i);
                return r;
            }
        r.error = std::string(spec.key) + " must be " + rangeText(spec) + ", got '" + std::string(text) + "'";
        return r;
    }
    double v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) {
        r.error = std::string(spec.key) + " must be a number in " + rangeText(spec) + ", got '" + std::string(text) + "'";
        return r;
    }
    r.error = checkRange(spec, v);
    r.value = v;
    return r;
}

std::string setFromText(Parameters& p, std::string_view key, std::string_view text)
{
    const ParamSpec* spec = findParameter(key);
    if (!spec) {
        std::string known;
        for (const auto& s : table())
            known += (known.empty() ? "" : ", ") + std::string(s.key);
        return "unknown parameter '" + std::string(key) + "' (known: " + known + ")";
    }
    ParseResult r = parseValue(*spec, text);
    if (!r.error.empty())
        return r.error;
    setValue(p, *spec, r.value);
    return {};
}

std::vector<std::string> validate(const Parameters& p)
{
    std::vector<std::string> problems;
    for (const auto& spec : table()) {
        if (spec.isChoice())
            continue;
        if (std::string e = checkRange(spec, getValue(p, spec)); !e.empty())
            problems.push_back(e);
    }
    if (!problems.empty())
        return problems;
    // Cross-parameter constraints (MODEL.md 3 and 4).
    if (p.stiction < p.coulomb)
        problems.push_back("stiction must be >= coulomb (" + formatNumber(p.coulomb) + "), got " + formatNumber(p.stiction)
                           + ": the static friction force cannot be below the sliding one");
    const double yStop = p.stroke * p.k2;
    if (std::abs(p.y_initial) > yStop)
        problems.push_back("y_initial must be inside the end stops [" + formatNumber(-yStop) + ", " + formatNumber(yStop)
                           + "] (stroke * k2), got " + formatNumber(p.y_initial));
    return problems;
}

} // namespace hs
