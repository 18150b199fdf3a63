// The plan of a fit (see fit_plan.hpp).
#include "fit_plan.hpp"
#include "fit_records.hpp"

#include "memory_budget.hpp"
#include "parameters.hpp"
#include "record_run.hpp"
#include "study.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace hs::fit_detail {

namespace {

double medianSpacing(const std::vector<double>& t)
{
    std::vector<double> d;
    d.reserve(t.size());
    for (std::size_t i = 1; i < t.size(); ++i)
        d.push_back(t[i] - t[i - 1]);
    if (d.empty())
        return 0;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d[d.size() / 2];
}

} // namespace

std::string boundsText(FitBounds b)
{
    return formatNumber(b.lo) + ":" + formatNumber(b.hi);
}

Plan makePlan(const FitProblem& problem)
{
    Plan plan;
    auto fail = [&](std::string message) {
        plan.error = std::move(message);
        return plan;
    };
    const Measurement& m = problem.measurement;
    const FitOptions& o = problem.options;
    const Parameters& start = problem.start.parameters;

    // The keys: known, numeric, each once, not too many; a per-record key once per record (fit_records.cpp).
    if (problem.keys.empty())
        return fail("no parameters to fit: name at least one numeric key of the parameter table (see --list-params), "
                    "e.g. coulomb,stiction,viscous");
    std::vector<Coordinate> stubs;
    if (std::string e = expandKeys(problem, stubs); !e.empty())
        return fail(e);
    if (stubs.size() > static_cast<std::size_t>(kMaxFitParameters))
        return fail(std::to_string(stubs.size()) + " parameters to fit: at most " + std::to_string(kMaxFitParameters) +
                    " at a time");
    std::vector<const ParamSpec*> specs;
    for (const Coordinate& c : stubs)
        specs.push_back(c.spec);
    if (const auto problems = validate(start); !problems.empty())
        return fail("the start scenario is invalid: " + problems.front());

    // The bounds: for fitted keys, inside the table's range, LO < HI ("KEY" for every record's
    // KEY, "KEY@N" for record N's).
    // Not given: a factor 10 either side of a positive start (log scale), clipped to the table's
    // range; the table's range for a start at 0 or a parameter that may be negative; a nuisance
    // key's own (nuisanceBounds).
    std::vector<FitBounds> bounds;
    std::vector<bool> given(specs.size(), false);
    for (const Coordinate& c : stubs)
        bounds.push_back(
            c.spec->member
                ? defaultFitBounds(*c.spec, getValue(start, *c.spec))
                : nuisanceBounds(*c.spec,
                                 c.record > 0 ? problem.moreMeasurements[static_cast<std::size_t>(c.record - 1)] : m,
                                 start));
    for (const auto& entry : problem.bounds) {
        // Not a structured binding: clang (the fuzz build) does not capture those in a lambda.
        const std::string& key = entry.first;
        const FitBounds& b = entry.second;
        const FitKeyName name = parseFitKey(key);
        bool found = false;
        for (std::size_t j = 0; j < stubs.size(); ++j) {
            if (!name.spec || name.spec != stubs[j].spec || (name.record > 0 && name.record != stubs[j].record + 1))
                continue;
            const ParamSpec& spec = *stubs[j].spec;
            if (!std::isfinite(b.lo) || !std::isfinite(b.hi) || !(b.lo < b.hi))
                return fail("bounds of " + key + " " + boundsText(b) + ": need finite LO < HI");
            if (b.lo < spec.minimum || b.hi > spec.maximum)
                return fail("bounds of " + key + " " + boundsText(b) + ": must lie inside the table's range " +
                            rangeText(spec));
            bounds[j] = b;
            given[j] = true;
            found = true;
        }
        if (!found)
            return fail("bounds given for '" + key +
                        "', which is not among the parameters to fit (add it to them, or "
                        "drop its bounds)");
    }

    // Coulomb and stiction: stiction >= coulomb by construction (fit.hpp).
    const ParamSpec& coulombSpec = specOf(&Parameters::coulomb);
    const ParamSpec& stictionSpec = specOf(&Parameters::stiction);
    const auto indexOf = [&](const ParamSpec& s) -> std::ptrdiff_t {
        const auto it = std::find(specs.begin(), specs.end(), &s);
        return it == specs.end() ? -1 : it - specs.begin();
    };
    const std::ptrdiff_t ic = indexOf(coulombSpec), is = indexOf(stictionSpec);
    if (ic >= 0 && is >= 0) {
        FitBounds& bc = bounds[static_cast<std::size_t>(ic)];
        FitBounds& bs = bounds[static_cast<std::size_t>(is)];
        // Default bounds give way: stiction's reach at least coulomb's.
        if (bc.hi > bs.hi && !given[static_cast<std::size_t>(is)])
            bs.hi = bc.hi;
        else if (bc.hi > bs.hi && !given[static_cast<std::size_t>(ic)])
            bc.hi = std::max(bs.hi, bc.lo * 1.0000001);
        if (!frictionOrdered(bc.hi, bs.hi))
            return fail("bounds of coulomb " + boundsText(bc) + " reach above those of stiction " + boundsText(bs) +
                        ": stiction >= coulomb needs coulomb's HI <= stiction's HI");
    } else if (ic >= 0) {
        FitBounds& bc = bounds[static_cast<std::size_t>(ic)];
        bc.hi = std::min(bc.hi, start.stiction); // frictionOrdered: coulomb's ceiling is stiction
        if (!(bc.lo < bc.hi))
            return fail("bounds of coulomb: with stiction fixed at " + formatNumber(start.stiction) +
                        " (stiction >= coulomb) no room is left above LO " + formatNumber(bc.lo) +
                        "; fit stiction too, or lower coulomb's LO");
    } else if (is >= 0) {
        FitBounds& bs = bounds[static_cast<std::size_t>(is)];
        bs.lo = std::max(bs.lo, start.coulomb); // frictionOrdered: stiction's floor is coulomb
        if (!(bs.lo < bs.hi))
            return fail("bounds of stiction: with coulomb fixed at " + formatNumber(start.coulomb) +
                        " (stiction >= coulomb) no room is left below HI " + formatNumber(bs.hi) +
                        "; fit coulomb too, or raise stiction's HI");
    }

    // The coordinates and the start point.
    for (std::size_t j = 0; j < specs.size(); ++j) {
        Coordinate c = stubs[j];
        c.shown = bounds[j];
        c.initial = specs[j]->member ? getValue(start, *specs[j]) : 0.0;
        c.excess = static_cast<std::ptrdiff_t>(j) == is && ic >= 0;
        double u = c.initial;
        if (c.excess) {
            c.lo = 0;
            c.hi = bounds[j].hi - bounds[static_cast<std::size_t>(ic)].lo;
            u = c.initial - start.coulomb;
        } else {
            c.lo = bounds[j].lo;
            c.hi = bounds[j].hi;
            c.defaultBounds = !given[j] && c.initial > 0 && specs[j]->minimum >= 0;
            c.logScale = c.lo > 0 && (c.hi / c.lo >= kLogSpan || c.defaultBounds);
        }
        if (c.initial < c.shown.lo || c.initial > c.shown.hi)
            plan.warnings.push_back("the start " + std::string(c.spec->key) + " = " + formatNumber(c.initial) +
                                    " lies outside its bounds " + boundsText(c.shown) +
                                    ": started at the nearest bound");
        c.x0 = c.toX(std::clamp(u, c.lo, c.hi));
        plan.coords.push_back(c);
    }

    // The signals and their weights.
    if (m.size() < 2)
        return fail("the measurement has " + std::to_string(m.size()) + " rows: a fit needs at least two times");
    if (std::string e = recordWeights(problem, m, plan.weights); !e.empty())
        return fail(e);

    // The options.
    if (o.maxEvaluations < 1 || o.maxEvaluations > kMaxFitEvaluations)
        return fail("maximum evaluations " + std::to_string(o.maxEvaluations) + ": must be in [1, " +
                    std::to_string(kMaxFitEvaluations) + "]");
    if (!(o.maxSeconds > 0) || !std::isfinite(o.maxSeconds))
        return fail("maximum time " + formatNumber(o.maxSeconds) + " s: must be a finite number > 0");
    if (!(o.globalShare >= 0 && o.globalShare <= 1))
        return fail("global share " + formatNumber(o.globalShare) + ": must be in [0, 1]");
    if (!(o.xTolerance > 0 && o.xTolerance < 0.1) || !(o.costTolerance >= 0 && o.costTolerance < 1))
        return fail("tolerances: the x tolerance must be in (0, 0.1) and the cost tolerance in [0, 1)");
    if (!(o.jacobianStep > 0 && o.jacobianStep <= 0.1))
        return fail("Jacobian step " + formatNumber(o.jacobianStep) + ": must be in (0, 0.1]");

    // The runs: from t = 0 to the measurement's end, sampled at least as finely as it.
    plan.base = problem.start;
    plan.base.family = {};
    if (!(m.t.back() > 0))
        return fail("the measurement ends at t = " + formatNumber(m.t.back()) +
                    ": the runs start at t = 0, so its times must reach past 0");
    if (m.t.front() < 0)
        return fail(recordSpan(m, m.t.back(), computeScales(problem.start.base())).notice +
                    ": shift the record's times so that it starts at t >= 0 (the runs start at t = 0)");
    plan.sampleTimes = recordSampleTimes(m, m.t.back());
    if (start.input == InputKind::Measured) {
        if (!m.command)
            return fail("input = measured replays the record's spool command, but the measurement " + m.source +
                        " has no command column: add a column z (the spool position) or u (the command), "
                        "nondimensional, in mm or in % of the full travel; or set input to sine or step");
        plan.command = m.command;
    }
    plan.base.duration = m.t.back();
    plan.base.cycles = 0;
    const double spacing = medianSpacing(m.t);
    plan.base.outputStep = std::min(problem.start.effectiveOutputStep(), spacing > 0 ? spacing : kMaxOutputStep);
    if (std::string e = checkRunLength(plan.base); !e.empty())
        return fail("the runs over the measurement's span: " + e);
    if (std::string e = planRecords(problem, plan); !e.empty())
        return fail(e);
    return plan;
}

