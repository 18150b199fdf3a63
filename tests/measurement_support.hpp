// What the measured-record suites share (tst_measurement, tst_measurement_read): a CSV text
// read, and the message of a refused one.
#pragma once

#include "measurement.hpp"

#include <sstream>
#include <string>

namespace hstest {

inline hs::Measurement read(const std::string& text, const hs::PhysicalBase& base = {})
{
    std::istringstream in(text);
    return hs::readMeasurementCsv(in, base, "test.csv");
}

// The message of the refusal of `text` (read with `options`), or "accepted".
inline std::string refusal(const std::string& text, const hs::MeasurementReadOptions& options = {})
{
    std::istringstream in(text);
    try {
        hs::readMeasurementCsv(in, hs::PhysicalBase{}, "test.csv", options);
    } catch (const hs::MeasurementError& e) {
        return e.what();
    }
    return "accepted";
}

} // namespace hstest
