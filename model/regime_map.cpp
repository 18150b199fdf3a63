// Regime maps: metrics, classes and the quadtree refinement (regime_map.hpp).
#include "regime_map.hpp"

#include "parameters.hpp"
#include "text.hpp"
#include "units.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace hs {

namespace {

std::string_view trimmed(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
        s.remove_suffix(1);
    return s;
}

bool readNumber(std::string_view text, double& value)
{
    text = trimmed(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return !text.empty() && ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

// The part of the run the late measures look at: its last quarter.
constexpr double kLateShare = 0.25;

} // namespace

std::string parseMapAxis(std::string_view text, MapAxis& axis)
{
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos)
        return "expected KEY=LO:HI or KEY=LO:HI:log, got '" + excerptText(text) + "'";
    const std::string_view key = trimmed(text.substr(0, eq));
    if (key.empty())
        return "no key before '=' in '" + excerptText(text) + "' (expected KEY=LO:HI[:log])";
    if (!isOverrideKey(key))
        return "unknown key '" + excerptText(key) +
               "' (a parameter of --list-params, physical.KEY in SI, or duration, cycles, output_step)";
    if (const ParamSpec* spec = findParameter(key); spec && spec->isChoice())
        return "'" + std::string(key) + "' is a choice, not a number: a map axis needs a numeric key";
    std::string_view range = text.substr(eq + 1);
    std::vector<std::string_view> parts;
    for (;;) {
        const std::size_t colon = range.find(':');
        parts.push_back(range.substr(0, colon));
        if (colon == std::string_view::npos)
            break;
        range.remove_prefix(colon + 1);
    }
    if (parts.size() < 2 || parts.size() > 3)
        return "expected KEY=LO:HI or KEY=LO:HI:log, got '" + excerptText(text) + "'";
    MapAxis a;
    a.key = std::string(key);
    if (!readNumber(parts[0], a.lo))
        return "LO: expected a number, got '" + excerptText(parts[0]) + "'";
    if (!readNumber(parts[1], a.hi))
        return "HI: expected a number, got '" + excerptText(parts[1]) + "'";
    if (parts.size() == 3) {
        const std::string_view scale = trimmed(parts[2]);
        if (scale == "log")
            a.log = true;
        else if (scale != "lin" && scale != "linear")
            return "the scale must be log or lin, got '" + excerptText(scale) + "'";
    }
    if (!(a.lo < a.hi))
        return "LO must be below HI, got " + formatNumber(a.lo) + ":" + formatNumber(a.hi);
    if (a.log && !(a.lo > 0))
        return "a log axis needs LO > 0, got " + formatNumber(a.lo);
    if (const ParamSpec* spec = findParameter(key))
        for (const double end : {a.lo, a.hi})
            if (std::string e = checkRange(*spec, end); !e.empty())
                return e;
    axis = std::move(a);
    return {};
}

double axisValue(const MapAxis& axis, double f)
{
    if (f <= 0)
        return axis.lo;
    if (f >= 1)
        return axis.hi;
    if (axis.log)
        return std::exp(std::log(axis.lo) + f * (std::log(axis.hi) - std::log(axis.lo)));
    return axis.lo + f * (axis.hi - axis.lo);
}

std::string_view regimeName(Regime r)
{
    switch (r) {
    case Regime::NoStick: return "no_stick";
    case Regime::StickSlip: return "stick_slip";
    case Regime::Hunting: return "hunting";
    case Regime::Settled: return "settled";
    case Regime::EndStops: return "end_stops";
    case Regime::Cavitating: return "cavitating";
    case Regime::None: break;
    }
    return "none";
}

MapMetrics mapMetrics(const Scenario& scenario, const Analysis& a, std::span<const Sample> samples)
{
    const Parameters& p = scenario.parameters;
    const bool step = p.input == InputKind::Step;
    MapMetrics m;
    m.stuckFraction = a.stuckFraction;
    const double span = a.windowTo - a.windowFrom;
    m.cavitationFraction = span > 0 ? a.cavitationTime / span : 0.0;
    // The stick phases and breakaways of the analysis (9.3), less the slips that did not move the
    // load: a breakaway and the stick after it count only when y moved away from where it was stuck
    // by more than the integrator's own tolerance for y (atol + rtol |y|) on the way. (With
    // f_s = f_c a load held at its target breaks away at |F_d| = f_s with no net force, creeps by
    // round-off and sticks again: a stick phase in the samples, but no motion.)
    std::vector<bool> unmoved(samples.size(), false); // a stick sample that ends such a slip
    int stickPhases = a.stickPhases, breakaways = a.breakaways;
    const auto inWindow = [&](std::size_t k) { return samples[k].t >= a.windowFrom && samples[k].t <= a.windowTo; };
    std::size_t breakaway = 0; // the first sample of the current slip (0: none seen yet)
    double excursion = 0;
    for (std::size_t k = 1; k < samples.size(); ++k) {
        const Sample& s0 = samples[k - 1];
        const Sample& s1 = samples[k];
        if (s0.stuck() && !s1.stuck()) {
            breakaway = k;
            excursion = 0;
        }
        if (breakaway > 0)
            excursion = std::max(excursion, std::abs(s1.y - samples[breakaway - 1].y));
        if (!s0.stuck() && s1.stuck()) {
            if (breakaway > 0 && excursion <= p.atol + p.rtol * std::abs(samples[breakaway - 1].y)) {
                unmoved[k] = true;
                if (inWindow(k - 1) && inWindow(k))
                    --stickPhases;
                if (inWindow(breakaway - 1) && inWindow(breakaway))
                    --breakaways;
            }
            breakaway = 0;
        }
    }
    m.stickPhasesPerCycle =
        !step && a.wholeCycles > 0 ? double(stickPhases) / double(a.wholeCycles) : double(stickPhases);
    m.breakaways = breakaways;
    if (samples.empty())
        return m;
    // The end-stop time over the window, trapezoidal over the 0/1 flag as the stuck fraction is.
    double atStop = 0;
    for (std::size_t k = 1; k < samples.size(); ++k) {
        const Sample& s0 = samples[k - 1];
        const Sample& s1 = samples[k];
        if (s0.t < a.windowFrom || s1.t > a.windowTo)
            continue;
        atStop += 0.5 * ((s0.atStop() ? 1.0 : 0.0) + (s1.atStop() ? 1.0 : 0.0)) * (s1.t - s0.t);
    }
    m.endStopFraction = span > 0 ? atStop / span : 0.0;
    // The last quarter of the run.
    const double late = samples.back().t - kLateShare * (samples.back().t - samples.front().t);
    double yMin = std::numeric_limits<double>::infinity(), yMax = -yMin;
    for (std::size_t k = 0; k < samples.size(); ++k) {
        const Sample& s = samples[k];
        if (s.t < late)
            continue;
        yMin = std::min(yMin, s.y);
        yMax = std::max(yMax, s.y);
        if (k > 0 && s.stuck() && !samples[k - 1].stuck() && !unmoved[k])
            ++m.lateStickPhases;
    }
    if (step && p.feedback_gain > 0 && yMax >= yMin) {
        m.huntingAmplitude = yMax - yMin;
        // Is the late motion dying out? The swing of y over the last quarter against the quarter
        // before it (a decaying oscillation shrinks from one to the next, a sustained one does
        // not, as long as a quarter holds a whole cycle of it).
        const double third = late - kLateShare * (samples.back().t - samples.front().t);
        double lo3 = std::numeric_limits<double>::infinity(), hi3 = -lo3;
        for (const Sample& s : samples)
            if (s.t >= third && s.t <= late) {
                lo3 = std::min(lo3, s.y);
                hi3 = std::max(hi3, s.y);
            }
        const double s3 = hi3 >= lo3 ? hi3 - lo3 : 0.0, s4 = m.huntingAmplitude;
        m.lateSwingTrend = std::max(s3, s4) > 0 ? (s4 - s3) / std::max(s3, s4) : 0.0;
    }
    return m;
}

Regime classify(const Scenario& scenario, const MapMetrics& m, const MapThresholds& t)
{
    const Parameters& p = scenario.parameters;
    if (m.cavitationFraction > t.cavitation)
        return Regime::Cavitating;
    if (m.endStopFraction > t.endStop)
        return Regime::EndStops;
    if (p.input == InputKind::Step) {
        const bool moving = m.huntingAmplitude > t.hunting * std::max(1.0, std::abs(p.step));
        return moving && m.lateSwingTrend >= t.sustained ? Regime::Hunting : Regime::Settled;
    }
    return m.stickPhasesPerCycle >= t.stickPerCycle ? Regime::StickSlip : Regime::NoStick;
}

std::span<const MapMetricSpec> mapMetricTable()
{
    static const MapMetricSpec table[] = {
        {"stuck_fraction", [](const MapMetrics& m) { return m.stuckFraction; }, "fraction of the window stuck"},
        {"stick_phases_per_cycle", [](const MapMetrics& m) { return m.stickPhasesPerCycle; },
         "stick phases per input cycle (a step: in the whole run)"},
        {"breakaways", [](const MapMetrics& m) { return double(m.breakaways); }, "breakaways in the window"},
        {"hunting_amplitude", [](const MapMetrics& m) { return m.huntingAmplitude; },
         "step with feedback: peak-to-peak y over the last quarter"},
        {"end_stop_fraction", [](const MapMetrics& m) { return m.endStopFraction; },
         "fraction of the window at a stop"},
        {"cavitation_fraction", [](const MapMetrics& m) { return m.cavitationFraction; },
         "fraction of the window with a chamber cavitating"},
        {"late_stick_phases", [](const MapMetrics& m) { return double(m.lateStickPhases); },
         "stick phases starting in the last quarter"},
        {"late_swing_trend", [](const MapMetrics& m) { return m.lateSwingTrend; },
         "step with feedback: (s4 - s3) / max(s3, s4), s3, s4 the peak-to-peak y over the third and last quarter"},
    };
    return table;
}

const MapMetricSpec* findMapMetric(std::string_view name)
{
    for (const MapMetricSpec& s : mapMetricTable())
        if (s.name == name)
            return &s;
    return nullptr;
}

int finestPoints(const MapOptions& o)
{
    return (o.n - 1) * (1 << o.levels) + 1;
}

std::string checkMapOptions(const MapOptions& o)
{
    if (o.n < 2 || o.n > 1025)
        return "--n " + std::to_string(o.n) + ": expected a whole number in [2, 1025] (points per axis)";
    if (o.levels < 0 || o.levels > 12)
        return "--refine " + std::to_string(o.levels) + ": expected a whole number in [0, 12] (levels)";
    if (static_cast<double>(o.n - 1) * std::ldexp(1.0, o.levels) + 1 > 65537)
        return "--n " + std::to_string(o.n) + " with --refine " + std::to_string(o.levels) +
               ": the finest grid would have more than 65537 points per axis; lower either";
    for (const auto& [name, axis] : {std::pair{"--x", &o.x}, std::pair{"--y", &o.y}}) {
        if (!(axis->lo < axis->hi))
            return std::string(name) + ": LO must be below HI";
        if (axis->log && !(axis->lo > 0))
            return std::string(name) + ": a log axis needs LO > 0";
    }
    if (o.x.key == o.y.key)
        return "--x and --y both vary '" + o.x.key + "': choose two different keys";
    if (!o.metric.empty() && !findMapMetric(o.metric)) {
        std::string known;
        for (const MapMetricSpec& s : mapMetricTable())
            known += (known.empty() ? "" : ", ") + std::string(s.name);
        return "--metric '" + excerptText(o.metric) + "': unknown metric (one of " + known + ")";
    }
    if (!(o.tolerance >= 0) || !std::isfinite(o.tolerance))
        return "--tolerance " + formatNumber(o.tolerance) + ": expected a number >= 0";
    return {};
}

namespace {

struct Cell {
    int i = 0, j = 0, size = 0; // the lower corner and the side, in finest coordinates
};

class Refiner {
public:
    Refiner(const MapOptions& o, const MapEvaluator& evaluate, const std::function<void(std::size_t)>& progress,
            const std::atomic<bool>* cancel)
        : m_o(o), m_evaluate(evaluate), m_progress(progress), m_cancel(cancel), m_n(finestPoints(o)),
          m_metric(o.metric.empty() ? nullptr : findMapMetric(o.metric))
    {
    }

