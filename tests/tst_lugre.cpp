// LuGre friction (friction_model = lugre, docs/friction.md), checked against results that do not
// come from the program: the steady state of the bristle equation worked out by hand (z* =
// g(v) sgn(v) / sigma0, F_f = g(v) sgn(v), with g written out here), presliding under a constant
// small force (the rest position from the bristle and oil balance solved here by bisection, and
// ~F / sigma0), the limit sigma0 -> infinity (the hybrid Stribeck run, by a convergence study), no
// stick mode and no breakaway, the key ranges and the end stops; and the accuracy at the default
// tolerances against a tight run.
#include "friction.hpp"
#include "parameters.hpp"
#include "servo_model.hpp"
#include "simulator.hpp"

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace hs;

Q_DECLARE_METATYPE(hs::Parameters)

namespace {

// g(v) = f_c + (f_s - f_c) exp(-(v / v_s)^2), written out from the issue.
double gOfIssue(double fc, double fs, double vs, double v)
{
    return fc + (fs - fc) * std::exp(-(v / vs) * (v / vs));
}

// The stribeck preset's system with LuGre at sigma0, sigma1 = 2 sqrt(sigma0 M) (critical).
Parameters lugreSystem(double sigma0)
{
    Parameters p;
    p.amplitude = 0.2;
    p.coulomb = 0.1;
    p.stiction = 0.2;
    p.stribeck_velocity = 0.05;
    p.friction_model = FrictionModel::LuGre;
    p.lugre_stiffness = sigma0;
    p.lugre_damping = 2 * std::sqrt(sigma0 * p.mass);
    return p;
}

std::vector<Sample> run(const Parameters& p, double duration, Simulator** keep = nullptr)
{
    static std::unique_ptr<Simulator> last;
    last = std::make_unique<Simulator>(p);
    std::vector<Sample> s;
    const AdvanceResult r = last->runTo(duration, s);
    if (r.status != AdvanceStatus::Ok)
        qFatal("simulation failed: %s", r.message.c_str());
    if (keep)
        *keep = last.get();
    return s;
}

} // namespace

class TestLuGre : public QObject {
    Q_OBJECT
private slots:
    void steadyStateIsTheFixedPoint_data();
    void steadyStateIsTheFixedPoint();
    void presliding_data();
    void presliding();
    void largeStiffnessApproachesStribeck();
    void noStickModeNoBreakaway();
    void keysAreValidated();
    void endStopsStillHold();
    void coulombKeepsItsSteps();
    void sampleStateIsTheIntegrators();
    void accurateAtDefaultTolerances_data();
    void accurateAtDefaultTolerances();
};

void TestLuGre::steadyStateIsTheFixedPoint_data()
{
    QTest::addColumn<double>("sigma0");
    QTest::addColumn<double>("v");
    for (double s0 : {10.0, 1e3, 1e4})
        for (double v : {-2.0, -0.05, -0.01, 0.003, 0.05, 0.3})
            QTest::addRow("sigma0 %g, v %g", s0, v) << s0 << v;
}

// At constant velocity v the bristle rate vanishes at z* = g(v) sgn(v) / sigma0, there F_f =
// g(v) sgn(v) (dz/dt = 0, so the damping term drops out), and the fixed point attracts: dz/dt
// has the sign of z* - z on both sides.
void TestLuGre::steadyStateIsTheFixedPoint()
{
    QFETCH(double, sigma0);
    QFETCH(double, v);
    Parameters p = lugreSystem(sigma0);
    const ServoModel model(p);
    const double g = gOfIssue(p.coulomb, p.stiction, p.stribeck_velocity, v);
    const double zStar = g * (v > 0 ? 1 : -1) / sigma0;
    const Mode mode{v > 0 ? Motion::SlipForward : Motion::SlipBackward, false, false};
    const StateVector x{0.6, 0.4, 0.0, v, zStar};
    const Evaluation e = model.evaluate(mode, 1.0, x);
    QVERIFY2(std::abs(e.dxdt[Z]) <= 1e-12 * std::abs(v), qPrintable(QString::number(e.dxdt[Z])));
    QVERIFY(std::abs(e.friction - g * (v > 0 ? 1 : -1)) <= 1e-12);
    for (double k : {0.5, 1.5}) {
        StateVector off = x;
        off[Z] = k * zStar;
        const double rate = model.evaluate(mode, 1.0, off).dxdt[Z];
        QVERIFY(rate * (zStar - off[Z]) > 0);
    }
    // And integrated at that velocity (z' = v - sigma0 |v| z / g: linear in z, solved by hand),
    // z(t) = z* + (z(0) - z*) exp(-sigma0 |v| t / g): the friction after 20 time constants is
    // g sgn(v) to 1e-8 of g.
    const double tau = g / (sigma0 * std::abs(v));
    const double z20 = zStar * (1 - std::exp(-20.0));
    StateVector at = x;
    at[Z] = z20;
    QVERIFY(std::abs(model.evaluate(mode, 20 * tau, at).friction - g * (v > 0 ? 1 : -1)) <
            1e-8 * g * (1 + p.lugre_damping * sigma0));
}

