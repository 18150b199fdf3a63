// The watch of a long call of the hydroservo module (module.cpp, map.cpp): progress reported to a
// Python callback, and Ctrl+C (or another signal's exception) turned into the C++ work's cancel
// flag, the exception kept and raised once the work has returned.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <cstddef>
#include <optional>

namespace hs::python {

namespace py = pybind11;

// Progress and Ctrl+C of a long call: `callback(done, total)` with the GIL, and a pending
// KeyboardInterrupt sets the cancel flag (raised once the C++ work has returned).
struct Watch {
    py::object callback = py::none();
    std::atomic<bool> cancel{false};
    std::optional<py::error_already_set> error;

    void operator()(std::size_t done, std::size_t total)
    {
        const py::gil_scoped_acquire gil;
        if (error)
            return;
        try {
            if (PyErr_CheckSignals() != 0)
                throw py::error_already_set();
            if (!callback.is_none())
                callback(done, total);
        } catch (py::error_already_set& e) {
            keep(std::move(e));
        }
    }
    // An exception of Python code called from the C++ work (with the GIL): the work stops, and the
    // first exception is the one raised.
    void keep(py::error_already_set&& e)
    {
        if (!error)
            error.emplace(std::move(e));
        cancel = true;
    }
    // A pending Ctrl+C (or another signal's exception), looked at from the C++ side now and then.
    void checkSignals()
    {
        const py::gil_scoped_acquire gil;
        if (error)
            return;
        if (PyErr_CheckSignals() != 0) {
            error.emplace();
            cancel = true;
        }
    }
    void rethrow()
    {
        if (error)
            throw std::move(*error);
    }
};

} // namespace hs::python
