// The records of a fit: nuisance keys, one plan per record, one evaluation over all of them
// (fit_records.hpp; the user's side in fit.hpp).
#include "fit_records.hpp"

#include "parameters.hpp"
#include "record_run.hpp"
#include "run.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hs {

namespace {

// The nuisance keys: not members of Parameters (member = null), a range wide enough for any
// record (the default bounds are the record's own, fit_detail::nuisanceBounds).
const ParamSpec& timeOffsetSpec()
{
    static const ParamSpec spec{
        kTimeOffsetKey,
        "tau",
        "-",
        "Record",
        "The record's time shift against the model: its y, v, p1, p2 at t are compared with the "
        "model at t - tau (tau > 0: the record lags its command)",
        0.0,
        -1e6,
        1e6,
        SliderScale::Linear,
        PhysicalDim::Time,
        nullptr,
        {},
        nullptr,
        nullptr};
    return spec;
}

const ParamSpec& yOffsetSpec()
{
    static const ParamSpec spec{
        kYOffsetKey,
        "y_off",
        "-",
        "Record",
        "The position sensor's offset: the model's y + y_offset is compared with the measured y",
        0.0,
        -9900.0,
        9900.0,
        SliderScale::Linear,
        PhysicalDim::Displacement,
        nullptr,
        {},
        nullptr,
        nullptr};
    return spec;
}

} // namespace

FitKeyName parseFitKey(std::string_view key)
{
    FitKeyName out;
    const auto at = key.find('@');
    out.base = std::string(key.substr(0, at));
    if (out.base == kTimeOffsetKey)
        out.spec = &timeOffsetSpec();
    else if (out.base == kYOffsetKey)
        out.spec = &yOffsetSpec();
    else if (out.base == kRatedFlowKey)
        out.spec = &specOf(&Parameters::flow_gain);
    else
        out.spec = findParameter(out.base);
    if (!out.spec) {
        out.error = "unknown parameter '" + std::string(key) + "' to fit (see --list-params for the keys)";
        return out;
    }
    if (at == std::string_view::npos)
        return out;
    const std::string_view n = key.substr(at + 1);
    const auto [ptr, ec] = std::from_chars(n.data(), n.data() + n.size(), out.record);
    if (n.empty() || ec != std::errc() || ptr != n.data() + n.size() || out.record < 1) {
        out.error = "'" + std::string(key) +
                    "': the record number after @ must be a whole number from 1 (KEY@N, the "
                    "N-th --measured)";
        out.spec = nullptr;
    } else if (!isPerRecordKey(*out.spec)) {
        out.error = "'" + std::string(key) +
                    "': only a per-record key (time_offset, y_offset, y_initial, p1_initial, "
                    "p2_initial) takes a record number; " +
                    out.base + " is one for all the records";
        out.spec = nullptr;
    }
    return out;
}

const ParamSpec& fitKeySpec(std::string_view key)
{
    const FitKeyName name = parseFitKey(key);
    if (!name.spec)
        throw std::invalid_argument(name.error);
    return *name.spec;
}

const ParamSpec* fitTableSpec(std::string_view key)
{
    const FitKeyName name = parseFitKey(key);
    return name.spec && name.spec->member && name.record == 0 ? name.spec : nullptr;
}

bool isPerRecordKey(const ParamSpec& spec)
{
    return &spec == &timeOffsetSpec() || &spec == &yOffsetSpec() || spec.group == "Initial state";
}

} // namespace hs

