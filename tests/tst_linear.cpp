// The linearised servo (model/linear.hpp) against results derived by hand.
//
// At mid-stroke with p1 = p2 = 0.5 and z = 0, the chambers (volume K2) and the load reduce to
// two states, d = p1 - p2 and v, and the sum p1 + p2 which the load does not see:
//   dd/dt = (K1/K2) (2 Kq z - (2 C_i + C_o) d - 2 v),   M dv/dt = d - B v - K y,
// with the flow gain Kq = dQ/dz = 1 for a critical valve at p = 0.5 (2 for an underlapped one
// inside its lap). Hence w_h^2 = k_h / M with k_h = 2 K1 / K2, the damping ratio
// zeta = (B / M + (K1/K2)(2 C_i + C_o)) / (2 w_h), and for a critical valve
// v/z = k_h / (M s^2 + B s + k_h) when there is no leakage: static gain 1 (v = z, no load).
#include "linear.hpp"

#include <QtTest>

#include <cmath>
#include <complex>
#include <numbers>

using namespace hs;

namespace {

// A critical-centre valve, no leakage, no viscous or spring load. The friction fields keep their
// defaults (0.18): the linearisation sets them aside.
Parameters smoothServo(double k1, double k2, double mass)
{
    Parameters p;
    p.k1 = k1;
    p.k2 = k2;
    p.mass = mass;
    p.underlap = 0;
    p.viscous = 0;
    p.spring = 0;
    p.leak_internal = p.leak_external = 0;
    return p;
}

double relativeError(double measured, double expected)
{
    return std::abs(measured - expected) / std::abs(expected);
}

} // namespace

class TestLinear : public QObject {
    Q_OBJECT
private slots:
    void naturalFrequencyMidStroke_data();
    void naturalFrequencyMidStroke();
    void naturalFrequencyOffCentre_data();
    void naturalFrequencyOffCentre();
    void jacobianEntries_data();
    void jacobianEntries();
    void dampingFromViscous_data();
    void dampingFromViscous();
    void dampingFromLeakage_data();
    void dampingFromLeakage();
    void staticGain_data();
    void staticGain();
    void secondOrderResponse();
    void refusedPoints_data();
    void refusedPoints();
    void grid();
    void spoolHeldIsTheSineAtItsPeak();
};

void TestLinear::naturalFrequencyMidStroke_data()
{
    QTest::addColumn<double>("k1");
    QTest::addColumn<double>("k2");
    QTest::addColumn<double>("mass");
    QTest::newRow("paper 70 bar") << 95.3 << 200.0 << 0.5;
    QTest::newRow("140 bar") << 47.6 << 200.0 << 0.5;
    QTest::newRow("210 bar, heavy") << 31.8 << 200.0 << 5.0;
    QTest::newRow("small volume, light") << 95.3 << 20.0 << 0.01;
    QTest::newRow("large volume") << 95.3 << 5000.0 << 2.0;
}

// w_h = sqrt(2 K1 / (K2 M)), undamped (critical valve, no leakage, no viscous friction).
void TestLinear::naturalFrequencyMidStroke()
{
    QFETCH(double, k1);
    QFETCH(double, k2);
    QFETCH(double, mass);
    const Linearisation lin = linearise(smoothServo(k1, k2, mass));
    QVERIFY2(lin.error.empty(), lin.error.c_str());
    QVERIFY(lin.oscillatory);
    const double wh = std::sqrt(2 * k1 / (k2 * mass));
    QVERIFY2(relativeError(lin.naturalFrequency, wh) < 1e-7,
             qPrintable(QString("w = %1, expected %2").arg(lin.naturalFrequency, 0, 'g', 15).arg(wh, 0, 'g', 15)));
    QVERIFY2(std::abs(lin.dampingRatio) < 1e-9, qPrintable(QString("zeta = %1").arg(lin.dampingRatio)));
    // The other two eigenvalues (the p1 + p2 mode and the position) are zero.
    QVERIFY(std::abs(lin.eigenvalues[0]) < 1e-9 * wh);
    QVERIFY(std::abs(lin.eigenvalues[1]) < 1e-9 * wh);
}

void TestLinear::naturalFrequencyOffCentre_data()
{
    QTest::addColumn<double>("y0");
    QTest::newRow("y = K2 / 2") << 100.0;
    QTest::newRow("y = -K2 / 4") << -50.0;
    QTest::newRow("y = 0.85 K2") << 170.0;
}

