// Measured records: a rig's time series of any of y, v, p1, p2, read from CSV and converted to the
// model's nondimensional units once, on reading (the nondimensional run stays the single truth),
// and compared with a simulated run at the measurement's own times.
//
// The CSV: a header line naming a `t` column and at least one of `y`, `v`, `p1`, `p2`, and
// optionally the spool command `z` or `u` (Measurement::command, replayed by input = measured);
// other columns are ignored (unknown names listed in unknownColumns), so a CSV written by
// hydroservo-cli is a valid measurement. A plain name is
// nondimensional; a unit in brackets converts through the physical base (units.hpp):
//   t[s] t[ms] t[us]     y[m] y[mm] y[um]     v[m/s] v[mm/s]     p1[Pa] p1[kPa] p1[bar] p1[MPa]
//   z[m] z[mm] z[um] z[%] (and u: a length over Z_max, or a percentage of the full travel)
// (pressures are gauge pressures against the return line). Fields are separated by ',', ';' or a
// tab (whichever the header uses first, outside quotes); numbers use a decimal point. Any field,
// of the header or of a row, may be quoted as in RFC 4180 ("1.5", "t[s]", "a, b" with the
// separator inside, "say ""hi""" with a doubled quote, a line break inside the quotes); spaces
// around a field and inside the quotes around a name or a number are ignored. Blank lines and
// lines starting with '#' are skipped. An empty value field is a missing value (sensors logged at
// different rates may share one file); times must be finite and strictly increasing. The text is
// UTF-8 (a byte-order mark is skipped); UTF-16 and UTF-32 (a byte-order mark, or NUL bytes
// between the characters of the header) are refused naming the encoding. Anything else is
// refused with the line number, the column and the reason; a message quotes at most
// kExcerptBytes of a field, escaped (text.hpp).
//
// The reader is bounded (MeasurementLimits): the bytes read (a FIFO or a device too), a line, a
// field, the columns and the rows, each refused with a message naming the limit; every check is
// linear in the size of the text.
#pragma once

#include "signals.hpp"
#include "units.hpp"

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// The measurable signals, in this order everywhere (arrays below are indexed by it).
enum class Measured { Y = 0, V = 1, P1 = 2, P2 = 3 };
inline constexpr std::size_t measuredCount = 4;
// "y", "v", "p1", "p2": the column names, and the keys of the signal table they compare with.
std::string_view measuredKey(Measured s);
std::optional<Measured> findMeasured(std::string_view key);
// The simulated value of a measured signal in a sample.
double measuredValue(const Sample& s, Measured signal);

struct Measurement {
    std::vector<double> t; // nondimensional, finite, strictly increasing
    // Per signal: empty when the file has no such column, else one value per time (NaN: missing).
    std::array<std::vector<double>, measuredCount> values;
    std::string source; // where it came from (file name), for messages and legends
    // Header names that are neither t, y, v, p1, p2 nor another output of hydroservo-cli's CSV
    // (z, friction, ...): not used, named in unusedColumnsNotice() (a typo such as "p_1").
    std::vector<std::string> unknownColumns;
    // The spool command of the rig, when the record has a column z (the spool position) or u
    // (the command before saturation; z is preferred when both are there), nondimensional (a
    // length unit: Z_max is 1; u[%] or z[%]: 100 % is Z_max). input = measured replays it,
    // linearly between its samples (missing values skipped), held outside them.
    std::shared_ptr<const CommandTrace> command;
    std::string commandColumn; // "column 3 (z[mm])", for messages

    std::size_t size() const { return t.size(); }
    bool has(Measured s) const { return !values[static_cast<std::size_t>(s)].empty(); }
    const std::vector<double>& of(Measured s) const { return values[static_cast<std::size_t>(s)]; }
};

// A refused file: the 1-based line number (0: the file as a whole) and the reason.
class MeasurementError : public std::runtime_error {
public:
    // what(): "SOURCE: line N: REASON" (the parts that are known).
    MeasurementError(std::size_t line, const std::string& reason, const std::string& source = {},
                     bool cancelled = false);
    std::size_t line() const { return m_line; }
    const std::string& reason() const { return m_reason; }
    // The read was stopped by MeasurementReadOptions::cancel, not refused.
    bool cancelled() const { return m_cancelled; }

private:
    std::size_t m_line;
    std::string m_reason;
    bool m_cancelled = false;
};

// At most this many data rows (about 40 bytes each in memory).
inline constexpr std::size_t maxMeasurementRows = 20'000'000;

