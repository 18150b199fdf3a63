// The memory a run or a study will hold, and the cap (see memory_budget.hpp).
#include "memory_budget.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <thread>

#include <unistd.h>

namespace hs {

namespace {

constexpr std::uint64_t kFallbackMemory = 8ull << 30; // both sources missing: a cap of 4 GiB

std::string digits(double value, int significant)
{
    char text[64];
    const auto [end, ec] = std::to_chars(text, text + sizeof text, value, std::chars_format::general, significant);
    return ec == std::errc() ? std::string(text, end) : std::string("?");
}

// A whole number with thousands separators: "4,974,184".
std::string grouped(double value)
{
    if (!(value < 1e18))
        return digits(value, 3);
    std::string plain = std::to_string(static_cast<unsigned long long>(std::max(0.0, std::round(value))));
    for (int i = static_cast<int>(plain.size()) - 3; i > 0; i -= 3)
        plain.insert(static_cast<std::size_t>(i), ",");
    return plain;
}

std::string lower(std::string_view text)
{
    std::string out(text);
    for (char& c : out)
        if (c >= 'A' && c <= 'Z')
            c = static_cast<char>(c - 'A' + 'a');
    return out;
}

std::string trimmed(std::string_view text)
{
    const std::size_t first = text.find_first_not_of(" \t");
    if (first == std::string_view::npos)
        return {};
    return std::string(text.substr(first, text.find_last_not_of(" \t") - first + 1));
}

std::uint64_t readMemAvailable()
{
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:")
            return kib * 1024;
    return 0;
}

} // namespace

ByteSize parseByteSize(std::string_view raw)
{
    const std::string text = lower(trimmed(raw));
    const auto refuse = [&] {
        return ByteSize{0, "'" + std::string(raw) +
                               "': expected a size in bytes with an optional suffix K, M, G or T (powers of 1024: 8G, "
                               "512M, 1.5GiB), or 0 or none for no cap"};
    };
    if (text == "none" || text == "off")
        return {};
    double number = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
    if (ec != std::errc() || ptr == text.data() || !std::isfinite(number) || number < 0)
        return refuse();
    const std::string suffix =
        trimmed(std::string_view(ptr, static_cast<std::size_t>(text.data() + text.size() - ptr)));
    double factor = 0;
    double power = 1;
    for (const char* unit : {"k", "m", "g", "t"}) {
        power *= 1024.0;
        for (const std::string& form : {std::string(unit), std::string(unit) + "b", std::string(unit) + "ib"})
            if (suffix == form)
                factor = power;
    }
    if (suffix.empty() || suffix == "b")
        factor = 1;
    if (factor == 0)
        return refuse();
    const double bytes = std::round(number * factor);
    if (!(bytes < 1.8e19))
        return refuse();
    return {static_cast<std::uint64_t>(bytes), {}};
}

std::string formatBytes(double bytes)
{
    if (!(bytes >= 1024))
        return digits(std::max(0.0, bytes), 3) + " bytes";
    const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double value = bytes / 1024;
    std::size_t k = 0;
    while (value >= 1024 && k + 1 < std::size(units)) {
        value /= 1024;
        ++k;
    }
    return digits(value, 3) + " " + units[k];
}

std::uint64_t availableMemory()
{
    if (const std::uint64_t available = readMemAvailable(); available > 0)
        return available;
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long size = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0)
        return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(size);
    return 0;
}

MemoryCap defaultMemoryCap()
{
    static const MemoryCap cap = [] {
        const std::uint64_t available = availableMemory();
        MemoryCap c;
        if (available > 0) {
            c.bytes = available / 2;
            c.origin = "half of the " + formatBytes(static_cast<double>(available)) + " of memory available at start";
        } else {
            c.bytes = kFallbackMemory / 2;
            c.origin = "the default when the machine's memory is unknown";
        }
        return c;
    }();
    return cap;
}

MemoryCap memoryCap(std::string_view optionText, std::string_view optionName)
{
    const auto from = [](std::string_view text, std::string origin) {
        MemoryCap c;
        const ByteSize size = parseByteSize(text);
        if (!size.error.empty()) {
            c = defaultMemoryCap();
            c.error = origin + ": " + size.error;
            return c;
        }
        c.bytes = size.bytes;
        c.origin = origin;
        return c;
    };
    if (!optionText.empty())
        return from(optionText, std::string(optionName) + " " + std::string(optionText));
    if (const char* variable = std::getenv(kMaxMemoryVariable); variable && *variable)
        return from(variable, std::string(kMaxMemoryVariable) + "=" + variable);
    return defaultMemoryCap();
}

double runSampleCount(double duration, double outputStep)
{
    if (!(duration > 0) || !(outputStep > 0))
        return 0;
    // The simulator emits t_k = k h while t_k <= T (1e-12 relative slack).
    return std::floor(duration / outputStep * (1 + 1e-12)) + 1;
}

MemoryEstimate runMemory(const Scenario& s)
{
    const double samples = runSampleCount(s.effectiveDuration(), s.effectiveOutputStep());
    return {samples * static_cast<double>(kBytesPerSample),
            grouped(samples) + " samples x " + std::to_string(kBytesPerSample) + " bytes"};
}

