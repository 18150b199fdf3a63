// The frequency response of the fundamental (model/study.hpp): a frequency point is the analysis
// of a single long run; at small amplitude without Coulomb friction the describing function is
// the linear response of linear.hpp; with friction the velocity vanishes at high frequency (paper
// conclusion 4); bad limits are refused; the table pairs by grid index; the phase unwraps.
#include "model_support.hpp"
#include "study.hpp"
#include "study_io.hpp"

#include <QtTest>

#include <cmath>
#include <numbers>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

std::vector<Sample> singleRun(const Parameters& p, double duration, double outputStep)
{
    return hstest::runSamples(p, duration, outputStep);
}

// Small-signal servo: A = 0.01, no Coulomb friction or stiction, no leakage, critical valve. A
// viscous B = 0.4 (zeta = 0.29) lets the start transient die out, so that each point becomes
// steady; with B = 0 the linear pair is undamped and the homogeneous oscillation at w_h never
// leaves the fundamental.
Parameters smallSignal()
{
    Parameters p;
    p.amplitude = 0.01;
    p.coulomb = p.stiction = 0;
    p.leak_internal = p.leak_external = 0;
    p.underlap = 0;
    p.viscous = 0.4;
    return p;
}

} // namespace

class TestFrequencyResponse : public QObject {
    Q_OBJECT
private slots:
    void pointEqualsLongRun_data();
    void pointEqualsLongRun();
    void describingFunctionIsLinearAtSmallAmplitude();
    void frictionStopsVelocityAtHighFrequency();
    void frequencyResponseRefuses_data();
    void frequencyResponseRefuses();
    void frequencyLimitsRefuse_data();
    void frequencyLimitsRefuse();
    void frequencyTablePairsByGridIndex();
    void unwrapTakesARiseAsALag();
};

void TestFrequencyResponse::pointEqualsLongRun_data()
{
    QTest::addColumn<double>("omega");
    QTest::addColumn<bool>("friction");
    QTest::newRow("stick-slip, w = 0.5") << 0.5 << true;
    QTest::newRow("small signal, w = 1.2") << 1.2 << false;
}

// The point equals analyse() of one long run of the same parameters over the same window; the
// whole response at that single frequency gives the same point.

void TestFrequencyResponse::pointEqualsLongRun()
{
    QFETCH(double, omega);
    QFETCH(bool, friction);
    const Parameters base = friction ? Parameters{} : smallSignal();
    const FrequencyPoint pt = frequencyPoint(base, omega);
    QVERIFY2(pt.status == AdvanceStatus::Ok, pt.message.c_str());
    QVERIFY(pt.steady);
    QVERIFY(pt.cycles >= 5 && pt.cycles < 200);
    QCOMPARE(pt.parameters.omega, omega);

    const double period = 2 * pi / omega;
    const auto single = singleRun(pt.parameters, pt.cycles * period, pt.outputStep);
    const Analysis a = analyse(single, pt.parameters, pt.window);
    QCOMPARE(a.wholeCycles, 3);
    const auto close = [](const Fundamental& x, const Fundamental& y) {
        return std::abs(x.a1 - y.a1) < 1e-12 && std::abs(x.b1 - y.b1) < 1e-12;
    };
    QVERIFY(close(pt.analysis.velocity, a.velocity));
    QVERIFY(close(pt.analysis.displacement, a.displacement));
    QVERIFY(close(pt.analysis.pressure1, a.pressure1));
    QVERIFY(close(pt.analysis.pressure2, a.pressure2));
    QVERIFY(std::abs(pt.response.velocity.amplitude - a.velocity.amplitude / base.amplitude) < 1e-12);
    QVERIFY(std::abs(pt.response.velocity.phase - a.velocity.phase) < 1e-12);
    QCOMPARE(pt.windowSamples.size(), size_t(3 * 200 + 1));

    FrequencyResponseOptions fr;
    fr.omegaFrom = fr.omegaTo = omega;
    fr.points = 1;
    const FrequencyResponse r = frequencyResponse(base, fr);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(r.points.size(), size_t(1));
    QVERIFY(close(r.points[0].analysis.velocity, a.velocity));
    QCOMPARE(r.points[0].cycles, pt.cycles);
}

// A = 0.01 without Coulomb friction: the describing function is the linear H(jw) within a few
// percent, below, near and above the hydraulic resonance w_h = sqrt(2 K1 / (K2 M)) = 1.38.

