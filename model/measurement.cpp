// Measured records: the signal keys and the comparison with a run (interpolated at the measured
// times; RMS and R^2 from sums of squares kept in scaled form). The CSV reader is in
// measurement_read.cpp; see measurement.hpp for the file format.
#include "measurement.hpp"

#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hs {

MeasurementError::MeasurementError(std::size_t line, const std::string& reason, const std::string& source,
                                   bool cancelled)
    : std::runtime_error((source.empty() ? std::string() : printableText(source) + ": ") +
                         (line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + reason),
      m_line(line), m_reason(reason), m_cancelled(cancelled)
{
}

namespace {

constexpr std::array<std::string_view, measuredCount> kKeys = {"y", "v", "p1", "p2"};

} // namespace

std::string_view measuredKey(Measured s)
{
    return kKeys[static_cast<std::size_t>(s)];
}

std::optional<Measured> findMeasured(std::string_view key)
{
    for (std::size_t i = 0; i < measuredCount; ++i)
        if (kKeys[i] == key)
            return static_cast<Measured>(i);
    return std::nullopt;
}

double measuredValue(const Sample& s, Measured signal)
{
    switch (signal) {
    case Measured::Y: return s.y;
    case Measured::V: return s.v;
    case Measured::P1: return s.p1;
    case Measured::P2: return s.p2;
    }
    return 0;
}

std::string columnName(std::string_view field)
{
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    field = field.substr(0, field.find('['));
    while (!field.empty() && blank(field.front()))
        field.remove_prefix(1);
    while (!field.empty() && blank(field.back()))
        field.remove_suffix(1);
    return std::string(field);
}

std::string unusedColumnsNotice(const Measurement& m)
{
    if (m.unknownColumns.empty())
        return {};
    std::string names;
    for (const std::string& c : m.unknownColumns)
        names += (names.empty() ? "\"" : ", \"") + c + "\"";
    return printableText(m.source) + ": column" + (m.unknownColumns.size() > 1 ? "s " : " ") + names +
           " not used: the accepted columns are t, y, v, p1 and p2, nondimensional or with a unit in brackets "
           "(t[s], t[ms], y[mm], y[m], v[mm/s], v[m/s], p1[bar], p1[MPa], ...); the other outputs of hydroservo-cli's "
           "CSV (z, friction, ...) are ignored";
}

Measurement measurementFromSamples(std::span<const Sample> run, std::span<const Measured> which)
{
    Measurement m;
    m.t.reserve(run.size());
    for (const Sample& s : run)
        m.t.push_back(s.t);
    for (const Measured signal : which) {
        std::vector<double>& values = m.values[static_cast<std::size_t>(signal)];
        values.reserve(run.size());
        for (const Sample& s : run)
            values.push_back(measuredValue(s, signal));
    }
    m.source = "simulated";
    return m;
}

double interpolateRun(std::span<const Sample> run, Measured signal, double t)
{
    const auto after =
        std::lower_bound(run.begin(), run.end(), t, [](const Sample& s, double time) { return s.t < time; });
    if (after == run.end())
        return measuredValue(run.back(), signal);
    if (after == run.begin() || after->t == t)
        return measuredValue(*after, signal);
    const Sample& a = *(after - 1);
    const Sample& b = *after;
    const double w = (t - a.t) / (b.t - a.t);
    return measuredValue(a, signal) + w * (measuredValue(b, signal) - measuredValue(a, signal));
}

MeasurementComparison compareToMeasurement(std::span<const Sample> run, const Measurement& m)
{
    // A non-owning pointer: the comparison does not outlive this call.
    RunningComparison running(std::shared_ptr<const Measurement>(&m, [](const Measurement*) {}));
    running.advance(run.size(), [&run](std::size_t i) -> const Sample& { return run[i]; });
    return running.comparison();
}

void RunningComparison::reset(std::shared_ptr<const Measurement> m)
{
    m_measurement = std::move(m);
    m_out = {};
    m_spread = {};
    m_next = 0;
    if (!m_measurement)
        return;
    for (std::size_t k = 0; k < measuredCount; ++k) {
        m_out.channels[k].present = m_measurement->has(static_cast<Measured>(k));
        if (m_out.channels[k].present)
            m_out.residual[k].assign(m_measurement->size(), std::numeric_limits<double>::quiet_NaN());
    }
}

bool RunningComparison::advance(std::size_t size, const SampleAt& sampleAt, std::size_t maxRows)
{
    if (!m_measurement || size == 0)
        return true;
    const Measurement& m = *m_measurement;
    const double front = sampleAt(0).t;
    const double back = sampleAt(size - 1).t;
    // Rows before the run's first sample are never compared; skip them.
    while (m_next < m.size() && m.t[m_next] < front)
        ++m_next;
    if (m_next >= m.size() || m.t[m_next] > back)
        return true;
    // The bracket of the first row by binary search, then forwards with the rows.
    std::size_t lo = 0, hi = size - 1;
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (sampleAt(mid).t < m.t[m_next])
            lo = mid + 1;
        else
            hi = mid;
    }
    std::size_t j = lo > 0 ? lo - 1 : 0; // sampleAt(j).t < t <= sampleAt(j + 1).t, or j = 0
    std::size_t done = 0;
    for (; m_next < m.size() && m.t[m_next] <= back; ++m_next) {
        if (maxRows > 0 && done == maxRows) {
            finish();
            return false;
        }
        ++done;
        const double t = m.t[m_next];
        while (j + 1 < size && sampleAt(j + 1).t < t)
            ++j;
        const Sample& a = sampleAt(j);
        const bool exact = a.t >= t || j + 1 == size;
        const Sample* b = exact ? nullptr : &sampleAt(j + 1);
        for (std::size_t k = 0; k < measuredCount; ++k) {
            SignalComparison& c = m_out.channels[k];
            if (!c.present)
                continue;
            const double measured = m.values[k][m_next];
            if (std::isnan(measured))
                continue;
            const Measured signal = static_cast<Measured>(k);
            const double model =
                exact ? measuredValue(a, signal)
                      : measuredValue(a, signal) +
                            (t - a.t) / (b->t - a.t) * (measuredValue(*b, signal) - measuredValue(a, signal));
            const double r = model - measured;
            m_out.residual[k][m_next] = r;
            Spread& s = m_spread[k];
            ++c.points;
            s.res.add(r);
            // Welford's update on halved values (no overflow of the difference near the largest
            // double): m2 += (n - 1) / n * delta^2, kept as the squares of delta/2 sqrt((n-1)/n).
            const double n = static_cast<double>(c.points);
            const double halfDelta = 0.5 * measured - 0.5 * s.mean;
            s.mean += halfDelta * (2.0 / n);
            s.spread.add(halfDelta * std::sqrt((n - 1.0) / n));
            s.lo = c.points == 1 ? measured : std::min(s.lo, measured);
            s.hi = c.points == 1 ? measured : std::max(s.hi, measured);
        }
    }
    finish();
    return true;
}

void RunningComparison::ScaledSquares::add(double x)
{
    const double a = std::abs(x);
    if (a == 0 || std::isnan(a))
        return;
    if (a > scale) {
        const double q = scale / a;
        ssq = 1.0 + ssq * q * q;
        scale = a;
    } else {
        const double q = a / scale;
        ssq += q * q;
    }
}

double RunningComparison::ScaledSquares::ratio(const ScaledSquares& other) const
{
    if (scale == 0)
        return 0;
    const double q = scale / other.scale;
    return q * q * (ssq / other.ssq);
}

void RunningComparison::finish()
{
    for (std::size_t k = 0; k < measuredCount; ++k) {
        SignalComparison& c = m_out.channels[k];
        if (c.points == 0)
            continue;
        const Spread& s = m_spread[k];
        c.rms = s.res.scale * std::sqrt(s.res.ssq / static_cast<double>(c.points));
        // SS_tot = 4 * the halved spread's sum.
        c.r2 = s.spread.scale > 0 ? 1.0 - s.res.ratio(s.spread) / 4.0 : 0.0;
        c.range = s.hi - s.lo;
    }
}

} // namespace hs