    MapResult run()
    {
        const int s0 = 1 << m_o.levels;
        std::vector<std::array<int, 2>> coarse;
        for (int j = 0; j < m_o.n; ++j)
            for (int i = 0; i < m_o.n; ++i)
                coarse.push_back({i * s0, j * s0});
        if (!evaluate(coarse, std::vector<int>(coarse.size(), 0)))
            return std::move(m_result);
        // The leaves of the quadtree. Each round splits every leaf (larger than a finest cell)
        // whose boundary disagrees, and runs the new points as one batch; a leaf is looked at
        // again whenever a split neighbour puts new points on its edges, so that a boundary that
        // enters a cell between its corners is followed into it (the corners alone miss a thin
        // tongue of one class in another).
        std::vector<Cell> leaves;
        for (int j = 0; j + 1 < m_o.n; ++j)
            for (int i = 0; i + 1 < m_o.n; ++i)
                leaves.push_back({i * s0, j * s0, s0});
        for (;;) {
            std::vector<Cell> next;
            std::vector<std::array<int, 2>> fresh;
            std::vector<int> freshLevel;
            std::unordered_set<long long> queued;
            for (const Cell& p : leaves) {
                if (p.size < 2 || !disagrees(p)) {
                    next.push_back(p);
                    continue;
                }
                const int h = p.size / 2;
                const int level = m_o.levels - std::countr_zero(static_cast<unsigned>(h));
                for (int dj = 0; dj <= 2; ++dj)
                    for (int di = 0; di <= 2; ++di) {
                        const std::array<int, 2> q{p.i + di * h, p.j + dj * h};
                        if (!m_known.count(key(q)) && queued.insert(key(q)).second) {
                            fresh.push_back(q);
                            freshLevel.push_back(level);
                        }
                    }
                for (int dj = 0; dj < 2; ++dj)
                    for (int di = 0; di < 2; ++di)
                        next.push_back({p.i + di * h, p.j + dj * h, h});
            }
            leaves = std::move(next);
            if (fresh.empty())
                break;
            std::vector<std::size_t> order(fresh.size());
            for (std::size_t k = 0; k < order.size(); ++k)
                order[k] = k;
            std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
                if (freshLevel[a] != freshLevel[b])
                    return freshLevel[a] < freshLevel[b];
                return fresh[a][1] != fresh[b][1] ? fresh[a][1] < fresh[b][1] : fresh[a][0] < fresh[b][0];
            });
            std::vector<std::array<int, 2>> points;
            std::vector<int> levels;
            for (std::size_t k : order) {
                points.push_back(fresh[k]);
                levels.push_back(freshLevel[k]);
            }
            if (!evaluate(points, levels))
                return std::move(m_result);
        }
        return std::move(m_result);
    }

private:
    long long key(const std::array<int, 2>& q) const { return static_cast<long long>(q[1]) * m_n + q[0]; }

