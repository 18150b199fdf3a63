// CSV of output samples: header line "t,z,y,v,p1,p2,friction,stuck,..." (signalTable() order),
// then one row per sample; numbers with std::to_chars (locale-independent, shortest round-trip).
#pragma once

#include "signals.hpp"

#include <cstddef>
#include <functional>
#include <ostream>
#include <span>
#include <string>

namespace hs {

std::string csvHeader();
std::string csvRow(const Sample& s);
void writeCsv(std::ostream& out, std::span<const Sample> samples);

// Called between rows with the rows written so far and the total; false stops the writing.
using CsvProgress = std::function<bool(std::size_t done, std::size_t total)>;
// As above, calling `progress` every `csvProgressRows` rows and after the last; false when the
// callback stopped it (the stream then holds a partial file, which the caller discards).
inline constexpr std::size_t csvProgressRows = 16'384;
bool writeCsv(std::ostream& out, std::span<const Sample> samples, const CsvProgress& progress);

// The same bytes written a sample at a time, as a run produces them (a run streamed to its file
// instead of held: the CLI's plain run with --csv FILE): the header at construction, the rows
// buffered and written in pieces of 64 KiB, the rest at finish() (or destruction).
class CsvWriter {
public:
    explicit CsvWriter(std::ostream& out);
    ~CsvWriter();
    CsvWriter(const CsvWriter&) = delete;
    CsvWriter& operator=(const CsvWriter&) = delete;
    void add(const Sample& s);
    void finish();
    std::size_t rows() const { return m_rows; }

private:
    std::ostream& m_out;
    std::string m_buffer;
    std::size_t m_rows = 0;
};

} // namespace hs
