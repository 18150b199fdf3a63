// hydroservo._core: the model's runs, batches, frequency responses and fits for Python (pybind11).
// The package's Python layer (python/hydroservo/__init__.py) gives them their Pythonic form; this
// file converts the arguments while it holds the GIL and releases it only around the C++ work,
// so other Python threads run while a batch goes on. Errors are ValueError (bad input: the CLI's
// messages) or MemoryError (over the memory cap, with the ways out).
#include "convert.hpp"
#include "map.hpp"
#include "watch.hpp"

#include "batch.hpp"
#include "fit.hpp"
#include "measurement.hpp"
#include "memory_budget.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "run_summary.hpp"
#include "signals.hpp"
#include "study.hpp"
#include "study_io.hpp"
#include "units.hpp"

#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <map>
#include <optional>

namespace py = pybind11;
using namespace hs;
using namespace hs::python;

namespace {

Scenario loaded(const ScenarioResult& r)
{
    if (!r.error.empty())
        valueError(r.error);
    return r.scenario;
}

// The memory cap of a call: the max_memory argument (bytes or "8G"; None: the variable or the default).
MemoryCap capOf(const py::object& maxMemory)
{
    MemoryCap cap;
    if (maxMemory.is_none())
        cap = memoryCap();
    else if (py::isinstance<py::str>(maxMemory))
        cap = memoryCap(maxMemory.cast<std::string>(), "max_memory");
    else
        cap = memoryCap(std::to_string(maxMemory.cast<long long>()), "max_memory");
    if (!cap.error.empty())
        valueError(cap.error);
    return cap;
}

void checkCap(const std::string& what, const MemoryEstimate& need, const MemoryCap& cap, const std::string& waysOut)
{
    if (std::string e = checkMemory(what, need, cap, waysOut); !e.empty()) {
        PyErr_SetString(PyExc_MemoryError, e.c_str());
        throw py::error_already_set();
    }
}

py::dict runOne(const Scenario& s, std::uint64_t maxSteps, bool events, const py::object& maxMemory)
{
    if (std::string e = checkCase(s); !e.empty())
        valueError(e);
    checkCap("the run", runMemory(s), capOf(maxMemory),
             "use a coarser output_step or a shorter duration; or raise the cap with max_memory= or " +
                 std::string(kMaxMemoryVariable));
    // Ctrl+C stops the run: its watch (every 256 steps) looks for a signal every 0.1 s.
    Watch watch;
    RunOutcome outcome;
    {
        const py::gil_scoped_release release;
        RunOptions ro;
        ro.recordEvents = events;
        ro.maxAttempts = maxSteps;
        ro.cancel = &watch.cancel;
        auto last = std::chrono::steady_clock::now();
        ro.watch = [&watch, &last](double, std::uint64_t) {
            const auto now = std::chrono::steady_clock::now();
            if (now - last < std::chrono::milliseconds(100))
                return;
            last = now;
            watch.checkSignals();
        };
        outcome = runScenario(s, ro);
    }
    watch.rethrow();
    py::dict d;
    RunSummary summary;
    summary.status = outcome.status == AdvanceStatus::Ok ? RunStatus::Ok : RunStatus::Failed;
    if (outcome.status != AdvanceStatus::Ok)
        summary.message = simulationFailureMessage(outcome.message, outcome.time, outcome.state, outcome.motion);
    d["status"] = std::string(runStatusName(summary.status));
    d["message"] = summary.message;
    d["time"] = outcome.time;
    d["summary"] = summaryJson(s, "python", outcome, outcome.samples, 0.0, 0.0);
    d["samples"] = samplesArray(outcome.samples);
    d["events"] = eventsList(outcome.events);
    return d;
}

py::list batchRows(const std::vector<BatchCase>& cases, unsigned threads, std::uint64_t maxSteps,
                   const py::object& progress, const py::object& maxMemory)
{
    const unsigned workers = static_cast<unsigned>(studyWorkers(threads));
    checkCap("the batch's runs going at once", batchMemory(cases, false, workers), capOf(maxMemory),
             "use a coarser output_step or fewer threads; or raise the cap with max_memory=");
    Watch watch;
    watch.callback = progress;
    BatchOptions options;
    options.threads = workers;
    options.maxAttempts = maxSteps;
    options.cancel = &watch.cancel;
    options.progress = [&watch](std::size_t done, std::size_t total) { watch(done, total); };
    options.tick = [&watch](const StudyMeter&) { watch.checkSignals(); }; // Ctrl+C between completions
    options.tickSeconds = 0.1;
    BatchResult result;
    {
        const py::gil_scoped_release release;
        result = runBatch(cases, options);
    }
    watch.rethrow();
    py::list rows;
    for (const BatchRun& run : result.runs)
        rows.append(rowList(run.summary));
    return rows;
}

std::vector<BatchCase> casesOf(const py::list& scenarios)
{
    std::vector<BatchCase> cases;
    cases.reserve(scenarios.size());
    for (const py::handle& item : scenarios) {
        BatchCase c{item.cast<Scenario>(), {}};
        c.scenario.family = {};
        c.error = checkCase(c.scenario);
        cases.push_back(std::move(c));
    }
    return cases;
}

// A table of overrides: keys, rows of numbers or texts (a choice by name).
// `firstRow`: the number of the first row in messages (a chunk of a larger table: its place there).
std::vector<BatchCase> overrideCases(const Scenario& base, const std::vector<std::string>& keys, const py::list& rows,
                                     std::size_t firstRow)
{
    // The header's checks (unknown or repeated keys) are the table's.
    OverrideTable header;
    header.keys = keys;
    if (const OverrideCases checked = applyOverrides(base, header); !checked.error.empty())
        valueError(checked.error);
    std::vector<BatchCase> cases;
    cases.reserve(rows.size());
    std::size_t r = firstRow - 1;
    for (const py::handle& rowObject : rows) {
        ++r;
        const py::sequence row = py::reinterpret_borrow<py::sequence>(rowObject);
        if (row.size() != keys.size())
            valueError("row " + std::to_string(r) + ": " + std::to_string(row.size()) + " values for " +
                       std::to_string(keys.size()) + " keys");
        OverrideTable one;
        one.keys = keys;
        std::vector<std::string> cells;
        for (std::size_t k = 0; k < keys.size(); ++k) {
            const py::handle cell = row[k];
            if (py::isinstance<py::str>(cell))
                cells.push_back(cell.cast<std::string>());
            else if (py::isinstance<py::bool_>(cell) ||
                     !(py::isinstance<py::float_>(cell) || py::isinstance<py::int_>(cell) ||
                       py::hasattr(cell, "__float__")))
                valueError("row " + std::to_string(r) + ": " + keys[k] + " = " + py::repr(cell).cast<std::string>() +
                           ": expected a number or a text");
            else
                cells.push_back(formatNumber(cell.cast<double>()));
        }
        one.rows.push_back(std::move(cells));
        BatchCase c = std::move(applyOverrides(base, one).cases.at(0));
        if (!c.error.empty() && c.error.starts_with("row 1: "))
            c.error = "row " + std::to_string(r) + ": " + c.error.substr(7);
        cases.push_back(std::move(c));
    }
    return cases;
}

std::string frequencyResponseTable(const Scenario& s, double from, double to, int points, bool logarithmic,
                                   double tolerance, int minCycles, int maxCycles, unsigned threads)
{
    FrequencyResponseOptions fr;
    fr.omegaFrom = from;
    fr.omegaTo = to;
    fr.points = points;
    fr.logarithmic = logarithmic;
    fr.steadyTolerance = tolerance;
    fr.minCycles = minCycles;
    fr.maxCycles = maxCycles;
    if (std::string e = checkFrequencyLimits(fr); !e.empty())
        valueError(e);
    const std::size_t workers = studyWorkers(threads);
    checkCap("the frequency response's runs", frequencyResponseMemory(fr, workers), memoryCap(),
             "use a lower max_cycles");
    Watch watch;
    StudyOptions options;
    options.workers = static_cast<unsigned>(workers);
    options.cancel = &watch.cancel;
    options.progress = [&watch](std::size_t done, std::size_t total) { watch(done, total); };
    FrequencyResponse result;
    {
        const py::gil_scoped_release release;
        result = frequencyResponse(s.parameters, fr, options);
    }
    watch.rethrow();
    if (!result.error.empty())
        valueError(result.error);
    for (const FrequencyPoint& pt : result.points)
        if (pt.status != AdvanceStatus::Ok)
            throw std::runtime_error("frequency response at omega = " + formatNumber(pt.omega) +
                                     ": simulation failed: " + pt.message);
    return frequencyResponseCsv(result);
}

py::dict fitRecord(const Scenario& start, const std::string& measured, const std::vector<std::string>& keys,
                   const std::vector<std::string>& bounds, const std::map<std::string, double>& weights,
                   const std::string& global, const std::string& local, int maxEvaluations, double maxTime)
{
    FitProblem problem;
    problem.start = start;
    problem.keys = keys;
    for (const std::string& text : bounds) {
        const BoundsText b = parseBoundsText(text);
        if (!b.error.empty())
            valueError("bounds " + b.error);
        problem.bounds.emplace_back(b.key, b.bounds);
    }
    for (const auto& [name, w] : weights) {
        const std::optional<Measured> signal = findMeasured(name);
        if (!signal)
            valueError("weights: " + name + ": one of y, v, p1, p2");
        problem.weights[static_cast<std::size_t>(*signal)] = w;
    }
    const auto g = findFitGlobal(global);
    if (!g)
        valueError("global_search " + global + ": one of crs2, direct-l, none");
    const auto l = findFitLocal(local);
    if (!l)
        valueError("local_search " + local + ": one of bobyqa, sbplx, none");
    problem.options.global = *g;
    problem.options.local = *l;
    if (maxEvaluations < 1 || maxEvaluations > kMaxFitEvaluations)
        valueError("max_evaluations " + std::to_string(maxEvaluations) + ": expected 1 to " +
                   std::to_string(kMaxFitEvaluations));
    if (!(maxTime > 0) || maxTime > 86400)
        valueError("max_time " + formatNumber(maxTime) + ": expected a number of seconds in (0, 86400]");
    problem.options.maxEvaluations = maxEvaluations;
    problem.options.maxSeconds = maxTime;
    try {
        problem.measurement = readMeasurementFile(measured, problem.start.base());
    } catch (const MeasurementError& e) {
        valueError(std::string("measured ") + e.what());
    }
    if (std::string e = checkFitProblem(problem); !e.empty())
        valueError(e);
    checkCap("the fit's runs", fitMemory(problem), memoryCap(), "use a shorter or coarser measurement");
    Watch watch;
    FitResult result;
    {
        const py::gil_scoped_release release;
        result = fitToMeasurement(problem, [&watch](int evaluations, double) {
            watch(static_cast<std::size_t>(evaluations), 0);
            return !watch.cancel.load();
        });
    }
    watch.rethrow();
    if (!result.ok())
        valueError(result.error);
    py::dict d;
    d["summary"] = fitSummaryJson(problem, result, measured);
    d["fitted"] = result.fitted;
    d["samples"] = samplesArray(result.run);
    return d;
}

py::list parameterList()
{
    py::list out;
    for (const ParamSpec& spec : parameterTable()) {
        py::dict d;
        d["key"] = std::string(spec.key);
        d["symbol"] = std::string(spec.symbol);
        d["unit"] = std::string(spec.unit);
        d["group"] = std::string(spec.group);
        d["description"] = std::string(spec.description);
        if (spec.isChoice()) {
            std::vector<std::string> choices(spec.choices.begin(), spec.choices.end());
            d["choices"] = choices;
            d["default"] = choices.at(static_cast<std::size_t>(spec.defaultValue));
        } else {
            d["default"] = spec.defaultValue;
            d["minimum"] = spec.minimum;
            d["maximum"] = spec.maximum;
        }
        out.append(d);
    }
    return out;
}

} // namespace