void TestLuGre::presliding_data()
{
    QTest::addColumn<double>("sigma0");
    QTest::addColumn<double>("force");
    QTest::newRow("sigma0 1000, F = 0.02") << 1e3 << 0.02;
    QTest::newRow("sigma0 1000, F = -0.05") << 1e3 << -0.05;
    QTest::newRow("sigma0 100, F = 0.03") << 100.0 << 0.03;
}

// The valve closed (A = 0, critical lap, no leakage) and a pressure difference F below f_s = 0.2:
// the load creeps to rest at a presliding displacement ~ F / sigma0. Worked out here: along a
// forward creep dz/dy = 1 - sigma0 z / g with g ~ f_s (v << v_s), so z(y) = (f_s / sigma0)
// (1 - exp(-sigma0 y / f_s)); the trapped oil takes k_oil = K1 / (K2 + y) + K1 / (K2 - y) of the
// force back as y grows; at rest F - k_oil y = sigma0 z(y), solved by bisection.
void TestLuGre::presliding()
{
    QFETCH(double, sigma0);
    QFETCH(double, force);
    Parameters p = lugreSystem(sigma0);
    p.amplitude = 0;
    p.p1_initial = 0.5 + force / 2;
    p.p2_initial = 0.5 - force / 2;
    const std::vector<Sample> s = run(p, 40.0);
    const double y = s.back().y;
    const double fs = p.stiction, a = std::abs(force);
    double lo = 0, hi = a / sigma0 * 10;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double koil = p.k1 / (p.k2 + mid) + p.k1 / (p.k2 - mid);
        const double balance = a - koil * mid - fs * (1 - std::exp(-sigma0 * mid / fs));
        (balance > 0 ? lo : hi) = mid;
    }
    const double expected = std::copysign(lo, force);
    qInfo("sigma0 %g, F %g: rest at y = %.6g, worked out %.6g, F / sigma0 = %.6g", sigma0, force, y, expected,
          force / sigma0);
    QVERIFY2(std::abs(y - expected) <= 0.005 * std::abs(expected), qPrintable(QString::number(y)));
    // F / sigma0 to first order in F / f_s: -ln(1 - F / f_s) f_s / F is 1.15 at F / f_s = 0.25.
    QVERIFY(std::abs(y - force / sigma0) <= 0.2 * std::abs(force / sigma0));
    // At rest: v ~ 0 and the friction carries the remaining force (no breakaway, no stick mode).
    QVERIFY(std::abs(s.back().v) < 1e-6);
    QVERIFY(std::abs(s.back().friction - s.back().drivingForce) < 1e-6);
}

// As sigma0 grows the bristles stiffen and LuGre approaches the hybrid Stribeck run (exact stick,
// breakaway at f_s) on the stribeck preset's system over two cycles. Observed RMS distances of y
// (amplitude 1.8): 0.153, 0.118, 0.029 at sigma0 = 100, 1000, 10000.
void TestLuGre::largeStiffnessApproachesStribeck()
{
    Parameters stribeck = lugreSystem(1.0);
    stribeck.friction_model = FrictionModel::Stribeck;
    const double duration = 2 * 2 * std::numbers::pi / stribeck.omega;
    const std::vector<Sample> ref = run(stribeck, duration);
    double previous = 1e300;
    for (double s0 : {1e2, 1e3, 1e4}) {
        const std::vector<Sample> s = run(lugreSystem(s0), duration);
        QCOMPARE(s.size(), ref.size());
        double sum = 0;
        for (std::size_t i = 0; i < s.size(); ++i)
            sum += (s[i].y - ref[i].y) * (s[i].y - ref[i].y);
        const double rms = std::sqrt(sum / static_cast<double>(s.size()));
        qInfo("sigma0 %g: RMS |y_lugre - y_stribeck| = %.4g", s0, rms);
        QVERIFY2(rms < previous, qPrintable(QString::number(rms)));
        previous = rms;
    }
    QVERIFY2(previous < 0.05, qPrintable(QString::number(previous)));
}

