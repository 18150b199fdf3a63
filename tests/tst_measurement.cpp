// Measured records: the CSV reader's unit conversion against the scales of docs/model.md section 5
// worked out here from the physical constants (not through units.cpp), a hydroservo-cli CSV read
// back exactly, every refusal with its line, the comparison with a run against residuals known in
// closed form, and the RMS of values near the largest double. The reader's bounds are in
// tst_measurement_read.cpp.
#include "csv.hpp"
#include "measurement.hpp"
#include "measurement_support.hpp"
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

using namespace hs;
using hstest::read;
using hstest::refusal;

namespace {

// A run whose signals are known functions of time: y = 2t + 1, v = -t, p1 = 0.5, p2 = t^2.
std::vector<Sample> linearRun(double t0, double t1, double dt)
{
    std::vector<Sample> run;
    for (int k = 0; t0 + k * dt <= t1 + 1e-12; ++k) {
        Sample s;
        s.t = t0 + k * dt;
        s.y = 2 * s.t + 1;
        s.v = -s.t;
        s.p1 = 0.5;
        s.p2 = s.t * s.t;
        run.push_back(s);
    }
    return run;
}

} // namespace

class TestMeasurement : public QObject {
    Q_OBJECT
private slots:
    void unitsConvertThroughThePhysicalBase();
    void plainNamesAreNondimensional();
    void cliCsvReadsBackExactly();
    void separatorsCommentsAndMissingValues();
    void refusals_data();
    void refusals();
    void missingFileNamesThePath();
    void comparisonOfARunWithItself();
    void comparisonWithAKnownOffset();
    void comparisonSkipsTimesOutsideTheRun();
    void interpolation();
    void runningComparisonFollowsAGrowingRun();
    void rmsNearTheLargestDouble();
};

void TestMeasurement::unitsConvertThroughThePhysicalBase()
{
    PhysicalBase base;
    base.supplyPressure = 100e5;
    base.pistonArea = 8e-4;
    base.maxSpoolTravel = 0.4e-3;
    // docs/model.md (1.2), (1.4): B_v = C_d pi D sqrt(2/rho), T_c = sqrt(2) A_p / (B_v sqrt(P_s)).
    const double bv = base.dischargeCoefficient * std::numbers::pi * base.spoolDiameter * std::sqrt(2.0 / base.density);
    const double tc = std::sqrt(2.0) * base.pistonArea / (bv * std::sqrt(base.supplyPressure));
    const Measurement m = read("t[ms],y[mm],v[mm/s],p1[bar],p2[MPa]\n"
                               "0,0.1,-2,35,7\n"
                               "2.5,0.2,4,50,2.5\n",
                               base);
    QCOMPARE(m.size(), std::size_t(2));
    QVERIFY(std::abs(m.t[1] - 2.5e-3 / tc) <= 1e-12 * m.t[1]);
    QVERIFY(std::abs(m.of(Measured::Y)[0] - 0.1e-3 / 0.4e-3) <= 1e-15);
    QVERIFY(std::abs(m.of(Measured::V)[1] - 4e-3 / (0.4e-3 / tc)) <= 1e-12);
    QVERIFY(std::abs(m.of(Measured::P1)[0] - 0.35) <= 1e-15);
    QVERIFY(std::abs(m.of(Measured::P2)[1] - 0.25) <= 1e-15);

    // Seconds, metres, pascals and micro-units give the same numbers.
    const Measurement si = read("t[s],y[m],p1[Pa]\n0,1e-4,3.5e6\n0.0025,2e-4,5e6\n", base);
    QVERIFY(std::abs(si.t[1] - m.t[1]) <= 1e-12 * m.t[1]);
    QVERIFY(std::abs(si.of(Measured::Y)[1] - m.of(Measured::Y)[1]) <= 1e-15);
    QVERIFY(std::abs(si.of(Measured::P1)[1] - m.of(Measured::P1)[1]) <= 1e-15);
    const Measurement micro = read("t[us],y[um],p1[kPa]\n0,100,3500\n2500,200,5000\n", base);
    QVERIFY(std::abs(micro.t[1] - m.t[1]) <= 1e-12 * m.t[1]);
    QVERIFY(std::abs(micro.of(Measured::Y)[0] - 0.25) <= 1e-15);
    QVERIFY(std::abs(micro.of(Measured::P1)[0] - 0.35) <= 1e-15);
    QVERIFY(!micro.has(Measured::V));
    QVERIFY(!micro.has(Measured::P2));
}