// w_h = sqrt((K1/M)(1/(K2 + y) + 1/(K2 - y))), both through y_initial and an explicit point.
void TestLinear::naturalFrequencyOffCentre()
{
    QFETCH(double, y0);
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.y_initial = y0;
    const double wh = std::sqrt(p.k1 / p.mass * (1 / (p.k2 + y0) + 1 / (p.k2 - y0)));
    const Linearisation fromInitial = linearise(p);
    QVERIFY2(fromInitial.error.empty(), fromInitial.error.c_str());
    QVERIFY(relativeError(fromInitial.naturalFrequency, wh) < 1e-7);

    OperatingPoint op;
    op.x = {0.5, 0.5, y0, 0.0};
    const Linearisation explicitPoint = linearise(smoothServo(95.3, 200.0, 0.5), op);
    QVERIFY2(explicitPoint.error.empty(), explicitPoint.error.c_str());
    QVERIFY(relativeError(explicitPoint.naturalFrequency, wh) < 1e-7);
    QVERIFY(std::abs(explicitPoint.dampingRatio) < 1e-9);
}

void TestLinear::jacobianEntries_data()
{
    QTest::addColumn<double>("underlap");
    QTest::addColumn<double>("viscous");
    QTest::addColumn<double>("spring");
    QTest::addColumn<double>("ci");
    QTest::addColumn<double>("co");
    QTest::newRow("critical") << 0.0 << 0.0 << 0.0 << 0.0 << 0.0;
    QTest::newRow("viscous and spring") << 0.0 << 0.3 << 0.2 << 0.0 << 0.0;
    QTest::newRow("leakage") << 0.0 << 0.0 << 0.0 << 0.02 << 0.01;
    QTest::newRow("underlap 0.1") << 0.1 << 0.0 << 0.0 << 0.0 << 0.0;
}

// The entries of A and B at mid-stroke, p = 0.5, z = 0, derived from the equations by hand:
//   dp1/dt = (K1/K2)(QA - C_i (p1 - p2) - C_o p1 - v), dp2/dt = (K1/K2)(-QB + C_i (p1 - p2) - C_o p2 + v)
//   with openings a = b = Y: dQA/dp1 = -2 Y, dQB/dp2 = 2 Y, dQA/dz = dQB/dz = 1 + [Y > 0]
//   dv/dt = (p1 - p2 - B v - K y) / M
void TestLinear::jacobianEntries()
{
    QFETCH(double, underlap);
    QFETCH(double, viscous);
    QFETCH(double, spring);
    QFETCH(double, ci);
    QFETCH(double, co);
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.underlap = underlap;
    p.viscous = viscous;
    p.spring = spring;
    p.leak_internal = ci;
    p.leak_external = co;
    const Linearisation lin = linearise(p);
    QVERIFY2(lin.error.empty(), lin.error.c_str());

    const double c = p.k1 / p.k2, m = p.mass;
    const double kq = underlap > 0 ? 2.0 : 1.0;
    // The external leakage C_o p = C_o / 2 flows at the point, so the volume terms K1 / (K2 +- y)
    // give dp/dy = +-(K1 / K2^2) C_o / 2.
    const Matrix4 a = {{
        {c * (-2 * underlap - ci - co), c * ci, c * co / 2 / p.k2, -c},
        {c * ci, c * (-2 * underlap - ci - co), -c * co / 2 / p.k2, c},
        {0, 0, 0, 1},
        {1 / m, -1 / m, -spring / m, -viscous / m},
    }};
    const StateVector b = {c * kq, -c * kq, 0, 0};
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j)
            QVERIFY2(
                std::abs(lin.a[i][j] - a[i][j]) < 1e-8 * std::max(1.0, std::abs(a[i][j])),
                qPrintable(
                    QString("A[%1][%2] = %3, expected %4").arg(i).arg(j).arg(lin.a[i][j], 0, 'g', 12).arg(a[i][j])));
        QVERIFY2(std::abs(lin.b[i] - b[i]) < 1e-8,
                 qPrintable(QString("B[%1] = %2, expected %3").arg(i).arg(lin.b[i], 0, 'g', 12).arg(b[i])));
    }
}

void TestLinear::dampingFromViscous_data()
{
    QTest::addColumn<double>("viscous");
    QTest::newRow("B = 0.001") << 0.001;
    QTest::newRow("B = 0.01") << 0.01;
    QTest::newRow("B = 0.1") << 0.1;
    QTest::newRow("B = 0.4") << 0.4;
}

