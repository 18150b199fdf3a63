// Parameter sweeps and the frequency response of the fundamental (see study.hpp).
//
// Both are lists of independent runs. runInParallel() hands the indices to worker threads through
// an atomic counter; each job writes only its own slot of the result. The calling thread waits on
// a condition variable and reports progress; workers never call back into the caller.
#include "study.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <iterator>
#include <mutex>
#include <numbers>
#include <system_error>
#include <thread>

namespace hs {

namespace {

constexpr double twoPi = 2.0 * std::numbers::pi;

bool isCancelled(const std::atomic<bool>* cancel) { return cancel && cancel->load(std::memory_order_relaxed); }

// Run job(i) for every i in [0, n) on worker threads. job returns false when it was cancelled.
// Returns the number of jobs that finished; an exception inside a job ends the study with its
// message in `failure`.
std::size_t runInParallel(std::size_t n, const StudyOptions& options, const std::function<bool(std::size_t)>& job,
                          std::string& failure)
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
    for (;;) {
        changed.wait(lock, [&] { return done != reported || running == 0; });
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

// Apply one value of the swept parameter to the scenario; an error names key and value.
std::string applyValue(Scenario& s, const ParamSpec& spec, double value)
{
    if (std::string e = checkRange(spec, value); !e.empty())
        return e;
    setValue(s.parameters, spec, value);
    if (const auto problems = validate(s.parameters); !problems.empty())
        return std::string(spec.key) + " = " + formatNumber(value) + ": " + problems.front();
    if (!(s.effectiveDuration() > 0))
        return std::string(spec.key) + " = " + formatNumber(value)
               + ": the scenario has no duration (set duration, or cycles for a sine input)";
    return {};
}

// One sweep run, in chunks of about a thousand samples so that a cancel is seen soon. The
// simulator's output does not depend on how a run is split, so this equals runTo(duration).
bool runSweepMember(SweepRun& run, const std::atomic<bool>* cancel)
{
    SimulatorOptions so;
    so.outputStep = run.outputStep;
    Simulator sim(run.parameters, so);
    const double chunk = 1000.0 * run.outputStep;
    for (std::size_t k = 1;; ++k) {
        if (isCancelled(cancel))
            return false;
        const double tEnd = std::min(run.duration, static_cast<double>(k) * chunk);
        const AdvanceResult r = sim.runTo(tEnd, run.samples);
        if (r.status != AdvanceStatus::Ok) {
            run.status = r.status;
            run.message = r.message;
            break;
        }
        if (tEnd >= run.duration)
            break;
    }
    run.counters = sim.counters();
    run.warnings = sim.warnings();
    run.analysis = analyse(run.samples, run.parameters);
    return true;
}

// The parameters of one frequency point, or an error.
std::string prepareFrequency(const Parameters& base, double omega, const FrequencyResponseOptions& fr, Parameters& p)
{
    p = base;
    p.input = InputKind::Sine;
    p.omega = omega;
    if (std::string e = checkRange(*findParameter("omega"), omega); !e.empty())
        return e;
    if (!(p.amplitude > 0))
        return "amplitude must be > 0 for a frequency response, got " + formatNumber(p.amplitude);
    if (fr.centreStroke) {
        const double yStop = p.stroke * p.k2;
        p.y_initial = std::clamp(-p.amplitude / omega, -yStop, yStop);
    }
    if (const auto problems = validate(p); !problems.empty())
        return "omega = " + formatNumber(omega) + ": " + problems.front();
    return {};
}

std::string checkOptions(const FrequencyResponseOptions& fr)
{
    if (!(fr.omegaFrom > 0) || !(fr.omegaTo >= fr.omegaFrom) || !std::isfinite(fr.omegaTo))
        return "the frequency range must satisfy 0 < omega-from <= omega-to, got " + formatNumber(fr.omegaFrom) + " .. "
               + formatNumber(fr.omegaTo);
    if (fr.points < 1 || fr.points > 10000)
        return "points must be in [1, 10000], got " + std::to_string(fr.points);
    if (fr.minCycles < 2 || fr.maxCycles < fr.minCycles || fr.maxCycles > 100000)
        return "cycles must satisfy 2 <= min-cycles <= max-cycles <= 100000, got " + std::to_string(fr.minCycles)
               + " .. " + std::to_string(fr.maxCycles);
    if (fr.windowCycles < 1)
        return "window-cycles must be >= 1, got " + std::to_string(fr.windowCycles);
    if (fr.samplesPerCycle < 20 || fr.samplesPerCycle > 100000)
        return "samples-per-cycle must be in [20, 100000], got " + std::to_string(fr.samplesPerCycle);
    if (!(fr.steadyTolerance > 0))
        return "the steady tolerance must be > 0, got " + formatNumber(fr.steadyTolerance);
    return {};
}

Gain gainOf(const Fundamental& f, double amplitude) { return {f.amplitude / amplitude, f.phase}; }

// Run one prepared frequency point period by period until steady or maxCycles. Returns false if
// cancelled.
bool runFrequencyPoint(FrequencyPoint& pt, const FrequencyResponseOptions& fr, const std::atomic<bool>* cancel)
{
    const Parameters& p = pt.parameters;
    const double period = twoPi / p.omega;
    const auto perCycle = static_cast<std::size_t>(fr.samplesPerCycle);
    pt.outputStep = period / fr.samplesPerCycle;
    SimulatorOptions so;
    so.outputStep = pt.outputStep;
    Simulator sim(p, so);
    std::vector<Sample> samples;
    samples.reserve(perCycle * static_cast<std::size_t>(fr.minCycles + 1) + 1);

    for (int k = 1; k <= fr.maxCycles; ++k) {
        if (isCancelled(cancel))
            return false;
        const AdvanceResult r = sim.runTo(k * period, samples);
        if (r.status != AdvanceStatus::Ok) {
            pt.status = r.status;
            pt.message = r.message;
            break;
        }
        pt.cycles = k;
        // Steady: analyse() of the last two whole periods alone compares exactly those two.
        const std::size_t start = static_cast<std::size_t>(k - 2) * perCycle;
        if (k >= fr.minCycles && start < samples.size()) {
            const std::span<const Sample> lastTwo(samples.data() + start, samples.size() - start);
            if (analyse(lastTwo, p, {}, fr.steadyTolerance).steady.reached) {
                pt.steady = true;
                break;
            }
        }
    }

    // The fundamental over the last windowCycles whole periods.
    const int n = std::min(fr.windowCycles, pt.cycles);
    const double tEnd = pt.cycles * period;
    pt.window = {tEnd - n * period, tEnd};
    pt.analysis = analyse(samples, p, pt.window, fr.steadyTolerance);
    pt.response.omega = p.omega;
    pt.response.velocity = gainOf(pt.analysis.velocity, p.amplitude);
    pt.response.displacement = gainOf(pt.analysis.displacement, p.amplitude);
    pt.response.pressure1 = gainOf(pt.analysis.pressure1, p.amplitude);
    pt.response.pressure2 = gainOf(pt.analysis.pressure2, p.amplitude);
    const double slack = 1e-9 * period;
    std::copy_if(samples.begin(), samples.end(), std::back_inserter(pt.windowSamples), [&](const Sample& s) {
        return s.t >= pt.window.from - slack && s.t <= pt.window.to + slack;
    });
    pt.counters = sim.counters();
    return true;
}

} // namespace

SweepResult runSweep(const Scenario& base, std::string_view key, std::span<const double> values, const StudyOptions& options)
{
    SweepResult result;
    result.key = std::string(key);
    result.values.assign(values.begin(), values.end());
    const ParamSpec* spec = findParameter(key);
    if (!spec) {
        result.error = "unknown parameter '" + std::string(key) + "' for a sweep";
        return result;
    }
    if (values.empty()) {
        result.error = "a sweep of " + std::string(key) + " needs at least one value";
        return result;
    }

    // Every value is checked before any run starts.
    std::vector<SweepRun> slots(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        Scenario s = base;
        s.family = {};
        if (std::string e = applyValue(s, *spec, values[i]); !e.empty()) {
            result.error = "sweep value " + std::to_string(i + 1) + " of " + std::string(key) + ": " + e;
            return result;
        }
        slots[i].index = i;
        slots[i].value = values[i];
        slots[i].parameters = s.parameters;
        slots[i].duration = s.effectiveDuration();
        slots[i].outputStep = s.effectiveOutputStep();
    }

    std::vector<char> finished(values.size(), 0);
    const std::size_t done = runInParallel(
        values.size(), options,
        [&](std::size_t i) {
            finished[i] = runSweepMember(slots[i], options.cancel) ? 1 : 0;
            return finished[i] != 0;
        },
        result.error);
    result.cancelled = done < values.size() && result.error.empty();
    for (std::size_t i = 0; i < slots.size(); ++i)
        if (finished[i])
            result.runs.push_back(std::move(slots[i]));
    return result;
}

SweepResult runFamily(const Scenario& scenario, const StudyOptions& options)
{
    if (scenario.family.empty()) {
        SweepResult result;
        result.error = "the scenario '" + scenario.name + "' has no family (a parameter with several values)";
        return result;
    }
    return runSweep(scenario, scenario.family.parameter, scenario.family.values, options);
}

FrequencyPoint frequencyPoint(const Parameters& base, double omega, const FrequencyResponseOptions& fr)
{
    FrequencyPoint pt;
    pt.omega = omega;
    std::string e = checkOptions(fr);
    if (e.empty())
        e = prepareFrequency(base, omega, fr, pt.parameters);
    if (!e.empty()) {
        pt.status = AdvanceStatus::Failed;
        pt.message = e;
        return pt;
    }
    runFrequencyPoint(pt, fr, nullptr);
    return pt;
}

FrequencyResponse frequencyResponse(const Parameters& base, const FrequencyResponseOptions& fr, const StudyOptions& options)
{
    FrequencyResponse result;
    if (result.error = checkOptions(fr); !result.error.empty())
        return result;

    // Every frequency is checked before any run starts.
    const std::vector<double> omegas = frequencyGrid(fr.omegaFrom, fr.omegaTo, fr.points, fr.logarithmic);
    std::vector<FrequencyPoint> slots(omegas.size());
    for (std::size_t i = 0; i < omegas.size(); ++i) {
        slots[i].index = i;
        slots[i].omega = omegas[i];
        if (result.error = prepareFrequency(base, omegas[i], fr, slots[i].parameters); !result.error.empty())
            return result;
    }

    // The linear model at the centre of the motion, for the overlay.
    Parameters sine = base;
    sine.input = InputKind::Sine;
    OperatingPoint op = defaultOperatingPoint(sine);
    if (fr.centreStroke)
        op.x[Y] = 0.0;
    result.linear = linearise(sine, op);
    if (result.linear.error.empty())
        result.linearPoints = linearResponse(result.linear, omegas);

    std::vector<char> finished(omegas.size(), 0);
    const std::size_t done = runInParallel(
        omegas.size(), options,
        [&](std::size_t i) {
            finished[i] = runFrequencyPoint(slots[i], fr, options.cancel) ? 1 : 0;
            return finished[i] != 0;
        },
        result.error);
    result.cancelled = done < omegas.size() && result.error.empty();
    for (std::size_t i = 0; i < slots.size(); ++i)
        if (finished[i])
            result.points.push_back(std::move(slots[i]));

    // Unwrap the phases along the frequencies that finished.
    std::vector<ResponsePoint> responses;
    for (const auto& pt : result.points)
        responses.push_back(pt.response);
    unwrapPhases(responses);
    for (std::size_t i = 0; i < responses.size(); ++i)
        result.points[i].response = responses[i];
    return result;
}

} // namespace hs