// LuGre is smooth: the load is never "stuck" and there is no breakaway event (reversals only).
void TestLuGre::noStickModeNoBreakaway()
{
    Simulator* sim = nullptr;
    const std::vector<Sample> s = run(lugreSystem(1e3), 2 * 2 * std::numbers::pi / 0.2, &sim);
    QVERIFY(std::none_of(s.begin(), s.end(), [](const Sample& x) { return x.motion == Motion::Stuck; }));
    QCOMPARE(sim->counters().eventCount(EventKind::Breakaway), std::uint64_t{0});
    QCOMPARE(sim->counters().eventCount(EventKind::Stick), std::uint64_t{0});
    QVERIFY(sim->counters().eventCount(EventKind::Reversal) > 0);
    // The characteristic drawn is the steady state g(v) sgn(v), with no stick band.
    const Parameters p = lugreSystem(1e3);
    const FrictionCharacteristic c = frictionCharacteristic(p, -1, 1, StateVector{0.5, 0.5, 0, 0, 0});
    QVERIFY(c.stick.empty());
    for (const auto& pt : c.forward)
        QVERIFY(std::abs(pt[1] - gOfIssue(0.1, 0.2, 0.05, pt[0])) < 1e-15);
    for (const auto& pt : c.backward)
        QVERIFY(std::abs(pt[1] + gOfIssue(0.1, 0.2, 0.05, pt[0])) < 1e-15);
}

void TestLuGre::keysAreValidated()
{
    Parameters p = lugreSystem(1e3);
    QVERIFY(validate(p).empty());
    const std::string s0 = setFromText(p, "lugre_stiffness", "0");
    QVERIFY2(s0.find("lugre_stiffness") != std::string::npos && s0.find("[1, 10000]") != std::string::npos, s0.c_str());
    const std::string s1 = setFromText(p, "lugre_damping", "500");
    QVERIFY2(s1.find("lugre_damping") != std::string::npos && s1.find("[0, 200]") != std::string::npos, s1.c_str());
    p.coulomb = 0;
    const auto problems = validate(p);
    QVERIFY(std::any_of(problems.begin(), problems.end(),
                        [](const std::string& m) { return m.find("lugre needs coulomb > 0") != std::string::npos; }));
    p.friction_model = FrictionModel::Stribeck;
    QVERIFY(validate(p).empty());
    QVERIFY(setFromText(p, "friction_model", "lugre").empty());
    QCOMPARE(p.friction_model, FrictionModel::LuGre);
}

// A large sine drives the piston into its stops with LuGre too: held there (v = 0, the stop takes
// the force), released again, and never past them.
void TestLuGre::endStopsStillHold()
{
    Parameters p = lugreSystem(1e3);
    p.amplitude = 1.0;
    p.k2 = 20;
    p.omega = 0.05;
    Simulator* sim = nullptr;
    const std::vector<Sample> s = run(p, 2 * 2 * std::numbers::pi / p.omega, &sim);
    const double yStop = p.stroke * p.k2;
    QVERIFY(std::all_of(s.begin(), s.end(), [&](const Sample& x) { return std::abs(x.y) <= yStop; }));
    QVERIFY(sim->counters().eventCount(EventKind::StopHit) > 0);
    QVERIFY(sim->counters().eventCount(EventKind::StopRelease) > 0);
    for (const Sample& x : s)
        if (x.atStop())
            QCOMPARE(x.v, 0.0);
}

// Coulomb runs keep DOPRI5 and their step counts (the fifth state entry z stays 0 with dz/dt = 0,
// so the error norm, a max over the entries, is unchanged): the stribeck preset's system with
// coulomb over 50 cycles, 344 accepted steps per cycle as measured before LuGre (docs/friction.md).
void TestLuGre::coulombKeepsItsSteps()
{
    Parameters p;
    p.amplitude = 0.2;
    p.coulomb = 0.1;
    p.stiction = 0.2;
    Simulator* sim = nullptr;
    const std::vector<Sample> s = run(p, 50 * 2 * std::numbers::pi / p.omega, &sim);
    const double perCycle = static_cast<double>(sim->counters().acceptedSteps) / 50;
    QVERIFY2(std::abs(perCycle - 344) < 1, qPrintable(QString::number(perCycle)));
    QVERIFY(std::all_of(s.begin(), s.end(), [](const Sample& x) { return std::isfinite(x.y); }));
}

void TestLuGre::accurateAtDefaultTolerances_data()
{
    QTest::addColumn<Parameters>("p");
    QTest::addColumn<double>("duration");
    Parameters preset = lugreSystem(1e3); // the lugre preset (sigma1 = 45)
    preset.lugre_damping = 45;
    const double cycle = 2 * std::numbers::pi / preset.omega;
    QTest::newRow("lugre preset, sine") << preset << 2 * cycle;
    Parameters stiff = lugreSystem(1e4);
    QTest::newRow("sigma0 1e4, sine") << stiff << 2 * cycle;
    Parameters dither = preset;
    dither.dither_amplitude = 0.05;
    dither.dither_omega = 5;
    QTest::newRow("sine with dither") << dither << 2 * cycle;
    Parameters step = preset;
    step.input = InputKind::Step;
    step.step = 2;
    QTest::newRow("step with feedback") << step << 40.0;
    Parameters stepDither = step;
    stepDither.dither_amplitude = 0.2;
    stepDither.dither_omega = 2;
    QTest::newRow("step with feedback and dither") << stepDither << 40.0;
}