std::string recordWeights(const FitProblem& problem, const Measurement& m, std::array<double, measuredCount>& weights)
{
    int matched = 0;
    for (std::size_t k = 0; k < measuredCount; ++k) {
        const auto signal = static_cast<Measured>(k);
        const std::string name(measuredKey(signal));
        const std::optional<double>& w = problem.weights[k];
        if (w && (!std::isfinite(*w) || *w < 0))
            return "weight of " + name + " " + formatNumber(*w) + ": must be a finite number >= 0 (0: not matched)";
        if (w && *w > 0 && !m.has(signal))
            return "weight given for " + name + ", which the measurement " + m.source +
                   " does not have (its signals are the columns y, v, p1, p2 it holds)";
        if (!m.has(signal) || (w && *w == 0))
            continue;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (double value : m.of(signal))
            if (std::isfinite(value)) {
                lo = std::min(lo, value);
                hi = std::max(hi, value);
            }
        if (!(hi >= lo))
            return "signal " + name + " of the measurement has no values: give it weight 0";
        if (w)
            weights[k] = *w;
        else if (hi > lo)
            weights[k] = 1.0 / (hi - lo);
        else
            return "signal " + name + " of the measurement is constant (range 0): give it an explicit weight, or 0";
        ++matched;
    }
    if (matched == 0)
        return "no signals to match: the measurement must hold at least one of y, v, p1, p2 with a weight > 0";

    return {};
}

