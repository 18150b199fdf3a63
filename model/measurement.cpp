// Measured records: reading (with the unit conversion through the physical base) and the
// comparison with a run. See measurement.hpp for the file format.
#include "measurement.hpp"

#include "text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <system_error>

namespace hs {

namespace {

constexpr std::array<std::string_view, measuredCount> kKeys = {"y", "v", "p1", "p2"};

// A unit a column may carry, as the factor from the unit to the SI base unit of its quantity.
struct UnitSpec {
    std::string_view name;
    double toSi;
};
constexpr UnitSpec kTimeUnits[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}};
constexpr UnitSpec kLengthUnits[] = {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}};
constexpr UnitSpec kVelocityUnits[] = {{"m/s", 1.0}, {"mm/s", 1e-3}};
constexpr UnitSpec kPressureUnits[] = {{"Pa", 1.0}, {"kPa", 1e3}, {"bar", 1e5}, {"MPa", 1e6}};

std::string unitList(std::span<const UnitSpec> units)
{
    std::string list;
    for (const UnitSpec& u : units) {
        if (!list.empty())
            list += ", ";
        list += u.name;
    }
    return list;
}

std::string_view trim(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> splitFields(std::string_view line, char separator)
{
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = line.find(separator, start);
        fields.push_back(trim(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
        if (end == std::string_view::npos)
            return fields;
        start = end + 1;
    }
}

// The column a header field names: which quantity (-1: time, 0..3: Measured, -2: ignored) and
// the factor from the file's numbers to nondimensional values.
struct Column {
    int quantity = -2;
    double factor = 1.0;
};

Column parseHeaderField(std::string_view field, const Scales& scales, std::size_t column)
{
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
        field = trim(field.substr(1, field.size() - 2));
    std::string_view name = field;
    std::optional<std::string_view> unit;
    if (const std::size_t open = field.find('['); open != std::string_view::npos) {
        if (field.back() != ']')
            throw MeasurementError(1, "column " + std::to_string(column) + " \"" + printableText(field)
                                          + "\": a unit is written in brackets at the end, like y[mm]");
        name = trim(field.substr(0, open));
        unit = trim(field.substr(open + 1, field.size() - open - 2));
    }
    Column c;
    std::span<const UnitSpec> units;
    double siScale = 1.0; // SI value of one nondimensional unit
    if (name == "t") {
        c.quantity = -1;
        units = kTimeUnits;
        siScale = scales.tc;
    } else if (const std::optional<Measured> m = findMeasured(name)) {
        c.quantity = static_cast<int>(*m);
        switch (*m) {
        case Measured::Y: units = kLengthUnits; siScale = scales.length; break;
        case Measured::V: units = kVelocityUnits; siScale = scales.velocity; break;
        case Measured::P1:
        case Measured::P2: units = kPressureUnits; siScale = scales.pressure; break;
        }
    } else {
        return c; // another column (z, friction, ... of a hydroservo-cli CSV): ignored
    }
    if (!unit || unit->empty() || *unit == "-")
        return c; // nondimensional
    for (const UnitSpec& u : units)
        if (*unit == u.name) {
            c.factor = u.toSi / siScale;
            return c;
        }
    throw MeasurementError(1, "column " + std::to_string(column) + " \"" + printableText(field) + "\": unknown unit \""
                                  + printableText(*unit) + "\" for " + std::string(name) + " (known: " + unitList(units)
                                  + ", or no unit for nondimensional values)");
}

// A number field: nullopt when empty; throws with the reason otherwise.
std::optional<double> parseNumber(std::string_view field, std::size_t line, std::string_view column)
{
    if (field.empty())
        return std::nullopt;
    double value = 0;
    std::string_view text = field;
    if (text.front() == '+')
        text.remove_prefix(1);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size()) {
        std::string reason = "column " + std::string(column) + ": \"" + printableText(field) + "\" is not a number";
        if (field.find(',') != std::string_view::npos || (ec == std::errc() && *end == ','))
            reason += " (use a decimal point, not a comma)";
        throw MeasurementError(line, reason);
    }
    if (!std::isfinite(value))
        throw MeasurementError(line, "column " + std::string(column) + ": " + printableText(field)
                                         + " is not finite (leave the field empty for a missing value)");
    return value;
}

} // namespace

