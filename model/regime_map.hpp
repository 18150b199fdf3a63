// Regime maps (issue 23, docs/model.md section 12): a scenario run over a grid of two numeric
// parameters, each point reduced to a few metrics and a regime class, the grid refined where the
// class (or a chosen metric) changes.
//
// - Axes: any key that the batch runner's overrides take (batch.hpp applyOverride: a parameter of
//   --list-params, physical.KEY in SI, duration, cycles, output_step), from lo to hi on a linear
//   or a logarithmic scale. A point's values are axisValue() of its integer grid coordinate at
//   the finest level, so a point shared by cells (or levels) is one run.
// - Metrics of a run (mapMetrics): stuck fraction, stick phases per input cycle, breakaways,
//   hunting amplitude (step input with feedback: peak-to-peak y over the last quarter of the run),
//   end-stop fraction, cavitation fraction, the stick phases of the last quarter, and the late
//   swing trend (the last quarter's peak-to-peak y against the third quarter's); computed from
//   the run's analysis (analysis.hpp) and its samples, so they are those of the single run at that
//   point, bit for bit (a map point is runCase() of its scenario, the batch runner's own run).
// - Classes (classify): cavitating, end_stops, then for a sine no_stick / stick_slip and for a
//   step hunting (a late motion that does not die out, with or without stick) / settled, with the
//   thresholds of MapThresholds (docs/model.md 12.3).
// - Refinement (buildMap): a coarse grid of n x n points, the corners of (n-1)^2 cells; a cell is
//   split in four (a quadtree) when the points known on its boundary disagree in class (or in the
//   chosen metric by more than a tolerance), down to `levels` splits. Each round's new points are
//   one call of the evaluator (one parallel batch). The evaluator is a parameter, so the
//   refinement can be tested on a synthetic classifier.
// - Memory: the batch runner's reduce hook computes the metrics on the worker and drops the
//   samples, so a map holds one run's samples per worker and one small MapPoint per point.
#pragma once

#include "batch.hpp"
#include "scenario.hpp"
#include "signals.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

struct MapAxis {
    std::string key;
    double lo = 0, hi = 1;
    bool log = false;
};

// "KEY=LO:HI" or "KEY=LO:HI:log" (or ":lin"). Empty on success, else why (without the option).
std::string parseMapAxis(std::string_view text, MapAxis& axis);
// The axis at fraction f in [0, 1]: lo + f (hi - lo), or lo (hi / lo)^f on a log axis.
double axisValue(const MapAxis& axis, double fraction);

enum class Regime { NoStick, StickSlip, Hunting, Settled, EndStops, Cavitating, None };
// "no_stick", "stick_slip", "hunting", "settled", "end_stops", "cavitating"; "none" for a point
// that did not run (refused) or failed.
std::string_view regimeName(Regime r);

struct MapMetrics {
    double stuckFraction = 0;
    // Without the motionless slips (a breakaway and the stick after it, y never moving by more
    // than atol + rtol |y| in between; docs/model.md 12.2):
    double stickPhasesPerCycle = 0; // sine: stick phases / whole cycles; step: the run's stick phases
    int breakaways = 0;
    double huntingAmplitude = 0;   // step input with feedback_gain > 0; else 0
    double endStopFraction = 0;    // time at a stop / the analysis window
    double cavitationFraction = 0; // cavitation_time / the analysis window
    int lateStickPhases = 0;       // stick phases starting in the last quarter of the run
    // Step input with feedback_gain > 0: (s4 - s3) / max(s3, s4) with s3, s4 the peak-to-peak y over
    // the third and the last quarter of the run (s4 = huntingAmplitude; 0 when both are 0, and for
    // any other input): in [-1, 1], about 0 for a sustained oscillation, negative for a decaying
    // one, positive for a growing one.
    double lateSwingTrend = 0;
};

struct MapThresholds {
    double cavitation = 0.01; // cavitating: cavitation fraction above this
    double endStop = 0.01;    // end_stops: end-stop fraction above this
    double hunting = 1e-3;    // hunting: amplitude above hunting * max(1, |r|) ...
    double sustained = -0.2;  // ... and the late swing trend at least this (not decaying)
    double stickPerCycle = 1; // stick_slip: at least this many stick phases per cycle
};

// The metrics of one run from its analysis (over the whole run, analysis.hpp) and its samples.
MapMetrics mapMetrics(const Scenario& scenario, const Analysis& analysis, std::span<const Sample> samples);
Regime classify(const Scenario& scenario, const MapMetrics& m, const MapThresholds& t = {});

// The metrics by name (the CSV's columns and --metric), in the CSV's order.
struct MapMetricSpec {
    std::string_view name;
    double (*read)(const MapMetrics&);
    std::string_view meaning;
};
std::span<const MapMetricSpec> mapMetricTable();
const MapMetricSpec* findMapMetric(std::string_view name);

// What the evaluator returns for one point.
struct MapValue {
    RunStatus status = RunStatus::Ok;
    std::string message;
    MapMetrics metrics;
    Regime regime = Regime::None;
};

struct MapPoint {
    int i = 0, j = 0;    // grid coordinates at the finest level (0 .. finest - 1)
    int level = 0;       // the refinement round that ran it (0: the coarse grid)
    double x = 0, y = 0; // the parameter values
    MapValue value;
};

// Runs a list of points (x, y) and returns their values in order: one round of the refinement.
using MapEvaluator = std::function<std::vector<MapValue>(std::span<const std::array<double, 2>> points)>;

struct MapOptions {
    MapAxis x, y;
    int n = 17;             // coarse points per axis (>= 2)
    int levels = 0;         // refinement levels (0: the coarse grid only)
    std::string metric;     // empty: refine on the class only; else also on this metric ...
    double tolerance = 0.1; // ... where it differs by more than this along a cell's boundary
};

// Checks of the options (n, levels, the axes: lo < hi, both > 0 on a log axis, the point count);
// empty when fine, else why, naming the option ("--n", "--refine", "--x", "--y", "--metric").
std::string checkMapOptions(const MapOptions& options);
// Points per axis at the finest level: (n - 1) 2^levels + 1.
int finestPoints(const MapOptions& options);

struct MapResult {
    std::vector<MapPoint> points; // in the order run: round by round, each round by (level, j, i)
    std::vector<std::size_t> runsPerLevel;
    bool cancelled = false;
    std::string error; // the options were refused (checkMapOptions): nothing ran
};

// The map (see the file header); `progress` (optional) after each round with the points run so far.
MapResult buildMap(const MapOptions& options, const MapEvaluator& evaluate,
                   const std::function<void(std::size_t done)>& progress = {},
                   const std::atomic<bool>* cancel = nullptr);

// The evaluator of real runs: each point is `base` with the two axis keys applied (physical keys
// first), checked as a batch case (checkCase), run through runBatch on `batch.threads` workers,
// and reduced to its metrics on the worker (BatchOptions::reduce).
MapEvaluator scenarioEvaluator(const Scenario& base, const MapOptions& options, const BatchOptions& batch,
                               const MapThresholds& thresholds = {});
// The scenario of one point (what the evaluator runs); error: why it is refused.
BatchCase mapCase(const Scenario& base, const MapOptions& options, double x, double y);

} // namespace hs
