// The analytic results of docs/model.md section 6, each against a value derived by hand (never from an
// earlier run): no-load velocity, hydraulic natural frequency, Coulomb decay with blocked ports,
// and the valve flow equations at points where they can be evaluated exactly.
#include "model_support.hpp"
#include "servo_model.hpp"
#include "simulator.hpp"

#include <QtTest>

#include <cmath>
#include <numbers>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

// A frictionless, leak-free, critical-centre system with blocked ports (A = 0, Y = 0).
Parameters blockedPorts(double k1, double k2, double mass, double y0, double dp)
{
    Parameters p;
    p.k1 = k1;
    p.k2 = k2;
    p.mass = mass;
    p.coulomb = p.stiction = 0;
    p.amplitude = 0;
    p.underlap = 0;
    p.y_initial = y0;
    p.p1_initial = 0.5 + dp;
    p.p2_initial = 0.5 - dp;
    return p;
}

std::vector<Sample> run(const Parameters& p, double duration, double outputStep)
{
    return hstest::runSamples(p, duration, outputStep);
}

// Times at which v changes sign from + to - (linear interpolation between samples).
std::vector<double> downCrossings(const std::vector<Sample>& s)
{
    std::vector<double> t;
    for (size_t i = 1; i < s.size(); ++i)
        if (s[i - 1].v > 0 && s[i].v <= 0)
            t.push_back(s[i - 1].t + (s[i].t - s[i - 1].t) * s[i - 1].v / (s[i - 1].v - s[i].v));
    return t;
}

} // namespace

class TestPhysics : public QObject {
    Q_OBJECT
private slots:
    void valveFlows_data();
    void valveFlows();
    void noLoadVelocity_data();
    void noLoadVelocity();
    void hydraulicNaturalFrequency_data();
    void hydraulicNaturalFrequency();
    void coulombDecay_data();
    void coulombDecay();
    void volumeConservationWhileStuck();
};

// Paper eq. 4 at hand-computed points: z = 0.5, Y = 0, p1 = 0.5, p2 = 0.5 gives
// Q1 = 0.5 sqrt(2 * 0.5) = 0.5 and Q4 = 0.5; reverse flow when p1 > 1.
void TestPhysics::valveFlows_data()
{
    QTest::addColumn<double>("underlap");
    QTest::addColumn<double>("z");
    QTest::addColumn<double>("p1");
    QTest::addColumn<double>("p2");
    QTest::addColumn<double>("qa");
    QTest::addColumn<double>("qb");
    QTest::newRow("critical, half open, balanced") << 0.0 << 0.5 << 0.5 << 0.5 << 0.5 << 0.5;
    // a = 0.3, b = 0: Q1 = 0.3 sqrt(2 * 0.68) ; Q4 = 0.3 sqrt(2 * 0.32)
    QTest::newRow("critical, loaded") << 0.0 << 0.3 << 0.32 << 0.32 << 0.3 * std::sqrt(1.36) << 0.3 * std::sqrt(0.64);
    // p1 = 1.5 above supply: Q1 = 0.3 * -sqrt(2 * 0.5) = -0.3 (flow back into the supply line)
    QTest::newRow("above supply") << 0.0 << 0.3 << 1.5 << 0.5 << -0.3 << 0.3;
    // Underlap 0.1, z = 0: a = b = 0.1; QA = 0.1 (sqrt(2 * 0.5) - sqrt(2 * 0.5)) = 0
    QTest::newRow("underlap, centred") << 0.1 << 0.0 << 0.5 << 0.5 << 0.0 << 0.0;
    // Underlap 0.1, z = 0.05: a = 0.15, b = 0.05: QA = 0.15 - 0.05 = 0.1 at p = 0.5
    QTest::newRow("underlap, offset") << 0.1 << 0.05 << 0.5 << 0.5 << 0.1 << 0.1;
    // Overlap -0.1, z = 0.05: both closed
    QTest::newRow("overlap dead band") << -0.1 << 0.05 << 0.5 << 0.5 << 0.0 << 0.0;
    // Cavitated chamber: p1 = 0, a = 0, b = 0.2: Q2 = 0.2 * sqrt(0) = 0; guard against NaN
    QTest::newRow("empty chamber") << 0.0 << -0.2 << 0.0 << 1.0 << 0.0 << -0.0;
}

