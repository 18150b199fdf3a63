// Parameter sweeps and the frequency response of the fundamental (model/study.hpp): each sweep
// run is bitwise a single run; a frequency point is the analysis of a single long run; at small
// amplitude without Coulomb friction the describing function is the linear response of
// linear.hpp; with friction the velocity vanishes at high frequency (paper conclusion 4).
#include "model_support.hpp"
#include "study.hpp"

#include <QtTest>

#include <cmath>
#include <numbers>
#include <thread>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

using hstest::sameBits;
using hstest::sameSample;

std::vector<Sample> singleRun(const Parameters& p, double duration, double outputStep)
{
    return hstest::runSamples(p, duration, outputStep);
}

// The sweep run equals a single run of its parameters, sample for sample, bit for bit.
void verifyEqualsSingleRun(const SweepRun& run)
{
    const auto single = singleRun(run.parameters, run.duration, run.outputStep);
    QCOMPARE(run.samples.size(), single.size());
    for (size_t i = 0; i < single.size(); ++i)
        QVERIFY2(sameSample(run.samples[i], single[i]), qPrintable(QString("sample %1 differs").arg(i)));
    const Analysis a = analyse(single, run.parameters);
    QVERIFY(sameBits(run.analysis.velocity.amplitude, a.velocity.amplitude));
    QVERIFY(sameBits(run.analysis.stuckFraction, a.stuckFraction));
}

// The stick-slip regime of MODEL.md over one and a half input periods.
Scenario baseScenario()
{
    Scenario s;
    s.name = "sweep base";
    s.cycles = 1.5;
    return s;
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

class TestStudy : public QObject {
    Q_OBJECT
private slots:
    void sweepEqualsSingleRuns_data();
    void sweepEqualsSingleRuns();
    void sweepRefusesBadValues_data();
    void sweepRefusesBadValues();
    void sweepCancel();
    void familyOfScenario();
    void pointEqualsLongRun_data();
    void pointEqualsLongRun();
    void describingFunctionIsLinearAtSmallAmplitude();
    void frictionStopsVelocityAtHighFrequency();
    void frequencyResponseRefuses_data();
    void frequencyResponseRefuses();
};

void TestStudy::sweepEqualsSingleRuns_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QList<double>>("values");
    QTest::newRow("mass (Fig. 7)") << "mass" << QList<double>{0.1, 0.5, 2.0};
    QTest::newRow("viscous (Fig. 9)") << "viscous" << QList<double>{0.0, 1.0, 5.0};
    // The duration (cycles) and the default output step both follow omega.
    QTest::newRow("omega") << "omega" << QList<double>{0.1, 0.4, 1.6};
}

void TestStudy::sweepEqualsSingleRuns()
{
    QFETCH(QString, key);
    QFETCH(QList<double>, values);
    const std::vector<double> v(values.begin(), values.end());
    std::vector<std::pair<size_t, size_t>> progress;
    const auto caller = std::this_thread::get_id();
    bool onCaller = true;
    StudyOptions o;
    o.progress = [&](size_t done, size_t total) {
        progress.emplace_back(done, total);
        onCaller = onCaller && std::this_thread::get_id() == caller;
    };
    const SweepResult r = runSweep(baseScenario(), key.toStdString(), v, o);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(!r.cancelled);
    QCOMPARE(r.runs.size(), v.size());
    for (size_t i = 0; i < v.size(); ++i) {
        const SweepRun& run = r.runs[i];
        QCOMPARE(run.index, i);
        QCOMPARE(getValue(run.parameters, *findParameter(key.toStdString())), v[i]);
        QCOMPARE(run.status, AdvanceStatus::Ok);
        QVERIFY(run.duration > 0);
        verifyEqualsSingleRun(run);
    }
    // Progress on the calling thread, counting up to (n, n).
    QVERIFY(onCaller);
    QVERIFY(!progress.empty());
    QCOMPARE(progress.back(), std::make_pair(v.size(), v.size()));
    for (size_t i = 1; i < progress.size(); ++i)
        QVERIFY(progress[i].first > progress[i - 1].first);
}

void TestStudy::sweepRefusesBadValues_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QList<double>>("values");
    QTest::addColumn<QStringList>("mentions");
    QTest::newRow("unknown key") << "massive" << QList<double>{1.0} << QStringList{"massive"};
    QTest::newRow("out of range") << "mass" << QList<double>{0.5, -1.0} << QStringList{"mass", "-1", "[0.01, 100]"};
    QTest::newRow("coulomb above stiction") << "coulomb" << QList<double>{0.1, 0.5}
                                            << QStringList{"coulomb = 0.5", "stiction must be >= coulomb"};
    QTest::newRow("no values") << "mass" << QList<double>{} << QStringList{"mass"};
}