void TestMeasurement::plainNamesAreNondimensional()
{
    const Measurement m = read("t,p2,y\n0,0.25,0.5\n1.5,0.75,-0.125\n");
    QCOMPARE(m.t[1], 1.5);
    QCOMPARE(m.of(Measured::Y)[1], -0.125);
    QCOMPARE(m.of(Measured::P2)[0], 0.25);
    QVERIFY(!m.has(Measured::P1));
    QCOMPARE(m.source, std::string("test.csv"));
    // "[-]" says nondimensional too.
    QCOMPARE(read("t[-],y[-]\n0,1\n2,3\n").of(Measured::Y)[1], 3.0);
}

void TestMeasurement::cliCsvReadsBackExactly()
{
    const std::vector<Sample> run = hstest::runSamples(Parameters{}, 20.0);
    std::ostringstream out;
    writeCsv(out, run);
    std::istringstream in(out.str());
    const Measurement m = readMeasurementCsv(in, PhysicalBase{});
    QCOMPARE(m.size(), run.size());
    for (std::size_t i = 0; i < run.size(); ++i) {
        QVERIFY(hstest::sameBits(m.t[i], run[i].t));
        QVERIFY(hstest::sameBits(m.of(Measured::Y)[i], run[i].y));
        QVERIFY(hstest::sameBits(m.of(Measured::V)[i], run[i].v));
        QVERIFY(hstest::sameBits(m.of(Measured::P1)[i], run[i].p1));
        QVERIFY(hstest::sameBits(m.of(Measured::P2)[i], run[i].p2));
    }
    const MeasurementComparison c = compareToMeasurement(run, m);
    for (const SignalComparison& s : c.channels) {
        QVERIFY(s.present);
        QCOMPARE(s.points, run.size());
        QCOMPARE(s.rms, 0.0);
        QCOMPARE(s.r2, 1.0);
    }
}

void TestMeasurement::separatorsCommentsAndMissingValues()
{
    const Measurement semi =
        read("\xEF\xBB\xBF# rig 3, run 12\r\n\"t[s]\" ; \"y[mm]\" ; note\r\n\r\n0;0.5;a\r\n0.001;0.25;b\r\n");
    QCOMPARE(semi.size(), std::size_t(2));
    QCOMPARE(semi.of(Measured::Y)[1], 0.5);
    const Measurement tab = read("t\ty\tp1\n0\t1\t\n1\t\t0.5\n# end\n");
    QCOMPARE(tab.size(), std::size_t(2));
    QVERIFY(std::isnan(tab.of(Measured::P1)[0]));
    QVERIFY(std::isnan(tab.of(Measured::Y)[1]));
    QCOMPARE(tab.of(Measured::P1)[1], 0.5);
    QCOMPARE(read("t,y\n+1,-2e-3\n2,3\n").of(Measured::Y)[0], -2e-3);
}