    const MapPoint* find(int i, int j) const
    {
        const auto it = m_known.find(static_cast<long long>(j) * m_n + i);
        return it == m_known.end() ? nullptr : &m_result.points[it->second];
    }

    // Whether the points known on the cell's boundary (its corners, and any point that a split
    // neighbour has run on its edges) disagree in class, or in the metric by more than the tolerance.
    bool disagrees(const Cell& c) const
    {
        const MapPoint* first = nullptr;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        const auto look = [&](int i, int j) {
            const MapPoint* p = find(i, j);
            if (!p)
                return false;
            if (!first)
                first = p;
            else if (p->value.regime != first->value.regime)
                return true;
            if (m_metric) {
                const double v = m_metric->read(p->value.metrics);
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
            return false;
        };
        for (int k = 0; k < c.size; ++k)
            if (look(c.i + k, c.j) || look(c.i + c.size, c.j + k) || look(c.i + c.size - k, c.j + c.size) ||
                look(c.i, c.j + c.size - k))
                return true;
        return m_metric && hi - lo > m_o.tolerance;
    }

    bool evaluate(const std::vector<std::array<int, 2>>& grid, const std::vector<int>& levels)
    {
        if (isCancelled(m_cancel)) {
            m_result.cancelled = true;
            return false;
        }
        const double last = m_n - 1;
        std::vector<std::array<double, 2>> values;
        values.reserve(grid.size());
        for (const auto& q : grid)
            values.push_back({axisValue(m_o.x, q[0] / last), axisValue(m_o.y, q[1] / last)});
        std::vector<MapValue> out = m_evaluate(values);
        for (std::size_t k = 0; k < grid.size(); ++k) {
            MapPoint p;
            p.i = grid[k][0];
            p.j = grid[k][1];
            p.level = levels[k];
            p.x = values[k][0];
            p.y = values[k][1];
            if (k < out.size())
                p.value = std::move(out[k]);
            if (p.value.status == RunStatus::Cancelled)
                m_result.cancelled = true;
            m_known.emplace(key(grid[k]), m_result.points.size());
            m_result.points.push_back(std::move(p));
        }
        for (const int level : levels) {
            if (static_cast<int>(m_result.runsPerLevel.size()) <= level)
                m_result.runsPerLevel.resize(static_cast<std::size_t>(level) + 1, 0);
            ++m_result.runsPerLevel[static_cast<std::size_t>(level)];
        }
        if (m_progress)
            m_progress(m_result.points.size());
        return !m_result.cancelled;
    }

    const MapOptions& m_o;
    const MapEvaluator& m_evaluate;
    const std::function<void(std::size_t)>& m_progress;
    const std::atomic<bool>* m_cancel;
    int m_n;
    const MapMetricSpec* m_metric;
    std::unordered_map<long long, std::size_t> m_known;
    MapResult m_result;
};

} // namespace

