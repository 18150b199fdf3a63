// The batch runner and its override tables (batch.hpp).
#include "batch.hpp"

#include "parameters.hpp"
#include "text.hpp"
#include "units.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <charconv>
#include <cmath>
#include <exception>
#include <functional>
#include <set>

namespace hs {

namespace {

constexpr char unknownKeyText[] =
    "unknown key (a parameter of --list-params, physical.KEY for a physical key of --list-params in SI, or "
    "duration, cycles, output_step)";

constexpr std::string_view kRunKeys[] = {"duration", "cycles", "output_step"};

constexpr std::string_view kPhysicalPrefix = "physical.";

// "physical.mass" -> the physical key "mass"; null for anything else.
const PhysicalKey* physicalOverride(std::string_view key)
{
    if (!key.starts_with(kPhysicalPrefix))
        return nullptr;
    return findPhysicalKey(key.substr(kPhysicalPrefix.size()));
}

bool isRunKey(std::string_view key)
{
    return std::find(std::begin(kRunKeys), std::end(kRunKeys), key) != std::end(kRunKeys);
}

std::string_view trim(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

bool readNumber(std::string_view text, double& value)
{
    text = trim(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

// The run's own numbers, with the limits of a scenario file (scenario.hpp).
std::string setRunKey(Scenario& s, std::string_view key, double value)
{
    const double maximum = key == "duration" ? kMaxDuration : key == "cycles" ? kMaxCycles : kMaxOutputStep;
    if (!(value >= 0) || value > maximum)
        return "must be in [0, " + formatNumber(maximum) + "], got " + formatNumber(value);
    if (key == "duration")
        s.duration = value;
    else if (key == "cycles") {
        s.cycles = value;
        s.duration = 0; // a number of cycles replaces a duration, as --cycles does
    } else
        s.outputStep = value;
    return {};
}

std::string setPhysicalKey(Scenario& s, const PhysicalKey& key, double value)
{
    PhysicalBase base = s.base();
    Parameters p = s.parameters;
    if (std::string e = setPhysical(key, value, base, p); !e.empty())
        return e;
    s.parameters = p;
    s.physical = base;
    return {};
}

// Splits one CSV line into cells (quotes as RFC 4180 inside one line).
bool splitCells(std::string_view line, std::vector<std::string>& cells, std::string& error)
{
    cells.clear();
    std::size_t i = 0;
    for (;;) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
            ++i;
        std::string cell;
        if (i < line.size() && line[i] == '"') {
            ++i;
            for (;;) {
                if (i >= line.size()) {
                    error = "an unterminated quoted cell";
                    return false;
                }
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') {
                        cell += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                cell += line[i++];
            }
            while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
                ++i;
            if (i < line.size() && line[i] != ',') {
                error = "text after a quoted cell";
                return false;
            }
        } else {
            const std::size_t comma = line.find(',', i);
            const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
            cell = std::string(trim(line.substr(i, end - i)));
            i = end;
        }
        cells.push_back(std::move(cell));
        if (i >= line.size())
            return true;
        ++i; // the comma
    }
}

} // namespace

bool isOverrideKey(std::string_view key)
{
    return findParameter(key) || physicalOverride(key) || isRunKey(key);
}

std::string applyOverride(Scenario& scenario, std::string_view key, std::string_view value)
{
    if (const ParamSpec* spec = findParameter(key)) {
        const ParseResult r = parseValue(*spec, trim(value));
        if (!r.error.empty())
            return r.error;
        setValue(scenario.parameters, *spec, r.value);
        return {};
    }
    double number = 0;
    if (const PhysicalKey* pk = physicalOverride(key)) {
        if (!readNumber(value, number))
            return "expected a number in " + std::string(pk->unit) + ", got '" + excerptText(value) + "'";
        return setPhysicalKey(scenario, *pk, number);
    }
    if (isRunKey(key)) {
        if (!readNumber(value, number))
            return "expected a number, got '" + excerptText(value) + "'";
        return setRunKey(scenario, key, number);
    }
    return unknownKeyText;
}

std::string applyOverride(Scenario& scenario, std::string_view key, double value)
{
    if (const ParamSpec* spec = findParameter(key)) {
        if (std::string e = checkRange(*spec, value); !e.empty())
            return e;
        setValue(scenario.parameters, *spec, value);
        return {};
    }
    if (!std::isfinite(value))
        return "expected a finite number, got " + formatNumber(value);
    if (const PhysicalKey* pk = physicalOverride(key))
        return setPhysicalKey(scenario, *pk, value);
    if (isRunKey(key))
        return setRunKey(scenario, key, value);
    return unknownKeyText;
}

std::string checkCase(const Scenario& scenario)
{
    if (const std::vector<std::string> problems = validate(scenario.parameters); !problems.empty())
        return problems.front();
    return checkRunLength(scenario);
}

OverrideRead parseOverrides(std::string_view text, std::string_view sourceName)
{
    OverrideRead out;
    const std::string source = printableText(sourceName);
    if (text.size() > kMaxOverrideBytes) {
        out.error = source + ": " + std::to_string(text.size()) + " bytes, at most " +
                    std::to_string(kMaxOverrideBytes) + " bytes are read";
        return out;
    }
    std::vector<std::string> cells;
    std::string error;
    std::size_t lineNumber = 0;
    bool header = true;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        const std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        ++lineNumber;
        const std::string_view trimmed = trim(line);
        if (trimmed.empty() || trimmed.front() == '#') {
            if (end == text.size())
                break;
            continue;
        }
        if (!splitCells(line, cells, error)) {
            out.error = source + ":" + std::to_string(lineNumber) + ": " + error;
            return out;
        }
        if (header) {
            out.table.keys = cells;
            header = false;
        } else {
            if (cells.size() != out.table.keys.size()) {
                out.error = source + ":" + std::to_string(lineNumber) + ": " + std::to_string(cells.size()) +
                            " cells, the header has " + std::to_string(out.table.keys.size());
                return out;
            }
            if (out.table.rows.size() >= kMaxBatchRuns) {
                out.error = source + ":" + std::to_string(lineNumber) + ": more than " + std::to_string(kMaxBatchRuns) +
                            " rows (runs) in one batch";
                return out;
            }
            out.table.rows.push_back(cells);
        }
        if (end == text.size())
            break;
    }
    if (header)
        out.error = source + ": no header line (the first line names the keys, e.g. \"coulomb,stiction\")";
    return out;
}

OverrideRead readOverrideFile(const std::string& path)
{
    OverrideRead out;
    const std::string name = path == "-" ? std::string("standard input") : printableText(path);
    std::ifstream file;
    std::istream* in = &std::cin;
    if (path != "-") {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) {
            out.error = name + ": is a folder, not an override CSV";
            return out;
        }
        file.open(path, std::ios::binary);
        if (!file) {
            const int why = errno;
            out.error = name + (why == ENOENT ? std::string(": no such file")
                                              : ": cannot read (" + std::string(std::strerror(why)) + ")");
            return out;
        }
        in = &file;
    }
    std::string text;
    char chunk[1 << 16];
    while (text.size() <= kMaxOverrideBytes && (in->read(chunk, sizeof chunk), in->gcount() > 0))
        text.append(chunk, static_cast<std::size_t>(in->gcount()));
    if (in->bad()) {
        out.error = name + ": cannot read";
        return out;
    }
    return parseOverrides(text, name);
}

OverrideCases applyOverrides(const Scenario& base, const OverrideTable& table)
{
    OverrideCases out;
    // The header: every key known, none twice; physical keys first, base constants before loads.
    std::set<std::string_view> seen;
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < table.keys.size(); ++k) {
        const std::string& key = table.keys[k];
        if (key.empty()) {
            out.error = "column " + std::to_string(k + 1) + " has no key in the header";
            return out;
        }
        if (!isOverrideKey(key)) {
            out.error = "column " + std::to_string(k + 1) + " '" + excerptText(key) + "': " + unknownKeyText;
            return out;
        }
        if (!seen.insert(key).second) {
            out.error = "column " + std::to_string(k + 1) + " '" + excerptText(key) + "' is given twice";
            return out;
        }
        order.push_back(k);
    }
    const auto rank = [&](std::size_t k) {
        const PhysicalKey* pk = physicalOverride(table.keys[k]);
        return pk ? (pk->isBase() ? 0 : 1) : findParameter(table.keys[k]) ? 2 : 3;
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });

    out.cases.reserve(table.rows.size());
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
        BatchCase c{base, {}};
        c.scenario.family = {};
        const std::vector<std::string>& row = table.rows[r];
        for (std::size_t k : order) {
            if (k >= row.size())
                break;
            if (std::string e = applyOverride(c.scenario, table.keys[k], row[k]); !e.empty()) {
                c.error =
                    "row " + std::to_string(r + 1) + ": " + table.keys[k] + " = " + excerptText(row[k]) + ": " + e;
                break;
            }
        }
        if (c.error.empty())
            if (std::string e = checkCase(c.scenario); !e.empty())
                c.error = "row " + std::to_string(r + 1) + ": " + e;
        out.cases.push_back(std::move(c));
    }
    return out;
}

