// The measured-data reader (see measurement.hpp for the format and its limits): records read in
// 64 KiB chunks from a stream or a file descriptor (a FIFO and a device too) within the byte and
// line limits, the cancel flag polled at every chunk and when a read is interrupted; RFC 4180
// fields split in one pass (quotes may hold separators and line breaks); the header checked in
// one pass (a slot per quantity finds a repeated one); messages that quote an escaped excerpt.
#include "measurement.hpp"

#include "measurement_columns.hpp"
#include "text.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace hs {

namespace {

using namespace measurement_detail;

std::string_view trim(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

// "16777216 bytes (16 MiB)": a limit in bytes, with its binary size when it is a round one.
std::string bytesText(std::uint64_t n)
{
    std::string text = std::to_string(n) + " bytes";
    constexpr std::pair<std::uint64_t, std::string_view> units[] = {
        {1ull << 30, "GiB"}, {1ull << 20, "MiB"}, {1ull << 10, "KiB"}};
    for (const auto& [size, name] : units)
        if (n >= size && n % size == 0)
            return text + " (" + std::to_string(n / size) + " " + std::string(name) + ")";
    return text;
}

// One field of a record: the text between its separators without the spaces around it, or the
// text inside its quotes (doubled quotes still doubled).
struct Field {
    std::string_view text;
    bool quoted = false;
};

// The field's value: the quotes' content with doubled quotes made single (header names, messages).
std::string fieldValue(const Field& f)
{
    if (!f.quoted || f.text.find('"') == std::string_view::npos)
        return std::string(f.text);
    std::string value;
    value.reserve(f.text.size());
    for (std::size_t i = 0; i < f.text.size(); ++i) {
        value += f.text[i];
        if (f.text[i] == '"')
            ++i; // the second of a doubled quote
    }
    return value;
}

bool isBlank(char c, std::string_view separators)
{
    return c == ' ' || c == '\r' || (c == '\t' && separators.find('\t') == std::string_view::npos);
}

// Where the record stands in its quotes, carried from one of its lines to the next.
struct QuoteState {
    bool inQuote = false;
    bool fieldStart = true; // only blanks since the last separator
};

// Scan one more piece of a record (a line; the line break before it is inside a quote).
void scanQuotes(std::string_view piece, std::string_view separators, QuoteState& st)
{
    for (std::size_t i = 0; i < piece.size(); ++i) {
        const char c = piece[i];
        if (st.inQuote) {
            if (c == '"') {
                if (i + 1 < piece.size() && piece[i + 1] == '"')
                    ++i;
                else
                    st.inQuote = false;
            }
        } else if (separators.find(c) != std::string_view::npos) {
            st.fieldStart = true;
        } else if (c == '"' && st.fieldStart) {
            st.inQuote = true;
            st.fieldStart = false;
        } else if (!isBlank(c, separators)) {
            st.fieldStart = false;
        }
    }
}

// Reads records (lines, or several lines when a quoted field holds line breaks) from chunks of
// bytes, within the limits: the bytes in all, the bytes of a record. Polls the cancel flag at
// every chunk.
class RecordReader {
public:
    // Fills the buffer; 0 at the end. Throws MeasurementError.
    using ReadChunk = std::function<std::size_t(char*, std::size_t)>;

    RecordReader(ReadChunk read, const MeasurementReadOptions& options)
        : m_read(std::move(read)), m_options(options), m_buffer(kChunk)
    {
    }

    void setSeparators(std::string_view separators) { m_separators = separators; }

    // The next record that is not blank or a comment, false at the end; `line`: its first line.
    bool next(std::string& record, std::size_t& line)
    {
        while (true) {
            record.clear();
            if (!nextLine(record, 0))
                return false;
            line = m_recordLine = m_lines;
            if (line == 1)
                checkEncoding(record);
            const std::string_view text = trim(record);
            if (text.empty() || text.front() == '#')
                continue;
            QuoteState st;
            scanQuotes(record, m_separators, st);
            std::string piece;
            while (st.inQuote) {
                piece.clear();
                if (!nextLine(piece, record.size() + 1))
                    throw MeasurementError(line, "a quoted field is not closed before the end of the file");
                record += '\n';
                record += piece;
                scanQuotes(piece, m_separators, st);
            }
            if (record.ends_with('\r'))
                record.pop_back();
            return true;
        }
    }

private:
    static constexpr std::size_t kChunk = std::size_t(1) << 16;

    // Append the next physical line (without its '\n') to `out`; `used`: bytes of the record before
    // it. False at the end of the text when no byte is left.
    bool nextLine(std::string& out, std::size_t used)
    {
        bool any = false;
        const std::size_t limit = m_options.limits.maxLineBytes;
        while (true) {
            if (m_pos == m_end && !fill())
                break;
            any = true;
            const char* begin = m_buffer.data() + m_pos;
            const char* stop = static_cast<const char*>(std::memchr(begin, '\n', m_end - m_pos));
            const std::size_t n = stop ? static_cast<std::size_t>(stop - begin) : m_end - m_pos;
            if (used + out.size() + n > limit)
                throw MeasurementError(m_lines + 1, (used > 0 ? "the record from line " + std::to_string(m_recordLine) +
                                                                    " (a quoted field with line breaks)"
                                                              : std::string("the line")) +
                                                        " is longer than the limit of " + bytesText(limit) +
                                                        (m_lines == 0 ? " (is this a CSV file?)" : ""));
            out.append(begin, n);
            m_pos += n;
            if (stop) {
                ++m_pos;
                ++m_lines;
                return true;
            }
        }
        if (any)
            ++m_lines;
        return any;
    }

    bool fill()
    {
        if (m_eof)
            return false;
        if (m_options.cancel && m_options.cancel->load())
            throw MeasurementError(m_lines, "reading cancelled", {}, true);
        const std::size_t n = m_read(m_buffer.data(), m_buffer.size());
        if (n == 0) {
            m_eof = true;
            return false;
        }
        m_total += n;
        if (m_total > m_options.limits.maxBytes)
            throw MeasurementError(0, "more than " + bytesText(m_options.limits.maxBytes) +
                                          " read: a measurement is at most that (after line " +
                                          std::to_string(m_lines) + ")");
        m_pos = 0;
        m_end = n;
        return true;
    }

    // The first line: UTF-16 and UTF-32 (a byte-order mark, or NUL bytes between the characters)
    // are named; a UTF-8 byte-order mark is dropped.
    static void checkEncoding(std::string& first)
    {
        const std::string_view s = first;
        std::string_view encoding;
        if (s.starts_with(std::string_view("\x00\x00\xFE\xFF", 4)))
            encoding = "UTF-32 (big-endian, with a byte-order mark)";
        else if (s.starts_with(std::string_view("\xFF\xFE\x00\x00", 4)))
            encoding = "UTF-32 (little-endian, with a byte-order mark)";
        else if (s.starts_with("\xFE\xFF"))
            encoding = "UTF-16 (big-endian, with a byte-order mark)";
        else if (s.starts_with("\xFF\xFE"))
            encoding = "UTF-16 (little-endian, with a byte-order mark)";
        else if (s.size() >= 4 && s[0] != 0 && s[1] == 0 && s[2] == 0 && s[3] == 0)
            encoding = "UTF-32 (little-endian: NUL bytes between the characters)";
        else if (s.size() >= 4 && s[0] == 0 && s[1] == 0 && s[2] == 0 && s[3] != 0)
            encoding = "UTF-32 (big-endian: NUL bytes between the characters)";
        else if (s.size() >= 2 && s[0] != 0 && s[1] == 0)
            encoding = "UTF-16 (little-endian: NUL bytes between the characters)";
        else if (s.size() >= 2 && s[0] == 0 && s[1] != 0)
            encoding = "UTF-16 (big-endian: NUL bytes between the characters)";
        if (!encoding.empty())
            throw MeasurementError(1, "the file is " + std::string(encoding) +
                                          " text; save it as UTF-8 (or plain ASCII) CSV");
        if (s.starts_with("\xEF\xBB\xBF"))
            first.erase(0, 3); // a UTF-8 byte-order mark
    }

    ReadChunk m_read;
    const MeasurementReadOptions& m_options;
    std::vector<char> m_buffer;
    std::size_t m_pos = 0, m_end = 0;
    std::uint64_t m_total = 0;
    std::size_t m_lines = 0;
    std::size_t m_recordLine = 0; // the first line of the record being read
    bool m_eof = false;
    std::string_view m_separators = ",;\t";
};

// Split a whole record into its fields (at most maxFields kept, all counted); a quoted field runs
// to its closing quote, separators and line breaks inside it included. Returns the count.
std::size_t splitFields(std::string_view record, std::string_view separators, std::size_t line,
                        const MeasurementLimits& limits, std::size_t maxFields, std::vector<Field>& fields)
{
    fields.clear();
    std::size_t count = 0;
    std::size_t i = 0;
    const std::size_t n = record.size();
    const auto isSeparator = [&](char c) { return separators.find(c) != std::string_view::npos; };
    while (true) {
        ++count;
        const std::size_t fieldStart = i;
        while (i < n && isBlank(record[i], separators))
            ++i;
        Field f;
        if (i < n && record[i] == '"') {
            const std::size_t open = ++i;
            while (true) {
                if (i >= n)
                    throw MeasurementError(line, "column " + std::to_string(count) + ": a quoted field is not closed");
                if (record[i] == '"') {
                    if (i + 1 < n && record[i + 1] == '"') {
                        i += 2;
                        continue;
                    }
                    break;
                }
                ++i;
            }
            f.text = record.substr(open, i - open);
            f.quoted = true;
            ++i;
            while (i < n && isBlank(record[i], separators))
                ++i;
            if (i < n && !isSeparator(record[i]))
                throw MeasurementError(line, "column " + std::to_string(count) + ": \"" +
                                                 excerptText(record.substr(i)) + "\" after the closing quote of \"" +
                                                 excerptText(f.text) +
                                                 "\" (a quote inside a quoted field is doubled: \"\")");
        } else {
            const std::size_t start = i;
            while (i < n && !isSeparator(record[i]))
                ++i;
            f.text = trim(record.substr(start, i - start));
            // Tabs inside a field of a ';' or ',' file are blanks too.
            while (!f.text.empty() && isBlank(f.text.back(), separators))
                f.text.remove_suffix(1);
        }
        if (i - fieldStart > limits.maxFieldBytes)
            throw MeasurementError(line, "column " + std::to_string(count) + ": a field of " +
                                             std::to_string(i - fieldStart) + " bytes, more than the limit of " +
                                             bytesText(limits.maxFieldBytes) + " (\"" + excerptText(f.text) + "\")");
        if (count <= maxFields)
            fields.push_back(f);
        if (i >= n)
            return count;
        ++i; // the separator
    }
}

Column parseHeaderField(const Field& raw, const Scales& scales, std::size_t line, std::size_t column)
{
    const std::string value = fieldValue(raw);
    const std::string_view field = trim(value);
    std::string_view name = field;
    std::optional<std::string_view> unit;
    if (const std::size_t open = field.find('['); open != std::string_view::npos) {
        if (field.back() != ']')
            throw MeasurementError(line, "column " + std::to_string(column) + " \"" + excerptText(field) +
                                             "\": a unit is written in brackets at the end, like y[mm]");
        name = trim(field.substr(0, open));
        unit = trim(field.substr(open + 1, field.size() - open - 2));
    }
    std::string reason;
    const Column c = resolveColumn(name, unit, scales, reason);
    if (!reason.empty())
        throw MeasurementError(line, "column " + std::to_string(column) + " \"" + excerptText(field) + "\": " + reason);
    return c;
}

// A number field: nullopt when empty; throws with the reason otherwise. `column`: "column 2 (y)".
std::optional<double> parseNumber(const Field& f, std::size_t line, const std::string& column)
{
    std::string_view text = f.quoted ? trim(f.text) : f.text;
    if (text.empty())
        return std::nullopt;
    const std::string_view field = text;
    double value = 0;
    if (text.front() == '+')
        text.remove_prefix(1);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size()) {
        if (ec == std::errc::result_out_of_range && end == text.data() + text.size())
            throw MeasurementError(line,
                                   column + ": " + excerptText(field) +
                                       " is out of the range of a double (magnitudes from about 2.2e-308 to 1.8e308)");
        std::string reason = column + ": \"" + excerptText(field) + "\" is not a number";
        if (field.find(',') != std::string_view::npos || (ec == std::errc() && *end == ','))
            reason += " (use a decimal point, not a comma)";
        throw MeasurementError(line, reason);
    }
    if (!std::isfinite(value))
        throw MeasurementError(line, column + ": " + excerptText(field) +
                                         " is not finite (leave the field empty for a missing value)");
    return value;
}

// The header: the separator (the first of ',', ';', tab used outside quotes, in that order of
// preference) and the columns. Linear in the header's length.
struct Header {
    char separator = ',';
    std::vector<Column> columns;
    std::array<std::size_t, kQuantitySlots> used{};  // per quantity (t first): 1-based column, 0: none
    std::array<std::string, kQuantitySlots> names{}; // "column 2 (y[mm])" for messages
    std::vector<std::string> unknown;                // names neither measured nor of the signal table
    std::size_t timeColumn = 0;
};

std::size_t quantitySlot(int quantity) // t first, then y, v, p1, p2, z, u
{
    return static_cast<std::size_t>(quantity + 1);
}

Header readHeader(std::string_view whole, std::size_t line, const Scales& scales, const MeasurementLimits& limits,
                  std::vector<Field>& fields)
{
    // The header without the blanks around it (a tab after the last name is no empty column).
    const std::string_view record = trim(whole);
    if (const std::size_t nul = record.find('\0'); nul != std::string_view::npos)
        throw MeasurementError(line, "the header has a NUL byte (at byte " + std::to_string(nul + 1) +
                                         "): not a text file, or UTF-16 or UTF-32 text; save it as UTF-8 CSV");
    Header h;
    // Which separators split the header outside quotes: split on all three, noting which did.
    {
        bool comma = false, semicolon = false, tab = false;
        QuoteState st;
        for (char c : record) {
            const bool wasQuoted = st.inQuote;
            scanQuotes(std::string_view(&c, 1), ",;\t", st);
            if (!wasQuoted && !st.inQuote) {
                comma = comma || c == ',';
                semicolon = semicolon || c == ';';
                tab = tab || c == '\t';
            }
        }
        h.separator = comma ? ',' : semicolon ? ';' : tab ? '\t' : ',';
    }
    const std::string_view separator(&h.separator, 1);
    const std::size_t count = splitFields(record, separator, line, limits, limits.maxColumns, fields);
    if (count > limits.maxColumns)
        throw MeasurementError(line, "the header has " + std::to_string(count) + " columns, more than the limit of " +
                                         std::to_string(limits.maxColumns));
    h.columns.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        const Column c = parseHeaderField(fields[i], scales, line, i + 1);
        if (c.quantity != kIgnoredQuantity) {
            std::size_t& first = h.used[quantitySlot(c.quantity)];
            if (first != 0)
                throw MeasurementError(line, "columns " + std::to_string(first) + " and " + std::to_string(i + 1) +
                                                 " both hold " + quantityName(c.quantity));
            first = i + 1;
            h.names[quantitySlot(c.quantity)] =
                "column " + std::to_string(i + 1) + " (" + excerptText(trim(fieldValue(fields[i]))) + ")";
        } else if (const std::string name = columnName(fieldValue(fields[i]));
                   !findSignal(name) && h.unknown.size() < 20) {
            h.unknown.push_back(excerptText(name));
        }
        h.columns.push_back(c);
    }
    if (h.used[0] == 0)
        throw MeasurementError(line, "no time column: the header needs a column t (or t[s], t[ms], t[us])");
    h.timeColumn = h.used[0] - 1;
    bool anySignal = false;
    for (std::size_t k = 1; k <= measuredCount; ++k)
        anySignal = anySignal || h.used[k] != 0;
    if (!anySignal)
        throw MeasurementError(line, "no measured signal: the header needs at least one of the columns y, v, p1, p2 "
                                     "(with or without a unit, like y[mm] or p1[bar])");
    return h;
}

