// CSV of output samples: one header line of signalTable() keys, then one row per sample, fields
// separated by ',' and lines ended by '\n'. Numbers go through formatNumber (std::to_chars,
// shortest round-trip), so the file reads back exactly and never depends on the C locale.
#include "csv.hpp"

#include "parameters.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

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
    writeCsv(out, samples, {});
}

namespace {

constexpr std::size_t kFlushSize = 1 << 16;

// One row into the buffer. The hot loop of a long run: each number goes straight from
// std::to_chars into the buffer (the same shortest round-trip text as formatNumber, without a
// string per field).
void appendRow(std::string& buffer, std::span<const SignalSpec> signals, const Sample& s)
{
    char number[64];
    for (std::size_t i = 0; i < signals.size(); ++i) {
        if (i > 0)
            buffer += ',';
        const double value = signals[i].read(s);
        // Flags, modes and exact zeros (a third of the fields) skip the shortest-form search:
        // a single digit is what to_chars would write for them.
        if (value >= 0 && value <= 9 && value == static_cast<double>(static_cast<int>(value)) && !std::signbit(value)) {
            buffer += static_cast<char>('0' + static_cast<int>(value));
            continue;
        }
        const auto [end, ec] = std::to_chars(number, number + sizeof number, value);
        if (ec == std::errc())
            buffer.append(number, end);
        else
            buffer += formatNumber(signals[i].read(s));
    }
    buffer += '\n';
}

} // namespace

bool writeCsv(std::ostream& out, std::span<const Sample> samples, const CsvProgress& progress)
{
    // The buffer is written in large pieces.
    const std::span<const SignalSpec> signals = signalTable();
    std::string buffer = csvHeader();
    buffer += '\n';
    buffer.reserve(kFlushSize + 4096);
    std::size_t done = 0;
    for (const Sample& s : samples) {
        appendRow(buffer, signals, s);
        if (buffer.size() >= kFlushSize) {
            out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            buffer.clear();
        }
        // A long export reports its progress and can be stopped between two rows.
        if (++done % csvProgressRows == 0 && progress && !progress(done, samples.size()))
            return false;
    }
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    return !progress || progress(samples.size(), samples.size());
}

CsvWriter::CsvWriter(std::ostream& out) : m_out(out), m_buffer(csvHeader())
{
    m_buffer += '\n';
    m_buffer.reserve(kFlushSize + 4096);
}

CsvWriter::~CsvWriter()
{
    finish();
}

void CsvWriter::add(const Sample& s)
{
    appendRow(m_buffer, signalTable(), s);
    ++m_rows;
    if (m_buffer.size() >= kFlushSize) {
        m_out.write(m_buffer.data(), static_cast<std::streamsize>(m_buffer.size()));
        m_buffer.clear();
    }
}

void CsvWriter::finish()
{
    if (m_buffer.empty())
        return;
    m_out.write(m_buffer.data(), static_cast<std::streamsize>(m_buffer.size()));
    m_buffer.clear();
}

} // namespace hs
