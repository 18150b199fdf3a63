// Conversions between the model's values and Python's for the hydroservo module (module.cpp):
// scenarios edited from keyword arguments with the CLI's messages, samples and events as numpy
// arrays, summary rows as Python lists.
#pragma once

#include "batch.hpp"
#include "scenario.hpp"
#include "simulator.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>
#include <string>
#include <vector>

namespace hs::python {

namespace py = pybind11;

// The scenario with each key of `values` set (a number, or a text read as --set reads it: a choice
// by name), then checked whole (validate): a ValueError naming the key, the value and the range.
Scenario withParams(const Scenario& s, const py::dict& values);
// The same for physical keys in SI (--set-physical): a base constant moves the servo to the new
// base, a load, valve or leakage quantity sets its parameter.
Scenario withPhysical(const Scenario& s, const py::dict& values);
// The run's own numbers (None: unchanged); cycles replaces a duration and the other way round.
Scenario withRun(const Scenario& s, const py::object& duration, const py::object& cycles, const py::object& outputStep);

// Every parameter's value (a choice as its name), and every physical key's value in SI.
py::dict paramsDict(const Scenario& s);
py::dict physicalDict(const Scenario& s);

// Samples as an (n, columns) float64 array in the CLI CSV's column order (signalTable()).
py::array_t<double> samplesArray(std::span<const Sample> samples);
// Events as a list of tuples (kind, index of its kind from 1, t, from, to, p1, p2, y, v, bristle,
// cav1, cav2).
py::list eventsList(std::span<const Event> events);
// A summary row as a list of float, int, bool, str or None (a missing cell).
py::list rowList(const RunSummary& summary);
// The columns of rowList: (name, kind) with kind "number", "count", "flag" or "text".
py::list columnsList();

// A ValueError (or MemoryError) with the message.
[[noreturn]] void valueError(const std::string& message);

} // namespace hs::python
