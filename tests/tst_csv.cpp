// CSV output: the header, exact round trip of every number through strtod, '\n' line ends, and
// independence from the C locale (a German locale uses ',' as decimal separator).
#include "csv.hpp"

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include <clocale>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

using namespace hs;

namespace {

std::vector<std::string> split(const std::string& line)
{
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ','))
        fields.push_back(field);
    if (!line.empty() && line.back() == ',')
        fields.emplace_back();
    return fields;
}

// Samples whose numbers are awkward in decimal: thirds, tenths, tiny, huge, negative zero.
std::vector<Sample> awkwardSamples()
{
    std::vector<Sample> samples;
    const double values[] = {0.1,    1.0 / 3.0, -2.0 / 3.0,  1e-300,       -1.2345678901234567e10, std::numbers::pi,
                             5e-324, 0.0,       1.0 - 1e-16, 123456789.125};
    for (int i = 0; i < 10; ++i) {
        Sample s;
        s.t = i * 0.1;
        s.spool = values[i % 10];
        s.y = values[(i + 1) % 10];
        s.v = values[(i + 2) % 10];
        s.p1 = values[(i + 3) % 10];
        s.p2 = values[(i + 4) % 10];
        s.friction = -values[(i + 5) % 10];
        s.drivingForce = values[(i + 6) % 10];
        s.qa = values[(i + 7) % 10];
        s.qb = values[(i + 8) % 10];
        s.u = values[(i + 9) % 10] * 3;
        s.motion = static_cast<Motion>(i % 5);
        s.cavitating1 = i % 2 == 0;
        s.cavitating2 = i % 3 == 0;
        samples.push_back(s);
    }
    return samples;
}

} // namespace

class TestCsv : public QObject {
    Q_OBJECT
private slots:
    void header();
    void rowsRoundTrip();
    void file();
    void progressAndStop();
    void locale();
};

void TestCsv::header()
{
    const std::string h = csvHeader();
    QVERIFY(h.starts_with("t,z,y,v,p1,p2,friction,stuck"));
    const auto fields = split(h);
    QCOMPARE(fields.size(), signalTable().size());
    for (std::size_t i = 0; i < fields.size(); ++i)
        QCOMPARE(fields[i], std::string(signalTable()[i].key));
}

// Every field reads back with strtod to exactly the value the signal table reads.
void TestCsv::rowsRoundTrip()
{
    for (const Sample& s : awkwardSamples()) {
        const std::string row = csvRow(s);
        const auto fields = split(row);
        QCOMPARE(fields.size(), signalTable().size());
        for (std::size_t i = 0; i < fields.size(); ++i) {
            char* end = nullptr;
            const double back = std::strtod(fields[i].c_str(), &end);
            QVERIFY2(*end == '\0', fields[i].c_str());
            const double expected = signalTable()[i].read(s);
            QVERIFY2(back == expected && std::signbit(back) == std::signbit(expected),
                     qPrintable(QString("%1: %2").arg(signalTable()[i].key.data()).arg(fields[i].c_str())));
        }
        // The stuck column is 0 or 1.
        QCOMPARE(fields[7], std::string(s.stuck() ? "1" : "0"));
    }
}

// writeCsv: header, one line per sample, '\n' endings, no '\r'.
void TestCsv::file()
{
    const auto samples = awkwardSamples();
    std::ostringstream out;
    writeCsv(out, samples);
    const std::string text = out.str();
    QVERIFY(text.starts_with(csvHeader() + "\n"));
    QVERIFY(text.ends_with("\n"));
    QVERIFY(text.find('\r') == std::string::npos);
    std::size_t lines = 0;
    for (char c : text)
        lines += c == '\n';
    QCOMPARE(lines, samples.size() + 1);
    // The bulk writer gives exactly the text of csvHeader and csvRow.
    std::string expected = csvHeader() + "\n";
    for (const Sample& s : samples)
        expected += csvRow(s) + "\n";
    QCOMPARE(text, expected);
}

// writeCsv with a progress callback: the same text, calls every csvProgressRows rows and after
// the last, rising counts; a false from the callback stops the writing there.
void TestCsv::progressAndStop()
{
    std::vector<Sample> samples;
    for (std::size_t i = 0; i < 2 * csvProgressRows + 5; ++i)
        samples.push_back(awkwardSamples()[i % 10]);
    std::ostringstream plain;
    writeCsv(plain, samples);

    std::ostringstream out;
    std::vector<std::size_t> calls;
    QVERIFY(writeCsv(out, samples, [&](std::size_t done, std::size_t total) {
        calls.push_back(done);
        return total == samples.size();
    }));
    QCOMPARE(out.str(), plain.str());
    const std::vector<std::size_t> expected{csvProgressRows, 2 * csvProgressRows, samples.size()};
    QCOMPARE(calls, expected);

    std::ostringstream stopped;
    QVERIFY(!writeCsv(stopped, samples, [](std::size_t, std::size_t) { return false; }));
    QVERIFY(stopped.str().size() < plain.str().size());
}

// Switch the C locale to German: an installed one, or else one compiled with localedef into a
// temporary directory that LOCPATH points to (glibc reads LOCPATH on every setlocale).
static bool setGermanLocale(const QTemporaryDir& dir)
{
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "de_DE"})
        if (std::setlocale(LC_ALL, name))
            return true;
    QProcess localedef;
    localedef.start(QStringLiteral("localedef"), {"-i", "de_DE", "-f", "UTF-8", dir.filePath("de_DE.UTF-8")});
    if (!localedef.waitForFinished(60000) || !QFile::exists(dir.filePath("de_DE.UTF-8")))
        return false;
    qputenv("LOCPATH", dir.path().toLocal8Bit());
    return std::setlocale(LC_ALL, "de_DE.UTF-8") != nullptr;
}

// Under a German C locale the decimal separator stays '.' and the field count stays fixed.
void TestCsv::locale()
{
    const std::string before = csvRow(awkwardSamples()[1]);
    QTemporaryDir dir;
    if (!setGermanLocale(dir))
        QSKIP("no German locale installed and localedef failed");
    const bool commaDecimal = std::localeconv()->decimal_point[0] == ',';
    const std::string under = csvRow(awkwardSamples()[1]);
    std::setlocale(LC_ALL, "C");
    qunsetenv("LOCPATH");
    QVERIFY(commaDecimal);
    QCOMPARE(under, before);
    QCOMPARE(split(under).size(), signalTable().size());
    QVERIFY(under.find('.') != std::string::npos);
}

QTEST_GUILESS_MAIN(TestCsv)
#include "tst_csv.moc"