namespace {

// Where one run has got to, written by its worker (SimulatorOptions::watch) and read by the
// calling thread for BatchOptions::tick.
struct RunMeter {
    std::atomic<double> reached{0};
    std::atomic<std::uint64_t> steps{0};
};

BatchRun runMetered(const BatchCase& c, const BatchOptions& options, std::size_t index, RunMeter* meter)
{
    BatchRun run;
    run.index = index;
    RunSummary& s = run.summary;
    s.duration = c.scenario.effectiveDuration();
    s.outputStep = c.scenario.effectiveOutputStep();
    if (!c.error.empty()) {
        s.status = RunStatus::Refused;
        s.message = c.error;
        return run;
    }
    try {
        RunOptions ro;
        ro.slice = 1000.0 * s.outputStep;
        ro.cancel = options.cancel;
        ro.recordEvents = options.keepEvents;
        ro.maxAttempts = options.maxAttempts;
        if (meter)
            ro.watch = [meter, end = s.duration](double t, std::uint64_t attempts) {
                meter->reached.store(std::min(t, end), std::memory_order_relaxed);
                meter->steps.store(attempts, std::memory_order_relaxed);
            };
        // Without keepSamples the samples go to this thread's scratch vector, reused from run to
        // run: a fresh vector per run would be allocated (and, past glibc's mmap threshold, mapped
        // and faulted in page by page) for every run. In a Dask worker, whose nanny sets
        // MALLOC_TRIM_THRESHOLD_ and so fixes that threshold at 128 KiB, that cost made each run
        // 45 % slower (docs/performance.md). The samples are the same either way.
        thread_local std::vector<Sample> scratch;
        scratch.clear();
        if (!options.keepSamples) {
            ro.sink = [](const Sample& x) { scratch.push_back(x); };
            const double expected = s.outputStep > 0 ? std::floor(s.duration / s.outputStep) + 1 : 0;
            if (expected > static_cast<double>(scratch.capacity()) && expected < kMaxSamples)
                scratch.reserve(static_cast<std::size_t>(expected) + 2);
        }
        RunOutcome outcome = runScenario(c.scenario, ro);
        if (meter) {
            meter->reached.store(outcome.time, std::memory_order_relaxed);
            meter->steps.store(outcome.counters.acceptedSteps + outcome.counters.rejectedSteps,
                               std::memory_order_relaxed);
        }
        run.failure = outcome.message;
        const std::vector<Sample>& samples = options.keepSamples ? outcome.samples : scratch;
        s.time = outcome.time;
        s.samples = samples.size();
        s.counters = outcome.counters;
        s.warnings = std::move(outcome.warnings);
        run.state = outcome.state;
        run.motion = outcome.motion;
        if (outcome.status == AdvanceStatus::Cancelled) {
            s.status = RunStatus::Cancelled;
            s.message = "cancelled at t = " + formatNumber(outcome.time);
        } else if (outcome.status == AdvanceStatus::Failed) {
            s.status = RunStatus::Failed;
            s.message = simulationFailureMessage(outcome.message, outcome.time, outcome.state, outcome.motion);
        }
        s.analysis = analyse(samples, c.scenario.parameters);
        if (options.reduce)
            options.reduce(index, c.scenario, samples, run);
        scratch.clear();
        if (options.keepSamples)
            run.samples = std::move(outcome.samples);
        if (options.keepEvents)
            run.events = std::move(outcome.events);
    } catch (const std::exception& e) {
        // Out of memory in one run (or any exception of it) fails that row only.
        run.samples.clear();
        run.samples.shrink_to_fit();
        run.events.clear();
        s.status = RunStatus::Failed;
        s.message = std::string("simulation failed: ") + e.what();
        run.failure = e.what();
    }
    return run;
}

} // namespace

