// Measured records: a rig's time series of any of y, v, p1, p2, read from CSV and converted to the
// model's nondimensional units once, on reading (the nondimensional run stays the single truth),
// and compared with a simulated run at the measurement's own times.
//
// The CSV: a header line naming a `t` column and at least one of `y`, `v`, `p1`, `p2`; other
// columns are ignored, so a CSV written by hydroservo-cli is a valid measurement. A plain name is
// nondimensional; a unit in brackets converts through the physical base (units.hpp):
//   t[s] t[ms] t[us]     y[m] y[mm] y[um]     v[m/s] v[mm/s]     p1[Pa] p1[kPa] p1[bar] p1[MPa]
// (pressures are gauge pressures against the return line). Fields are separated by ',', ';' or a
// tab (whichever the header uses); numbers use a decimal point. Blank lines and lines starting
// with '#' are skipped. An empty value field is a missing value (sensors logged at different rates
// may share one file); times must be finite and strictly increasing. Anything else is refused
// with the line number and the reason.
#pragma once

#include "signals.hpp"
#include "units.hpp"

#include <array>
#include <cstddef>
#include <istream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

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

    std::size_t size() const { return t.size(); }
    bool has(Measured s) const { return !values[static_cast<std::size_t>(s)].empty(); }
    const std::vector<double>& of(Measured s) const { return values[static_cast<std::size_t>(s)]; }
};

// A refused file: the 1-based line number (0: the file as a whole) and the reason.
class MeasurementError : public std::runtime_error {
public:
    // what(): "SOURCE: line N: REASON" (the parts that are known).
    MeasurementError(std::size_t line, const std::string& reason, const std::string& source = {});
    std::size_t line() const { return m_line; }
    const std::string& reason() const { return m_reason; }

private:
    std::size_t m_line;
    std::string m_reason;
};

// At most this many data rows (about 40 bytes each in memory).
inline constexpr std::size_t maxMeasurementRows = 20'000'000;

// Read a measurement; units in brackets convert through `base`. Throws MeasurementError.
Measurement readMeasurementCsv(std::istream& in, const PhysicalBase& base, std::string source = {});
// The same from a file (a missing or unreadable file is a MeasurementError at line 0).
Measurement readMeasurementFile(const std::string& path, const PhysicalBase& base);

// The given signals of a run, as a measurement taken at every sample (a synthetic record).
Measurement measurementFromSamples(std::span<const Sample> run, std::span<const Measured> which);

// How far a run is from a measurement, per signal, at the measurement's times inside the run's
// time span (the run is interpolated linearly between its samples; missing values skipped).
struct SignalComparison {
    bool present = false;   // the measurement has this signal
    std::size_t points = 0; // values compared
    double rms = 0;         // sqrt(mean((model - measured)^2))
    double r2 = 0;          // 1 - SS_res / SS_tot about the measured mean (0 when SS_tot = 0)
    double range = 0;       // max - min of the measured values compared
};
struct MeasurementComparison {
    std::array<SignalComparison, measuredCount> channels;
    // model - measured at each measurement time (NaN where not compared), per present signal.
    std::array<std::vector<double>, measuredCount> residual;
};
MeasurementComparison compareToMeasurement(std::span<const Sample> run, const Measurement& m);

// The run's value of a signal at time t, linear between the samples around it (the samples are in
// time order; t inside [run.front().t, run.back().t]).
double interpolateRun(std::span<const Sample> run, Measured signal, double t);

} // namespace hs
