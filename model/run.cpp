// One run of a scenario and the worker pool (run.hpp).
//
// runInParallel() hands the indices to worker threads through an atomic counter; each job writes
// only its own slot of the result. The calling thread waits on a condition variable and reports
// progress; workers never call back into the caller.
#include "run.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

namespace hs {

std::size_t runInParallel(std::size_t n, const StudyOptions& options, const std::function<bool(std::size_t)>& job,
                          std::string& failure, const std::function<void()>& tick)
{
    if (n == 0)
        return 0;
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const unsigned wanted = options.workers > 0 ? std::min(options.workers, hardware) : hardware;
    const unsigned workers = static_cast<unsigned>(std::min<std::size_t>(wanted, n));

    std::mutex mutex;
    std::condition_variable changed;
    std::atomic<std::size_t> next{0};
    std::atomic<bool> abort{false};
    std::size_t done = 0;
    unsigned running = 0;

    // One worker: take the next index until none is left or the study is cancelled.
    auto work = [&] {
        for (;;) {
            if (abort.load() || isCancelled(options.cancel))
                break;
            const std::size_t i = next.fetch_add(1);
            if (i >= n)
                break;
            bool finished = false;
            try {
                finished = job(i);
            } catch (const std::exception& e) {
                const std::lock_guard lock(mutex);
                if (failure.empty())
                    failure = std::string("run ") + std::to_string(i) + " failed: " + e.what();
                abort = true;
            }
            const std::lock_guard lock(mutex);
            if (finished)
                ++done;
            changed.notify_all();
        }
        const std::lock_guard lock(mutex);
        --running;
        changed.notify_all();
    };

    // Start the workers; if no thread can be created, run the jobs on the calling thread.
    std::vector<std::jthread> threads;
    {
        const std::lock_guard lock(mutex);
        for (unsigned w = 0; w < workers; ++w) {
            try {
                threads.emplace_back(work);
                ++running;
            } catch (const std::system_error&) {
                break;
            }
        }
    }
    if (threads.empty()) {
        running = 1;
        work();
        if (options.progress && done > 0)
            options.progress(done, n);
        return done;
    }

    // Report progress on this thread until every worker has ended.
    std::size_t reported = 0;
    std::unique_lock lock(mutex);
    const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(std::max(options.tickSeconds, 0.01)));
    for (;;) {
        const auto woken = [&] { return done != reported || running == 0; };
        if (!tick) {
            changed.wait(lock, woken);
        } else if (!changed.wait_for(lock, interval, woken)) {
            lock.unlock();
            tick();
            lock.lock();
            continue;
        }
        if (done != reported) {
            reported = done;
            if (options.progress) {
                lock.unlock();
                options.progress(reported, n);
                lock.lock();
            }
            continue;
        }
        if (running == 0)
            break;
    }
    lock.unlock();
    threads.clear();
    return done;
}

RunOutcome runScenario(const Scenario& scenario, const RunOptions& options)
{
    RunOutcome outcome;
    SimulatorOptions so;
    so.outputStep = scenario.effectiveOutputStep();
    so.recordEvents = options.recordEvents;
    so.cancel = options.cancel;
    so.watch = options.watch;
    so.maxAttemptsPerRun = options.maxAttempts;
    so.sampleTimes = options.sampleTimes;
    so.command = options.command;
    Simulator sim(scenario.parameters, so);
    const double length = scenario.effectiveDuration();
    outcome.outputStep = sim.outputStep();
    if (options.sampleTimes && !options.sink)
        outcome.samples.reserve(options.sampleTimes->size() + 1);
    else if (!options.sink && outcome.outputStep > 0 && length > 0)
        outcome.samples.reserve(static_cast<std::size_t>(std::min(length / outcome.outputStep, kMaxSamples)) + 2);
    const std::function<void(const Sample&)> collect = [&](const Sample& s) { outcome.samples.push_back(s); };
    const std::function<void(const Sample&)>& sink = options.sink ? options.sink : collect;

    // One advance, or slices k * slice, the last one ending on the duration exactly.
    AdvanceResult result;
    const double slice = options.slice > 0 ? options.slice : length;
    for (std::size_t k = 1;; ++k) {
        if (isCancelled(options.cancel)) {
            result = {AdvanceStatus::Cancelled, "cancelled"};
            break;
        }
        const double target = std::min(length, static_cast<double>(k) * slice);
        result = sim.advanceTo(target, sink);
        if (options.progress)
            options.progress(target);
        if (result.status != AdvanceStatus::Ok || target >= length)
            break;
    }
    outcome.status = result.status;
    outcome.message = result.message;
    outcome.time = sim.time();
    outcome.state = sim.state();
    outcome.motion = sim.mode().motion;
    outcome.counters = sim.counters();
    outcome.warnings = sim.warnings();
    if (scenario.parameters.input == InputKind::Measured && !options.command)
        outcome.warnings.push_back("input = measured without a measured command: the spool command is 0 (give a record "
                                   "with a command column z or u)");
    if (options.recordEvents)
        outcome.events = sim.events();
    return outcome;
}

} // namespace hs
