// The batch runner: many independent runs (a list of scenarios, or one scenario and a table of
// parameter overrides) on a pool of worker threads (runInParallel, study.hpp), each returning its
// summary row (run_summary.hpp: status, message, the analysis of the CLI's --summary, counters,
// events, warnings) and, when asked, its samples and its event record.
//
// - Order and bits: the rows come back in the input order whatever the threads, and each run is
//   runScenario() of its scenario, so its samples (and so its summary) are bitwise those of the
//   same run made on its own (the CLI's plain run, hydroservo.run). Runs go in slices of a
//   thousand output steps so that a cancel is seen soon; the simulator's output does not depend
//   on the slicing (simulator.hpp).
// - Failures stay in their row: a case refused before the batch (bad override, run too long) has
//   status "refused" and the message; a run that fails (a work cap, a failed step, an exception
//   such as std::bad_alloc inside it) has status "failed", the simulator's message with the last
//   good state, and the summary of what it did. Neither stops the batch.
// - Cancel: a set flag ends the runs going on between their steps and starts no more; every row
//   not finished has status "cancelled". Progress (done, total) is reported on the calling thread.
// - Memory: without keepSamples each worker analyses its run and drops the samples, so a batch
//   holds one run per worker; with keepSamples every run's samples are held (batchMemory).
//
// Overrides: a table whose header names the keys and whose rows hold the values as text. A key is
// a parameter of the table (nondimensional, a choice by name: "input" = "step"), "physical." and a
// physical key in SI (units.hpp physicalKeys(): "physical.mass" in kg, "physical.supply_pressure"
// in Pa; the prefix, because several physical keys share their name with a nondimensional
// parameter) or one of the run's own numbers: "duration", "cycles", "output_step". Each row is applied to the base scenario (physical keys first, then parameters,
// then the run's numbers) and checked as a scenario file is (validate(), checkRunLength()).
// An unknown or repeated key refuses the whole table; a bad value refuses its row only, with a
// message "row N: KEY = VALUE: why" (N counting the data rows from 1).
#pragma once

#include "run.hpp"
#include "run_summary.hpp"
#include "scenario.hpp"
#include "simulator.hpp"

#include <atomic>
#include <filesystem>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// The most runs of one batch, and the largest override file read.
inline constexpr std::size_t kMaxBatchRuns = 10'000'000;
inline constexpr std::size_t kMaxOverrideBytes = std::size_t{1} << 30;

// One run of a batch: its scenario, or why it was refused before the batch started.
struct BatchCase {
    Scenario scenario;
    std::string error; // non-empty: refused; the row reports it and runs nothing
};

// A table of overrides (see the file header).
struct OverrideTable {
    std::vector<std::string> keys;
    std::vector<std::vector<std::string>> rows; // each as long as keys
};

// Reads an override CSV: a header of keys, then one row per run; cells trimmed, a cell may be
// quoted ("a,b" with "" for a quote), empty lines and lines starting with '#' skipped. A row with
// another number of cells than the header, a text over kMaxOverrideBytes or more than
// kMaxBatchRuns rows is refused; the message names the line.
struct OverrideRead {
    OverrideTable table;
    std::string error;
};
OverrideRead parseOverrides(std::string_view csvText, std::string_view sourceName = "overrides");
// The same from a file ("-": standard input; a FIFO or pipe is read as it comes), at most
// kMaxOverrideBytes read; a folder, a missing or unreadable file is refused naming it.
OverrideRead readOverrideFile(const std::string& path);

// The cases of `table` applied to `base` (see the file header). error: the header was refused
// (an unknown or a repeated key), and cases is empty.
struct OverrideCases {
    std::vector<BatchCase> cases;
    std::string error;
};
OverrideCases applyOverrides(const Scenario& base, const OverrideTable& table);

// One override applied to a scenario: a parameter key, a physical key or a run key with its value
// as text. Empty on success, else why (without the key: "expected a number, got 'x'").
std::string applyOverride(Scenario& scenario, std::string_view key, std::string_view value);
// The same with a number (a choice parameter takes its index).
std::string applyOverride(Scenario& scenario, std::string_view key, double value);
// Whether `key` is one applyOverride knows.
bool isOverrideKey(std::string_view key);
// The cross-parameter and run-length checks of a scenario made by overrides: empty when it can run.
std::string checkCase(const Scenario& scenario);

struct BatchRun;

struct BatchOptions {
    unsigned threads = 0;                      // 0: std::thread::hardware_concurrency()
    bool keepSamples = false;                  // BatchRun::samples
    bool keepEvents = false;                   // BatchRun::events (the event record of each run)
    StudyProgress progress;                    // optional; on the calling thread
    const std::atomic<bool>* cancel = nullptr; // optional
    double tickSeconds = 0.25;                 // how often progress is looked at
    std::uint64_t maxAttempts = 0;             // > 0: each run's work cap in step attempts
    // Optional: called on the calling thread about every tickSeconds while runs go on, with the
    // simulated time and step attempts done so far over all runs (a sweep's cost estimate).
    std::function<void(const StudyMeter&)> tick{};
    // Optional: called on the run's worker thread once its analysis is done, with the case's
    // index, its scenario and its samples (also those not kept), before they are dropped: for a
    // caller that reduces the samples to its own numbers (the regime map's metrics) without
    // holding them. Called for every case that ran (ok, failed or cancelled), never for a
    // refused one; concurrent calls have different indices.
    std::function<void(std::size_t index, const Scenario& scenario, std::span<const Sample> samples,
                       const BatchRun& run)>
        reduce{};
};

struct BatchRun {
    std::size_t index = 0;
    RunSummary summary;
    std::vector<Sample> samples; // with keepSamples (a failed run: up to where it ended)
    std::vector<Event> events;   // with keepEvents
    StateVector state{};         // where the run ended
    Motion motion = Motion::Stuck;
    std::string failure; // a failed run: the simulator's own message (summary.message adds the state)
};

struct BatchResult {
    std::vector<BatchRun> runs; // one per case, in the input order
    bool cancelled = false;
};

BatchResult runBatch(std::span<const BatchCase> cases, const BatchOptions& options = {});

// One case run as the batch runs it, on the calling thread (runBatch's worker job).
BatchRun runCase(const BatchCase& c, const BatchOptions& options, std::size_t index = 0);

} // namespace hs
