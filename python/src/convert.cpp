// Conversions of the hydroservo module (convert.hpp).
#include "convert.hpp"

#include "parameters.hpp"
#include "servo_model.hpp"
#include "signals.hpp"
#include "text.hpp"
#include "units.hpp"

#include <charconv>
#include <cmath>
#include <map>

namespace hs::python {

void valueError(const std::string& message)
{
    throw py::value_error(message);
}

namespace {

// A Python value as the text a --set would carry, or a number.
struct Given {
    bool isText = false;
    std::string text;
    double number = 0;
};

Given given(const std::string& key, const py::handle& value)
{
    Given g;
    if (py::isinstance<py::str>(value)) {
        g.isText = true;
        g.text = value.cast<std::string>();
    } else if (py::isinstance<py::bool_>(value)) {
        valueError(key + " = " + py::repr(value).cast<std::string>() + ": expected a number or a text, not a bool");
    } else {
        try {
            g.number = value.cast<double>();
        } catch (const py::error_already_set&) {
            valueError(key + " = " + excerptText(py::repr(value).cast<std::string>()) +
                       ": expected a number or a text");
        }
    }
    return g;
}

std::string shownValue(const Given& g)
{
    return g.isText ? excerptText(g.text) : formatNumber(g.number);
}

} // namespace

Scenario withParams(const Scenario& s, const py::dict& values)
{
    Scenario out = s;
    for (const auto& [k, v] : values) {
        const std::string key = py::str(k).cast<std::string>();
        const ParamSpec* spec = findParameter(key);
        if (!spec)
            valueError(setFromText(out.parameters, key, "0"));
        const Given g = given(key, v);
        std::string error;
        if (g.isText)
            error = setFromText(out.parameters, key, g.text);
        else if (!std::isfinite(g.number))
            error = key + " must be a finite number, got " + formatNumber(g.number);
        else if (spec->isChoice())
            error = key + " = " + formatNumber(g.number) + ": give a choice by name: " + rangeText(*spec);
        else if (error = checkRange(*spec, g.number); error.empty())
            setValue(out.parameters, *spec, g.number);
        if (!error.empty())
            valueError(error);
    }
    if (const std::vector<std::string> problems = validate(out.parameters); !problems.empty()) {
        std::string joined;
        for (const std::string& p : problems)
            joined += (joined.empty() ? "" : "; ") + p;
        valueError(joined);
    }
    return out;
}

Scenario withPhysical(const Scenario& s, const py::dict& values)
{
    Scenario out = s;
    PhysicalBase base = out.base();
    for (const auto& [k, v] : values) {
        const std::string key = py::str(k).cast<std::string>();
        const PhysicalKey* pk = findPhysicalKey(key);
        if (!pk) {
            std::string known;
            for (const PhysicalKey& p : physicalKeys())
                known += (known.empty() ? "" : ", ") + std::string(p.key);
            valueError(excerptText(key) + ": unknown physical key (known: " + known + ")");
        }
        const Given g = given(key, v);
        double number = g.number;
        if (g.isText) {
            const char* first = g.text.data();
            const auto [end, ec] = std::from_chars(first, first + g.text.size(), number);
            if (ec != std::errc() || end != first + g.text.size())
                valueError(key + " = " + excerptText(g.text) + ": expected a number in " + std::string(pk->unit));
        }
        if (std::string e = setPhysical(*pk, number, base, out.parameters); !e.empty())
            valueError(key + " = " + shownValue(g) + ": " + e);
    }
    out.physical = base;
    return out;
}

Scenario withRun(const Scenario& s, const py::object& duration, const py::object& cycles, const py::object& outputStep)
{
    Scenario out = s;
    const auto apply = [&](const char* key, const py::object& value) {
        if (value.is_none())
            return;
        const Given g = given(key, value);
        const std::string e =
            g.isText ? applyOverride(out, key, std::string_view(g.text)) : applyOverride(out, key, g.number);
        if (!e.empty())
            valueError(std::string(key) + " = " + shownValue(g) + ": " + e);
    };
    if (!duration.is_none() && !cycles.is_none())
        valueError("duration and cycles exclude each other");
    apply("cycles", cycles);
    apply("duration", duration);
    apply("output_step", outputStep);
    return out;
}

py::dict paramsDict(const Scenario& s)
{
    py::dict d;
    for (const ParamSpec& spec : parameterTable()) {
        if (spec.isChoice())
            d[py::str(std::string(spec.key))] = formatValue(s.parameters, spec);
        else
            d[py::str(std::string(spec.key))] = getValue(s.parameters, spec);
    }
    return d;
}

py::dict physicalDict(const Scenario& s)
{
    py::dict d;
    const PhysicalBase base = s.base();
    for (const PhysicalKey& key : physicalKeys())
        d[py::str(std::string(key.key))] = physicalValue(key, base, s.parameters);
    return d;
}

py::array_t<double> samplesArray(std::span<const Sample> samples)
{
    const auto table = signalTable();
    const auto columns = static_cast<py::ssize_t>(table.size());
    py::array_t<double> out({static_cast<py::ssize_t>(samples.size()), columns});
    double* data = out.mutable_data();
    for (std::size_t i = 0; i < samples.size(); ++i)
        for (std::size_t c = 0; c < table.size(); ++c)
            data[i * table.size() + c] = table[c].read(samples[i]);
    return out;
}

py::list eventsList(std::span<const Event> events)
{
    py::list out;
    std::map<EventKind, long long> seen;
    for (const Event& e : events) {
        const long long index = ++seen[e.kind];
        out.append(py::make_tuple(std::string(eventKindName(e.kind)), index, e.t, std::string(motionName(e.from)),
                                  std::string(motionName(e.to)), e.state[P1], e.state[P2], e.state[Y], e.state[V],
                                  e.state[Z], e.cavitating1, e.cavitating2));
    }
    return out;
}

py::list columnsList()
{
    py::list out;
    for (const RunColumn& c : runColumns()) {
        const char* kind = c.kind == ColumnKind::Number  ? "number"
                           : c.kind == ColumnKind::Count ? "count"
                           : c.kind == ColumnKind::Flag  ? "flag"
                                                         : "text";
        out.append(py::make_tuple(c.name, kind));
    }
    return out;
}

py::list rowList(const RunSummary& summary)
{
    py::list out;
    const std::vector<RunColumn>& columns = runColumns();
    const std::vector<RunCell> cells = runRow(summary);
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const RunCell& cell = cells[c];
        if (cell.missing) {
            out.append(py::none());
            continue;
        }
        switch (columns[c].kind) {
        case ColumnKind::Number: out.append(cell.number); break;
        case ColumnKind::Count: out.append(static_cast<long long>(cell.number)); break;
        case ColumnKind::Flag: out.append(cell.number != 0); break;
        case ColumnKind::Text: out.append(cell.text); break;
        }
    }
    return out;
}

} // namespace hs::python