void TestFrequencyResponse::describingFunctionIsLinearAtSmallAmplitude()
{
    const Parameters p = smallSignal();
    const double wh = std::sqrt(2 * p.k1 / (p.k2 * p.mass));
    FrequencyResponseOptions fr;
    fr.omegaFrom = 0.1 * wh;
    fr.omegaTo = 10 * wh;
    fr.points = 9; // 0.1, 0.18, 0.32, 0.56, 1, 1.8, 3.2, 5.6, 10 w_h
    fr.maxCycles = 400;
    const FrequencyResponse r = frequencyResponse(p, fr);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY2(r.linear.error.empty(), r.linear.error.c_str());
    QVERIFY(std::abs(r.linear.naturalFrequency - wh) < 1e-6 * wh);
    QCOMPARE(r.points.size(), size_t(9));
    QCOMPARE(r.linearPoints.size(), size_t(9));
    for (size_t i = 0; i < r.points.size(); ++i) {
        const FrequencyPoint& pt = r.points[i];
        const ResponsePoint& lin = r.linearPoints[i];
        QVERIFY2(pt.steady, qPrintable(QString("w = %1 not steady after %2 cycles").arg(pt.omega).arg(pt.cycles)));
        const auto report = [&](const char* what, const Gain& df, const Gain& ln) {
            return QString("w/w_h = %1 %2: describing %3 at %4 rad, linear %5 at %6 rad")
                .arg(pt.omega / wh)
                .arg(what)
                .arg(df.amplitude)
                .arg(df.phase)
                .arg(ln.amplitude)
                .arg(ln.phase);
        };
        // The steady criterion watches v and p1. What is left of the start transient rings at w_h
        // and enters y = int v dt w / w_h times more strongly than v: hence the wider band for y.
        const auto compare = [&](const char* what, const Gain& df, const Gain& ln, double tolerance) {
            QVERIFY2(std::abs(df.amplitude - ln.amplitude) < tolerance * ln.amplitude,
                     qPrintable(report(what, df, ln)));
            QVERIFY2(std::abs(df.phase - ln.phase) < tolerance, qPrintable(report(what, df, ln)));
        };
        compare("v", pt.response.velocity, lin.velocity, 0.03);
        compare("p1", pt.response.pressure1, lin.pressure1, 0.03);
        compare("p2", pt.response.pressure2, lin.pressure2, 0.03);
        compare("y", pt.response.displacement, lin.displacement, 0.06);
        qInfo("w/w_h = %.3f: |V/Z| describing %.5f linear %.5f, phase %.4f / %.4f rad, %d cycles", pt.omega / wh,
              pt.response.velocity.amplitude, lin.velocity.amplitude, pt.response.velocity.phase, lin.velocity.phase,
              pt.cycles);
    }
}

// Paper conclusion 4, f_c = f_s = 0.18, A = 1: at high frequency the pressures are nearly
// sinusoidal and the velocity vanishes. With the piston held, each chamber integrates the valve
// flow: p1 = 0.5 + (K1/K2)(A/w)(1 - cos w t), so |p1 - p2| peaks at 4 (K1/K2) A / w, below
// f_s for w > 4 (K1/K2) A / f_s = 10.6: at w = 20 the piston never breaks away (v = 0 exactly)
// and |P1| / A = K1 / (K2 w).

