// Parameter sweeps and the frequency response of the fundamental (see study.hpp): lists of
// independent runs, a sweep's through the batch runner (batch.hpp), a frequency response's points
// on the worker pool (run.hpp runInParallel).
#include "study.hpp"

#include "batch.hpp"
#include "study_io.hpp"

#include <algorithm>
#include <chrono>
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

} // namespace

namespace {

// The parameters of one frequency point, or an error.
std::string prepareFrequency(const Parameters& base, double omega, const FrequencyResponseOptions& fr, Parameters& p)
{
    p = base;
    p.input = InputKind::Sine;
    p.omega = omega;
    if (std::string e = checkRange(specOf(&Parameters::omega), omega); !e.empty())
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

Gain gainOf(const Fundamental& f, double amplitude)
{
    return {f.amplitude / amplitude, f.phase};
}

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
    std::copy_if(samples.begin(), samples.end(), std::back_inserter(pt.windowSamples),
                 [&](const Sample& s) { return s.t >= pt.window.from - slack && s.t <= pt.window.to + slack; });
    pt.counters = sim.counters();
    return true;
}

// The items of a list, split at the commas and trimmed of blanks.
std::vector<std::string_view> splitItems(std::string_view text)
{
    std::vector<std::string_view> items;
    for (std::size_t from = 0;;) {
        const std::size_t comma = text.find(',', from);
        std::string_view item =
            text.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from);
        const std::size_t first = item.find_first_not_of(" \t\r\n");
        item = first == std::string_view::npos ? std::string_view()
                                               : item.substr(first, item.find_last_not_of(" \t\r\n") - first + 1);
        items.push_back(item);
        if (comma == std::string_view::npos)
            return items;
        from = comma + 1;
    }
}

// One item of a list or an end of a range: read through the table and range-checked. `what`
// names the item in a message ("value 2", "from").
std::string readItem(const ParamSpec& spec, std::string_view what, std::string_view item, double& value)
{
    const std::string key(spec.key);
    if (item.empty())
        return key + ": " + std::string(what) + " is an empty value (expected a list such as 0.5, 1, 2)";
    const ParseResult parsed = parseValue(spec, item);
    if (!parsed.error.empty())
        return key + ": " + std::string(what) + " '" + std::string(item) + "': " + parsed.error;
    if (std::string e = checkRange(spec, parsed.value); !e.empty())
        return key + ": " + std::string(what) + " '" + std::string(item) + "': " + e;
    value = parsed.value;
    return {};
}

} // namespace

ValueList parseValueList(const ParamSpec& spec, std::string_view text)
{
    ValueList out;
    const std::vector<std::string_view> items = splitItems(text);
    if (items.size() > kMaxSweepValues) {
        out.error = std::string(spec.key) + ": " + std::to_string(items.size()) + " values, at most " +
                    std::to_string(kMaxSweepValues);
        return out;
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
        double v = 0;
        if (std::string e = readItem(spec, "value " + std::to_string(i + 1), items[i], v); !e.empty())
            return {{}, e};
        out.values.push_back(v);
    }
    return out;
}

ValueList parseValueRange(const ParamSpec& spec, std::string_view fromText, std::string_view toText, int count,
                          bool logarithmic)
{
    const std::string key(spec.key);
    if (spec.isChoice())
        return {{}, key + ": a choice takes a list of its choices, not a range"};
    if (count < 2 || static_cast<std::size_t>(count) > kMaxSweepValues)
        return {{},
                key + ": count " + std::to_string(count) + " must be in [2, " + std::to_string(kMaxSweepValues) + "]"};
    const auto trimmed = [](std::string_view t) {
        const std::vector<std::string_view> one = splitItems(t);
        return one.size() == 1 ? one.front() : t;
    };
    double from = 0, to = 0;
    if (std::string e = readItem(spec, "from", trimmed(fromText), from); !e.empty())
        return {{}, e};
    if (std::string e = readItem(spec, "to", trimmed(toText), to); !e.empty())
        return {{}, e};
    if (logarithmic && !(from > 0 && to > 0))
        return {{},
                key + ": a log spacing needs both ends above 0 (from = " + formatNumber(from) +
                    ", to = " + formatNumber(to) + ")"};
    return {frequencyGrid(from, to, count, logarithmic), {}};
}

std::string memberValueText(const ParamSpec& spec, double value)
{
    if (!checkRange(spec, value).empty())
        return formatNumber(value);
    Parameters p;
    setValue(p, spec, value);
    return formatValue(p, spec);
}

