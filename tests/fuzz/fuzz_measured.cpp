// libFuzzer target: the measured-data reader (model/measurement.hpp) and the comparison.
//
// Any input is read twice: with small limits (64 columns, 4 KiB lines, 256-byte fields, 200 rows,
// 32 KiB in all, so that the fuzzer reaches every limit) and with the default ones. Each read must
// return a measurement or throw MeasurementError without crashing, hanging or leaking (ASan +
// UBSan are on), and:
//   - a refusal's message has no control byte and is short (at most 400 bytes: it quotes at most
//     an excerpt of a field), and names a line no later than the text has;
//   - a measurement has at least two finite, strictly increasing times, at least one signal, and
//     per signal one value per time (finite, or NaN: missing);
//   - its comparison with a run (the first and last time, y = v = p1 = p2 = t) has, per signal
//     present, a finite RMS that is no larger than the largest residual, and an R^2 that is not NaN.
// Anything else is a finding: __builtin_trap() after printing what was wrong.
//
// Seeds: tests/fuzz/corpus/measured/ (tools/run-fuzzers.sh).
#include "measurement.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail)
{
    std::fprintf(stderr, "fuzz_measured: %s\n%s\n", what, detail.c_str());
    __builtin_trap();
}

void checkMessage(const hs::MeasurementError& e, std::string_view text)
{
    const std::string message = e.what();
    if (message.size() > 400)
        fail("a message longer than 400 bytes", message.substr(0, 600));
    for (const char c : message) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f)
            fail("a control byte in a message", message);
    }
    const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
    if (e.line() > lines)
        fail("a message names a line after the end of the text", message);
}

void checkMeasurement(const hs::Measurement& m)
{
    if (m.t.size() < 2)
        fail("a measurement of fewer than two rows", std::to_string(m.t.size()));
    for (std::size_t i = 0; i < m.t.size(); ++i) {
        if (!std::isfinite(m.t[i]))
            fail("a time that is not finite", std::to_string(i));
        if (i > 0 && !(m.t[i] > m.t[i - 1]))
            fail("times that do not increase", std::to_string(i));
    }
    bool any = false;
    for (const std::vector<double>& values : m.values) {
        if (values.empty())
            continue;
        any = true;
        if (values.size() != m.t.size())
            fail("a signal with another count of values than times", std::to_string(values.size()));
        for (const double v : values)
            if (std::isinf(v))
                fail("an infinite value", "");
    }
    if (!any)
        fail("a measurement without a signal", "");

    // A run over the measurement's span, every signal equal to t.
    std::vector<hs::Sample> run(2);
    run[0].t = m.t.front();
    run[1].t = m.t.back();
    for (hs::Sample& s : run)
        s.y = s.v = s.p1 = s.p2 = s.t;
    const hs::MeasurementComparison c = hs::compareToMeasurement(run, m);
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        const hs::SignalComparison& s = c.channels[k];
        if (!s.present || s.points == 0)
            continue;
        double largest = 0;
        bool overflow = false;
        for (const double r : c.residual[k])
            if (!std::isnan(r)) {
                overflow = overflow || std::isinf(r);
                largest = std::max(largest, std::abs(r));
            }
        if (overflow)
            continue; // model - measured itself overflowed (a value near the largest double)
        if (!std::isfinite(s.rms) || s.rms > largest * (1 + 1e-12))
            fail("an RMS that is not finite or above the largest residual",
                 std::to_string(s.rms) + " > " + std::to_string(largest));
        if (std::isnan(s.r2))
            fail("an R^2 that is NaN", "");
    }
}

void readWith(std::string_view text, const hs::MeasurementLimits& limits)
{
    std::istringstream in{std::string(text)};
    hs::MeasurementReadOptions options;
    options.limits = limits;
    try {
        checkMeasurement(hs::readMeasurementCsv(in, hs::PhysicalBase{}, "fuzz.csv", options));
    } catch (const hs::MeasurementError& e) {
        checkMessage(e, text);
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    hs::MeasurementLimits small;
    small.maxBytes = 32 << 10;
    small.maxLineBytes = 4 << 10;
    small.maxFieldBytes = 256;
    small.maxColumns = 64;
    small.maxRows = 200;
    readWith(text, small);
    readWith(text, hs::MeasurementLimits{});
    return 0;
}