// zeta = B / (2 sqrt(k_h M)), k_h = 2 K1 / K2 (exact for the two-state reduction while zeta < 1),
// and it grows with B.
void TestLinear::dampingFromViscous()
{
    QFETCH(double, viscous);
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.viscous = viscous;
    const Linearisation lin = linearise(p);
    QVERIFY2(lin.error.empty(), lin.error.c_str());
    const double kh = 2 * p.k1 / p.k2;
    const double expected = viscous / (2 * std::sqrt(kh * p.mass));
    QVERIFY2(relativeError(lin.dampingRatio, expected) < 1e-6,
             qPrintable(QString("zeta = %1, expected %2").arg(lin.dampingRatio, 0, 'g', 12).arg(expected, 0, 'g', 12)));
    Parameters more = p;
    more.viscous = 1.5 * viscous;
    QVERIFY(linearise(more).dampingRatio > lin.dampingRatio);
}

void TestLinear::dampingFromLeakage_data()
{
    QTest::addColumn<double>("ci");
    QTest::addColumn<double>("co");
    QTest::newRow("internal 0.001") << 0.001 << 0.0;
    QTest::newRow("internal 0.05") << 0.05 << 0.0;
    QTest::newRow("external 0.01") << 0.0 << 0.01;
    QTest::newRow("both") << 0.02 << 0.02;
}

// zeta = (K1/K2)(2 C_i + C_o) / (2 w_h), growing with the leakage. The external leakage also
// couples y in (dp/dy = +-(K1/K2^2) C_o / 2: at p = 0.5 the point is not an equilibrium): the
// characteristic polynomial becomes l^3 + a l^2 + w_h^2 l - (K1 C_o / (K2^2 M)) with
// a = (K1/K2)(2 C_i + C_o), whose slow real root r = C_o / (2 K2) takes its share of the trace:
// zeta = (a + r) / (2 w_h), to second order in r.
void TestLinear::dampingFromLeakage()
{
    QFETCH(double, ci);
    QFETCH(double, co);
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.leak_internal = ci;
    p.leak_external = co;
    const Linearisation lin = linearise(p);
    QVERIFY2(lin.error.empty(), lin.error.c_str());
    const double wh = std::sqrt(2 * p.k1 / (p.k2 * p.mass));
    const double drift = co / (2 * p.k2);
    const double expected = (p.k1 / p.k2 * (2 * ci + co) + drift) / (2 * wh);
    QVERIFY2(relativeError(lin.dampingRatio, expected) < 1e-5,
             qPrintable(QString("zeta = %1, expected %2").arg(lin.dampingRatio, 0, 'g', 12).arg(expected, 0, 'g', 12)));
    // The undamped natural frequency |lambda| stays sqrt(2 K1 / (K2 M)).
    QVERIFY(relativeError(lin.naturalFrequency, wh) < 1e-4);
    Parameters more = p;
    more.leak_internal = 2 * ci;
    more.leak_external = 2 * co;
    QVERIFY(linearise(more).dampingRatio > lin.dampingRatio);
}

void TestLinear::staticGain_data()
{
    QTest::addColumn<double>("underlap");
    QTest::addColumn<double>("viscous");
    QTest::addColumn<double>("gain");
    QTest::newRow("critical: v = z") << 0.0 << 0.0 << 1.0;
    QTest::newRow("critical with viscous load") << 0.0 << 0.5 << 1.0;
    QTest::newRow("underlap: both edges, gain 2") << 0.1 << 0.0 << 2.0;
}

// v / z at w -> 0 is the flow gain: with no leakage all of the flow moves the piston.
void TestLinear::staticGain()
{
    QFETCH(double, underlap);
    QFETCH(double, viscous);
    QFETCH(double, gain);
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.underlap = underlap;
    p.viscous = viscous;
    const Linearisation lin = linearise(p);
    QVERIFY2(lin.error.empty(), lin.error.c_str());
    // H_v = 1 - j w B / k_h + O(w^2): at w = 1e-8 w_h the lag term is below 1e-8.
    const double w = 1e-8 * std::sqrt(2 * p.k1 / (p.k2 * p.mass));
    const auto h = transferAt(lin, w);
    QVERIFY2(std::abs(h[V] - gain) < 1e-6 * gain,
             qPrintable(QString("H_v = %1 %2j, expected %3").arg(h[V].real(), 0, 'g', 12).arg(h[V].imag()).arg(gain)));
    // Displacement integrates the velocity: y/z = gain / (j w), a lag of 90 degrees.
    QVERIFY(std::abs(std::arg(h[Y]) + M_PI / 2) < 1e-4);
}