// The bounds of one read; each is refused with a message naming it and what was found.
struct MeasurementLimits {
    // Bytes read in all (4 GiB): room for the largest CSV hydroservo-cli writes (5 million samples
    // of 16 signals: about 160 bytes a row, at most about 400), and what stops an endless FIFO.
    std::uint64_t maxBytes = std::uint64_t(4) << 30;
    // One line (16 MiB; a quoted field's line breaks make one record of several lines): room
    // for a header of maxColumns short names, and what stops a file without line breaks.
    std::size_t maxLineBytes = std::size_t(16) << 20;
    // One field (64 KiB): a number is a few dozen bytes; a note in an ignored column may be long.
    std::size_t maxFieldBytes = std::size_t(64) << 10;
    // Columns of the header (a million): far more than any logger writes (hundreds of channels).
    std::size_t maxColumns = 1'000'000;
    std::size_t maxRows = maxMeasurementRows;
};

struct MeasurementReadOptions {
    MeasurementLimits limits;
    // Polled while reading (every 64 KiB, and when a read from a FIFO is interrupted by a signal):
    // set, the read ends with a MeasurementError whose cancelled() is true.
    const std::atomic<bool>* cancel = nullptr;
};

// A header field's name without its unit in brackets and the blanks around it ("y[mm] " -> "y").
std::string columnName(std::string_view field);
// Empty when every column is known, else one line naming the unknown columns and the accepted ones.
std::string unusedColumnsNotice(const Measurement& m);

// Read a measurement; units in brackets convert through `base`. Throws MeasurementError.
Measurement readMeasurementCsv(std::istream& in, const PhysicalBase& base, std::string source = {},
                               const MeasurementReadOptions& options = {});
// The same from a file, a FIFO or a device (a missing or unreadable file, or a folder, is a
// MeasurementError at line 0; a regular file larger than maxBytes is refused before reading).
Measurement readMeasurementFile(const std::string& path, const PhysicalBase& base,
                                const MeasurementReadOptions& options = {});

// The given signals of a run, as a measurement taken at every sample (a synthetic record).
Measurement measurementFromSamples(std::span<const Sample> run, std::span<const Measured> which);

// How far a run is from a measurement, per signal, at the measurement's times inside the run's
// time span (the run is interpolated linearly between its samples; missing values skipped).
struct SignalComparison {
    bool present = false;   // the measurement has this signal
    std::size_t points = 0; // values compared
    double rms = 0;         // sqrt(mean((model - measured)^2)), summed in a scaled form (no overflow)
    double r2 = 0;          // 1 - SS_res / SS_tot about the measured mean (0 when SS_tot = 0)
    double range = 0;       // max - min of the measured values compared
};
struct MeasurementComparison {
    std::array<SignalComparison, measuredCount> channels;
    // model - measured at each measurement time (NaN where not compared), per present signal.
    std::array<std::vector<double>, measuredCount> residual;
};
MeasurementComparison compareToMeasurement(std::span<const Sample> run, const Measurement& m);

// The same comparison kept up to date while a run grows (the GUI's recorded history): each
// advance() compares only the measurement's rows that the run has reached since the last call, at
// most maxRows of them, so a frame costs its new rows, not the whole record. The run is read
// through sampleAt(i), i in [0, size), in time order, so a ring buffer needs no copy. The measured
// spread for R^2 is kept with Welford's update. compareToMeasurement is one advance over a span.
class RunningComparison {
public:
    using SampleAt = std::function<const Sample&(std::size_t)>;

    RunningComparison() = default;
    explicit RunningComparison(std::shared_ptr<const Measurement> m) { reset(std::move(m)); }
    // Start again (a new measurement, or the run was reset); null: nothing to compare.
    void reset(std::shared_ptr<const Measurement> m);
    // Compare the next rows the run reaches (0: no limit). True when no reached row is left.
    bool advance(std::size_t size, const SampleAt& sampleAt, std::size_t maxRows = 0);
    const MeasurementComparison& comparison() const { return m_out; }
    const Measurement* measurement() const { return m_measurement.get(); }
    std::size_t rowsDone() const { return m_next; } // rows passed (compared or skipped)

private:
    void finish(); // rms, r2 and range from the sums
    // A sum of squares kept as scale^2 * ssq (scale: the largest magnitude added), so that values
    // near the largest double neither overflow nor lose their small neighbours (LAPACK's dnrm2).
    struct ScaledSquares {
        double scale = 0, ssq = 0;
        void add(double x);
        double ratio(const ScaledSquares& other) const; // this sum / other's (other non-zero)
    };
    struct Spread {
        ScaledSquares res;    // sum of residual^2
        ScaledSquares spread; // sum of (x - mean)^2 / 4 by Welford's update on halved values
        double mean = 0;
        double lo = 0, hi = 0;
    };
    std::shared_ptr<const Measurement> m_measurement;
    MeasurementComparison m_out;
    std::array<Spread, measuredCount> m_spread{};
    std::size_t m_next = 0;
};

// The run's value of a signal at time t, linear between the samples around it (the samples are in
// time order; t inside [run.front().t, run.back().t]).
double interpolateRun(std::span<const Sample> run, Measured signal, double t);

} // namespace hs
