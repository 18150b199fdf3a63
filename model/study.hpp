// Studies made of many independent runs: a parameter sweep (a family of curves, the paper's
// Figs 7, 9, 13, 14) and the frequency response of the fundamental (the describing-function view
// of the nonlinear servo), both computed in parallel on worker threads.
//
// Parameter sweep: the base scenario is run once per value of one parameter of the table, for
// the scenario's effective duration and output step (both re-evaluated per value, since they may
// depend on omega). Each run is the same as a single Simulator::runTo(duration) with the same
// parameters and output step: the samples are bitwise the same.
//
// Frequency response of the fundamental: for each input frequency w the servo is driven by the
// sine z = A sin(w t) (the input kind is set to sine; dither is kept), run whole period by whole
// period until analyse() finds the run steady (the cycle-to-cycle change of the fundamentals of v
// and p1 between the last two cycles below the tolerance), with at least minCycles and at most
// maxCycles periods. The fundamental of v, y, p1 and p2 is then taken over the last windowCycles
// whole periods (analysis.hpp: a1 = (2/T) int x sin(w t) dt, b1 = (2/T) int x cos(w t) dt), and
// reported as the amplitude ratio |X1| / A against the spool command amplitude A and the phase
// atan2(b1, a1) (negative = lag), unwrapped along the frequency list. By default the run starts at
// y(0) = -A / w (inside the stops) so that the quasi-static motion y = y(0) + (A/w)(1 - cos w t)
// swings about mid-stroke instead of drifting into an end stop at low frequency. Where an
// amplitude is zero (the piston held by stiction throughout) its phase is 0 and carries no meaning.
//
// One run (runScenario) and the worker pool (runInParallel) are in run.hpp; the sweeps run their
// members through the batch runner (batch.hpp).
//
// Study inputs are checked here, once, for the CLI and the GUI: a value list ("0.5, 1, 2": each
// item read through the parameter table, range-checked, at most kMaxSweepValues items), a
// from / to / count range of values (the grid of frequencyGrid), a sweep member (range, the
// cross-parameter rules, the run length of checkRunLength), and the limits of a frequency
// response (checkFrequencyLimits). Messages name the key (or the limit), the bad item and the
// range.
//
#pragma once

#include "analysis.hpp"
#include "linear.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "simulator.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// The most values of one sweep (a value list or a range).
inline constexpr std::size_t kMaxSweepValues = 32;
// The most frequencies of one frequency response.
inline constexpr int kMaxFrequencyPoints = 10000;

// --- Study inputs ---

struct ValueList {
    std::vector<double> values;
    std::string error; // empty on success: names the key, the bad item and the range
};

// "0.5, 1, 2" (numbers, or choice names for a choice parameter), split at the commas, each item
// trimmed, read through the table (parseValue) and range-checked (checkRange). An empty item, a
// bad item or more than kMaxSweepValues items is refused, naming the key and the item.
ValueList parseValueList(const ParamSpec& spec, std::string_view text);
// `count` values from `from` to `to` (inclusive, the ends as text read like the items of a list),
// spaced linearly or logarithmically (frequencyGrid). A choice parameter, a count outside
// [2, kMaxSweepValues] or a log spacing with an end <= 0 is refused.
ValueList parseValueRange(const ParamSpec& spec, std::string_view fromText, std::string_view toText, int count,
                          bool logarithmic);

// The value of a member as the table writes it ("2", "sine"); a value outside the range as a number.
std::string memberValueText(const ParamSpec& spec, double value);

// Member `value` of a sweep of `spec` over `base`: the scenario, or an error that names the member
// ("coulomb = 0.5: stiction must be >= coulomb ...") when the value is out of range, breaks a
// cross-parameter rule, or gives a run without a duration or over the limits of checkRunLength().
struct SweepMember {
    Scenario scenario;
    std::string problem; // what is wrong, without the member's name
    std::string error;   // "key = value: " + problem
};
SweepMember sweepMember(const Scenario& base, const ParamSpec& spec, double value);

// --- Studies ---