// H_v(jw) = k_h / (M (jw)^2 + B jw + k_h) for the critical valve without leakage, at and around
// the resonance; the phases of linearResponse() run continuously from 0 to -pi.
void TestLinear::secondOrderResponse()
{
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.viscous = 0.2;
    const Linearisation lin = linearise(p);
    QVERIFY2(lin.error.empty(), lin.error.c_str());
    const double kh = 2 * p.k1 / p.k2;
    const double wh = std::sqrt(kh / p.mass);
    const std::vector<double> omegas = frequencyGrid(0.01 * wh, 100 * wh, 41);
    const auto response = linearResponse(lin, omegas);
    QCOMPARE(response.size(), omegas.size());
    for (const ResponsePoint& r : response) {
        const std::complex<double> s(0.0, r.omega);
        const std::complex<double> expected = kh / (p.mass * s * s + p.viscous * s + kh);
        QVERIFY2(relativeError(r.velocity.amplitude, std::abs(expected)) < 1e-7,
                 qPrintable(QString("w = %1: |H| = %2, expected %3")
                                .arg(r.omega)
                                .arg(r.velocity.amplitude)
                                .arg(std::abs(expected))));
        QVERIFY(std::abs(r.velocity.phase - std::arg(expected)) < 1e-7);
        QVERIFY(r.velocity.phase <= 0 && r.velocity.phase >= -M_PI);
    }
    // The displacement lags a further 90 degrees and, unwrapped, ends below -pi.
    QVERIFY(response.back().displacement.phase < -M_PI);
    for (size_t i = 1; i < response.size(); ++i)
        QVERIFY(response[i].displacement.phase <= response[i - 1].displacement.phase + 1e-12);
}

void TestLinear::refusedPoints_data()
{
    QTest::addColumn<double>("z");
    QTest::addColumn<double>("p1");
    QTest::addColumn<double>("stiction");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("saturated spool") << 1.0 << 0.5 << 0.18 << "spool";
    QTest::newRow("open edge at supply pressure") << 0.2 << 1.0 << 0.18 << "singularity";
    QTest::newRow("stiction below coulomb") << 0.0 << 0.5 << 0.1 << "stiction";
}

void TestLinear::refusedPoints()
{
    QFETCH(double, z);
    QFETCH(double, p1);
    QFETCH(double, stiction);
    QFETCH(QString, mentions);
    Parameters p = smoothServo(95.3, 200.0, 0.5);
    p.stiction = stiction;
    OperatingPoint op;
    op.x = {p1, 0.5, 0.0, 0.0};
    op.spool = z;
    const Linearisation lin = linearise(p, op);
    QVERIFY(!lin.error.empty());
    QVERIFY2(QString::fromStdString(lin.error).contains(mentions), lin.error.c_str());
}

void TestLinear::grid()
{
    const auto w = frequencyGrid(0.1, 10.0, 5);
    QCOMPARE(w.size(), size_t(5));
    QCOMPARE(w.front(), 0.1);
    QCOMPARE(w.back(), 10.0);
    QVERIFY(std::abs(w[2] - 1.0) < 1e-14);
    const auto lin = frequencyGrid(1.0, 3.0, 3, false);
    QVERIFY(std::abs(lin[1] - 2.0) < 1e-15);
    QCOMPARE(frequencyGrid(2.0, 5.0, 1).size(), size_t(1));
}

// evaluateAtSpool(z) is what the former sine of amplitude z read at t = pi / 2 (w = 1) gave, bit
// for bit: the linearisation did not move.
void TestLinear::spoolHeldIsTheSineAtItsPeak()
{
    for (double z : {-0.9, -0.3, 0.0, 1e-6, 0.25, 0.7}) {
        Parameters p;
        p.underlap = 0.05;
        p.coulomb = p.stiction = 0.0;
        const ServoModel held(p);
        Parameters sine = p;
        sine.input = InputKind::Sine;
        sine.amplitude = z;
        sine.omega = 1.0;
        const ServoModel trick(sine);
        const StateVector x{0.6, 0.4, 3.0, 0.01};
        const Mode mode{Motion::SlipForward, false, false};
        const StateVector a = held.evaluateAtSpool(mode, z, x).dxdt;
        const StateVector b = trick.evaluate(mode, std::numbers::pi / 2, x).dxdt;
        for (int i = 0; i < kStateCount; ++i)
            QCOMPARE(a[i], b[i]);
    }
}

QTEST_APPLESS_MAIN(TestLinear)
#include "tst_linear.moc"
