// CSV of output samples: one header line of signalTable() keys, then one row per sample, fields
// separated by ',' and lines ended by '\n'. Numbers go through formatNumber (std::to_chars,
// shortest round-trip), so the file reads back exactly and never depends on the C locale.
#include "csv.hpp"

#include "parameters.hpp"

namespace hs {

std::string csvHeader()
{
    std::string line;
    for (const SignalSpec& signal : signalTable()) {
        if (!line.empty())
            line += ',';
        line += signal.key;
    }
    return line;
}

std::string csvRow(const Sample& s)
{
    std::string line;
    for (const SignalSpec& signal : signalTable()) {
        if (!line.empty())
            line += ',';
        line += formatNumber(signal.read(s));
    }
    return line;
}

void writeCsv(std::ostream& out, std::span<const Sample> samples)
{
    // Rows are gathered in a buffer and written in large pieces.
    constexpr std::size_t kFlushSize = 1 << 20;
    std::string buffer = csvHeader();
    buffer += '\n';
    for (const Sample& s : samples) {
        buffer += csvRow(s);
        buffer += '\n';
        if (buffer.size() >= kFlushSize) {
            out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            buffer.clear();
        }
    }
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

} // namespace hs