void TestFrequencyResponse::frictionStopsVelocityAtHighFrequency()
{
    const Parameters p; // the stick-slip regime of docs/model.md section 6.7
    FrequencyResponseOptions fr;
    fr.omegaFrom = 0.2;
    fr.omegaTo = 20;
    fr.points = 3; // 0.2, 2, 20
    size_t lastDone = 0, lastTotal = 0;
    StudyOptions o;
    o.progress = [&](size_t done, size_t total) {
        lastDone = done;
        lastTotal = total;
    };
    const FrequencyResponse r = frequencyResponse(p, fr, o);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(r.points.size(), size_t(3));
    QCOMPARE(lastDone, size_t(3));
    QCOMPARE(lastTotal, size_t(3));
    const FrequencyPoint& low = r.points[0];
    const FrequencyPoint& mid = r.points[1];
    const FrequencyPoint& high = r.points[2];
    qInfo("|V/Z|: %.4f at w = 0.2, %.4f at w = 2, %.3g at w = 20; stuck %.3f, %.3f, %.3f",
          low.response.velocity.amplitude, mid.response.velocity.amplitude, high.response.velocity.amplitude,
          low.analysis.stuckFraction, mid.analysis.stuckFraction, high.analysis.stuckFraction);
    QVERIFY(low.steady && high.steady);
    // Slipping at about z sqrt(1 - f_c) = 0.906 z, held 11 % of the time, with a surge after each
    // breakaway: within 10 % of the quasi-static value.
    const double quasiStatic = std::sqrt(1 - p.coulomb);
    QVERIFY(std::abs(low.response.velocity.amplitude - quasiStatic) < 0.1 * quasiStatic);
    QVERIFY(mid.response.velocity.amplitude < low.response.velocity.amplitude);
    QCOMPARE(high.response.velocity.amplitude, 0.0);
    QCOMPARE(high.analysis.stuckFraction, 1.0);
    QVERIFY(high.response.velocity.amplitude < 0.01 * low.response.velocity.amplitude);
    const double expectedP1 = p.k1 / (p.k2 * 20);
    QVERIFY2(std::abs(high.response.pressure1.amplitude - expectedP1) < 0.05 * expectedP1,
             qPrintable(QString("|P1|/A = %1, expected %2").arg(high.response.pressure1.amplitude).arg(expectedP1)));
}

void TestFrequencyResponse::frequencyResponseRefuses_data()
{
    QTest::addColumn<double>("from");
    QTest::addColumn<double>("to");
    QTest::addColumn<double>("amplitude");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("zero frequency") << 0.0 << 1.0 << 1.0 << "omega-from";
    QTest::newRow("above the table") << 1.0 << 200.0 << 1.0 << "omega";
    QTest::newRow("no input") << 0.1 << 1.0 << 0.0 << "amplitude";
}

void TestFrequencyResponse::frequencyResponseRefuses()
{
    QFETCH(double, from);
    QFETCH(double, to);
    QFETCH(double, amplitude);
    QFETCH(QString, mentions);
    Parameters p;
    p.amplitude = amplitude;
    FrequencyResponseOptions fr;
    fr.omegaFrom = from;
    fr.omegaTo = to;
    fr.points = 4;
    const FrequencyResponse r = frequencyResponse(p, fr);
    QVERIFY(!r.error.empty());
    QVERIFY2(QString::fromStdString(r.error).contains(mentions), r.error.c_str());
    QVERIFY(r.points.empty());
}

// runScenario in slices (with progress) or through a sink gives the samples of one run, bit for bit.

void TestFrequencyResponse::frequencyLimitsRefuse_data()
{
    QTest::addColumn<double>("from");
    QTest::addColumn<double>("to");
    QTest::addColumn<int>("points");
    QTest::addColumn<int>("minCycles");
    QTest::addColumn<int>("maxCycles");
    QTest::addColumn<double>("tolerance");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("from 0") << 0.0 << 1.0 << 3 << 5 << 200 << 1e-3 << "omega-from 0";
    QTest::newRow("to above the table") << 1.0 << 200.0 << 3 << 5 << 200 << 1e-3 << "omega-to 200";
    QTest::newRow("reversed") << 2.0 << 1.0 << 3 << 5 << 200 << 1e-3 << "omega-to 1 must be above omega-from 2";
    QTest::newRow("reversed, one point") << 2.0 << 1.0 << 1 << 5 << 200 << 1e-3 << "omega-to 1";
    QTest::newRow("equal ends, 3 points")
        << 1.0 << 1.0 << 3 << 5 << 200 << 1e-3 << "omega-to 1 must be above omega-from 1 for more than one point";
    QTest::newRow("points 0") << 1.0 << 2.0 << 0 << 5 << 200 << 1e-3 << "points 0";
    QTest::newRow("points 10001") << 1.0 << 2.0 << 10001 << 5 << 200 << 1e-3 << "points 10001";
    QTest::newRow("min-cycles 1") << 1.0 << 2.0 << 3 << 1 << 200 << 1e-3 << "min-cycles 1";
    QTest::newRow("max below min") << 1.0 << 2.0 << 3 << 10 << 5 << 1e-3 << "max-cycles 5";
    QTest::newRow("tolerance 0") << 1.0 << 2.0 << 3 << 5 << 200 << 0.0 << "tolerance 0";
    QTest::newRow("tolerance 2") << 1.0 << 2.0 << 3 << 5 << 200 << 2.0 << "tolerance 2";
}

