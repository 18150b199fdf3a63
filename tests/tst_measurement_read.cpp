// The measured-record reader's bounds: a wide header in one pass, messages that quote a short
// escaped excerpt, the limits of bytes, lines, fields, columns and rows (a FIFO and /dev/zero
// too), a cancel within a chunk, other encodings named, and RFC 4180 quoting.
#include "csv.hpp"
#include "measurement.hpp"
#include "model_support.hpp"
#include "presets.hpp"
#include "text.hpp"

#include <QTemporaryDir>
#include <QTest>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <streambuf>
#include <thread>

#include <algorithm>
#include <cmath>
#include <memory>
#include <limits>
#include <numbers>
#include <sstream>
#include "measurement_support.hpp"

using namespace hs;
using hstest::read;
using hstest::refusal;

namespace {

bool hasControlByte(std::string_view text)
{
    return std::any_of(text.begin(), text.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return u < 0x20 || u == 0x7f;
    });
}

// Endless rows "t,y" 0,0 / 1,1 / ...; sets `cancel` once `after` bytes were made, and counts the
// bytes made after that.
class EndlessRows : public std::streambuf {
public:
    EndlessRows(std::atomic<bool>& cancel, std::size_t after) : m_cancel(cancel), m_after(after) {}
    std::size_t madeAfterCancel() const { return m_made > m_after ? m_made - m_after : 0; }

protected:
    int_type underflow() override
    {
        m_text = m_row == 0 ? std::string("t,y\n") : std::to_string(m_row) + "," + std::to_string(m_row) + "\n";
        ++m_row;
        m_made += m_text.size();
        if (m_made >= m_after)
            m_cancel = true;
        setg(m_text.data(), m_text.data(), m_text.data() + m_text.size());
        return traits_type::to_int_type(m_text[0]);
    }

private:
    std::atomic<bool>& m_cancel;
    std::size_t m_after;
    std::size_t m_made = 0;
    std::size_t m_row = 0;
    std::string m_text;
};

} // namespace

class TestMeasurementRead : public QObject {
    Q_OBJECT
private slots:
    void wideHeaderIsReadInLinearTime();
    void messagesQuoteAShortExcerpt();
    void limitsOfBytesLinesAndRows();
    void devicesAndFifosAreBounded();
    void cancelEndsTheReadPromptly();
    void otherEncodingsAreNamed_data();
    void otherEncodingsAreNamed();
    void quotedFieldsAsRfc4180();
};

void TestMeasurementRead::wideHeaderIsReadInLinearTime()
{
    // 200,000 columns (the duplicate check was quadratic: 10 s): read, one pass over the header.
    constexpr std::size_t kColumns = 200'000;
    std::string text = "t,y";
    for (std::size_t i = 0; i < kColumns; ++i)
        text += ",c" + std::to_string(i);
    text += '\n';
    const std::string commas(kColumns, ',');
    text += "0,1" + commas + "\n1,2" + commas + "\n";
    const Measurement m = read(text);
    QCOMPARE(m.size(), std::size_t(2));
    QCOMPARE(m.of(Measured::Y)[1], 2.0);
    // Two signals among them far apart are still found to repeat, naming both columns.
    std::string twice = "t,y";
    for (std::size_t i = 0; i < kColumns; ++i)
        twice += ",c";
    twice += ",y[mm]\n0,1\n";
    QVERIFY2(refusal(twice).find("columns 2 and " + std::to_string(kColumns + 3) + " both hold y") != std::string::npos,
             refusal(twice).c_str());
    // More than the limit: refused naming the limit and the count found.
    MeasurementReadOptions options;
    options.limits.maxColumns = 1000;
    std::string wide = "t,y" + std::string(1000, ',') + "\n";
    const std::string message = refusal(wide, options);
    QVERIFY2(message.find("the header has 1002 columns, more than the limit of 1000") != std::string::npos,
             message.c_str());
    QVERIFY(refusal(wide).find("accepted") == std::string::npos); // no rows: refused, but for that
}