// Every LuGre run within 1e-6 of its range of a tight run (rtol 1e-12, atol 1e-14, the table's
// lower bounds) at the default tolerances (rtol 1e-8, atol 1e-10), signal by signal (y, v, p1, p2)
// at the common output times: measured 6e-9 to 1.1e-7. The tight runs are not only the method's
// own: an explicit DOPRI5 run at rtol 1e-12 (by hand, with the stiff switch off) matched the
// sine, sigma0 1e4 and dither ones to 1e-9 of range. With Boost's own Rosenbrock table
// (stiff_stepper.hpp) every run with a time-dependent input was off by 1.6e-5 to 1.4e-4 of range
// (first order in time); the step input without dither was the same bit for bit.
void TestLuGre::accurateAtDefaultTolerances()
{
    QFETCH(Parameters, p);
    QFETCH(double, duration);
    Parameters tight = p;
    tight.rtol = 1e-12;
    tight.atol = 1e-14;
    Simulator* sim = nullptr;
    const std::vector<Sample> s = run(p, duration, &sim);
    const std::uint64_t steps = sim->counters().acceptedSteps;
    const std::vector<Sample> ref = run(tight, duration, &sim);
    const std::uint64_t tightSteps = sim->counters().acceptedSteps;
    QCOMPARE(s.size(), ref.size());
    qInfo("accepted steps %llu at the default tolerances, %llu at the tight ones",
          static_cast<unsigned long long>(steps), static_cast<unsigned long long>(tightSteps));
    struct Signal {
        const char* name;
        double Sample::*field;
        bool checked;
    };
    // The friction force is shown, not checked: sigma0 z + sigma1 dz/dt carries the bristle state
    // with a gain of about sigma0 + sigma1 sigma0 |v| / g(v) (~2e5 on the preset), so its error at
    // the default atol 1e-10 on z is a few 1e-6 of its range, with either table.
    QString failed;
    for (const Signal& signal :
         {Signal{"y", &Sample::y, true}, Signal{"v", &Sample::v, true}, Signal{"p1", &Sample::p1, true},
          Signal{"p2", &Sample::p2, true}, Signal{"friction", &Sample::friction, false}}) {
        double lo = 1e300, hi = -1e300, diff = 0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            QCOMPARE(s[i].t, ref[i].t);
            lo = std::min(lo, ref[i].*signal.field);
            hi = std::max(hi, ref[i].*signal.field);
            diff = std::max(diff, std::abs(s[i].*signal.field - ref[i].*signal.field));
        }
        const double relative = diff / (hi - lo);
        qInfo("%s: max |diff| %.3g, range %.4g: %.3g of range%s", signal.name, diff, hi - lo, relative,
              signal.checked ? "" : " (not checked)");
        if (signal.checked && !(relative <= 1e-6))
            failed += QStringLiteral(" %1 (%2)").arg(signal.name).arg(relative, 0, 'g', 3);
    }
    QVERIFY2(failed.isEmpty(), qPrintable(failed));
}

// Sample::state() is the integrator's state at the sample's time in every entry the sample holds:
// p1, p2, y, v and the ideal spool's x_s = w_s = 0, exactly, at the end of several advances.
// LuGre's bristle z is not held by the sample (its 96 bytes are pinned by the memory estimate):
// state() gives 0 there, while the integrator's z is not.
void TestLuGre::sampleStateIsTheIntegrators()
{
    Simulator sim(lugreSystem(1000.0));
    std::vector<Sample> out;
    double largest = 0;
    for (int steps : {7, 310, 940, 2500}) {
        const double t = steps * sim.outputStep(); // a sample's time
        QVERIFY(sim.advanceTo(t, [&](const Sample& s) { out.push_back(s); }).status == AdvanceStatus::Ok);
        const StateVector fromSample = out.back().state(), integrated = sim.state();
        for (int i : {P1, P2, Y, V, XS, WS})
            QVERIFY2(fromSample[static_cast<std::size_t>(i)] == integrated[static_cast<std::size_t>(i)],
                     qPrintable(QStringLiteral("t = %1, entry %2: %3 vs %4")
                                    .arg(t)
                                    .arg(i)
                                    .arg(fromSample[static_cast<std::size_t>(i)], 0, 'g', 17)
                                    .arg(integrated[static_cast<std::size_t>(i)], 0, 'g', 17)));
        QCOMPARE(fromSample[Z], 0.0);
        largest = std::max(largest, std::abs(integrated[Z]));
    }
    QVERIFY(largest > 0);
}

QTEST_APPLESS_MAIN(TestLuGre)
#include "tst_lugre.moc"
