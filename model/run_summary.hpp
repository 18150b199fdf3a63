// What one run comes to, in the forms the CLI, the batch runner and the Python module share:
//
// - summaryJson: the CLI's --summary (what was run, the analysis of the measure table, the
//   scales, the counters and events, the warnings, the wall times, and the comparison with a
//   measurement when there is one). hydroservo.run(...).summary is this JSON read back, so the
//   Python summary and the CLI's are the same document (the wall times aside).
// - simulationFailureMessage: the message of a run that ended early (a work cap, a failed step),
//   with the last good state.
// - runColumns / runRow: one run as a flat row (the batch's CSV and DataFrame): the
//   status and message, duration, output step and samples, every analysis measure under its
//   dotted path ("velocity.amplitude"), the counters ("counters.accepted_steps"), the events of each
//   kind ("events.stick") and the warnings joined by "; ". A row that was refused before it ran,
//   or cancelled before it started, has empty cells (missing) for what it would have measured; a
//   failed run has the numbers of what it did before it ended, and the message.
#pragma once

#include "analysis.hpp"
#include "scenario.hpp"
#include "simulator.hpp"
#include "run.hpp"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// measurementJson: a JSON object (text) put under "measurement", or empty for none.
std::string summaryJson(const Scenario& scenario, std::string_view source, const RunOutcome& run,
                        std::span<const Sample> samples, double simulationSeconds, double totalSeconds,
                        std::string_view measurementJson = {});

struct FitProblem;
struct FitResult;
// hydroservo-cli fit --summary: the fitted parameters with their errors, bounds and correlations,
// the cost, the evaluations, how the search ended, the signals compared.
// With `units` (fit_units.hpp) the values, errors, starts and bounds are in its units, each with
// its "unit" and its "nondimensional" value and error beside; fit.units names them, fit.scales
// gives the scales of the base (T_c, P_s A_p, Z_max, P_s, ...).
struct FitUnits;
std::string fitSummaryJson(const FitProblem& problem, const FitResult& result, std::string_view source,
                           const FitUnits* units = nullptr);

// "simulation failed: WHAT (last good state at t = ...: p1 = ..., p2 = ..., y = ..., v = ..., MOTION)".
std::string simulationFailureMessage(const std::string& what, double t, const StateVector& x, Motion motion);

// How a run of a batch ended.
enum class RunStatus { Ok, Refused, Failed, Cancelled };
std::string_view runStatusName(RunStatus s); // "ok", "refused", "failed", "cancelled"

// A cell of a summary row: a number or a text.
enum class ColumnKind { Number, Count, Flag, Text };
struct RunColumn {
    std::string name;
    ColumnKind kind;
};
struct RunCell {
    double number = 0;
    std::string text;     // for a Text column
    bool missing = false; // a run that never ran has no analysis: an empty cell, NaN in Python
};

// The columns of runRow, in order.
const std::vector<RunColumn>& runColumns();

// What a row holds of one run.
struct RunSummary {
    RunStatus status = RunStatus::Ok;
    std::string message; // a refusal or a failure; empty when ok
    double time = 0;     // where the run ended
    double duration = 0, outputStep = 0;
    std::size_t samples = 0;
    Analysis analysis;
    Counters counters;
    std::vector<std::string> warnings;
};
std::vector<RunCell> runRow(const RunSummary& run);

// A value as a CSV cell: numbers shortest round-trip (formatNumber), counts and flags as whole
// numbers, texts quoted when they hold a comma, a quote or a line break.
std::string runCellText(const RunColumn& column, const RunCell& cell);
// A text as a CSV cell (quoted when it holds a comma, a quote or a line break): runCellText's texts.
std::string csvTextCell(const std::string& text);

} // namespace hs