void TestMeasurementRead::messagesQuoteAShortExcerpt()
{
    // A bad field of 50 MB: the line is over the limit; the message stays short.
    {
        const std::string text = "t,y\n0,1\n1," + std::string(50'000'000, 'a') + "\n";
        const std::string message = refusal(text);
        QVERIFY2(message.size() < 200, message.substr(0, 300).c_str());
        QVERIFY2(message.find("line 3: the line is longer than the limit of 16777216 bytes (16 MiB)") !=
                     std::string::npos,
                 message.c_str());
    }
    // 50 MB of NUL bytes (a message of 200 MB once): short, and no control byte.
    {
        const std::string text = "t,y\n0,1\n1," + std::string(50'000'000, '\0') + "\n";
        const std::string message = refusal(text);
        QVERIFY2(message.size() < 200, message.substr(0, 300).c_str());
        QVERIFY(!hasControlByte(message));
    }
    // A field over the field limit (1 MB): the limit and the size found.
    {
        const std::string message = refusal("t,y\n0,1\n1," + std::string(1'000'000, '7') + "x\n");
        QVERIFY2(
            message.find("line 3: column 2: a field of 1000001 bytes, more than the limit of 65536 bytes (64 KiB)") !=
                std::string::npos,
            message.c_str());
        QVERIFY2(message.size() < 200, message.c_str());
    }
    // A bad field under the limits: its first 40 bytes, escaped, then "…", with line and column.
    {
        const std::string field = "\x1b]0;title\x07" + std::string(60'000, 'b');
        const std::string message = refusal("t,y\n0,1\n1," + field + "\n");
        QVERIFY2(message.size() < 200, message.c_str());
        QVERIFY(!hasControlByte(message));
        QVERIFY2(message.find("test.csv: line 3: column 2 (y): \"\\x1b]0;title\\x07bbbbbbbbbbbbbbbbbbbbbbbb\u2026\" is "
                              "not a number") != std::string::npos,
                 message.c_str());
    }
    // The helpers themselves: C0, DEL, C1 (U+0080..U+009F) and invalid UTF-8 escaped, other UTF-8 kept.
    QCOMPARE(printableText("a\tb\nc\x7f\xc2\x9b[2J\xc3\xa9\xe2\x82\xac\xff"),
             std::string("a\\x09b\\x0ac\\x7f\\xc2\\x9b[2J\xc3\xa9\xe2\x82\xac\\xff"));
    QCOMPARE(excerptText("short"), std::string("short"));
    QCOMPARE(excerptText(std::string(41, 'x')), std::string(40, 'x') + "\u2026");
    QCOMPARE(excerptText(std::string(20, '\0')),
             std::string("\\x00\\x00\\x00\\x00\\x00\\x00\\x00\\x00\\x00\\x00\u2026"));
    QCOMPARE(excerptText(std::string(10'000'000, '\0')).size(), std::size_t(40 + 3));
}

void TestMeasurementRead::limitsOfBytesLinesAndRows()
{
    MeasurementReadOptions options;
    options.limits.maxBytes = 100'000;
    std::string rows = "t,y\n";
    for (int i = 0; rows.size() <= 200'000; ++i)
        rows += std::to_string(i) + ",1\n";
    std::string message = refusal(rows, options);
    QVERIFY2(message.find("more than 100000 bytes read: a measurement is at most that") != std::string::npos,
             message.c_str());
    options = {};
    options.limits.maxRows = 10;
    message = refusal(rows, options);
    QVERIFY2(message.find("line 12: more than 10 rows") != std::string::npos, message.c_str());
    options = {};
    options.limits.maxLineBytes = 1 << 10;
    message = refusal("t,y\n0,1\n# " + std::string(2000, 'c') + "\n1,2\n", options);
    QVERIFY2(message.find("line 3: the line is longer than the limit of 1024 bytes (1 KiB)") != std::string::npos,
             message.c_str());
    // A quoted field with line breaks: the record as a whole is bounded.
    message =
        refusal("t,y,note\n0,1,\"" + std::string(600, 'n') + "\n" + std::string(600, 'n') + "\"\n1,2,x\n", options);
    QVERIFY2(message.find("line 3: the record from line 2 (a quoted field with line breaks) is longer than the limit "
                          "of 1024 bytes") != std::string::npos,
             message.c_str());
}

void TestMeasurementRead::devicesAndFifosAreBounded()
{
    // /dev/zero has no line break: refused at the line limit, naming it.
    try {
        readMeasurementFile("/dev/zero", PhysicalBase{});
        QFAIL("accepted");
    } catch (const MeasurementError& e) {
        QVERIFY2(QString::fromUtf8(e.what()).startsWith(
                     "/dev/zero: line 1: the line is longer than the limit of 16777216 bytes"),
                 e.what());
    }
    // A FIFO of endless rows: refused at the byte limit.
    QTemporaryDir dir;
    const std::string fifo = dir.filePath("rows").toStdString();
    QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
    std::signal(SIGPIPE, SIG_IGN);
    std::thread writer([&fifo] {
        const int fd = ::open(fifo.c_str(), O_WRONLY);
        std::string text = "t,y\n";
        for (long i = 0;; ++i) {
            text += std::to_string(i) + ",1\n";
            if (text.size() < 4096)
                continue;
            if (::write(fd, text.data(), text.size()) < 0)
                break; // the reader is gone (EPIPE)
            text.clear();
        }
        ::close(fd);
    });
    MeasurementReadOptions options;
    options.limits.maxBytes = 1 << 20;
    try {
        readMeasurementFile(fifo, PhysicalBase{}, options);
        QFAIL("accepted");
    } catch (const MeasurementError& e) {
        QVERIFY2(QString::fromUtf8(e.what()).contains("more than 1048576 bytes (1 MiB) read"), e.what());
    }
    writer.join();
    // A folder is named as one.
    try {
        readMeasurementFile(dir.path().toStdString(), PhysicalBase{});
        QFAIL("accepted");
    } catch (const MeasurementError& e) {
        QVERIFY2(QString::fromUtf8(e.what()).endsWith("is a folder, not a measurement file"), e.what());
    }
}

void TestMeasurementRead::cancelEndsTheReadPromptly()
{
    // The flag is polled at every 64 KiB chunk: at most a chunk or two is read after it is set.
    std::atomic<bool> cancel{false};
    EndlessRows rows(cancel, 1 << 20);
    std::istream in(&rows);
    MeasurementReadOptions options;
    options.cancel = &cancel;
    try {
        readMeasurementCsv(in, PhysicalBase{}, "endless", options);
        QFAIL("accepted");
    } catch (const MeasurementError& e) {
        QVERIFY(e.cancelled());
        QVERIFY2(rows.madeAfterCancel() <= 2 * (std::size_t(1) << 16), std::to_string(rows.madeAfterCancel()).c_str());
    }
    // A refusal is not a cancel.
    try {
        read("t,y\n0,1\n1,x\n");
    } catch (const MeasurementError& e) {
        QVERIFY(!e.cancelled());
    }
}

void TestMeasurementRead::otherEncodingsAreNamed_data()
{
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("encoding");
    const auto utf16le = [](const char* s, bool bom) {
        QByteArray out = bom ? QByteArray("\xFF\xFE", 2) : QByteArray();
        for (const char* p = s; *p; ++p)
            out.append(*p).append('\0');
        return out;
    };
    const auto utf16be = [](const char* s, bool bom) {
        QByteArray out = bom ? QByteArray("\xFE\xFF", 2) : QByteArray();
        for (const char* p = s; *p; ++p)
            out.append('\0').append(*p);
        return out;
    };
    const char* csv = "t,y\n0,1\n1,2\n";
    QTest::newRow("UTF-16 LE, BOM") << utf16le(csv, true) << "UTF-16 (little-endian, with a byte-order mark)";
    QTest::newRow("UTF-16 BE, BOM") << utf16be(csv, true) << "UTF-16 (big-endian, with a byte-order mark)";
    QTest::newRow("UTF-16 LE") << utf16le(csv, false) << "UTF-16 (little-endian: NUL bytes between the characters)";
    QTest::newRow("UTF-16 BE") << utf16be(csv, false) << "UTF-16 (big-endian: NUL bytes between the characters)";
    QTest::newRow("UTF-32 LE, BOM") << QByteArray("\xFF\xFE\0\0t\0\0\0", 8)
                                    << "UTF-32 (little-endian, with a byte-order mark)";
    QTest::newRow("UTF-32 BE, BOM") << QByteArray("\0\0\xFE\xFF\0\0\0t", 8)
                                    << "UTF-32 (big-endian, with a byte-order mark)";
    QTest::newRow("UTF-32 LE") << QByteArray("t\0\0\0,\0\0\0", 8)
                               << "UTF-32 (little-endian: NUL bytes between the characters)";
}

void TestMeasurementRead::otherEncodingsAreNamed()
{
    QFETCH(QByteArray, text);
    QFETCH(QString, encoding);
    const std::string message = refusal(text.toStdString());
    QVERIFY2(QString::fromStdString(message).contains("line 1: the file is " + encoding + " text; save it as UTF-8"),
             message.c_str());
    // A NUL in a header that is not on the first line.
    const std::string later = refusal(std::string("# rig\nt,y\0z\n0,1\n", 17));
    QVERIFY2(later.find("line 2: the header has a NUL byte (at byte 4)") != std::string::npos, later.c_str());
}

void TestMeasurementRead::quotedFieldsAsRfc4180()
{
    // Quoted names and quoted numbers, a separator and a doubled quote inside quotes, blanks
    // inside the quotes of a number, a line break inside a quoted note.
    const Measurement m = read("\"t[ms]\",\"y\",\"note\"\n"
                               "\"0\",\"1.5\",\"a, b\"\n"
                               "\"1\",\" 2.5 \",\"say \"\"hi\"\"\"\n"
                               "2,\"\",\"two\nlines\"\n"
                               "3,4.5,x\n");
    QCOMPARE(m.size(), std::size_t(4));
    QCOMPARE(m.of(Measured::Y)[0], 1.5);
    QCOMPARE(m.of(Measured::Y)[1], 2.5);
    QVERIFY(std::isnan(m.of(Measured::Y)[2])); // "" is an empty field: missing
    QCOMPARE(m.of(Measured::Y)[3], 4.5);
    // The semicolon file whose header is quoted, as before; a comma inside a quoted name does not
    // make it a comma file.
    const Measurement semi = read("\"t, in s\";t;\"y\"\n9;0;1\n9;1;2\n");
    QCOMPARE(semi.of(Measured::Y)[1], 2.0);
    // Line numbers after a record of two lines are the file's lines.
    QVERIFY2(refusal("t,y,note\n0,1,\"a\nb\"\n1,x,c\n").find("line 4: column 2 (y): \"x\" is not a number") !=
                 std::string::npos,
             refusal("t,y,note\n0,1,\"a\nb\"\n1,x,c\n").c_str());
    // Refused: a quote not closed, text after the closing quote, a quoted text that is no number.
    QVERIFY2(refusal("t,y\n0,1\n1,\"2\n").find("line 3: a quoted field is not closed before the end of the file") !=
                 std::string::npos,
             refusal("t,y\n0,1\n1,\"2\n").c_str());
    QVERIFY2(refusal("t,y\n0,1\n1,\"2\"3\n").find("line 3: column 2: \"3\" after the closing quote of \"2\"") !=
                 std::string::npos,
             refusal("t,y\n0,1\n1,\"2\"3\n").c_str());
    QVERIFY2(refusal("t,y\n0,1\n1,\"2\"\"\"\n").find("column 2 (y): \"2\"\"\" is not a number") != std::string::npos,
             refusal("t,y\n0,1\n1,\"2\"\"\"\n").c_str());
}

QTEST_APPLESS_MAIN(TestMeasurementRead)
#include "tst_measurement_read.moc"
