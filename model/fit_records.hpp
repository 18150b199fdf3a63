// The records of a fit (fit.cpp's internal part, issue 24 item 1): the nuisance keys
// (time_offset, y_offset, the initial state per record), the plan of each record, and one
// evaluation of a candidate over every record, residuals stacked. Not an interface of the model:
// fit.hpp is.
#pragma once

#include "fit_plan.hpp"

#include <atomic>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hs::fit_detail {

// One evaluation: the cost over every record, its stacked weighted residuals and their blocks.
struct Trial {
    bool ok = false; // every run finished (else: failed or refused; cost = kFailedCost)
    bool cancelled = false;
    double cost = kFailedCost;
    std::vector<double> residuals;                  // weighted, per record, per matched signal, NaN where not compared
    std::vector<std::size_t> blocks;                // the residuals of each (record, matched signal), in order
    std::vector<Sample> run;                        // record 1's (keepRun)
    MeasurementComparison comparison;               // record 1's
    std::vector<MeasurementComparison> comparisons; // every record's
};

// The runs of a fit against its deadline: how many started after it (none, when every stage
// checks it) and how many it stopped while they ran.
struct DeadlineTally {
    const std::atomic<bool>* timeUp = nullptr;
    std::atomic<int> startedLate{0};
    std::atomic<int> stopped{0};
};

// The candidate x run for every record and compared with it (fit.hpp: residuals and cost).
Trial evaluate(const Plan& plan, std::span<const double> x, const std::atomic<bool>* cancel, bool keepRun = false,
               DeadlineTally* tally = nullptr);

// The keys of the problem expanded per record (fit.hpp parseFitKey): one coordinate stub each
// (spec, name, record), or the error.
std::string expandKeys(const FitProblem& problem, std::vector<Coordinate>& out);
// The weights of one record's signals (fit.hpp FitProblem::weights), or the error (fit_plan.cpp).
std::string recordWeights(const FitProblem& problem, const Measurement& m, std::array<double, measuredCount>& weights);
// The default bounds of a nuisance key (time_offset, y_offset) for record `m`.
FitBounds nuisanceBounds(const ParamSpec& spec, const Measurement& m, const Parameters& start);
// Every record's weights, runs and nuisance coordinates, after the coordinates (record 1: the
// plan's own fields). Empty, or the error naming the record.
std::string planRecords(const FitProblem& problem, Plan& plan);
// The misfit warnings of records 2, 3, ... and every record's report (FitResult::records).
void addRecordReports(const Plan& plan, const Trial& best, FitResult& result);

// The cost of a model that meets every record's own noise (estimateNoise), weighted as the fit's.
double noiseCost(const Plan& plan);
// A start for one more local stage when the best end is a misfit on a stick-slip record
// (fit_stickslip.cpp): x0 with stiction at 0.9 times the 99th percentile of record 1's driving
// force |p1 - alpha p2 - K y| (coulomb below it). None when stiction is not fitted, record 1 lacks
// p1 or p2, or bestCost is within kStickSlipCostFactor of noiseCost.
inline constexpr double kStickSlipCostFactor = 1.5;
std::optional<std::vector<double>> stickSlipStart(const Plan& plan, std::span<const double> x0, double bestCost);

} // namespace hs::fit_detail