void TestPhysics::valveFlows()
{
    QFETCH(double, underlap);
    QFETCH(double, z);
    QFETCH(double, p1);
    QFETCH(double, p2);
    QFETCH(double, qa);
    QFETCH(double, qb);
    Parameters p;
    p.underlap = underlap;
    p.amplitude = z;
    p.omega = 1.0;
    ServoModel m(p);
    // sin(w t) = 1 at t = pi / 2: u = A.
    const Evaluation e = m.evaluate(Mode{Motion::Stuck}, pi / 2, {p1, p2, 0.0, 0.0});
    QCOMPARE_LE(std::abs(e.spool - z), 1e-15);
    QCOMPARE_LE(std::abs(e.qa - qa), 1e-12);
    QCOMPARE_LE(std::abs(e.qb - qb), 1e-12);
}

// docs/model.md (6.1), (6.2): v -> z with no load, v -> z sqrt(1 - f_c) slipping against Coulomb
// friction.
// Quasi-static derivation: QA = QB = v and p1 + p2 = 1 (symmetric flows), p1 - p2 = f_c,
// hence v = z sqrt(2 (1 - p1)) = z sqrt(1 - f_c).
void TestPhysics::noLoadVelocity_data()
{
    QTest::addColumn<double>("coulomb");
    QTest::newRow("no friction") << 0.0;
    QTest::newRow("f_c = 0.18") << 0.18;
    QTest::newRow("f_c = 0.5") << 0.5;
}

void TestPhysics::noLoadVelocity()
{
    QFETCH(double, coulomb);
    Parameters p;
    p.mass = 0.01;
    p.coulomb = p.stiction = coulomb;
    p.amplitude = 0.8;
    // Slow against the pressure lag (of order K2 / K1 = 0.2 time units): w tau ~ 2e-3. The half
    // period sweeps 2 A / w = 160 of the stroke, from y = -190 near the lower stop.
    p.omega = 0.01;
    p.k1 = 1000;
    p.k2 = 200;
    p.stroke = 0.99;
    p.y_initial = -190;
    const double period = 2 * pi / p.omega;
    const auto s = run(p, 0.5 * period, period / 2000);
    int checked = 0;
    for (const Sample& x : s) {
        if (x.spool < 0.9 * p.amplitude)
            continue; // near the crest, where the lag error (w tau cot(w t)) is smallest
        const double expected = x.spool * std::sqrt(1.0 - coulomb);
        QVERIFY2(std::abs(x.v - expected) < 2e-3 * expected,
                 qPrintable(QString("t=%1 z=%2 v=%3 expected %4").arg(x.t).arg(x.spool).arg(x.v).arg(expected)));
        ++checked;
    }
    QVERIFY(checked > 200);
}

// docs/model.md (6.4): blocked ports oscillate at w_h = sqrt((K1 / M) (1/(K2 + y0) + 1/(K2 - y0))).
void TestPhysics::hydraulicNaturalFrequency_data()
{
    QTest::addColumn<double>("k1");
    QTest::addColumn<double>("k2");
    QTest::addColumn<double>("mass");
    QTest::addColumn<double>("y0");
    QTest::newRow("paper 70 bar, mid-stroke") << 95.3 << 200.0 << 0.5 << 0.0;
    QTest::newRow("210 bar, heavy") << 31.8 << 200.0 << 5.0 << 0.0;
    QTest::newRow("small volume, light") << 95.3 << 20.0 << 0.01 << 0.0;
    QTest::newRow("off centre y0 = K2/2") << 95.3 << 200.0 << 0.5 << 100.0;
}