std::vector<double> initialSteps(const Plan& plan, std::span<const double> x, double share)
{
    const Parameters p = parametersAt(plan, x);
    std::vector<double> steps;
    for (std::size_t j = 0; j < plan.coords.size(); ++j) {
        const Coordinate& c = plan.coords[j];
        const double u = c.toU(x[j]);
        double dx = 0.01;
        if (c.logScale)
            dx = std::log1p(share) / std::log(c.hi / c.lo);
        else if (u != 0)
            dx = share * std::abs(u) / (c.hi - c.lo);
        else if (c.excess && p.coulomb > 0)
            dx = share * p.coulomb / (c.hi - c.lo);
        steps.push_back(std::clamp(dx, 1e-4, 0.25));
    }
    return steps;
}

// Apply x (the search's coordinates) to a parameter set.
Parameters parametersAt(const Plan& plan, std::span<const double> x, int record)
{
    Parameters p = plan.base.parameters;
    for (std::size_t j = 0; j < plan.coords.size(); ++j) {
        const Coordinate& c = plan.coords[j];
        if (!c.excess && c.spec->member && (c.record < 0 || c.record == record))
            setValue(p, *c.spec, c.toU(x[j]));
    }
    for (std::size_t j = 0; j < plan.coords.size(); ++j)
        if (plan.coords[j].excess) {
            const Coordinate& c = plan.coords[j];
            p.stiction = std::clamp(p.coulomb + c.toU(x[j]), std::max(c.shown.lo, p.coulomb), c.shown.hi);
        }
    return p;
}