SweepMember sweepMember(const Scenario& base, const ParamSpec& spec, double value)
{
    SweepMember m{base, {}, {}};
    m.scenario.family = {};
    const auto refuse = [&](std::string problem) {
        return SweepMember{{}, problem, memberLabel(spec, value) + ": " + problem};
    };
    if (std::string e = checkRange(spec, value); !e.empty())
        return refuse(e);
    setValue(m.scenario.parameters, spec, value);
    if (const auto problems = validate(m.scenario.parameters); !problems.empty())
        return refuse(problems.front());
    if (!(m.scenario.effectiveDuration() > 0))
        return refuse("the scenario has no duration (set duration, or cycles for a sine input)");
    if (std::string e = checkRunLength(m.scenario); !e.empty())
        return refuse(e);
    return m;
}

std::string checkFrequencyLimits(const FrequencyResponseOptions& fr)
{
    const ParamSpec& omega = specOf(&Parameters::omega);
    if (std::string e = checkRange(omega, fr.omegaFrom); !e.empty())
        return "omega-from " + formatNumber(fr.omegaFrom) + ": " + e;
    if (std::string e = checkRange(omega, fr.omegaTo); !e.empty())
        return "omega-to " + formatNumber(fr.omegaTo) + ": " + e;
    if (fr.points < 1 || fr.points > kMaxFrequencyPoints)
        return "points " + std::to_string(fr.points) + ": must be in [1, " + std::to_string(kMaxFrequencyPoints) + "]";
    if (fr.omegaTo < fr.omegaFrom || (fr.points > 1 && !(fr.omegaTo > fr.omegaFrom)))
        return "omega-to " + formatNumber(fr.omegaTo) + " must be above omega-from " + formatNumber(fr.omegaFrom) +
               (fr.points > 1 ? " for more than one point" : "");
    if (fr.minCycles < 2 || fr.minCycles > 100000)
        return "min-cycles " + std::to_string(fr.minCycles) + ": must be in [2, 100000]";
    if (fr.maxCycles < fr.minCycles || fr.maxCycles > 100000)
        return "max-cycles " + std::to_string(fr.maxCycles) +
               ": must be in [min-cycles = " + std::to_string(fr.minCycles) + ", 100000]";
    if (fr.windowCycles < 1)
        return "window-cycles " + std::to_string(fr.windowCycles) + ": must be >= 1";
    if (fr.samplesPerCycle < 20 || fr.samplesPerCycle > 100000)
        return "samples-per-cycle " + std::to_string(fr.samplesPerCycle) + ": must be in [20, 100000]";
    if (!(fr.steadyTolerance > 0 && fr.steadyTolerance <= 1))
        return "tolerance " + formatNumber(fr.steadyTolerance) + ": must be in (0, 1]";
    return {};
}

SweepResult runSweep(const Scenario& base, std::string_view key, std::span<const double> values,
                     const StudyOptions& options)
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

    // Every value is checked before any run starts; the members run as one batch (batch.hpp).
    std::vector<SweepRun> slots(values.size());
    std::vector<BatchCase> cases(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        const SweepMember member = sweepMember(base, *spec, values[i]);
        if (!member.error.empty()) {
            result.error = "sweep value " + std::to_string(i + 1) + " of " + std::string(key) + ": " + member.error;
            return result;
        }
        const Scenario& s = member.scenario;
        cases[i].scenario = s;
        cases[i].scenario.family = {};
        slots[i].index = i;
        slots[i].value = values[i];
        slots[i].parameters = s.parameters;
        slots[i].duration = s.effectiveDuration();
        slots[i].outputStep = s.effectiveOutputStep();
    }
    BatchOptions batch;
    batch.threads = options.workers;
    batch.keepSamples = options.keepSamples;
    batch.keepEvents = false; // a sweep keeps no events
    batch.progress = options.progress;
    batch.cancel = options.cancel;
    batch.tickSeconds = options.tickSeconds;
    batch.tick = options.tick;
    BatchResult runs = runBatch(cases, batch);
    result.cancelled = runs.cancelled;
    for (std::size_t i = 0; i < slots.size(); ++i) {
        BatchRun& run = runs.runs[i];
        if (run.summary.status == RunStatus::Cancelled)
            continue;
        SweepRun& slot = slots[i];
        slot.samples = std::move(run.samples);
        slot.status = run.summary.status == RunStatus::Ok ? AdvanceStatus::Ok : AdvanceStatus::Failed;
        slot.message = std::move(run.failure);
        slot.counters = run.summary.counters;
        slot.warnings = std::move(run.summary.warnings);
        slot.analysis = run.summary.analysis;
        result.runs.push_back(std::move(slot));
    }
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
    std::string e = checkFrequencyLimits(fr);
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

FrequencyResponse frequencyResponse(const Parameters& base, const FrequencyResponseOptions& fr,
                                    const StudyOptions& options)
{
    FrequencyResponse result;
    if (result.error = checkFrequencyLimits(fr); !result.error.empty())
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
