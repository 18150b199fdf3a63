// One run of a scenario, and many runs on worker threads: the layer under the batch runner
// (batch.hpp) and the studies (study.hpp).
//
// One run of a scenario (runScenario): the Simulator with the scenario's parameters and output
// step, advanced to the effective duration, in slices when asked (for a progress bar, or to see a
// cancel between chunks). The simulator's output does not depend on how a run is split, so the
// samples are bitwise those of one Simulator::runTo(duration). The CLI's run, its figures and
// sweeps, the GUI's sweeps and the test suites all run a scenario through it.
//
// Threads: up to std::thread::hardware_concurrency() workers take the runs in turn; every run owns
// its Simulator, so nothing mutable is shared. The progress callback is called on the calling
// thread (the one inside runSweep / frequencyResponse), never on a worker. Cancellation is
// checked between chunks of each run; a cancelled study returns the runs that finished.
#pragma once

#include "scenario.hpp"
#include "simulator.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hs {

// Whether a cancel flag (optional) is set.
inline bool isCancelled(const std::atomic<bool>* cancel)
{
    return cancel && cancel->load(std::memory_order_relaxed);
}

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
    // Optional: SimulatorOptions::sampleTimes, the samples at t = 0 and at these times (a record's
    // own times) instead of the output step; the run ends at the last of them.
    std::shared_ptr<const std::vector<double>> sampleTimes{};
    // input = measured: SimulatorOptions::command, the record's spool command.
    std::shared_ptr<const CommandTrace> command{};
};

struct RunOutcome {
    std::vector<Sample> samples; // empty when RunOptions::sink took them
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message;           // on failure: the simulator's message
    double time = 0;               // where the run ended (the last good time on a failure)
    StateVector state{};           // the state there
    Motion motion = Motion::Stuck; // and its motion
    double outputStep = 0;
    Counters counters;
    std::vector<std::string> warnings;
    std::vector<Event> events; // every mode transition, when RunOptions::recordEvents
    bool ok() const { return status == AdvanceStatus::Ok; }
};

// Run `scenario` for its effective duration at its effective output step (see the file header).
// The run length is not checked here: checkRunLength() before, where the scenario came from outside.
RunOutcome runScenario(const Scenario& scenario, const RunOptions& options = {});

// --- Many runs ---

// done runs out of total; called on the calling thread after each run ends.
using StudyProgress = std::function<void(std::size_t done, std::size_t total)>;

// What a sweep has done so far, summed over its runs, for its cost estimate (cost_estimate.hpp).
struct StudyMeter {
    double done = 0;         // simulated time done
    double total = 0;        // simulated time in all
    std::uint64_t steps = 0; // step attempts
};

struct StudyOptions {
    unsigned workers = 0;                      // 0: std::thread::hardware_concurrency()
    StudyProgress progress;                    // optional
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

} // namespace hs