void TestMeasurement::refusals_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<int>("line");
    QTest::addColumn<QString>("reason");
    QTest::newRow("unsorted") << "t,y\n0,1\n2,1\n1,1\n" << 4 << "before the previous row";
    QTest::newRow("duplicated") << "t,y\n0,1\n1,1\n1,2\n" << 4 << "repeats the previous row";
    QTest::newRow("nan time") << "t,y\n0,1\nnan,1\n" << 3 << "not finite";
    QTest::newRow("inf value") << "t,y\n0,1\n1,inf\n" << 3 << "not finite";
    QTest::newRow("empty time") << "t,y\n0,1\n,1\n" << 3 << "time field is empty";
    QTest::newRow("text") << "t,y\n0,1\n1,abc\n" << 3 << "\"abc\" is not a number";
    QTest::newRow("decimal comma") << "t;y\n0;1\n1;0,5\n" << 3 << "decimal point";
    QTest::newRow("field count") << "t,y,p1\n0,1,2\n1,2\n" << 3 << "2 fields, but the header has 3 columns";
    QTest::newRow("unknown unit") << "t[s],y[inch]\n0,1\n1,2\n" << 1 << "unknown unit \"inch\" for y (known: m, mm, um";
    QTest::newRow("wrong kind of unit") << "t[s],p1[mm]\n0,1\n1,2\n" << 1 << "known: Pa, kPa, bar, MPa";
    QTest::newRow("unit syntax") << "t[s,y\n0,1\n1,2\n" << 1 << "in brackets at the end";
    QTest::newRow("no time") << "time,y\n0,1\n1,2\n" << 1 << "no time column";
    QTest::newRow("no signal") << "t,z\n0,1\n1,2\n" << 1 << "at least one of the columns y, v, p1, p2";
    QTest::newRow("two time columns") << "t[s],y,t[ms]\n0,1,0\n" << 1 << "columns 1 and 3 both hold t";
    QTest::newRow("empty") << "# nothing\n\n" << 0 << "empty file";
    QTest::newRow("one row") << "t,y\n0,1\n" << 0 << "fewer than two rows";
}

void TestMeasurement::refusals()
{
    QFETCH(QString, text);
    QFETCH(int, line);
    QFETCH(QString, reason);
    try {
        read(text.toStdString());
        QFAIL("accepted");
    } catch (const MeasurementError& e) {
        QCOMPARE(e.line(), std::size_t(line));
        QVERIFY2(QString::fromStdString(e.reason()).contains(reason), e.what());
        QVERIFY2(QString::fromUtf8(e.what()).startsWith(line > 0 ? QString("test.csv: line %1: ").arg(line)
                                                                 : QString("test.csv: ")),
                 e.what());
    }
}

void TestMeasurement::missingFileNamesThePath()
{
    try {
        readMeasurementFile("/nonexistent/rig.csv", PhysicalBase{});
        QFAIL("accepted");
    } catch (const MeasurementError& e) {
        QVERIFY2(QString::fromUtf8(e.what()).startsWith("/nonexistent/rig.csv: cannot open"), e.what());
    }
}

void TestMeasurement::comparisonOfARunWithItself()
{
    const std::vector<Sample> run = linearRun(0, 10, 0.1);
    const Measured all[] = {Measured::Y, Measured::V, Measured::P1, Measured::P2};
    const MeasurementComparison c = compareToMeasurement(run, measurementFromSamples(run, all));
    QCOMPARE(c.channels[0].rms, 0.0);
    QCOMPARE(c.channels[0].r2, 1.0);
    QCOMPARE(c.channels[0].range, 20.0);
    // A constant signal: no variance to explain, R^2 is reported as 0.
    QCOMPARE(c.channels[2].r2, 0.0);
    QCOMPARE(c.channels[2].range, 0.0);
    const Measured onlyY[] = {Measured::Y};
    const Measurement m = measurementFromSamples(run, onlyY);
    QVERIFY(m.has(Measured::Y) && !m.has(Measured::V));
    QVERIFY(!compareToMeasurement(run, m).channels[1].present);
}

