// The summary of one run: the CLI's JSON and the batch's flat row (run_summary.hpp).
#include "run_summary.hpp"

#include "fit.hpp"
#include "fit_units.hpp"
#include "parameters.hpp"
#include "servo_model.hpp"
#include "units.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace hs {

namespace {
using Json = nlohmann::ordered_json;

// A number or null (JSON has no NaN).
Json number(double v)
{
    return std::isfinite(v) ? Json(v) : Json(nullptr);
}
} // namespace

std::string summaryJson(const Scenario& scenario, std::string_view source, const RunOutcome& run,
                        std::span<const Sample> samples, double simulationSeconds, double totalSeconds,
                        std::string_view measurementJson)
{
    const Analysis a = analyse(samples, scenario.parameters);
    Json j;
    j["scenario"] = scenario.name;
    j["source"] = std::string(source);
    j["duration"] = scenario.effectiveDuration();
    j["output_step"] = run.outputStep;
    j["samples"] = samples.size();
    j["wall_time_s"] = {{"simulation", simulationSeconds}, {"total", totalSeconds}};

    Json params = Json::object();
    for (const ParamSpec& spec : parameterTable()) {
        if (spec.isChoice())
            params[std::string(spec.key)] = formatValue(scenario.parameters, spec);
        else
            params[std::string(spec.key)] = getValue(scenario.parameters, spec);
    }
    j["parameters"] = std::move(params);
    // The scales of the scenario's physical base, in SI: a nondimensional value times its scale.
    const Scales scales = computeScales(scenario.base());
    j["scales"] = {{"time_s", scales.tc},
                   {"length_m", scales.length},
                   {"velocity_m_per_s", scales.velocity},
                   {"pressure_Pa", scales.pressure},
                   {"flow_m3_per_s", scales.qmax},
                   {"force_N", scales.force},
                   // B_v: Q = B_v x sqrt(dp) through one land (from C_d, D, rho or the datasheet's Q_N)
                   {"orifice_coefficient_m2_per_s_sqrt_Pa", scales.bv}};

    // The analysis object from the measure table: "velocity.amplitude" nests as velocity.amplitude.
    Json analysis = Json::object();
    for (const AnalysisMeasure& m : analysisMeasures()) {
        const double value = m.read(a);
        const Json entry = m.kind == MeasureKind::Flag    ? Json(value != 0)
                           : m.kind == MeasureKind::Count ? Json(static_cast<long long>(value))
                                                          : Json(value);
        std::string pointer = "/" + std::string(m.path);
        std::replace(pointer.begin(), pointer.end(), '.', '/');
        analysis[Json::json_pointer(pointer)] = entry;
    }
    j["analysis"] = std::move(analysis);

    const Counters& c = run.counters;
    j["counters"] = {
        {"accepted_steps", c.acceptedSteps},     {"rejected_steps", c.rejectedSteps},
        {"rhs_evaluations", c.rhsEvaluations},   {"restarts", c.restarts},
        {"chatter_warnings", c.chatterWarnings}, {"samples", c.samples},
        {"total_events", c.totalEvents()},
    };
    Json events = Json::object();
    for (int k = 0; k < static_cast<int>(EventKind::Count); ++k) {
        const auto kind = static_cast<EventKind>(k);
        events[std::string(eventKindName(kind))] = c.eventCount(kind);
    }
    j["events"] = std::move(events);
    j["warnings"] = run.warnings;
    if (!measurementJson.empty())
        j["measurement"] = Json::parse(measurementJson);
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

namespace {

// A profile-likelihood interval (fit_profile.hpp): an unbounded side as "unbounded", one that
// could not be completed as null.
Json profileJson(const FitProfile& pr)
{
    const auto side = [](double v, bool unbounded) { return unbounded ? Json("unbounded") : number(v); };
    Json points = Json::array();
    for (const auto& [v, d] : pr.points)
        points.push_back({number(v), number(d)});
    return {{"lower", side(pr.lower, pr.lowerUnbounded)},
            {"upper", side(pr.upper, pr.upperUnbounded)},
            {"level", pr.level},
            {"threshold", pr.threshold},
            {"points", std::move(points)}};
}

} // namespace

// The fit's summary (fit.hpp), as hydroservo-cli fit --summary writes it.
std::string fitSummaryJson(const FitProblem& problem, const FitResult& r, std::string_view source,
                           const FitUnits* units)
{
    const FitUnits plain = fitUnits(problem.start, false);
    const FitUnits& u = units ? *units : plain;
    const std::vector<FitParameter> shownParams = parametersInUnits(r, u);
    Json j;
    j["scenario"] = problem.start.name;
    j["source"] = std::string(source);
    j["measurement"] = {{"source", problem.measurement.source},
                        {"rows", problem.measurement.size()},
                        {"t_from", problem.measurement.t.front()},
                        {"t_to", problem.measurement.t.back()}};
    Json fit;
    Json params = Json::object();
    for (std::size_t i = 0; i < shownParams.size(); ++i) {
        const FitParameter& p = shownParams[i];
        params[p.key] = {{"value", p.value},
                         {"std_error", number(p.stdError)},
                         {"std_error_corrected", number(p.stdErrorCorrected)},
                         {"initial", p.initial},
                         {"bounds", {p.bounds.lo, p.bounds.hi}},
                         {"log_scale", p.logScale},
                         {"at_bound", p.atBound},
                         {"unit", u.unit(fitKeySpec(p.key))}};
        if (u.physical)
            params[p.key]["nondimensional"] = {{"value", r.parameters[i].value},
                                               {"std_error", number(r.parameters[i].stdError)}};
        if (p.profile.done) {
            params[p.key]["profile"] = profileJson(p.profile);
            if (u.physical)
                params[p.key]["nondimensional"]["profile"] = profileJson(r.parameters[i].profile);
        }
    }
    fit["parameters"] = std::move(params);
    fit["units"] = u.name();
    fit["scales"] = {{"time_s", u.scales.tc},
                     {"force_n", u.scales.force},
                     {"length_m", u.scales.length},
                     {"pressure_pa", u.scales.pressure},
                     {"velocity_m_per_s", u.scales.velocity},
                     {"flow_m3_per_s", u.scales.qmax}};
    fit["cost"] = number(r.cost);
    fit["initial_cost"] = number(r.initialCost);
    fit["evaluations"] = r.evaluations;
    fit["global_evaluations"] = r.globalEvaluations;
    fit["converged"] = r.converged;
    fit["timed_out"] = r.timedOut;
    fit["message"] = r.message;
    fit["seconds"] = r.seconds;
    fit["algorithms"] = {{"global", fitGlobalName(problem.options.global)},
                         {"local", fitLocalName(problem.options.local)}};
    fit["residuals"] = r.residuals;
    Json weights = Json::object(), compared = Json::object();
    for (std::size_t k = 0; k < measuredCount; ++k) {
        const std::string name(measuredKey(static_cast<Measured>(k)));
        if (r.weights[k] <= 0)
            continue;
        weights[name] = r.weights[k];
        const SignalComparison& c = r.comparison.channels[k];
        compared[name] = {{"rms", c.rms}, {"r2", c.r2}, {"points", c.points}};
    }
    fit["weights"] = std::move(weights);
    fit["signals"] = std::move(compared);
    // Per record (record 1 first): its source and each matched signal's RMS, R^2 and diagnostics.
    Json records = Json::array();
    for (const FitResult::Record& rec : r.records) {
        Json signals = Json::object();
        for (std::size_t k = 0; k < measuredCount; ++k) {
            if (rec.weights[k] <= 0)
                continue;
            const SignalComparison& c = rec.comparison.channels[k];
            signals[std::string(measuredKey(static_cast<Measured>(k)))] = {
                {"rms", c.rms}, {"r2", c.r2}, {"points", c.points}, {"weight", rec.weights[k]}};
        }
        for (const SignalDiagnostics& d : rec.diagnostics)
            signals[std::string(measuredKey(d.signal))]["diagnostics"] = {
                {"noise", number(d.noise)}, {"ratio", number(d.ratio)}, {"lag1", number(d.lag1)}};
        records.push_back({{"source", rec.source}, {"rows", rec.rows}, {"signals", std::move(signals)}});
    }
    fit["records"] = std::move(records);
    Json keys = Json::array(), matrix = Json::array();
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
        keys.push_back(r.parameters[i].key);
        Json row = Json::array();
        for (double c : r.correlation[i])
            row.push_back(number(c));
        matrix.push_back(std::move(row));
    }
    fit["correlation"] = {{"keys", std::move(keys)}, {"matrix", std::move(matrix)}};
    fit["history"] = r.history;
    Json warnings = Json::array();
    for (const FitWarning& w : r.warnings) {
        Json figures = Json::object();
        for (const auto& [name, value] : w.figures)
            figures[name] = number(value);
        warnings.push_back({{"kind", w.kind}, {"message", w.message}, {"figures", std::move(figures)}});
    }
    fit["warnings"] = std::move(warnings);
    Json diagnostics = Json::object();
    for (const SignalDiagnostics& d : r.diagnostics)
        diagnostics[std::string(measuredKey(d.signal))] = {{"noise", number(d.noise)},
                                                           {"rms", number(d.residualRms)},
                                                           {"ratio", number(d.ratio)},
                                                           {"lag1", number(d.lag1)},
                                                           {"inflation", number(d.inflation)}};
    fit["diagnostics"] = std::move(diagnostics);
    Json starts = Json::array();
    for (const FitResult::Start& st : r.starts)
        starts.push_back({{"cost", number(st.cost)}, {"values", st.values}});
    fit["starts"] = std::move(starts);
    j["fit"] = std::move(fit);
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string simulationFailureMessage(const std::string& what, double t, const StateVector& x, Motion motion)
{
    return "simulation failed: " + what + " (last good state at t = " + formatNumber(t) +
           ": p1 = " + formatNumber(x[P1]) + ", p2 = " + formatNumber(x[P2]) + ", y = " + formatNumber(x[Y]) +
           ", v = " + formatNumber(x[V]) + ", " + std::string(motionName(motion)) + ")";
}

std::string_view runStatusName(RunStatus s)
{
    switch (s) {
    case RunStatus::Ok: return "ok";
    case RunStatus::Refused: return "refused";
    case RunStatus::Failed: return "failed";
    case RunStatus::Cancelled: return "cancelled";
    }
    return "?";
}

namespace {

// The counters of a row, in the order of the summary JSON's "counters".
struct CounterColumn {
    std::string_view name;
    std::uint64_t (*read)(const Counters&);
};
constexpr CounterColumn kCounterColumns[] = {
    {"accepted_steps", [](const Counters& c) { return c.acceptedSteps; }},
    {"rejected_steps", [](const Counters& c) { return c.rejectedSteps; }},
    {"rhs_evaluations", [](const Counters& c) { return c.rhsEvaluations; }},
    {"restarts", [](const Counters& c) { return c.restarts; }},
    {"chatter_warnings", [](const Counters& c) { return c.chatterWarnings; }},
    {"total_events", [](const Counters& c) { return c.totalEvents(); }},
};

ColumnKind columnKind(MeasureKind k)
{
    return k == MeasureKind::Flag ? ColumnKind::Flag : k == MeasureKind::Count ? ColumnKind::Count : ColumnKind::Number;
}

} // namespace

const std::vector<RunColumn>& runColumns()
{
    static const std::vector<RunColumn> columns = [] {
        std::vector<RunColumn> c{{"status", ColumnKind::Text},        {"message", ColumnKind::Text},
                                 {"time", ColumnKind::Number},        {"duration", ColumnKind::Number},
                                 {"output_step", ColumnKind::Number}, {"samples", ColumnKind::Count}};
        for (const AnalysisMeasure& m : analysisMeasures())
            c.push_back({std::string(m.path), columnKind(m.kind)});
        for (const CounterColumn& k : kCounterColumns)
            c.push_back({"counters." + std::string(k.name), ColumnKind::Count});
        for (int k = 0; k < static_cast<int>(EventKind::Count); ++k)
            c.push_back({"events." + std::string(eventKindName(static_cast<EventKind>(k))), ColumnKind::Count});
        c.push_back({"warnings", ColumnKind::Text});
        return c;
    }();
    return columns;
}

std::vector<RunCell> runRow(const RunSummary& run)
{
    std::vector<RunCell> row;
    row.reserve(runColumns().size());
    const bool ran = run.status == RunStatus::Ok || run.status == RunStatus::Failed || run.time > 0 || run.samples > 0;
    const auto number = [&row](double x) { row.push_back({x, {}, false}); };
    const auto measured = [&row, ran](double x) { row.push_back({ran ? x : 0.0, {}, !ran}); };
    row.push_back({0, std::string(runStatusName(run.status))});
    row.push_back({0, run.message});
    measured(run.time);
    number(run.duration);
    number(run.outputStep);
    measured(static_cast<double>(run.samples));
    for (const AnalysisMeasure& m : analysisMeasures())
        measured(m.read(run.analysis));
    for (const CounterColumn& k : kCounterColumns)
        measured(static_cast<double>(k.read(run.counters)));
    for (int k = 0; k < static_cast<int>(EventKind::Count); ++k)
        measured(static_cast<double>(run.counters.eventCount(static_cast<EventKind>(k))));
    std::string warnings;
    for (const std::string& w : run.warnings)
        warnings += (warnings.empty() ? "" : "; ") + w;
    row.push_back({0, std::move(warnings)});
    return row;
}

std::string runCellText(const RunColumn& column, const RunCell& cell)
{
    if (cell.missing)
        return {};
    switch (column.kind) {
    case ColumnKind::Number: return formatNumber(cell.number);
    case ColumnKind::Count:
    case ColumnKind::Flag: return std::to_string(static_cast<long long>(cell.number));
    case ColumnKind::Text: break;
    }
    return csvTextCell(cell.text);
}

std::string csvTextCell(const std::string& text)
{
    if (text.find_first_of(",\"\r\n") == std::string::npos)
        return text;
    std::string quoted = "\"";
    for (char ch : text)
        quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return quoted + "\"";
}

} // namespace hs