Measurement readRows(RecordReader& reader, const PhysicalBase& base, const MeasurementLimits& limits)
{
    const Scales scales = computeScales(base);
    Measurement m;
    std::optional<Header> header;
    std::string record;
    std::size_t line = 0;
    std::vector<Field> fields;
    CommandTrace command;
    std::size_t commandSlot = 0;
    while (reader.next(record, line)) {
        if (!header) {
            header = readHeader(record, line, scales, limits, fields);
            reader.setSeparators(std::string_view(&header->separator, 1));
            for (std::size_t k = 1; k <= measuredCount; ++k)
                if (header->used[k] != 0)
                    m.values[k - 1].reserve(1024);
            // The spool command: z, else u (a hydroservo-cli CSV has both).
            commandSlot = header->used[kSpoolQuantity + 1] != 0 ? kSpoolQuantity + 1 : kCommandQuantity + 1;
            continue;
        }
        const Header& h = *header;
        const std::size_t count =
            splitFields(record, std::string_view(&h.separator, 1), line, limits, h.columns.size(), fields);
        if (count != h.columns.size())
            throw MeasurementError(line, std::to_string(count) + " fields, but the header has " +
                                             std::to_string(h.columns.size()) + " columns");
        if (m.t.size() >= limits.maxRows)
            throw MeasurementError(line,
                                   "more than " + std::to_string(limits.maxRows) + " rows: thin the record out first");
        const Field& timeField = fields[h.timeColumn];
        const std::optional<double> t = parseNumber(timeField, line, h.names[0]);
        if (!t)
            throw MeasurementError(line, "the time field is empty");
        const double time = *t * h.columns[h.timeColumn].factor;
        if (!m.t.empty() && !(time > m.t.back())) {
            const std::string shown = excerptText(trim(timeField.text));
            throw MeasurementError(line,
                                   time == m.t.back()
                                       ? "time " + shown + " repeats the previous row's (times must increase strictly)"
                                       : "time " + shown + " is before the previous row's (sort the rows by time)");
        }
        m.t.push_back(time);
        for (std::size_t k = 1; k < h.used.size(); ++k) {
            if (h.used[k] == 0 || (k > measuredCount && k != commandSlot))
                continue;
            const std::size_t i = h.used[k] - 1;
            const std::optional<double> value = parseNumber(fields[i], line, h.names[k]);
            if (k <= measuredCount)
                m.values[k - 1].push_back(value ? *value * h.columns[i].factor
                                                : std::numeric_limits<double>::quiet_NaN());
            else if (value) { // a missing command value: the command is interpolated across it
                command.t.push_back(time);
                command.u.push_back(*value * h.columns[i].factor);
            }
        }
    }
    if (header)
        m.unknownColumns = header->unknown;
    if (header && header->used[commandSlot] != 0 && !command.t.empty()) {
        m.command = std::make_shared<const CommandTrace>(std::move(command));
        m.commandColumn = header->names[commandSlot];
    }
    if (!header)
        throw MeasurementError(0, "empty file: a measurement needs a header line (t and any of y, v, p1, p2) and rows");
    if (m.t.size() < 2)
        throw MeasurementError(0, "fewer than two rows of data: a measurement needs at least two times");
    return m;
}

