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
    double lo = 0, hi = 0; // of u: the parameter's value, or the excess
    bool logScale = false;
    bool excess = false;        // u = stiction - coulomb
    bool defaultBounds = false; // not given: start / 10 to start x 10 (log scale), clipped to the table's range
    FitBounds shown;            // the bounds of the parameter itself (for the report)
    double initial = 0;         // the parameter's start value
    double x0 = 0;              // the start in [0, 1]
    std::string name;           // as reported: the key, or KEY@N for a per-record key of several records
    int record = -1;            // a per-record key (fit.hpp parseFitKey): its record from 0; -1: shared

    double toU(double x) const
    {
        x = std::clamp(x, 0.0, 1.0);
        // Clamped: exp(log(hi / lo)) may round above hi (a coulomb bound of the fixed stiction).
        return std::clamp(logScale ? lo * std::exp(x * std::log(hi / lo)) : lo + x * (hi - lo), lo, hi);
    }
    double toX(double u) const
    {
        const double x = logScale ? std::log(u / lo) / std::log(hi / lo) : (u - lo) / (hi - lo);
        return std::clamp(x, 0.0, 1.0);
    }
};

// One record of a fit (fit_records.cpp): its measurement, weights and runs.
struct RecordPlan {
    const Measurement* measurement = nullptr;
    std::array<double, measuredCount> weights{};
    Scenario base; // duration = the record's end (and the time offset's reach), output step
    std::shared_ptr<const std::vector<double>> sampleTimes;
    std::shared_ptr<const CommandTrace> command;
    int timeOffset = -1; // the coordinate of its time_offset, y_offset (-1: not fitted)
    int yOffset = -1;
};

// Everything a fit needs, checked: the coordinates, the weights, the scenario of every run.
struct Plan {
    std::vector<Coordinate> coords;
    std::array<double, measuredCount> weights{};
    Scenario base; // duration = the measurement's end, output step fine enough
    // The run's samples: at the measurement's own times (record_run.hpp), so the residuals carry
    // no interpolation error between output samples.
    std::shared_ptr<const std::vector<double>> sampleTimes;
    std::shared_ptr<const CommandTrace> command; // input = measured: the record's spool command
    std::vector<std::string> warnings;
    std::string error;
    std::vector<RecordPlan> records; // record 1 (the fields above) first, then the problem's moreMeasurements
};

// "lo:hi", as the CLI's --bounds writes them.
std::string boundsText(FitBounds b);
// The problem checked: a plan, or one with error set (naming the key and what is valid).
Plan makePlan(const FitProblem& problem);
// The local stage's first step in x per coordinate: `share` of the coordinate's value at x (on a
// log scale: a factor 1 + share), so that the first step follows the value, not the width of its
// bounds; a coordinate at 0 (an excess of stiction, viscous friction) steps by `share` of the
// coulomb value, or 1 % of its range. Clamped to [1e-4, 0.25].
std::vector<double> initialSteps(const Plan& plan, std::span<const double> x, double share);
// At the optimum (fit_statistics.cpp): the diagnostics per signal, the corrected standard
// errors, and the warnings of a misfit, of correlated residuals and of local starts that disagree.
void addMisfitWarnings(const Measurement& m, FitResult& result, const std::string& where = {});
// The misfit and correlated-residual warnings of one record's signals, their messages after `where`.
void addSignalWarnings(const std::vector<SignalDiagnostics>& diagnostics, const std::string& where,
                       std::vector<FitWarning>& warnings);
// Apply x (the search's coordinates) to a parameter set: the shared ones and record's own initial state.
Parameters parametersAt(const Plan& plan, std::span<const double> x, int record = 0);
// The parameters' own values at x (stiction, not its excess).
std::vector<double> valuesAt(const Plan& plan, std::span<const double> x);

} // namespace hs::fit_detail
