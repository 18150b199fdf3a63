// The fit's values in physical or nondimensional units (fit_units.hpp).
#include "fit_units.hpp"

#include "parameters.hpp"
#include "scenario.hpp"
#include "text.hpp"

#include <charconv>

namespace hs {

std::string FitUnits::unit(const ParamSpec& spec) const
{
    return physical ? std::string(physicalUnit(spec.dim)) : std::string(spec.unit);
}

FitUnits fitUnits(const Scenario& scenario, bool physical)
{
    FitUnits u;
    u.physical = physical;
    u.base = scenario.base();
    u.scales = computeScales(u.base);
    return u;
}

std::string valueText(double value, const ParamSpec& spec, const FitUnits& units)
{
    const std::string unit = units.unit(spec);
    return formatReadable(value) + (unit.empty() || unit == "-" ? std::string() : " " + unit);
}

std::string boundsFromUnits(const ParamSpec& spec, FitBounds given, const FitUnits& units, FitBounds& out)
{
    const double f = units.factor(spec);
    const std::string unit = units.unit(spec) == "-" ? std::string() : " " + units.unit(spec);
    const std::string shown =
        std::string(spec.key) + "=" + formatReadable(given.lo) + ":" + formatReadable(given.hi) + unit;
    const double lo = spec.minimum * f, hi = spec.maximum * f;
    if (given.lo < lo * (1 - 1e-12) - 1e-300 || given.hi > hi * (1 + 1e-12) + 1e-300)
        return "bounds " + shown + ": must lie inside the table's range [" + formatReadable(lo) + ", " +
               formatReadable(hi) + "]" + unit + (units.physical ? " (at this physical base)" : "");
    out = {std::max(given.lo / f, spec.minimum), std::min(given.hi / f, spec.maximum)};
    return {};
}

std::vector<FitParameter> parametersInUnits(const FitResult& r, const FitUnits& units)
{
    std::vector<FitParameter> out = r.parameters;
    for (FitParameter& p : out) {
        const double f = units.factor(fitKeySpec(p.key));
        p.value *= f;
        p.stdError *= f;
        p.stdErrorCorrected *= f;
        p.initial *= f;
        p.bounds = {p.bounds.lo * f, p.bounds.hi * f};
        p.profile.lower *= f;
        p.profile.upper *= f;
        for (auto& point : p.profile.points)
            point.first *= f;
    }
    return out;
}

std::string physicalCsv(std::span<const Sample> samples, const Scales& scales)
{
    std::string text;
    const auto table = signalTable();
    for (const SignalSpec& s : table) {
        text += (text.empty() ? "" : ",") + std::string(s.key);
        if (s.key == "t")
            text += "[s]";
        else if (s.dim != PhysicalDim::None && !s.isFlag)
            text += "[" + std::string(physicalUnit(s.dim)) + "]";
    }
    text += '\n';
    char number[32];
    for (const Sample& sample : samples) {
        bool first = true;
        for (const SignalSpec& s : table) {
            const double f =
                s.key == "t" ? scales.tc : (s.dim != PhysicalDim::None && !s.isFlag ? scales.factor(s.dim) : 1.0);
            const auto [end, ec] = std::to_chars(number, number + sizeof number, s.read(sample) * f);
            if (!first)
                text += ',';
            first = false;
            text.append(number, ec == std::errc() ? end : number);
        }
        text += '\n';
    }
    return text;
}

} // namespace hs
