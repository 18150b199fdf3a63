// libFuzzer target: the CSV writer (model/csv.hpp), through a round trip of its numbers.
//
// This target fuzzes the writer of output samples (the measured-data reader has its own target,
// fuzz_measured.cpp): the input bytes are decoded into samples (every double field raw bits, a
// small multiple of 1/4, a float, or one of the awkward values: +-0, +-inf, NaN of both signs,
// subnormals, extremes), and then
//   1. writeCsv (the fast path: a single digit for small integers, std::to_chars into one buffer,
//      flushed in 64 KiB pieces) must give exactly csvHeader() + '\n' + csvRow(s) + '\n' per sample
//      (csvRow goes through formatNumber), and
//   2. every field must read back with std::from_chars to the same double, bit for bit (NaN: a NaN
//      of the same sign), one row per sample, one field per column of signalTable().
// Anything else is a finding: __builtin_trap() after printing the offending line.
#include "csv.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

constexpr std::size_t kMaxSamples = 2048; // output of several of writeCsv's 64 KiB flushes

[[noreturn]] void fail(const char* what, std::string_view line)
{
    std::fprintf(stderr, "fuzz_csv: %s\n--- line ---\n%.*s\n", what, static_cast<int>(line.size()), line.data());
    __builtin_trap();
}

double awkward(std::uint8_t k)
{
    using L = std::numeric_limits<double>;
    const double values[] = {0.0,
                             -0.0,
                             1.0,
                             9.0,
                             9.5,
                             10.0,
                             -1.0,
                             0.5,
                             L::infinity(),
                             -L::infinity(),
                             L::quiet_NaN(),
                             -L::quiet_NaN(),
                             L::denorm_min(),
                             -L::denorm_min(),
                             L::min(),
                             L::max(),
                             -L::max(),
                             L::lowest(),
                             L::epsilon(),
                             0.1,
                             1.0 / 3.0,
                             1e-300,
                             1e300,
                             2147483647.0,
                             2147483648.0,
                             -2147483649.0,
                             9.000000000000002,
                             8.999999999999998};
    return values[k % (sizeof values / sizeof values[0])];
}

double consumeDouble(FuzzedDataProvider& in)
{
    const auto tag = in.ConsumeIntegral<std::uint8_t>();
    switch (tag % 4) {
    case 0: return std::bit_cast<double>(in.ConsumeIntegral<std::uint64_t>());
    case 1: return static_cast<double>(static_cast<std::int8_t>(tag)) / 4.0; // includes 0..9
    case 2: return static_cast<double>(std::bit_cast<float>(in.ConsumeIntegral<std::uint32_t>()));
    default: return awkward(static_cast<std::uint8_t>(tag >> 2));
    }
}

bool sameDouble(double a, double b)
{
    if (std::isnan(a) || std::isnan(b))
        return std::isnan(a) && std::isnan(b) && std::signbit(a) == std::signbit(b);
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    FuzzedDataProvider in(data, size);
    std::vector<hs::Sample> samples;
    while (in.remaining_bytes() > 0 && samples.size() < kMaxSamples) {
        hs::Sample s;
        for (double* field :
             {&s.t, &s.spool, &s.y, &s.v, &s.p1, &s.p2, &s.friction, &s.drivingForce, &s.qa, &s.qb, &s.u})
            *field = consumeDouble(in);
        const auto flags = in.ConsumeIntegral<std::uint8_t>();
        s.motion = static_cast<hs::Motion>((flags & 7u) % 5u);
        s.cavitating1 = (flags & 8u) != 0;
        s.cavitating2 = (flags & 16u) != 0;
        samples.push_back(s);
    }

    std::ostringstream out;
    hs::writeCsv(out, samples);
    const std::string text = out.str();

    // 1. The fast writer equals the per-row one.
    std::string expected = hs::csvHeader() + '\n';
    for (const hs::Sample& s : samples)
        expected += hs::csvRow(s) + '\n';
    if (text != expected)
        fail("writeCsv differs from csvHeader + csvRow", text.substr(0, 4096));

    // 2. Every number reads back exactly.
    const auto signals = hs::signalTable();
    std::string_view rest = text;
    auto nextLine = [&rest]() {
        const auto end = rest.find('\n');
        if (end == std::string_view::npos)
            fail("a line without '\\n'", rest);
        const std::string_view line = rest.substr(0, end);
        rest.remove_prefix(end + 1);
        return line;
    };
    if (nextLine() != hs::csvHeader())
        fail("the first line is not the header", text.substr(0, 200));
    for (const hs::Sample& s : samples) {
        const std::string_view line = nextLine();
        std::string_view fields = line;
        for (std::size_t i = 0; i < signals.size(); ++i) {
            const auto comma = fields.find(',');
            if ((comma == std::string_view::npos) != (i + 1 == signals.size()))
                fail("wrong number of fields", line);
            const std::string_view field = fields.substr(0, comma);
            double value = 0;
            const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
            if (ec != std::errc() || end != field.data() + field.size())
                fail("a field does not read back as a number", line);
            if (!sameDouble(value, signals[i].read(s)))
                fail("a number does not read back to the same double", line);
            if (comma != std::string_view::npos)
                fields.remove_prefix(comma + 1);
        }
    }
    if (!rest.empty())
        fail("text after the last sample", rest.substr(0, 200));
    return 0;
}