MemoryEstimate sweepMemory(const Scenario& base, const ParamSpec& spec, std::span<const double> values,
                           std::size_t held)
{
    std::vector<double> counts;
    for (double v : values) {
        const SweepMember member = sweepMember(base, spec, v);
        if (member.error.empty())
            counts.push_back(
                runSampleCount(member.scenario.effectiveDuration(), member.scenario.effectiveOutputStep()));
    }
    std::sort(counts.begin(), counts.end(), std::greater<>());
    const std::size_t kept = held == 0 ? counts.size() : std::min(held, counts.size());
    double samples = 0;
    for (std::size_t i = 0; i < kept; ++i)
        samples += counts[i];
    const bool same = !counts.empty() && counts.front() == counts.back();
    const std::string runs = std::to_string(kept) + (kept == 1 ? " run" : " runs");
    std::string detail;
    if (same)
        detail = runs + " x " + grouped(counts.front()) + " samples x " + std::to_string(kBytesPerSample) + " bytes";
    else
        detail = runs + ", " + grouped(samples) + " samples in all x " + std::to_string(kBytesPerSample) + " bytes";
    if (held > 0 && kept < counts.size())
        detail += ", the largest " + std::to_string(kept) + " of " + std::to_string(counts.size()) + " at once";
    return {samples * static_cast<double>(kBytesPerSample), detail};
}

MemoryEstimate frequencyResponseMemory(const FrequencyResponseOptions& fr, std::size_t workers)
{
    const double perCycle = std::max(0, fr.samplesPerCycle);
    const double points = std::max(0, fr.points);
    const double running = std::min(points, static_cast<double>(std::max<std::size_t>(1, workers)));
    const double perRun = 2 * (std::max(0, fr.maxCycles) * perCycle + 1);
    const double window = std::max(0, fr.windowCycles) * perCycle + 1;
    const double samples = running * perRun + points * window;
    return {samples * static_cast<double>(kBytesPerSample),
            digits(running, 6) + " points at once x up to 2 x " + grouped(fr.maxCycles * perCycle) +
                " samples (max-cycles x samples-per-cycle), and " + digits(points, 6) + " windows of " +
                grouped(window) + " samples, x " + std::to_string(kBytesPerSample) + " bytes"};
}

double roundUp3(double x)
{
    if (!(x > 0) || !std::isfinite(x))
        return x;
    const double scale = std::pow(10.0, std::floor(std::log10(x)) - 2);
    return std::ceil(x / scale * (1 - 1e-12)) * scale;
}

double roundDown3(double x)
{
    if (!(x > 0) || !std::isfinite(x))
        return x;
    const double scale = std::pow(10.0, std::floor(std::log10(x)) - 2);
    return std::floor(x / scale * (1 + 1e-12)) * scale;
}

SweepLimits sweepLimits(const Scenario& base, const ParamSpec& spec, std::span<const double> values,
                        const MemoryCap& cap, std::size_t workers)
{
    SweepLimits limits;
    limits.summaryOnly = sweepMemory(base, spec, values, workers);
    std::vector<double> steps, durations, bytes;
    for (double v : values) {
        const SweepMember member = sweepMember(base, spec, v);
        if (!member.error.empty())
            continue;
        steps.push_back(member.scenario.effectiveOutputStep());
        durations.push_back(member.scenario.effectiveDuration());
        bytes.push_back(runSampleCount(durations.back(), steps.back()) * static_cast<double>(kBytesPerSample));
    }
    if (bytes.empty() || cap.bytes == 0)
        return limits;
    double need = 0;
    for (double b : bytes)
        need += b;
    const double ratio = need / static_cast<double>(cap.bytes);
    const auto same = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); });
    };
    if (same(steps))
        limits.outputStep = roundUp3(steps.front() * ratio);
    if (same(durations))
        limits.duration = roundDown3(durations.front() / ratio);
    const double largest = *std::max_element(bytes.begin(), bytes.end());
    limits.values = static_cast<std::size_t>(std::floor(static_cast<double>(cap.bytes) / largest));
    return limits;
}

std::size_t studyWorkers(unsigned workers)
{
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    return workers > 0 ? std::min(workers, hardware) : hardware;
}

std::string checkMemory(std::string_view what, const MemoryEstimate& e, const MemoryCap& cap, std::string_view waysOut)
{
    if (cap.bytes == 0 || e.bytes <= static_cast<double>(cap.bytes))
        return {};
    return std::string(what) + " would hold about " + formatBytes(e.bytes) + " in memory (" + e.detail +
           "), more than the memory cap of " + formatBytes(static_cast<double>(cap.bytes)) + " (" + cap.origin + ")" +
           (waysOut.empty() ? std::string() : "; " + std::string(waysOut));
}

std::string capWaysOut(std::string_view optionName)
{
    return (optionName.empty() ? std::string() : std::string(optionName) + " SIZE or ") + kMaxMemoryVariable + "=SIZE";
}

MemoryEstimate batchMemory(std::span<const BatchCase> cases, bool keepSamples, unsigned workers)
{
    std::vector<double> counts;
    counts.reserve(cases.size());
    for (const BatchCase& c : cases)
        if (c.error.empty())
            counts.push_back(runSampleCount(c.scenario.effectiveDuration(), c.scenario.effectiveOutputStep()));
    std::size_t held = counts.size();
    if (!keepSamples) {
        held = std::min<std::size_t>(counts.size(), std::max(1u, workers));
        std::partial_sort(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(held), counts.end(),
                          std::greater<>());
    }
    double samples = 0;
    for (std::size_t i = 0; i < held; ++i)
        samples += counts[i];
    return {samples * static_cast<double>(kBytesPerSample),
            std::to_string(held) + (keepSamples ? " runs held" : " runs at once (one per worker)") + ", " +
                formatReadable(samples) + " samples x " + std::to_string(kBytesPerSample) + " bytes"};
}

} // namespace hs
