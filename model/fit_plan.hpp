// The plan of a fit (fit.cpp's internal part): the problem checked and turned into the search's
// coordinates, weights and base scenario, and the parameters at a point of the search. Not an
// interface of the model: fit.hpp is.
#pragma once

#include "fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hs::fit_detail {

// One coordinate of the search: a parameter (or the excess of stiction over coulomb) on [lo, hi].
struct Coordinate {
    const ParamSpec* spec = nullptr;
    double lo = 0, hi = 0;   // of u: the parameter's value, or the excess
    bool logScale = false;
    bool excess = false;     // u = stiction - coulomb
    FitBounds shown;         // the bounds of the parameter itself (for the report)
    double initial = 0;      // the parameter's start value
    double x0 = 0;           // the start in [0, 1]

    double toU(double x) const
    {
        x = std::clamp(x, 0.0, 1.0);
        return logScale ? lo * std::exp(x * std::log(hi / lo)) : lo + x * (hi - lo);
    }
    double toX(double u) const
    {
        const double x = logScale ? std::log(u / lo) / std::log(hi / lo) : (u - lo) / (hi - lo);
        return std::clamp(x, 0.0, 1.0);
    }
};

// Everything a fit needs, checked: the coordinates, the weights, the scenario of every run.
struct Plan {
    std::vector<Coordinate> coords;
    std::array<double, measuredCount> weights{};
    Scenario base;       // duration = the measurement's end, output step fine enough
    // The run's samples: at the measurement's own times (record_run.hpp), so the residuals carry
    // no interpolation error between output samples.
    std::shared_ptr<const std::vector<double>> sampleTimes;
    std::vector<std::string> warnings;
    std::string error;
};

// "lo:hi", as the CLI's --bounds writes them.
std::string boundsText(FitBounds b);
// The problem checked: a plan, or one with error set (naming the key and what is valid).
Plan makePlan(const FitProblem& problem);
// Apply x (the search's coordinates) to a parameter set.
Parameters parametersAt(const Plan& plan, std::span<const double> x);
// The parameters' own values at x (stiction, not its excess).
std::vector<double> valuesAt(const Plan& plan, std::span<const double> x);

} // namespace hs::fit_detail