void TestPhysics::hydraulicNaturalFrequency()
{
    QFETCH(double, k1);
    QFETCH(double, k2);
    QFETCH(double, mass);
    QFETCH(double, y0);
    const Parameters p = blockedPorts(k1, k2, mass, y0, 1e-5);
    const double wh = std::sqrt(k1 / mass * (1 / (k2 + y0) + 1 / (k2 - y0)));
    const double period = 2 * pi / wh;
    const auto s = run(p, 20.5 * period, period / 400);
    const auto t = downCrossings(s);
    QVERIFY(t.size() >= 15);
    const double measured = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    QVERIFY2(std::abs(measured - period) < 1e-4 * period,
             qPrintable(QString("period %1, expected %2").arg(measured).arg(period)));
    // No friction, no leakage, blocked ports: a conservative oscillation keeps its amplitude.
    double first = 0, lastPeak = 0;
    for (const Sample& x : s) {
        if (x.t < period)
            first = std::max(first, std::abs(x.v));
        if (x.t > 19 * period)
            lastPeak = std::max(lastPeak, std::abs(x.v));
    }
    QVERIFY(std::abs(lastPeak - first) < 1e-3 * first);
}

// docs/model.md (6.5), (6.6): with blocked ports and Coulomb friction, displacement peaks fall by
// 4 f_c / k_h per cycle and the motion stops inside |k_h (y - y_eq)| <= f_s,
// k_h = K1 (1/(K2+y) + 1/(K2-y)).
void TestPhysics::coulombDecay_data()
{
    QTest::addColumn<double>("coulomb");
    QTest::addColumn<double>("stiction");
    QTest::newRow("f_s = f_c") << 1e-3 << 1e-3;
    QTest::newRow("f_s = 2 f_c") << 1e-3 << 2e-3;
}

void TestPhysics::coulombDecay()
{
    QFETCH(double, coulomb);
    QFETCH(double, stiction);
    const double dp = 0.01; // p1 - p2 = 0.02 at start: well past breakaway
    Parameters p = blockedPorts(95.3, 200.0, 0.5, 0.0, dp);
    p.coulomb = coulomb;
    p.stiction = stiction;
    const double kh = 2 * p.k1 / p.k2;
    const double yEq = 2 * dp / kh; // where p1 - p2 = 0 (linearised chambers)
    const double wh = std::sqrt(kh / p.mass);
    const double period = 2 * pi / wh;
    const auto s = run(p, 12 * period, period / 2000);

    // Displacement maxima: at v crossing zero downwards.
    std::vector<double> peaks;
    for (size_t i = 1; i + 1 < s.size(); ++i)
        if (s[i].y > s[i - 1].y && s[i].y >= s[i + 1].y && s[i].y > yEq)
            peaks.push_back(s[i].y);
    QVERIFY(peaks.size() >= 2);
    const double decrement = 4 * coulomb / kh;
    for (size_t i = 1; i < peaks.size(); ++i) {
        const double fall = peaks[i - 1] - peaks[i];
        QVERIFY2(std::abs(fall - decrement) < 0.02 * decrement,
                 qPrintable(QString("peak %1 fell by %2, expected %3").arg(i).arg(fall).arg(decrement)));
    }
    // At rest in the end, inside the stiction band around the equilibrium.
    const Sample& end = s.back();
    QVERIFY(end.stuck());
    QCOMPARE(end.v, 0.0);
    QVERIFY2(std::abs(kh * (end.y - yEq)) <= stiction * 1.01,
             qPrintable(QString("k_h |y - y_eq| = %1 > f_s = %2").arg(std::abs(kh * (end.y - yEq))).arg(stiction)));
    // The same as a force: the driving force left is within stiction.
    QVERIFY(std::abs(end.drivingForce) <= stiction * (1 + 1e-9));
}

// Continuity with v = 0: while stuck with blocked ports and no leakage, no oil moves, so both
// pressures stay constant; with external leakage C_o they decay as exp(-K1 C_o t / K2).
void TestPhysics::volumeConservationWhileStuck()
{
    Parameters p = blockedPorts(95.3, 200.0, 0.5, 0.0, 0.0);
    p.coulomb = 0.1;
    p.stiction = 0.2;
    p.leak_external = 0.01;
    const auto s = run(p, 100.0, 0.5);
    for (const Sample& x : s) {
        QVERIFY(x.stuck());
        const double expected = 0.5 * std::exp(-p.k1 * p.leak_external * x.t / p.k2);
        QVERIFY2(std::abs(x.p1 - expected) < 1e-7,
                 qPrintable(QString("t=%1 p1=%2 expected %3").arg(x.t).arg(x.p1).arg(expected)));
        QCOMPARE(x.p1, x.p2);
    }
}

QTEST_APPLESS_MAIN(TestPhysics)
#include "tst_physics.moc"