void TestFrequencyResponse::frequencyLimitsRefuse()
{
    QFETCH(double, from);
    QFETCH(double, to);
    QFETCH(int, points);
    QFETCH(int, minCycles);
    QFETCH(int, maxCycles);
    QFETCH(double, tolerance);
    QFETCH(QString, mentions);
    FrequencyResponseOptions fr;
    fr.omegaFrom = from;
    fr.omegaTo = to;
    fr.points = points;
    fr.minCycles = minCycles;
    fr.maxCycles = maxCycles;
    fr.steadyTolerance = tolerance;
    const std::string e = checkFrequencyLimits(fr);
    QVERIFY2(QString::fromStdString(e).startsWith(mentions.section(' ', 0, 0)), e.c_str());
    QVERIFY2(QString::fromStdString(e).contains(mentions), e.c_str());
    // The valid neighbour: one point at equal ends, and the defaults.
    fr = {};
    fr.omegaFrom = fr.omegaTo = 1;
    fr.points = 1;
    QCOMPARE(checkFrequencyLimits(fr), std::string());
    QCOMPARE(checkFrequencyLimits(FrequencyResponseOptions{}), std::string());
}

// Labels and file names of members; a member refused names itself.

void TestFrequencyResponse::frequencyTablePairsByGridIndex()
{
    FrequencyResponse fr;
    for (std::size_t i = 0; i < 3; ++i) {
        FrequencyPoint pt;
        pt.index = i;
        pt.omega = 0.1 * double(i + 1);
        pt.cycles = 5;
        pt.steady = true;
        pt.response.velocity = {1.0 + double(i), -0.5};
        fr.points.push_back(pt);
        ResponsePoint lin;
        lin.omega = pt.omega;
        lin.velocity = {10.0 + double(i), -0.25};
        lin.pressure1 = {i == 1 ? INFINITY : 0.5, 0.125};
        fr.linearPoints.push_back(lin);
    }
    fr.points.erase(fr.points.begin()); // a point that did not finish: the rows are 1 and 2
    const QStringList lines = QString::fromStdString(frequencyResponseCsv(fr)).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 3);
    QCOMPARE(lines[0], QStringLiteral("omega,cycles,steady,v_ratio,v_phase,y_ratio,y_phase,p1_ratio,p1_phase,p2_ratio,"
                                      "p2_phase,linear_v_ratio,linear_v_phase,linear_p1_ratio,linear_p1_phase,"
                                      "linear_p2_ratio,linear_p2_phase"));
    const QStringList row1 = lines[1].split(','), row2 = lines[2].split(',');
    QCOMPARE(row1.size(), 17);
    QCOMPARE(row1[0], QStringLiteral("0.2"));
    QCOMPARE(row1[11], QStringLiteral("11"));
    QCOMPARE(row1[13], QString());
    QCOMPARE(row1[14], QString());
    QCOMPARE(row2[11], QStringLiteral("12"));
    QCOMPARE(row2[13], QStringLiteral("0.5"));
}

// One unwrap rule: a step is brought into (-3 pi / 2, pi / 2]; a rise of more than pi / 2 is a lag.

void TestFrequencyResponse::unwrapTakesARiseAsALag()
{
    const double phases[] = {-0.1, -1.5, -1.5 + 0.9 * pi, -1.5 + 0.9 * pi + 0.4 * pi, 2.9, -2.9};
    std::vector<ResponsePoint> points;
    for (double p : phases) {
        ResponsePoint r;
        r.velocity.phase = p;
        points.push_back(r);
    }
    unwrapPhases(points);
    QCOMPARE(points[1].velocity.phase, -1.5);
    QVERIFY(std::abs(points[2].velocity.phase - (-1.5 - 1.1 * pi)) < 1e-12); // +0.9 pi taken as -1.1 pi
    QVERIFY(std::abs(points[3].velocity.phase - (-1.5 - 0.7 * pi)) < 1e-12); // +0.4 pi kept
    for (std::size_t k = 1; k < points.size(); ++k) {
        const double step = points[k].velocity.phase - points[k - 1].velocity.phase;
        QVERIFY2(step > -1.5 * pi && step <= 0.5 * pi, qPrintable(QString::number(step)));
        const double turns = (points[k].velocity.phase - phases[k]) / (2 * pi);
        QVERIFY(std::abs(turns - std::round(turns)) < 1e-12);
    }
}

QTEST_APPLESS_MAIN(TestFrequencyResponse)
#include "tst_frequency_response.moc"