void TestMeasurement::comparisonWithAKnownOffset()
{
    // Measured at irregular times between the run's samples, 0.25 below the run's straight line y:
    // linear interpolation is exact for it, so every residual is +0.25 and rms = 0.25;
    // R^2 = 1 - n 0.25^2 / sum (y_i - mean)^2.
    const std::vector<Sample> run = linearRun(0, 10, 0.1);
    Measurement m;
    std::vector<double>& y = m.values[static_cast<std::size_t>(Measured::Y)];
    for (double t = 0.013; t < 9.99; t += 0.0731 + 0.05 * std::sin(t)) {
        m.t.push_back(t);
        y.push_back(2 * t + 1 - 0.25);
    }
    y[5] = std::numeric_limits<double>::quiet_NaN(); // a missing value is skipped
    const MeasurementComparison c = compareToMeasurement(run, m);
    const std::size_t n = m.size() - 1;
    QCOMPARE(c.channels[0].points, n);
    QVERIFY(std::abs(c.channels[0].rms - 0.25) < 1e-12);
    double mean = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (i != 5)
            mean += y[i] / static_cast<double>(n);
    double tot = 0;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (i != 5)
            tot += (y[i] - mean) * (y[i] - mean);
    QVERIFY(std::abs(c.channels[0].r2 - (1 - static_cast<double>(n) * 0.0625 / tot)) < 1e-12);
    QVERIFY(std::isnan(c.residual[0][5]));
    QVERIFY(std::abs(c.residual[0][7] - 0.25) < 1e-12);
    QVERIFY(c.residual[1].empty());
}

void TestMeasurement::comparisonSkipsTimesOutsideTheRun()
{
    const std::vector<Sample> run = linearRun(1, 2, 0.25);
    Measurement m;
    m.t = {0.5, 1.0, 1.6, 2.0, 2.5};
    m.values[static_cast<std::size_t>(Measured::V)] = {9, -1.0, -1.6, -2.0, 9};
    const MeasurementComparison c = compareToMeasurement(run, m);
    QCOMPARE(c.channels[1].points, std::size_t(3));
    QVERIFY(c.channels[1].rms < 1e-15);
    QVERIFY(std::isnan(c.residual[1][0]) && std::isnan(c.residual[1][4]));
    QCOMPARE(c.channels[1].range, 1.0);
}

void TestMeasurement::interpolation()
{
    const std::vector<Sample> run = linearRun(0, 1, 0.25);
    QCOMPARE(interpolateRun(run, Measured::Y, 0.25), 1.5);
    QCOMPARE(interpolateRun(run, Measured::Y, 0.375), 1.75);
    // p2 = t^2 between the samples at 0.5 and 0.75: the chord, not the parabola.
    QCOMPARE(interpolateRun(run, Measured::P2, 0.625), (0.25 + 0.5625) / 2);
    QCOMPARE(interpolateRun(run, Measured::V, 0.0), 0.0);
    QCOMPARE(interpolateRun(run, Measured::V, 1.0), -1.0);
}

