// hydroservo._core's regime maps (regime_map.hpp buildMap, map_overlay.hpp mapOverlays): the map of
// `hydroservo-cli map` with its options checked as the CLI checks them (the same messages, as
// ValueError), evaluated either on the batch runner's worker threads with the GIL released or by
// a Python function (hydroservo.dask: each round's points in chunks on a cluster), whose workers
// run their chunk with map_points.
#include "map.hpp"

#include "convert.hpp"
#include "watch.hpp"

#include "batch.hpp"
#include "map_overlay.hpp"
#include "memory_budget.hpp"
#include "regime_map.hpp"
#include "run_summary.hpp"
#include "text.hpp"

#include <pybind11/stl.h>

#include <array>
#include <span>
#include <string>
#include <vector>

namespace py = pybind11;

namespace hs::python {

namespace {

// The options of a map: the axes as --x and --y take them, then checkMapOptions. `tolerance`
// None: the default, and the only value allowed without a metric (as the CLI's --tolerance).
MapOptions mapOptions(const std::string& x, const std::string& y, int n, int refine, const std::string& metric,
                      const py::object& tolerance)
{
    MapOptions options;
    for (const auto& [name, text, axis] : {std::tuple{"--x", &x, &options.x}, std::tuple{"--y", &y, &options.y}})
        if (std::string e = parseMapAxis(*text, *axis); !e.empty())
            valueError(std::string(name) + " " + printableText(*text) + ": " + e);
    options.n = n;
    options.levels = refine;
    options.metric = metric;
    if (!tolerance.is_none()) {
        if (metric.empty())
            valueError("--tolerance applies to --metric: give --metric M too");
        options.tolerance = tolerance.cast<double>();
    }
    if (std::string e = checkMapOptions(options); !e.empty())
        valueError(e);
    return options;
}

// The local evaluator's batch options: the watch's cancel flag, and Ctrl+C looked for every 0.1 s
// between the runs' completions (as a batch's).
BatchOptions watchedBatch(unsigned threads, Watch& watch)
{
    BatchOptions batch;
    batch.threads = static_cast<unsigned>(studyWorkers(threads));
    batch.cancel = &watch.cancel;
    batch.tick = [&watch](const StudyMeter&) { watch.checkSignals(); };
    batch.tickSeconds = 0.1;
    return batch;
}

// A map value as it travels from a worker to the map (map_points, then valueOf): the status, the
// message, MapMetrics field by field, the class. Every field, so that the map refines on and prints
// what the local evaluator would have given it.
// (This compiles only while MapMetrics has eight fields: one added must be carried here too.)
[[maybe_unused]] void carriesEveryField(const MapMetrics& m)
{
    [[maybe_unused]] const auto& [stuck, perCycle, breakaways, hunting, endStop, cavitation, late, trend] = m;
}

py::tuple valueTuple(const MapValue& v)
{
    const MapMetrics& m = v.metrics;
    return py::make_tuple(std::string(runStatusName(v.status)), v.message, m.stuckFraction, m.stickPhasesPerCycle,
                          m.breakaways, m.huntingAmplitude, m.endStopFraction, m.cavitationFraction, m.lateStickPhases,
                          m.lateSwingTrend, std::string(regimeName(v.regime)));
}

MapValue valueOf(const py::handle& item, std::size_t k)
{
    const auto t = py::reinterpret_borrow<py::sequence>(item);
    if (t.size() != 11)
        throw py::value_error("map evaluator: value " + std::to_string(k) + " has " + std::to_string(t.size()) +
                              " fields, expected 11 (map_points' tuples)");
    MapValue v;
    const std::string status = t[0].cast<std::string>();
    const std::string regime = t[10].cast<std::string>();
    bool knownStatus = false, knownRegime = false;
    for (const RunStatus s : {RunStatus::Ok, RunStatus::Refused, RunStatus::Failed, RunStatus::Cancelled})
        if (runStatusName(s) == status) {
            v.status = s;
            knownStatus = true;
        }
    for (int r = 0; r <= static_cast<int>(Regime::None); ++r)
        if (regimeName(static_cast<Regime>(r)) == regime) {
            v.regime = static_cast<Regime>(r);
            knownRegime = true;
        }
    if (!knownStatus || !knownRegime)
        throw py::value_error("map evaluator: value " + std::to_string(k) + ": unknown status '" + status +
                              "' or class '" + regime + "'");
    v.message = t[1].cast<std::string>();
    MapMetrics& m = v.metrics;
    m.stuckFraction = t[2].cast<double>();
    m.stickPhasesPerCycle = t[3].cast<double>();
    m.breakaways = t[4].cast<int>();
    m.huntingAmplitude = t[5].cast<double>();
    m.endStopFraction = t[6].cast<double>();
    m.cavitationFraction = t[7].cast<double>();
    m.lateStickPhases = t[8].cast<int>();
    m.lateSwingTrend = t[9].cast<double>();
    return v;
}

// A Python function as the evaluator of buildMap: called (with the GIL) with a round's points as a
// list of (x, y), it returns their values in order (map_points' tuples). An exception of the
// function (a worker's error, Ctrl+C while it waits) stops the map and is raised by map().
MapEvaluator pythonEvaluator(const py::object& evaluate, Watch& watch)
{
    return [&evaluate, &watch](std::span<const std::array<double, 2>> points) {
        std::vector<MapValue> values(points.size());
        for (MapValue& v : values)
            v.status = RunStatus::Cancelled;
        const py::gil_scoped_acquire gil;
        if (watch.error)
            return values;
        try {
            py::list list;
            for (const auto& q : points)
                list.append(py::make_tuple(q[0], q[1]));
            const py::object out = evaluate(list);
            const auto got = py::reinterpret_borrow<py::sequence>(out);
            if (got.size() != points.size())
                throw py::value_error("map evaluator: " + std::to_string(got.size()) + " values for " +
                                      std::to_string(points.size()) + " points");
            std::vector<MapValue> read;
            read.reserve(points.size());
            for (std::size_t k = 0; k < points.size(); ++k)
                read.push_back(valueOf(got[k], k));
            values = std::move(read);
        } catch (py::error_already_set& e) {
            watch.keep(std::move(e));
        } catch (const py::cast_error& e) {
            PyErr_SetString(PyExc_TypeError, (std::string("map evaluator: ") + e.what()).c_str());
            watch.keep(py::error_already_set());
        } catch (const py::builtin_exception& e) {
            e.set_error();
            watch.keep(py::error_already_set());
        }
        return values;
    };
}

// The map: its rows (x, y, i, j, level, status, every metric of mapMetricTable() or None where the
// point did not run, class, message) in the order run, the runs of each level and the finest grid.
py::dict mapRecord(const Scenario& base, const std::string& x, const std::string& y, int n, int refine,
                   const std::string& metric, const py::object& tolerance, unsigned threads, const py::object& evaluate,
                   const py::object& progress)
{
    const MapOptions options = mapOptions(x, y, n, refine, metric, tolerance);
    Watch watch;
    watch.callback = progress;
    const MapEvaluator evaluator = evaluate.is_none() ? scenarioEvaluator(base, options, watchedBatch(threads, watch))
                                                      : pythonEvaluator(evaluate, watch);
    MapResult map;
    {
        const py::gil_scoped_release release;
        // After each round: the progress callback, and a pending Ctrl+C.
        map = buildMap(
            options, evaluator, [&watch](std::size_t done) { watch(done, 0); }, &watch.cancel);
    }
    watch.rethrow();
    if (!map.error.empty())
        valueError(map.error);
    py::list rows;
    for (const MapPoint& p : map.points) {
        py::list row;
        row.append(p.x);
        row.append(p.y);
        row.append(p.i);
        row.append(p.j);
        row.append(p.level);
        row.append(std::string(runStatusName(p.value.status)));
        // As the CLI's CSV: a point that never ran (refused, cancelled) has no metrics.
        const bool ran = p.value.status == RunStatus::Ok || p.value.status == RunStatus::Failed;
        for (const MapMetricSpec& m : mapMetricTable())
            row.append(ran ? py::object(py::float_(m.read(p.value.metrics))) : py::object(py::none()));
        row.append(std::string(regimeName(p.value.regime)));
        row.append(p.value.message);
        rows.append(py::tuple(row));
    }
    py::dict d;
    d["x_key"] = options.x.key;
    d["y_key"] = options.y.key;
    d["rows"] = rows;
    d["runs_per_level"] = map.runsPerLevel;
    d["finest"] = finestPoints(options);
    d["cancelled"] = map.cancelled;
    return d;
}

// A chunk of a map's points on a worker: each (x, y) run as the local map runs it
// (scenarioEvaluator), its value as valueTuple.
py::list mapPoints(const Scenario& base, const std::string& x, const std::string& y, const py::list& points,
                   unsigned threads)
{
    MapOptions options;
    for (const auto& [name, text, axis] : {std::tuple{"--x", &x, &options.x}, std::tuple{"--y", &y, &options.y}})
        if (std::string e = parseMapAxis(*text, *axis); !e.empty())
            valueError(std::string(name) + " " + printableText(*text) + ": " + e);
    std::vector<std::array<double, 2>> values;
    values.reserve(points.size());
    for (const py::handle& q : points) {
        const auto pair = py::reinterpret_borrow<py::sequence>(q);
        if (pair.size() != 2)
            valueError("map_points: expected (x, y) pairs");
        values.push_back({pair[0].cast<double>(), pair[1].cast<double>()});
    }
    Watch watch;
    const MapEvaluator evaluator = scenarioEvaluator(base, options, watchedBatch(threads, watch));
    std::vector<MapValue> out;
    {
        const py::gil_scoped_release release;
        out = evaluator(values);
    }
    watch.rethrow();
    py::list list;
    for (const MapValue& v : out)
        list.append(valueTuple(v));
    return list;
}

// The analytic lines of a map (mapOverlays): (name, label, segments, why) each; refused as the
// CLI's --overlay is when none applies.
py::list overlayLines(const Scenario& base, const std::string& x, const std::string& y, int n, int refine, int samples)
{
    const MapOptions options = mapOptions(x, y, n, refine, "", py::none());
    if (samples < 0)
        valueError("samples " + std::to_string(samples) + ": expected a whole number >= 0 (0: four per finest cell)");
    std::vector<OverlayLine> lines;
    {
        const py::gil_scoped_release release;
        lines = mapOverlays(base, options, samples);
    }
    std::string whys;
    bool any = false;
    py::list out;
    for (const OverlayLine& l : lines) {
        any = any || l.why.empty();
        whys += (whys.empty() ? "" : "; ") + l.name + ": " + l.why;
        out.append(py::make_tuple(l.name, l.label, l.segments, l.why));
    }
    if (!any)
        valueError("--overlay: no analytic line applies to this map (" + whys + ")");
    return out;
}

} // namespace

void bindMap(py::module_& m)
{
    m.def("map", &mapRecord, py::arg("scenario"), py::arg("x"), py::arg("y"), py::arg("n") = 17, py::arg("refine") = 0,
          py::arg("metric") = "", py::arg("tolerance") = py::none(), py::arg("threads") = 0,
          py::arg("evaluate") = py::none(), py::arg("progress") = py::none());
    m.def("map_points", &mapPoints, py::arg("scenario"), py::arg("x"), py::arg("y"), py::arg("points"),
          py::arg("threads") = 1);
    m.def("map_overlays", &overlayLines, py::arg("scenario"), py::arg("x"), py::arg("y"), py::arg("n") = 17,
          py::arg("refine") = 0, py::arg("samples") = 0);
    m.def("map_metrics", [] {
        py::list out;
        for (const MapMetricSpec& s : mapMetricTable())
            out.append(py::make_tuple(std::string(s.name), std::string(s.meaning)));
        return out;
    });
}

} // namespace hs::python