MeasurementError::MeasurementError(std::size_t line, const std::string& reason, const std::string& source)
    : std::runtime_error((source.empty() ? std::string() : printableText(source) + ": ")
                         + (line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + reason)
    , m_line(line)
    , m_reason(reason)
{
}

std::string_view measuredKey(Measured s) { return kKeys[static_cast<std::size_t>(s)]; }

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

namespace {

Measurement readRows(std::istream& in, const PhysicalBase& base)
{
    const Scales scales = computeScales(base);
    Measurement m;
    std::vector<Column> columns;
    std::vector<std::string> columnNames;
    char separator = ',';
    int timeColumn = -1;
    std::string line;
    std::size_t lineNumber = 0;
    bool haveHeader = false;
    while (std::getline(in, line)) {
        ++lineNumber;
        if (lineNumber == 1 && line.starts_with("\xEF\xBB\xBF"))
            line.erase(0, 3); // a UTF-8 byte-order mark
        const std::string_view text = trim(line);
        if (text.empty() || text.front() == '#')
            continue;
        if (!haveHeader) {
            haveHeader = true;
            const std::string_view header = text;
            if (header.find(',') == std::string_view::npos) {
                if (header.find(';') != std::string_view::npos)
                    separator = ';';
                else if (header.find('\t') != std::string_view::npos)
                    separator = '\t';
            }
            const std::vector<std::string_view> fields = splitFields(header, separator);
            for (std::size_t i = 0; i < fields.size(); ++i) {
                Column c = parseHeaderField(fields[i], scales, i + 1);
                for (std::size_t j = 0; j < columns.size(); ++j)
                    if (c.quantity != -2 && columns[j].quantity == c.quantity)
                        throw MeasurementError(lineNumber, "columns " + std::to_string(j + 1) + " and " + std::to_string(i + 1)
                                                               + " both hold " + (c.quantity == -1 ? std::string("t") : std::string(kKeys[static_cast<std::size_t>(c.quantity)])));
                if (c.quantity == -1)
                    timeColumn = static_cast<int>(i);
                columns.push_back(c);
                columnNames.emplace_back(fields[i]);
            }
            if (timeColumn < 0)
                throw MeasurementError(lineNumber, "no time column: the header needs a column t (or t[s], t[ms], t[us])");
            bool anySignal = false;
            for (const Column& c : columns)
                if (c.quantity >= 0) {
                    m.values[static_cast<std::size_t>(c.quantity)].reserve(1024);
                    anySignal = true;
                }
            if (!anySignal)
                throw MeasurementError(lineNumber, "no measured signal: the header needs at least one of the columns y, v, p1, p2 (with or without a unit, like y[mm] or p1[bar])");
            continue;
        }
        // Split the line as it is (trailing empty fields of a tab-separated row are fields).
        std::string_view row = line;
        if (row.ends_with('\r'))
            row.remove_suffix(1);
        const std::vector<std::string_view> fields = splitFields(row, separator);
        if (fields.size() != columns.size())
            throw MeasurementError(lineNumber, std::to_string(fields.size()) + " fields, but the header has "
                                                   + std::to_string(columns.size()) + " columns");
        if (m.t.size() >= maxMeasurementRows)
            throw MeasurementError(lineNumber, "more than " + std::to_string(maxMeasurementRows) + " rows: thin the record out first");
        const std::optional<double> t = parseNumber(fields[static_cast<std::size_t>(timeColumn)], lineNumber, columnNames[static_cast<std::size_t>(timeColumn)]);
        if (!t)
            throw MeasurementError(lineNumber, "the time field is empty");
        const double time = *t * columns[static_cast<std::size_t>(timeColumn)].factor;
        if (!m.t.empty() && !(time > m.t.back())) {
            throw MeasurementError(lineNumber, time == m.t.back()
                                                   ? "time " + std::string(fields[static_cast<std::size_t>(timeColumn)]) + " repeats the previous row's (times must increase strictly)"
                                                   : "time " + std::string(fields[static_cast<std::size_t>(timeColumn)]) + " is before the previous row's (sort the rows by time)");
        }
        m.t.push_back(time);
        for (std::size_t i = 0; i < columns.size(); ++i) {
            if (columns[i].quantity < 0)
                continue;
            const std::optional<double> value = parseNumber(fields[i], lineNumber, columnNames[i]);
            m.values[static_cast<std::size_t>(columns[i].quantity)].push_back(
                value ? *value * columns[i].factor : std::numeric_limits<double>::quiet_NaN());
        }
    }
    if (in.bad())
        throw MeasurementError(0, "reading failed after line " + std::to_string(lineNumber));
    if (!haveHeader)
        throw MeasurementError(0, "empty file: a measurement needs a header line (t and any of y, v, p1, p2) and rows");
    if (m.t.size() < 2)
        throw MeasurementError(0, "fewer than two rows of data: a measurement needs at least two times");
    return m;
}

} // namespace

Measurement readMeasurementCsv(std::istream& in, const PhysicalBase& base, std::string source)
{
    try {
        Measurement m = readRows(in, base);
        m.source = std::move(source);
        return m;
    } catch (const MeasurementError& e) {
        if (source.empty())
            throw;
        throw MeasurementError(e.line(), e.reason(), source);
    }
}

Measurement readMeasurementFile(const std::string& path, const PhysicalBase& base)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw MeasurementError(0, std::string("cannot open: ") + std::generic_category().message(errno), path);
    return readMeasurementCsv(in, base, path);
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
    const auto after = std::lower_bound(run.begin(), run.end(), t, [](const Sample& s, double time) { return s.t < time; });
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
    MeasurementComparison out;
    for (std::size_t k = 0; k < measuredCount; ++k) {
        const Measured signal = static_cast<Measured>(k);
        SignalComparison& c = out.channels[k];
        c.present = m.has(signal);
        if (!c.present || run.empty())
            continue;
        const std::vector<double>& measured = m.of(signal);
        std::vector<double>& residual = out.residual[k];
        residual.assign(m.size(), std::numeric_limits<double>::quiet_NaN());
        // Both in time order: one pass with a moving bracket.
        std::size_t j = 0;
        double sumRes2 = 0, sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t i = 0; i < m.size(); ++i) {
            const double t = m.t[i];
            if (std::isnan(measured[i]) || t < run.front().t || t > run.back().t)
                continue;
            while (j + 1 < run.size() && run[j + 1].t < t)
                ++j;
            double model;
            if (run[j].t >= t || j + 1 == run.size())
                model = measuredValue(run[j], signal);
            else {
                const Sample& a = run[j];
                const Sample& b = run[j + 1];
                model = measuredValue(a, signal) + (t - a.t) / (b.t - a.t) * (measuredValue(b, signal) - measuredValue(a, signal));
            }
            residual[i] = model - measured[i];
            sumRes2 += residual[i] * residual[i];
            sum += measured[i];
            lo = std::min(lo, measured[i]);
            hi = std::max(hi, measured[i]);
            ++c.points;
        }
        if (c.points == 0)
            continue;
        const double mean = sum / static_cast<double>(c.points);
        double sumTot2 = 0;
        for (std::size_t i = 0; i < m.size(); ++i)
            if (!std::isnan(residual[i]))
                sumTot2 += (measured[i] - mean) * (measured[i] - mean);
        c.rms = std::sqrt(sumRes2 / static_cast<double>(c.points));
        c.r2 = sumTot2 > 0 ? 1.0 - sumRes2 / sumTot2 : 0.0;
        c.range = hi - lo;
    }
    return out;
}

} // namespace hs
