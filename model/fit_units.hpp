// The fit's inputs and outputs in the units a person works in (issue 24, item 2): nondimensional,
// or the physical units of the scenario's base (N, kg, N s/m, mm, bar, rad/s, ...: the display
// units of units.hpp, Scales::factor). The fit itself (fit.hpp) stays nondimensional; this is the
// one conversion at its boundary, for the CLI, the JSON summary and the GUI dialog alike. Every
// conversion is a factor, so standard errors scale with the values and correlations do not change.
#pragma once

#include "fit.hpp"
#include "units.hpp"

#include <span>
#include <string>

namespace hs {

struct FitUnits {
    bool physical = false;
    Scales scales{};
    PhysicalBase base{};

    // A parameter's value in these units is factor(spec) times its nondimensional value.
    double factor(const ParamSpec& spec) const { return physical ? scales.factor(spec.dim) : 1.0; }
    // "N", "kg", ... or the nondimensional unit text.
    std::string unit(const ParamSpec& spec) const;
    std::string name() const { return physical ? "physical" : "nondimensional"; }
};
FitUnits fitUnits(const Scenario& scenario, bool physical);

// A value with its unit, as messages write it ("800 N", "0.5").
std::string valueText(double value, const ParamSpec& spec, const FitUnits& units);

// Bounds given in these units (the CLI's --bounds), checked against the table's range in the same
// units and turned into nondimensional ones; the error names the key, the bounds and the range.
std::string boundsFromUnits(const ParamSpec& spec, FitBounds given, const FitUnits& units, FitBounds& out);

// The result's values, standard errors, starts and bounds in these units.
std::vector<FitParameter> parametersInUnits(const FitResult& r, const FitUnits& units);

// The run as CSV in physical units with the unit in each header ("t[s],z[mm],y[mm],v[mm/s],
// p1[bar],..."), the form readMeasurementCsv reads back through the same base.
std::string physicalCsv(std::span<const Sample> samples, const Scales& scales);

} // namespace hs