// One run of a sweep.
struct SweepRun {
    std::size_t index = 0; // position in the list of values
    double value = 0;      // the swept parameter's value
    Parameters parameters;
    double duration = 0, outputStep = 0;
    std::vector<Sample> samples; // empty when the sweep kept summaries only (keepSamples)
    Analysis analysis;           // analyse(samples, parameters) over the whole run
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message; // on failure: the simulator's message
    Counters counters;
    std::vector<std::string> warnings;
};

struct SweepResult {
    std::string key;
    std::vector<double> values;
    std::vector<SweepRun> runs; // the runs that finished, in the order of the values
    bool cancelled = false;
    std::string error; // refused before any run: names the key and the value
};

// Run `base` once per value of the parameter `key`. An unknown key, an out-of-range value, or a
// value that breaks a cross-parameter rule (stiction >= coulomb, y_initial inside the stops) is
// an error naming the key and the value (sweepMember), and nothing is run.
SweepResult runSweep(const Scenario& base, std::string_view key, std::span<const double> values,
                     const StudyOptions& options = {});

// The same for a scenario that carries a family (scenario.hpp): its parameter and values.
SweepResult runFamily(const Scenario& scenario, const StudyOptions& options = {});

// The defaults, the one definition the GUI's sweep, the CLI's --points and Python's points read: 20
// frequencies, logarithmic, from 0.02 to 10 (nondimensional w T_c). That brackets the default servo's
// two frequencies a user looks for, the input's w = 0.2 and the hydraulic resonance w_h ~ 1.4
// (sqrt(2 K1 / (M K2))), by a decade below and seven times above, with about 7 points a decade; the
// lowest end stays at 0.02, not lower, since the slowest frequency's periods (314 T_c each, at least
// min-cycles of them) set the sweep's time.
struct FrequencyResponseOptions {
    double omegaFrom = 0.02;
    double omegaTo = 10.0;
    int points = 20;
    bool logarithmic = true;
    double steadyTolerance = 1e-3; // relative cycle-to-cycle change of the fundamental
    int minCycles = 5;
    int maxCycles = 200;
    int windowCycles = 3;      // whole periods the fundamental is taken over (at the end)
    int samplesPerCycle = 200; // output step = period / samplesPerCycle
    bool centreStroke = true;  // y(0) = -A / w, clamped inside the stops
};

// The limits of a frequency response: both ends inside the table's range of omega, from <= to
// (strictly below for more than one point), 1 to kMaxFrequencyPoints points, 2 <= min-cycles <=
// max-cycles <= 100000, window-cycles >= 1, 20 to 100000 samples per cycle, a tolerance in (0, 1].
// The message begins with the name of the limit and the bad value ("omega-from 0: ...",
// "points 0: ..."), the names of the CLI's options.
std::string checkFrequencyLimits(const FrequencyResponseOptions& fr);

// One frequency of the describing function.
struct FrequencyPoint {
    std::size_t index = 0;
    double omega = 0;
    Parameters parameters; // exactly what was run (omega, input, y_initial set)
    double outputStep = 0;
    int cycles = 0;                    // whole periods run
    bool steady = false;               // the steady criterion was met before maxCycles
    AnalysisWindow window;             // the last windowCycles periods
    Analysis analysis;                 // analyse() of the run over the window
    ResponsePoint response;            // ratios |X1| / A and phases (unwrapped over the list)
    std::vector<Sample> windowSamples; // the samples of the window, for plotting
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message;
    Counters counters;
};

struct FrequencyResponse {
    std::vector<FrequencyPoint> points;      // the points that finished, in frequency order
    Linearisation linear;                    // at (0.5, 0.5, y, 0), z = 0, y = 0 with centreStroke
    std::vector<ResponsePoint> linearPoints; // the linear response at the same frequencies
    bool cancelled = false;
    std::string error;
};

// The describing function over omegaFrom..omegaTo (see the file header).
FrequencyResponse frequencyResponse(const Parameters& base, const FrequencyResponseOptions& fr = {},
                                    const StudyOptions& options = {});

// One point of it, run on the calling thread (for tests and a single-frequency read-out). The
// phases are principal values. On refused parameters the status is Failed and the message says why.
FrequencyPoint frequencyPoint(const Parameters& base, double omega, const FrequencyResponseOptions& fr = {});

} // namespace hs