BatchRun runCase(const BatchCase& c, const BatchOptions& options, std::size_t index)
{
    return runMetered(c, options, index, nullptr);
}

BatchResult runBatch(std::span<const BatchCase> cases, const BatchOptions& options)
{
    BatchResult result;
    result.runs.resize(cases.size());
    std::vector<char> finished(cases.size(), 0);
    StudyOptions study;
    study.workers = options.threads;
    study.progress = options.progress;
    study.cancel = options.cancel;
    study.tickSeconds = options.tickSeconds;
    std::string failure;
    // The tick sums where the runs have got to.
    std::vector<RunMeter> meters(options.tick ? cases.size() : 0);
    double total = 0;
    for (const BatchCase& c : cases)
        total += c.error.empty() ? c.scenario.effectiveDuration() : 0.0;
    const std::function<void()> tick = [&] {
        StudyMeter m;
        m.total = total;
        for (const RunMeter& meter : meters) {
            m.done += meter.reached.load(std::memory_order_relaxed);
            m.steps += meter.steps.load(std::memory_order_relaxed);
        }
        options.tick(m);
    };
    runInParallel(
        cases.size(), study,
        [&](std::size_t i) {
            result.runs[i] = runMetered(cases[i], options, i, meters.empty() ? nullptr : &meters[i]);
            const bool cancelled = result.runs[i].summary.status == RunStatus::Cancelled;
            finished[i] = cancelled ? 0 : 1;
            return !cancelled;
        },
        failure, options.tick ? tick : std::function<void()>{});
    // Rows that never started (a cancel) or were stopped say so; runCase catches every exception,
    // so `failure` stays empty.
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (finished[i])
            continue;
        BatchRun& run = result.runs[i];
        run.index = i;
        run.summary.status = RunStatus::Cancelled;
        if (run.summary.message.empty())
            run.summary.message = failure.empty() ? "cancelled before it started" : failure;
        run.summary.duration = cases[i].scenario.effectiveDuration();
        run.summary.outputStep = cases[i].scenario.effectiveOutputStep();
        result.cancelled = true;
    }
    return result;
}

} // namespace hs