PYBIND11_MODULE(_core, m)
{
    m.doc() = "HydroServo's model (C++): runs, batches, regime maps, frequency responses, fits";
    m.attr("__version__") = HYDROSERVO_VERSION;

    py::class_<Scenario>(m, "CScenario")
        .def(py::init<>())
        .def("to_json", &serializeScenario)
        .def("with_params", &withParams)
        .def("with_physical", &withPhysical)
        .def("with_run", &withRun, py::arg("duration") = py::none(), py::arg("cycles") = py::none(),
             py::arg("output_step") = py::none())
        .def("params", &paramsDict)
        .def("physical", &physicalDict)
        .def("problem", &checkCase)
        .def_readwrite("name", &Scenario::name)
        .def_readwrite("description", &Scenario::description)
        .def_readonly("duration", &Scenario::duration)
        .def_readonly("cycles", &Scenario::cycles)
        .def_readonly("output_step", &Scenario::outputStep)
        .def_property_readonly("effective_duration", &Scenario::effectiveDuration)
        .def_property_readonly("effective_output_step", &Scenario::effectiveOutputStep)
        .def_property_readonly("family",
                               [](const Scenario& s) { return py::make_tuple(s.family.parameter, s.family.values); })
        .def("__eq__", [](const Scenario& a, const Scenario& b) { return a == b; });

    m.def("scenario_from_json",
          [](const std::string& text, const std::string& source) { return loaded(parseScenario(text, source)); });
    m.def("scenario_from_file", [](const std::string& path) { return loaded(loadScenarioFile(path)); });
    m.def("scenario_preset",
          [](const std::string& dir, const std::string& name) { return loaded(loadPreset(dir, name)); });
    m.def("list_presets", [](const std::string& dir) {
        py::list out;
        for (const PresetInfo& p : listPresets(dir))
            out.append(py::make_tuple(p.name, p.title, p.description));
        return out;
    });
    m.def("parameters", &parameterList);
    m.def("physical_keys", [] {
        py::list out;
        for (const PhysicalKey& k : physicalKeys())
            out.append(py::make_tuple(std::string(k.key), std::string(k.symbol), std::string(k.unit),
                                      std::string(k.description)));
        return out;
    });
    m.def("signal_columns", [] {
        py::list out;
        for (const SignalSpec& s : signalTable())
            out.append(py::make_tuple(std::string(s.key), s.isFlag, std::string(s.name), std::string(s.unit)));
        return out;
    });
    m.def("run_columns", &columnsList);
    m.def("run", &runOne, py::arg("scenario"), py::arg("max_steps") = 0, py::arg("events") = true,
          py::arg("max_memory") = py::none());
    m.def(
        "batch_scenarios",
        [](const py::list& scenarios, unsigned threads, std::uint64_t maxSteps, const py::object& progress,
           const py::object& maxMemory) {
            return batchRows(casesOf(scenarios), threads, maxSteps, progress, maxMemory);
        },
        py::arg("scenarios"), py::arg("threads") = 0, py::arg("max_steps") = 0, py::arg("progress") = py::none(),
        py::arg("max_memory") = py::none());
    m.def(
        "batch_overrides",
        [](const Scenario& base, const std::vector<std::string>& keys, const py::list& rows, unsigned threads,
           std::uint64_t maxSteps, const py::object& progress, const py::object& maxMemory, std::size_t firstRow) {
            if (firstRow < 1)
                valueError("first_row must be >= 1");
            return batchRows(overrideCases(base, keys, rows, firstRow), threads, maxSteps, progress, maxMemory);
        },
        py::arg("base"), py::arg("keys"), py::arg("rows"), py::arg("threads") = 0, py::arg("max_steps") = 0,
        py::arg("progress") = py::none(), py::arg("max_memory") = py::none(), py::arg("first_row") = 1);
    m.def("frequency_response", &frequencyResponseTable);
    // The frequency response's defaults: the model's, as the GUI's and the CLI's.
    const FrequencyResponseOptions defaults;
    py::dict frequencyDefaults;
    frequencyDefaults["points"] = defaults.points;
    frequencyDefaults["tolerance"] = defaults.steadyTolerance;
    frequencyDefaults["min_cycles"] = defaults.minCycles;
    frequencyDefaults["max_cycles"] = defaults.maxCycles;
    m.attr("frequency_response_defaults") = frequencyDefaults;
    m.def("fit", &fitRecord);
    bindMap(m);
    m.def("hardware_threads", [] { return studyWorkers(0); });
    // The benchmark's in-process reference (bench/python_batch.py): `n` runs of the scenario made
    // by runScenario() in C++, without Python between them; returns their wall time in seconds.
    m.def("bench_cpp_runs", [](const Scenario& s, int n) {
        const py::gil_scoped_release release;
        const auto start = std::chrono::steady_clock::now();
        std::size_t samples = 0;
        for (int i = 0; i < n; ++i) {
            RunOptions ro;
            ro.recordEvents = true;
            samples += runScenario(s, ro).samples.size();
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return samples > 0 ? seconds : -1.0;
    });
}