Measurement readWith(RecordReader::ReadChunk read, const PhysicalBase& base, const std::string& source,
                     const MeasurementReadOptions& options)
{
    try {
        RecordReader reader(std::move(read), options);
        Measurement m = readRows(reader, base, options.limits);
        m.source = source;
        return m;
    } catch (const MeasurementError& e) {
        if (source.empty())
            throw;
        throw MeasurementError(e.line(), e.reason(), source, e.cancelled());
    }
}

} // namespace

Measurement readMeasurementCsv(std::istream& in, const PhysicalBase& base, std::string source,
                               const MeasurementReadOptions& options)
{
    return readWith(
        [&in](char* buffer, std::size_t size) -> std::size_t {
            in.read(buffer, static_cast<std::streamsize>(size));
            const auto n = static_cast<std::size_t>(in.gcount());
            if (n == 0 && in.bad())
                throw MeasurementError(0, "reading failed");
            return n;
        },
        base, source, options);
}

Measurement readMeasurementFile(const std::string& path, const PhysicalBase& base,
                                const MeasurementReadOptions& options)
{
    // What the path is, before anything is read (opening a FIFO waits for a writer; a signal ends
    // the wait when the cancel flag is set).
    int fd = -1;
    while (true) {
        if (options.cancel && options.cancel->load()) // set before the open: it would wait unseen
            throw MeasurementError(0, "reading cancelled", path, true);
        fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd >= 0 || errno != EINTR)
            break;
    }
    if (fd < 0)
        throw MeasurementError(0, std::string("cannot open: ") + std::generic_category().message(errno), path);
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0)
        throw MeasurementError(0, std::string("cannot read: ") + std::generic_category().message(errno), path);
    if (S_ISDIR(st.st_mode))
        throw MeasurementError(0, "is a folder, not a measurement file", path);
    if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > options.limits.maxBytes)
        throw MeasurementError(0,
                               "is " + std::to_string(st.st_size) + " bytes; a measurement file is at most " +
                                   bytesText(options.limits.maxBytes),
                               path);
    return readWith(
        [fd, &options](char* buffer, std::size_t size) -> std::size_t {
            while (true) {
                const ssize_t n = ::read(fd, buffer, size);
                if (n >= 0)
                    return static_cast<std::size_t>(n);
                if (errno != EINTR)
                    throw MeasurementError(0, std::string("reading failed: ") + std::generic_category().message(errno));
                if (options.cancel && options.cancel->load())
                    throw MeasurementError(0, "reading cancelled", {}, true);
            }
        },
        base, path, options);
}

} // namespace hs