MapResult buildMap(const MapOptions& options, const MapEvaluator& evaluate,
                   const std::function<void(std::size_t)>& progress, const std::atomic<bool>* cancel)
{
    if (std::string e = checkMapOptions(options); !e.empty()) {
        MapResult refused;
        refused.error = std::move(e);
        return refused;
    }
    return Refiner(options, evaluate, progress, cancel).run();
}

BatchCase mapCase(const Scenario& base, const MapOptions& o, double x, double y)
{
    BatchCase c{base, {}};
    c.scenario.family = {};
    // Physical keys first (base constants before loads), as an override table applies them.
    const auto rank = [](const std::string& key) {
        if (key.starts_with("physical.")) {
            const PhysicalKey* pk = findPhysicalKey(std::string_view(key).substr(9));
            return pk && pk->isBase() ? 0 : 1;
        }
        return findParameter(key) ? 2 : 3;
    };
    std::pair<const MapAxis*, double> order[2] = {{&o.x, x}, {&o.y, y}};
    if (rank(o.y.key) < rank(o.x.key))
        std::swap(order[0], order[1]);
    for (const auto& [axis, value] : order)
        if (std::string e = applyOverride(c.scenario, axis->key, value); !e.empty()) {
            c.error = axis->key + " = " + formatNumber(value) + ": " + e;
            return c;
        }
    if (std::string e = checkCase(c.scenario); !e.empty())
        c.error = e;
    return c;
}

MapEvaluator scenarioEvaluator(const Scenario& base, const MapOptions& options, const BatchOptions& batch,
                               const MapThresholds& thresholds)
{
    return [base, options, batch, thresholds](std::span<const std::array<double, 2>> points) {
        std::vector<BatchCase> cases;
        cases.reserve(points.size());
        for (const auto& q : points)
            cases.push_back(mapCase(base, options, q[0], q[1]));
        std::vector<MapValue> values(points.size());
        BatchOptions o = batch;
        o.keepSamples = false;
        o.keepEvents = false;
        o.reduce = [&](std::size_t index, const Scenario& scenario, std::span<const Sample> samples,
                       const BatchRun& run) {
            values[index].metrics = mapMetrics(scenario, run.summary.analysis, samples);
        };
        const BatchResult result = runBatch(cases, o);
        for (std::size_t k = 0; k < values.size(); ++k) {
            const RunSummary& s = result.runs[k].summary;
            values[k].status = s.status;
            values[k].message = s.message;
            values[k].regime =
                s.status == RunStatus::Ok ? classify(cases[k].scenario, values[k].metrics, thresholds) : Regime::None;
        }
        return values;
    };
}

} // namespace hs