void TestMeasurement::runningComparisonFollowsAGrowingRun()
{
    // A run that grows in pieces and a row budget per call: the same residuals and statistics as
    // the known offset of comparisonWithAKnownOffset, whatever the pieces.
    const std::vector<Sample> run = linearRun(0, 10, 0.1);
    auto m = std::make_shared<Measurement>();
    std::vector<double>& y = m->values[static_cast<std::size_t>(Measured::Y)];
    for (double t = 0.013; t < 9.99; t += 0.0731 + 0.05 * std::sin(t)) {
        m->t.push_back(t);
        y.push_back(2 * t + 1 - 0.25);
    }
    RunningComparison running(m);
    std::size_t calls = 0;
    for (std::size_t size = 1; size <= run.size(); size += 7) {
        while (!running.advance(
            size, [&run](std::size_t i) -> const Sample& { return run[i]; }, 3))
            ++calls;
        // Every row the run has reached is compared, no other.
        const double back = run[size - 1].t;
        const std::size_t reached =
            static_cast<std::size_t>(std::count_if(m->t.begin(), m->t.end(), [&](double t) { return t <= back; }));
        QCOMPARE(running.comparison().channels[0].points, reached);
    }
    running.advance(run.size(), [&run](std::size_t i) -> const Sample& { return run[i]; });
    QVERIFY(calls > 10);
    const MeasurementComparison& c = running.comparison();
    QCOMPARE(c.channels[0].points, m->size());
    QVERIFY(std::abs(c.channels[0].rms - 0.25) < 1e-12);
    const MeasurementComparison batch = compareToMeasurement(run, *m);
    QVERIFY(std::abs(c.channels[0].r2 - batch.channels[0].r2) < 1e-12);
    for (std::size_t i = 0; i < m->size(); ++i)
        QVERIFY(std::abs(c.residual[0][i] - 0.25) < 1e-12);
    // A run whose first samples were dropped (a full ring): the rows before its front are skipped.
    RunningComparison late(m);
    late.advance(run.size() - 50, [&run](std::size_t i) -> const Sample& { return run[i + 50]; });
    QCOMPARE(
        late.comparison().channels[0].points,
        static_cast<std::size_t>(std::count_if(m->t.begin(), m->t.end(), [&](double t) { return t >= run[50].t; })));
    QVERIFY(std::isnan(late.comparison().residual[0][0]));
}

void TestMeasurement::rmsNearTheLargestDouble()
{
    // Residuals of 3e307 and 4e307 (their squares overflow a double): RMS sqrt(12.5) 1e307.
    const std::vector<Sample> run = linearRun(0, 10, 1); // y = 2t + 1
    Measurement m;
    std::vector<double>& y = m.values[static_cast<std::size_t>(Measured::Y)];
    for (int i = 0; i < 10; ++i) {
        m.t.push_back(i);
        y.push_back(2.0 * i + 1 - (i % 2 == 0 ? 3e307 : 4e307));
    }
    MeasurementComparison c = compareToMeasurement(run, m);
    QVERIFY2(std::abs(c.channels[0].rms / (std::sqrt(12.5) * 1e307) - 1) < 1e-15,
             qPrintable(QString::number(c.channels[0].rms)));
    // SS_tot: values alternating 3e307 and 4e307 below the line, whose own spread is small beside
    // that: sum (y - mean)^2 = 10 * (0.5e307)^2 (to 1e-15), SS_res = 5 (9 + 16) e614: R^2 = 1 - 50.
    QVERIFY2(std::abs(c.channels[0].r2 - (1 - 125.0 / 2.5)) < 1e-12, qPrintable(QString::number(c.channels[0].r2)));
    // Measured +-1.7e308 about a model near 0: RMS 1.7e308, R^2 0 (SS_res = SS_tot to rounding).
    y.clear();
    for (int i = 0; i < 10; ++i)
        y.push_back(i % 2 == 0 ? 1.7e308 : -1.7e308);
    std::vector<Sample> flat = linearRun(0, 10, 1);
    for (Sample& s : flat)
        s.y = 0;
    c = compareToMeasurement(flat, m);
    QVERIFY2(std::abs(c.channels[0].rms / 1.7e308 - 1) < 1e-15, qPrintable(QString::number(c.channels[0].rms)));
    QVERIFY2(std::abs(c.channels[0].r2) < 1e-12, qPrintable(QString::number(c.channels[0].r2)));
    // Through the reader and its message of a number beyond the doubles.
    const Measurement big = read("t,y\n0,1e308\n5,-1e308\n");
    QCOMPARE(big.of(Measured::Y)[0], 1e308);
    const std::string message = refusal("t,y\n0,1\n1,2e308\n");
    QVERIFY2(message.find("line 3: column 2 (y): 2e308 is out of the range of a double") != std::string::npos,
             message.c_str());
}

QTEST_APPLESS_MAIN(TestMeasurement)
#include "tst_measurement.moc"
