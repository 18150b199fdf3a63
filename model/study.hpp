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
// One run of a scenario (runScenario): the Simulator with the scenario's parameters and output
// step, advanced to the effective duration, in slices when asked (for a progress bar, or to see a
// cancel between chunks). The simulator's output does not depend on how a run is split, so the
// samples are bitwise those of one Simulator::runTo(duration). The CLI's run, its figures and
// sweeps, the GUI's sweeps and the test suites all run a scenario through it.
//
// Study inputs are checked here, once, for the CLI and the GUI: a value list ("0.5, 1, 2": each
// item read through the parameter table, range-checked, at most kMaxSweepValues items), a
// from / to / count range of values (the grid of frequencyGrid), a sweep member (range, the
// cross-parameter rules, the run length of checkRunLength), and the limits of a frequency
// response (checkFrequencyLimits). Messages name the key (or the limit), the bad item and the
// range.
//
// Threads: up to std::thread::hardware_concurrency() workers take the runs in turn; every run owns
// its Simulator, so nothing mutable is shared. The progress callback is called on the calling
// thread (the one inside runSweep / frequencyResponse), never on a worker. Cancellation is
// checked between chunks of each run; a cancelled study returns the runs that finished.
#pragma once

#include "analysis.hpp"
#include "linear.hpp"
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

// --- One run of a scenario ---

struct RunOptions {
    // Where the samples go; when empty they are collected in RunOutcome::samples.
    std::function<void(const Sample&)> sink;
    // > 0: advance in slices of this length (the last one ends on the duration exactly).
    double slice = 0;
    // Called after each slice with the time reached.
    std::function<void(double t)> progress;
    // Checked between steps and between slices: a set flag ends the run with status Cancelled.
    const std::atomic<bool>* cancel = nullptr;
    bool recordEvents = true;
    // Optional: SimulatorOptions::watch (every 256 steps: the integrator's time and the step
    // attempts), for the progress and the cost estimate of a long run.
    std::function<void(double t, std::uint64_t attempts)> watch{};
    // > 0: SimulatorOptions::maxAttemptsPerRun, the run's work cap in step attempts.
    std::uint64_t maxAttempts = 0;
};

struct RunOutcome {
    std::vector<Sample> samples;     // empty when RunOptions::sink took them
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message;             // on failure: the simulator's message
    double time = 0;                 // where the run ended (the last good time on a failure)
    StateVector state{};             // the state there
    Motion motion = Motion::Stuck;   // and its motion
    double outputStep = 0;
    Counters counters;
    std::vector<std::string> warnings;
    std::vector<Event> events;       // every mode transition, when RunOptions::recordEvents
    bool ok() const { return status == AdvanceStatus::Ok; }
};

// Run `scenario` for its effective duration at its effective output step (see the file header).
// The run length is not checked here: checkRunLength() before, where the scenario came from outside.
RunOutcome runScenario(const Scenario& scenario, const RunOptions& options = {});

// --- Study inputs ---

struct ValueList {
    std::vector<double> values;
    std::string error;   // empty on success: names the key, the bad item and the range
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
    std::string problem;  // what is wrong, without the member's name
    std::string error;    // "key = value: " + problem
};
SweepMember sweepMember(const Scenario& base, const ParamSpec& spec, double value);


// --- Studies ---

// done runs out of total; called on the calling thread after each run ends.
using StudyProgress = std::function<void(std::size_t done, std::size_t total)>;

// What a sweep has done so far, summed over its runs, for its cost estimate (cost_estimate.hpp).
struct StudyMeter {
    double done = 0;           // simulated time done
    double total = 0;          // simulated time in all
    std::uint64_t steps = 0;   // step attempts
};

struct StudyOptions {
    unsigned workers = 0;                  // 0: std::thread::hardware_concurrency()
    StudyProgress progress;                // optional
    const std::atomic<bool>* cancel = nullptr; // optional; true stops the study soon
    // Optional (a sweep): called on the calling thread about every tickSeconds while its runs go
    // on, with what they have done so far.
    std::function<void(const StudyMeter&)> tick{};
    double tickSeconds = 0.25;
    // A sweep: false analyses each member's samples on its worker and drops them (a sweep whose
    // output is the summary table): SweepRun::samples stays empty, and at most one run per worker
    // is held at a time (memory_budget.hpp).
    bool keepSamples = true;
};

// Run job(i) for every i in [0, n) on up to options.workers threads (the runs of a sweep, of a
// frequency response, the Jacobian columns of a fit). job returns false when it was cancelled.
// Returns the number of jobs that finished; an exception inside a job ends the study with its
// message in `failure`. options.progress is called on the calling thread, and so is `tick`,
// about every options.tickSeconds while jobs go on.
std::size_t runInParallel(std::size_t n, const StudyOptions& options, const std::function<bool(std::size_t)>& job,
                          std::string& failure, const std::function<void()>& tick = {});

// One run of a sweep.
struct SweepRun {
    std::size_t index = 0;          // position in the list of values
    double value = 0;               // the swept parameter's value
    Parameters parameters;
    double duration = 0, outputStep = 0;
    std::vector<Sample> samples;    // empty when the sweep kept summaries only (keepSamples)
    Analysis analysis;              // analyse(samples, parameters) over the whole run
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message;            // on failure: the simulator's message
    Counters counters;
    std::vector<std::string> warnings;
};

struct SweepResult {
    std::string key;
    std::vector<double> values;
    std::vector<SweepRun> runs;     // the runs that finished, in the order of the values
    bool cancelled = false;
    std::string error;              // refused before any run: names the key and the value
};

// Run `base` once per value of the parameter `key`. An unknown key, an out-of-range value, or a
// value that breaks a cross-parameter rule (stiction >= coulomb, y_initial inside the stops) is
// an error naming the key and the value (sweepMember), and nothing is run.
SweepResult runSweep(const Scenario& base, std::string_view key, std::span<const double> values,
                     const StudyOptions& options = {});

// The same for a scenario that carries a family (scenario.hpp): its parameter and values.
SweepResult runFamily(const Scenario& scenario, const StudyOptions& options = {});

struct FrequencyResponseOptions {
    double omegaFrom = 0.01;
    double omegaTo = 10.0;
    int points = 20;
    bool logarithmic = true;
    double steadyTolerance = 1e-3;  // relative cycle-to-cycle change of the fundamental
    int minCycles = 5;
    int maxCycles = 200;
    int windowCycles = 3;           // whole periods the fundamental is taken over (at the end)
    int samplesPerCycle = 200;      // output step = period / samplesPerCycle
    bool centreStroke = true;       // y(0) = -A / w, clamped inside the stops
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
    Parameters parameters;          // exactly what was run (omega, input, y_initial set)
    double outputStep = 0;
    int cycles = 0;                 // whole periods run
    bool steady = false;            // the steady criterion was met before maxCycles
    AnalysisWindow window;          // the last windowCycles periods
    Analysis analysis;              // analyse() of the run over the window
    ResponsePoint response;         // ratios |X1| / A and phases (unwrapped over the list)
    std::vector<Sample> windowSamples; // the samples of the window, for plotting
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message;
    Counters counters;
};

struct FrequencyResponse {
    std::vector<FrequencyPoint> points;  // the points that finished, in frequency order
    Linearisation linear;                // at (0.5, 0.5, y, 0), z = 0, y = 0 with centreStroke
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