namespace hs::fit_detail {

std::string expandKeys(const FitProblem& problem, std::vector<Coordinate>& out)
{
    const int records = 1 + static_cast<int>(problem.moreMeasurements.size());
    for (const std::string& key : problem.keys) {
        const FitKeyName name = parseFitKey(key);
        if (!name.spec)
            return name.error;
        const ParamSpec& spec = *name.spec;
        if (spec.isChoice()) {
            std::string choices;
            for (std::string_view c : spec.choices)
                choices += (choices.empty() ? "" : "|") + std::string(c);
            return "'" + key + "' is a choice (" + choices +
                   "), not a number: it cannot be fitted (set it with --set " + key + "=...)";
        }
        if (name.record > records)
            return "'" + key + "': there " +
                   (records == 1 ? "is 1 record" : "are " + std::to_string(records) + " records") +
                   " (one per --measured), so N must be in [1, " + std::to_string(records) + "]";
        const auto add = [&](int record, std::string shown) -> std::string {
            for (const Coordinate& c : out)
                if (c.spec == &spec && c.record == record)
                    return "parameter '" + key + "' named twice in the keys to fit";
            Coordinate c;
            c.spec = &spec;
            c.record = record;
            c.name = std::move(shown);
            out.push_back(c);
            return {};
        };
        std::string e;
        if (!isPerRecordKey(spec))
            e = add(-1, name.base);
        else if (name.record > 0)
            e = add(name.record - 1, key);
        else
            for (int r = 0; r < records && e.empty(); ++r)
                e = add(r, records == 1 ? name.base : name.base + "@" + std::to_string(r + 1));
        if (!e.empty())
            return e;
    }
    return {};
}

FitBounds nuisanceBounds(const ParamSpec& spec, const Measurement& m, const Parameters& /*start*/)
{
    if (spec.key == kTimeOffsetKey) {
        const double span = m.size() > 1 ? m.t.back() - m.t.front() : 0;
        return span > 0 ? FitBounds{-0.1 * span, 0.1 * span} : FitBounds{-1, 1};
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    if (m.has(Measured::Y))
        for (double y : m.of(Measured::Y))
            if (std::isfinite(y)) {
                lo = std::min(lo, y);
                hi = std::max(hi, y);
            }
    const double range = hi > lo ? hi - lo : 1.0;
    return {-0.1 * range, 0.1 * range};
}

std::string planRecords(const FitProblem& problem, Plan& plan)
{
    plan.records.clear();
    RecordPlan first;
    first.measurement = &problem.measurement;
    first.weights = plan.weights;
    first.base = plan.base;
    first.sampleTimes = plan.sampleTimes;
    first.command = plan.command;
    plan.records.push_back(first);
    for (std::size_t i = 0; i < problem.moreMeasurements.size(); ++i) {
        const Measurement& m = problem.moreMeasurements[i];
        const std::string label = "record " + std::to_string(i + 2) + " (" + m.source + "): ";
        RecordPlan r;
        r.measurement = &m;
        if (m.size() < 2)
            return label + "has " + std::to_string(m.size()) + " rows: a fit needs at least two times";
        if (std::string e = recordWeights(problem, m, r.weights); !e.empty())
            return label + e;
        if (!(m.t.back() > 0))
            return label + "ends at t = " + formatNumber(m.t.back()) +
                   ": the runs start at t = 0, so its times must reach past 0";
        if (m.t.front() < 0)
            return label + recordSpan(m, m.t.back(), computeScales(problem.start.base())).notice +
                   ": shift the record's times so that it starts at t >= 0 (the runs start at t = 0)";
        if (problem.start.parameters.input == InputKind::Measured) {
            if (!m.command)
                return label + "input = measured replays each record's spool command, but this one has no command "
                               "column: add a column z (the spool position) or u (the command)";
            r.command = m.command;
        }
        r.base = problem.start;
        r.base.family = {};
        r.base.duration = m.t.back();
        r.base.cycles = 0;
        std::vector<double> d;
        for (std::size_t k = 1; k < m.t.size(); ++k)
            d.push_back(m.t[k] - m.t[k - 1]);
        std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
        r.base.outputStep =
            std::min(problem.start.effectiveOutputStep(), d[d.size() / 2] > 0 ? d[d.size() / 2] : kMaxOutputStep);
        r.sampleTimes = recordSampleTimes(m, m.t.back());
        plan.records.push_back(std::move(r));
    }
    // The nuisance coordinates of each record; a time offset's reach lengthens the record's runs.
    for (std::size_t j = 0; j < plan.coords.size(); ++j) {
        const Coordinate& c = plan.coords[j];
        if (c.record < 0 || c.spec->member)
            continue;
        RecordPlan& r = plan.records[static_cast<std::size_t>(c.record)];
        const std::string label = "record " + std::to_string(c.record + 1) + " (" + r.measurement->source + "): ";
        if (c.spec->key == kTimeOffsetKey) {
            r.timeOffset = static_cast<int>(j);
            r.base.duration = r.measurement->t.back() - std::min(0.0, c.lo);
            if (!(r.measurement->t.back() - c.hi > 0))
                return label + "time_offset's upper bound " + formatNumber(c.hi) + " reaches past the record's end " +
                       formatNumber(r.measurement->t.back()) + ": no time of the record would be left in the run";
            if (std::string e = checkRunLength(r.base); !e.empty())
                return label + "the runs over the record's span and its time offset's reach: " + e;
        } else {
            r.yOffset = static_cast<int>(j);
            if (r.weights[static_cast<std::size_t>(Measured::Y)] <= 0)
                return label + "y_offset is fitted, but the record has no y matched (a column y with a weight > 0)";
        }
    }
    return {};
}

Trial evaluate(const Plan& plan, std::span<const double> x, const std::atomic<bool>* cancel, bool keepRun,
               DeadlineTally* tally)
{
    Trial e;
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t ri = 0; ri < plan.records.size(); ++ri) {
        const RecordPlan& rp = plan.records[ri];
        const Measurement& m = *rp.measurement;
        Scenario s = rp.base;
        s.parameters = parametersAt(plan, x, static_cast<int>(ri));
        if (!validate(s.parameters).empty())
            return e;
        const double tau =
            rp.timeOffset >= 0
                ? plan.coords[static_cast<std::size_t>(rp.timeOffset)].toU(x[static_cast<std::size_t>(rp.timeOffset)])
                : 0.0;
        const double yOffset =
            rp.yOffset >= 0
                ? plan.coords[static_cast<std::size_t>(rp.yOffset)].toU(x[static_cast<std::size_t>(rp.yOffset)])
                : 0.0;
        const auto late = [&] { return tally && tally->timeUp && tally->timeUp->load(); };
        if (late())
            ++tally->startedLate;
        RunOptions options;
        options.recordEvents = false;
        options.cancel = cancel;
        options.sampleTimes = rp.sampleTimes;
        options.command = rp.command;
        if (rp.timeOffset >= 0) {
            // The model at t - tau for every record time t (those before the run's start: its initial state).
            s.duration = m.t.back() - tau;
            auto times = std::make_shared<std::vector<double>>();
            for (double t : m.t)
                if (t - tau > 0)
                    times->push_back(std::min(t - tau, s.duration));
            options.sampleTimes = std::move(times);
        }
        RunOutcome outcome = runScenario(s, options);
        if (outcome.status == AdvanceStatus::Cancelled) {
            e.cancelled = true;
            if (late())
                ++tally->stopped;
            return e;
        }
        if (!outcome.ok() || outcome.samples.empty())
            return e;
        std::vector<Sample>& run = outcome.samples;
        if (rp.timeOffset >= 0 || rp.yOffset >= 0) {
            for (Sample& q : run) {
                q.t += tau;
                q.y += yOffset;
            }
            if (rp.timeOffset >= 0) {
                if (run.front().t > m.t.front()) { // held at its initial state before the run
                    Sample held = run.front();
                    held.t = m.t.front();
                    run.insert(run.begin(), held);
                }
                // (t - tau) + tau may round below t: the record's last time stays inside the run.
                if (run.back().t < m.t.back() && m.t.back() - run.back().t <= 1e-9 * std::max(1.0, m.t.back()))
                    run.back().t = m.t.back();
            }
        }
        MeasurementComparison comparison = compareToMeasurement(run, m);
        for (std::size_t k = 0; k < measuredCount; ++k) {
            if (rp.weights[k] == 0)
                continue;
            for (double r : comparison.residual[k]) {
                const double wr = rp.weights[k] * r;
                e.residuals.push_back(wr);
                if (std::isfinite(wr)) {
                    sum += wr * wr;
                    ++n;
                }
            }
            e.blocks.push_back(comparison.residual[k].size());
        }
        if (ri == 0) {
            e.comparison = comparison;
            if (keepRun)
                e.run = std::move(run);
        }
        e.comparisons.push_back(std::move(comparison));
    }
    if (n == 0)
        return e;
    e.ok = true;
    e.cost = sum / static_cast<double>(n);
    return e;
}

void addRecordReports(const Plan& plan, const Trial& best, FitResult& result)
{
    result.records.clear();
    for (std::size_t ri = 0; ri < plan.records.size() && ri < best.comparisons.size(); ++ri) {
        const RecordPlan& rp = plan.records[ri];
        FitResult::Record r;
        r.source = rp.measurement->source;
        r.rows = rp.measurement->size();
        r.weights = rp.weights;
        r.comparison = best.comparisons[ri];
        r.diagnostics = ri == 0 ? result.diagnostics : fitDiagnostics(*rp.measurement, r.comparison, rp.weights);
        if (ri > 0)
            addSignalWarnings(r.diagnostics,
                              "record " + std::to_string(ri + 1) + " (" + r.source + "): ", result.warnings);
        result.records.push_back(std::move(r));
    }
}

} // namespace hs::fit_detail