// The parameters' own values at x (stiction, not its excess).
std::vector<double> valuesAt(const Plan& plan, std::span<const double> x)
{
    std::vector<double> v;
    for (std::size_t j = 0; j < plan.coords.size(); ++j) {
        const Coordinate& c = plan.coords[j];
        v.push_back(c.spec->member ? getValue(parametersAt(plan, x, std::max(c.record, 0)), *c.spec) : c.toU(x[j]));
    }
    return v;
}

} // namespace hs::fit_detail

namespace hs {

FitBounds defaultFitBounds(const ParamSpec& spec, double start)
{
    if (spec.minimum >= 0 && start > 0)
        return {std::max(spec.minimum, start / 10), std::min(spec.maximum, start * 10)};
    return {spec.minimum, spec.maximum};
}

// "KEY=LO:HI" (fit.hpp), the CLI's --bounds.
BoundsText parseBoundsText(std::string_view text)
{
    BoundsText out;
    const auto eq = text.find('=');
    const auto colon = text.find(':', eq == std::string_view::npos ? 0 : eq);
    if (eq == std::string_view::npos || eq == 0 || colon == std::string_view::npos) {
        out.error = "'" + std::string(text) + "': expected KEY=LO:HI (e.g. mass=0.2:2)";
        return out;
    }
    out.key = std::string(text.substr(0, eq));
    const auto number = [&](std::string_view s, double& v) {
        const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return !s.empty() && ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
    };
    const std::string_view lo = text.substr(eq + 1, colon - eq - 1), hi = text.substr(colon + 1);
    if (!number(lo, out.bounds.lo) || !number(hi, out.bounds.hi))
        out.error = "'" + std::string(text) + "': LO and HI must be numbers (KEY=LO:HI, e.g. mass=0.2:2)";
    else if (!(out.bounds.lo < out.bounds.hi))
        out.error = "'" + std::string(text) + "': LO must be below HI";
    return out;
}

// What a fit holds at most (fit.hpp).
MemoryEstimate fitMemory(const FitProblem& problem)
{
    const fit_detail::Plan plan = fit_detail::makePlan(problem);
    if (!plan.error.empty())
        return {};
    // Several records: one run at a time per trial (the longest), the residuals of all of them.
    double samples = 0, residuals = 0;
    for (const fit_detail::RecordPlan& r : plan.records) {
        samples = std::max(samples, static_cast<double>(r.measurement->size() + 2));
        for (std::size_t k = 0; k < measuredCount; ++k)
            if (r.weights[k] != 0)
                residuals += static_cast<double>(r.measurement->size());
    }
    const double runs = static_cast<double>(std::max<std::size_t>(studyWorkers(problem.options.threads), 1) + 2);
    const double trials = 2.0 * static_cast<double>(plan.coords.size()) + 2;
    const double bytes =
        runs * samples * static_cast<double>(kBytesPerSample) + trials * residuals * 2 * sizeof(double);
    return {bytes, formatNumber(runs) + " runs at once x " + formatNumber(samples) + " samples x " +
                       std::to_string(kBytesPerSample) + " bytes, and " + formatNumber(trials) + " x " +
                       formatNumber(residuals) + " residuals"};
}

} // namespace hs
