// The text outputs of the studies, written once for the CLI and the GUI: the name of a sweep
// member (its legend label and its CSV file name), the sweep's summary table, and the frequency
// response table.
//
// Member names: the label is "key = value" (messages), the file stem "key=value" and the file
// "key=value.csv", the value as the parameter table writes it (memberValueText: "2", "0.05",
// "sine"). The legend of a family (the GUI's panel, its exported figure and `hydroservo-cli
// figures`) names a member by the symbol the parameter panel shows: "M = 2", "B = 0.5", or with
// the physical unit of the GUI's unit switch "M = 1.23 kg" (memberLegend).
//
// Sweep summary (summary.csv): a header "<key>," + the column names, then one row per run that
// finished without a failure, in the order of the values: the value text, then each column of
// summaryColumns() (stuck fraction, fundamental of v, amplitude of y, extreme pressures, stick
// phases, breakaways, cavitation time, end-stop contacts, steady). Header and row are both
// generated from that one table, so a column is added in one place.
//
// Frequency response (freqresp.csv): one row per finished frequency, in increasing order:
//   omega, cycles, steady, then ratio and phase of v, y, p1, p2 (measured, the phases unwrapped
//   along the list by hs::unwrapPhases), then ratio and phase of v, p1 and p2 of the linearised
//   model at the same frequency.
// The linear point of a frequency is linearPoints[point.index]: both lists come from the same
// frequency grid, so the grid index pairs them exactly and in constant time (an equality of
// doubles would pair them too, but only because both hold the same bits). The linear cells stay
// empty where the linear model was refused or is infinite (an undamped pole at that frequency):
// every cell is a finite number or empty. Every number has all its digits (formatNumber), with -0
// written as 0.
#pragma once

#include "analysis.hpp"
#include "parameters.hpp"
#include "study.hpp"

#include <span>
#include <string>
#include <string_view>

namespace hs {

// "mass = 2" / "mass=2" / "mass=2.csv" for member `value` of a sweep of `spec`.
std::string memberLabel(const ParamSpec& spec, double value);
std::string memberFileStem(const ParamSpec& spec, double value);
std::string memberFileName(const ParamSpec& spec, double value);
// "M = 2" (nondimensional: factor 1, the table's unit "-" left out), or "M = 1.23 kg" with the
// display factor and unit of a physical view (6 significant digits).
std::string memberLegend(const ParamSpec& spec, double value, double factor = 1.0, std::string_view unit = {});

// One column of the sweep summary: its name and the cell of a run's analysis.
struct SummaryColumn {
    std::string_view name;
    std::string (*cell)(const Analysis&);
};
std::span<const SummaryColumn> summaryColumns();

// The summary table of a sweep (see the file header); runs that failed have no row.
std::string sweepSummaryHeader(std::string_view key);
std::string sweepSummaryRow(std::string_view valueText, const Analysis& analysis);
std::string sweepSummaryCsv(const SweepResult& sweep);

// The frequency response table (see the file header).
std::string frequencyResponseCsv(const FrequencyResponse& response);

} // namespace hs