// Refused before any run: no progress, no runs, a message naming the key and the value.
void TestStudy::sweepRefusesBadValues()
{
    QFETCH(QString, key);
    QFETCH(QList<double>, values);
    QFETCH(QStringList, mentions);
    const std::vector<double> v(values.begin(), values.end());
    int calls = 0;
    StudyOptions o;
    o.progress = [&](size_t, size_t) { ++calls; };
    const SweepResult r = runSweep(baseScenario(), key.toStdString(), v, o);
    QVERIFY(!r.error.empty());
    for (const QString& m : mentions)
        QVERIFY2(QString::fromStdString(r.error).contains(m), r.error.c_str());
    QVERIFY(r.runs.empty());
    QCOMPARE(calls, 0);
}

// A cancel before the start runs nothing; a cancel after the first run returns what finished.
void TestStudy::sweepCancel()
{
    const std::vector<double> masses{0.1, 0.2, 0.5, 1.0, 2.0, 5.0};
    std::atomic<bool> cancel{true};
    StudyOptions o;
    o.cancel = &cancel;
    SweepResult r = runSweep(baseScenario(), "mass", masses, o);
    QVERIFY(r.error.empty());
    QVERIFY(r.cancelled);
    QVERIFY(r.runs.empty());

    // One worker and runs of many chunks: the cancel set after the first run is seen by the second.
    Scenario longer = baseScenario();
    longer.cycles = 30;
    cancel = false;
    o.workers = 1;
    o.progress = [&](size_t done, size_t) {
        if (done >= 1)
            cancel = true;
    };
    r = runSweep(longer, "mass", masses, o);
    QVERIFY(r.cancelled);
    QVERIFY(!r.runs.empty());
    QVERIFY(r.runs.size() < masses.size());
    for (const SweepRun& run : r.runs) {
        QCOMPARE(run.parameters.mass, masses[run.index]);
        verifyEqualsSingleRun(run);
    }
}

void TestStudy::familyOfScenario()
{
    Scenario s = baseScenario();
    s.parameters.coulomb = 0;
    s.family.parameter = "stiction";
    s.family.values = {0.0, 0.3};
    const SweepResult r = runFamily(s);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(r.runs.size(), size_t(2));
    QCOMPARE(r.runs[1].parameters.stiction, 0.3);
    verifyEqualsSingleRun(r.runs[1]);
    // Without stiction the piston is (next to) never held; stiction 0.3 holds it at each reversal.
    QVERIFY(r.runs[0].analysis.stuckFraction < 0.01);
    QVERIFY(r.runs[1].analysis.stuckFraction > 0.05);
    QVERIFY(!runFamily(baseScenario()).error.empty());
}

void TestStudy::pointEqualsLongRun_data()
{
    QTest::addColumn<double>("omega");
    QTest::addColumn<bool>("friction");
    QTest::newRow("stick-slip, w = 0.5") << 0.5 << true;
    QTest::newRow("small signal, w = 1.2") << 1.2 << false;
}

// The point equals analyse() of one long run of the same parameters over the same window; the
// whole response at that single frequency gives the same point.
void TestStudy::pointEqualsLongRun()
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
void TestStudy::describingFunctionIsLinearAtSmallAmplitude()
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
                .arg(pt.omega / wh).arg(what).arg(df.amplitude).arg(df.phase).arg(ln.amplitude).arg(ln.phase);
        };
        // The steady criterion watches v and p1. What is left of the start transient rings at w_h
        // and enters y = int v dt w / w_h times more strongly than v: hence the wider band for y.
        const auto compare = [&](const char* what, const Gain& df, const Gain& ln, double tolerance) {
            QVERIFY2(std::abs(df.amplitude - ln.amplitude) < tolerance * ln.amplitude, qPrintable(report(what, df, ln)));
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
void TestStudy::frictionStopsVelocityAtHighFrequency()
{
    const Parameters p; // the stick-slip regime of MODEL.md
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
    qInfo("|V/Z|: %.4f at w = 0.2, %.4f at w = 2, %.3g at w = 20; stuck %.3f, %.3f, %.3f", low.response.velocity.amplitude,
          mid.response.velocity.amplitude, high.response.velocity.amplitude, low.analysis.stuckFraction,
          mid.analysis.stuckFraction, high.analysis.stuckFraction);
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

void TestStudy::frequencyResponseRefuses_data()
{
    QTest::addColumn<double>("from");
    QTest::addColumn<double>("to");
    QTest::addColumn<double>("amplitude");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("zero frequency") << 0.0 << 1.0 << 1.0 << "omega-from";
    QTest::newRow("above the table") << 1.0 << 200.0 << 1.0 << "omega";
    QTest::newRow("no input") << 0.1 << 1.0 << 0.0 << "amplitude";
}

void TestStudy::frequencyResponseRefuses()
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

QTEST_APPLESS_MAIN(TestStudy)
#include "tst_study.moc"
