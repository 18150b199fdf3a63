// The spool's lag between command and position (valve_dynamics, docs/model.md section 13.6),
// checked against the lag's closed forms, never against an earlier run: the first-order step
// response 1 - exp(-t / tau_v) (also through Rosenbrock 4, friction_model = lugre); the
// second-order step response of an underdamped spool, its peak time and overshoot
// exp(-pi zeta / sqrt(1 - zeta^2)); the steady sine response of the simulated spool, magnitude and
// phase against |G_v(jw)| and arg G_v(jw) at several frequencies; the linear model's response
// H(jw) G_v(jw) and the lag's poles; a lag switched on mid-run starting where the spool was; the
// convergence to the ideal spool as tau_v -> 0 (first order in tau_v); the ideal spool's runs
// untouched by the lag's parameters, bit for bit; the Hz keys; and random sets with a lag.
#include "linear.hpp"
#include "model_support.hpp"
#include "scenario.hpp"
#include "simulator.hpp"
#include "units.hpp"

#include <QtTest>

#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <random>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

// A constant spool command u0 (input = measured, a trace held at its one value), tight tolerances.
Parameters constantCommand(ValveDynamics kind)
{
    Parameters p;
    p.input = InputKind::Measured;
    p.valve_dynamics = kind;
    p.rtol = 1e-11;
    p.atol = 1e-13;
    return p;
}

std::shared_ptr<const CommandTrace> held(double u0)
{
    auto trace = std::make_shared<CommandTrace>();
    trace->t = {0.0, 1.0};
    trace->u = {u0, u0};
    return trace;
}

std::vector<Sample> run(const Parameters& p, double duration, double step,
                        std::shared_ptr<const CommandTrace> command = {},
                        std::shared_ptr<const std::vector<double>> at = {})
{
    SimulatorOptions o;
    o.outputStep = step;
    o.command = std::move(command);
    o.sampleTimes = std::move(at);
    Simulator sim(p, o);
    std::vector<Sample> out;
    const AdvanceResult r = sim.runTo(duration, out);
    if (r.status != AdvanceStatus::Ok)
        qFatal("simulation failed: %s", r.message.c_str());
    return out;
}

// The underdamped second-order step response from rest: 1 - e^{-zeta w t} (cos w_d t + zeta /
// sqrt(1 - zeta^2) sin w_d t), w_d = w sqrt(1 - zeta^2).
double underdampedStep(double w, double zeta, double t)
{
    const double s = std::sqrt(1 - zeta * zeta), wd = w * s;
    return 1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / s * std::sin(wd * t));
}

// G_v(jw) written out: 1 / (1 + j w tau) and w_v^2 / (w_v^2 - w^2 + 2 j zeta w_v w).
std::complex<double> firstOrderLag(double tau, double w)
{
    return 1.0 / std::complex<double>(1.0, w * tau);
}
std::complex<double> secondOrderLag(double wv, double zeta, double w)
{
    return wv * wv / std::complex<double>(wv * wv - w * w, 2 * zeta * wv * w);
}

// The first harmonic of z over the whole periods [t0, t1) sampled every h: G A with
// z = Im(G A e^{j w t}) = (G A e^{j w t} - conj(G A) e^{-j w t}) / 2j, so G A = 2j mean(z e^{-j w t})
// (the rectangle rule, exact to rounding for a periodic band-limited signal).
std::complex<double> firstHarmonic(const std::vector<Sample>& s, double w, double t0, double t1, double h)
{
    std::complex<double> sum = 0;
    int n = 0;
    for (const Sample& x : s)
        if (x.t >= t0 - h / 2 && x.t < t1 - h / 2) {
            sum += x.spool * std::exp(std::complex<double>(0, -w * x.t));
            ++n;
        }
    return 2.0 * sum / static_cast<double>(n) * std::complex<double>(0, 1);
}

} // namespace

class TestValveLag : public QObject {
    Q_OBJECT
private slots:
    void firstOrderStep_data();
    void firstOrderStep();
    void secondOrderStep_data();
    void secondOrderStep();
    void sineResponse_data();
    void sineResponse();
    void linearModel();
    void switchedOnMidRun();
    void convergesToIdealSpool();
    void idealSpoolUntouched();
    void physicalKeys();
    void randomSetsWithALag();
};

void TestValveLag::firstOrderStep_data()
{
    QTest::addColumn<double>("command");
    QTest::addColumn<double>("tau");
    QTest::addColumn<bool>("lugre");
    QTest::newRow("u = 0.5, tau 2") << 0.5 << 2.0 << false;
    QTest::newRow("u = -0.3, tau 0.05") << -0.3 << 0.05 << false;
    QTest::newRow("u = 3 saturates at 1") << 3.0 << 1.0 << false;
    QTest::newRow("lugre, Rosenbrock 4") << 0.5 << 2.0 << true;
}

// z(t) = sat(u0) (1 - exp(-t / tau)) through stick, slip and their events.
void TestValveLag::firstOrderStep()
{
    QFETCH(double, command);
    QFETCH(double, tau);
    QFETCH(bool, lugre);
    Parameters p = constantCommand(ValveDynamics::FirstOrder);
    p.valve_time_constant = tau;
    if (lugre) {
        p.friction_model = FrictionModel::LuGre;
        p.rtol = 1e-10;
        p.atol = 1e-12;
    }
    const double target = std::clamp(command, -1.0, 1.0);
    const auto s = run(p, 6 * tau, tau / 20, held(command));
    double worst = 0;
    for (const Sample& x : s) {
        QCOMPARE(x.u, command);
        worst = std::max(worst, std::abs(x.spool - target * (1 - std::exp(-x.t / tau))));
    }
    qInfo("first order, tau %g: |z - (1 - exp(-t/tau))| at most %.2e", tau, worst);
    QVERIFY2(worst < 1e-11, qPrintable(QString::number(worst)));
}

void TestValveLag::secondOrderStep_data()
{
    QTest::addColumn<double>("w");
    QTest::addColumn<double>("zeta");
    QTest::newRow("w_v 1, zeta 0.3") << 1.0 << 0.3;
    QTest::newRow("w_v 4, zeta 0.1") << 4.0 << 0.1;
    QTest::newRow("w_v 0.5, zeta 0.7") << 0.5 << 0.7;
}

// The underdamped step response, the peak at t_p = pi / w_d and the overshoot e^{-pi zeta / sqrt(1 - zeta^2)}.
void TestValveLag::secondOrderStep()
{
    QFETCH(double, w);
    QFETCH(double, zeta);
    Parameters p = constantCommand(ValveDynamics::SecondOrder);
    p.valve_frequency = w;
    p.valve_damping = zeta;
    const double u0 = 0.5; // peaks below the travel's end: no saturation
    const double wd = w * std::sqrt(1 - zeta * zeta), peak = pi / wd;
    const auto s = run(p, 3 * peak, peak / 50, held(u0));
    double worst = 0, highest = 0;
    for (const Sample& x : s) {
        worst = std::max(worst, std::abs(x.spool - u0 * underdampedStep(w, zeta, x.t)));
        highest = std::max(highest, x.spool);
    }
    qInfo("second order w %g zeta %g: |z - closed form| at most %.2e", w, zeta, worst);
    QVERIFY2(worst < 1e-10, qPrintable(QString::number(worst)));
    // The peak sampled at t_p exactly: the overshoot of the closed form, and the largest sample.
    const auto atPeak = run(p, peak, 1.0, held(u0), std::make_shared<std::vector<double>>(std::vector<double>{peak}));
    const double overshoot = atPeak.back().spool / u0 - 1;
    const double expected = std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta));
    qInfo("overshoot %.12f, closed form %.12f", overshoot, expected);
    QVERIFY(std::abs(overshoot - expected) < 1e-10);
    QVERIFY(highest <= atPeak.back().spool + 1e-12);
}

void TestValveLag::sineResponse_data()
{
    QTest::addColumn<int>("kind");
    QTest::addColumn<double>("w");
    for (double w : {0.05, 0.5, 2.0})
        QTest::addRow("first order, w %g", w) << 1 << w;
    for (double w : {0.2, 0.9, 3.0})
        QTest::addRow("second order, w %g", w) << 2 << w;
}

// The simulated spool under a sine command u = 0.5 sin(w t), in its steady state: the magnitude
// and phase of z against the closed form of G_v(jw) (tau 2; w_v 1, zeta 0.3).
void TestValveLag::sineResponse()
{
    QFETCH(int, kind);
    QFETCH(double, w);
    Parameters p;
    p.valve_dynamics = kind == 1 ? ValveDynamics::FirstOrder : ValveDynamics::SecondOrder;
    p.valve_time_constant = 2.0;
    p.valve_frequency = 1.0;
    p.valve_damping = 0.3;
    p.amplitude = 0.5;
    p.omega = w;
    p.rtol = 1e-11;
    p.atol = 1e-13;
    const double period = 2 * pi / w;
    // The transient decays as exp(-t / 2) or exp(-0.3 t): gone (< 1e-12) past t = 100.
    const double t0 = period * std::ceil(100.0 / period);
    const auto s = run(p, t0 + 2 * period, period / 256);
    const std::complex<double> measured = firstHarmonic(s, w, t0, t0 + 2 * period, period / 256) / p.amplitude;
    const std::complex<double> expected = kind == 1 ? firstOrderLag(2.0, w) : secondOrderLag(1.0, 0.3, w);
    qInfo("|G| %.10f (closed form %.10f), phase %.8f rad (%.8f)", std::abs(measured), std::abs(expected),
          std::arg(measured), std::arg(expected));
    qInfo("gap in |G| %.1e, in phase %.1e rad", std::abs(std::abs(measured) - std::abs(expected)),
          std::abs(std::arg(measured) - std::arg(expected)));
    QVERIFY(std::abs(std::abs(measured) - std::abs(expected)) < 1e-9);
    QVERIFY(std::abs(std::arg(measured) - std::arg(expected)) < 1e-9);
    // The linear model's lag is the same closed form.
    QVERIFY(std::abs(spoolLag(p).at(w) - expected) < 1e-14 * std::abs(expected));
}

// The frequency response includes the lag's pole: H_lagged(jw) = H_ideal(jw) G_v(jw), the poles
// -1 / tau_v and w_v (-zeta +- j sqrt(1 - zeta^2)), A's eigenvalues unchanged.
void TestValveLag::linearModel()
{
    Parameters ideal;
    ideal.underlap = 0.05;
    ideal.coulomb = ideal.stiction = 0;
    const Linearisation base = linearise(ideal);
    QVERIFY2(base.error.empty(), base.error.c_str());
    QVERIFY(base.spoolPoles.empty());
    for (int kind : {1, 2}) {
        Parameters p = ideal;
        p.valve_dynamics = kind == 1 ? ValveDynamics::FirstOrder : ValveDynamics::SecondOrder;
        p.valve_time_constant = 0.4;
        p.valve_frequency = 3.0;
        p.valve_damping = 0.5;
        const Linearisation lin = linearise(p);
        QVERIFY2(lin.error.empty(), lin.error.c_str());
        QVERIFY(lin.eigenvalues == base.eigenvalues);
        if (kind == 1) {
            QCOMPARE(lin.spoolPoles.size(), std::size_t(1));
            QVERIFY(std::abs(lin.spoolPoles[0] - (-1 / 0.4)) < 1e-15);
        } else {
            QCOMPARE(lin.spoolPoles.size(), std::size_t(2));
            const std::complex<double> pole(-0.5 * 3.0, 3.0 * std::sqrt(1 - 0.25));
            QVERIFY(std::abs(lin.spoolPoles[0] - std::conj(pole)) < 1e-14 &&
                    std::abs(lin.spoolPoles[1] - pole) < 1e-14);
        }
        for (double w : {0.01, 0.3, 1.0, 3.0, 10.0}) {
            const std::complex<double> g = kind == 1 ? firstOrderLag(0.4, w) : secondOrderLag(3.0, 0.5, w);
            const auto h0 = transferAt(base, w);
            const auto h = transferAt(lin, w);
            for (int i = 0; i < kLinearStates; ++i)
                QVERIFY(std::abs(h[i] - h0[i] * g) <= 1e-13 * std::abs(h0[i] * g));
        }
        // In the response's terms: the gain times |G|, the phase minus arg G (the lag's own lag).
        const std::vector<double> w{0.3, 1.0, 3.0};
        const auto r0 = linearResponse(base, w), r = linearResponse(lin, w);
        for (std::size_t k = 0; k < w.size(); ++k) {
            const std::complex<double> g = kind == 1 ? firstOrderLag(0.4, w[k]) : secondOrderLag(3.0, 0.5, w[k]);
            QVERIFY(std::abs(r[k].displacement.amplitude - r0[k].displacement.amplitude * std::abs(g)) <
                    1e-12 * r0[k].displacement.amplitude);
            const double lag = std::remainder(r[k].displacement.phase - r0[k].displacement.phase - std::arg(g), 2 * pi);
            QVERIFY(std::abs(lag) < 1e-12);
        }
    }
}

// A first-order lag switched on at t1 of a sine run starts from the spool's position there:
// z(t) = Re(G A e^{j w t}) + (z(t1) - Re(G A e^{j w t1})) e^{-(t - t1) / tau} (solved by hand).
void TestValveLag::switchedOnMidRun()
{
    Parameters p;
    p.amplitude = 0.5;
    p.omega = 0.4;
    p.rtol = 1e-11;
    p.atol = 1e-13;
    SimulatorOptions o;
    o.outputStep = 0.05;
    Simulator sim(p, o);
    std::vector<Sample> out;
    QVERIFY(sim.runTo(7.0, out).status == AdvanceStatus::Ok);
    const double t1 = out.back().t, z1 = out.back().spool;
    QVERIFY(std::abs(z1 - 0.5 * std::sin(0.4 * t1)) < 1e-15);
    p.valve_dynamics = ValveDynamics::FirstOrder;
    p.valve_time_constant = 1.5;
    sim.setParameters(p);
    out.clear();
    QVERIFY(sim.runTo(15.0, out).status == AdvanceStatus::Ok);
    const std::complex<double> g = firstOrderLag(1.5, 0.4);
    // The sine as Im(A e^{j w t}): the steady part Im(G A e^{j w t}).
    const auto steady = [&](double t) { return std::imag(g * 0.5 * std::exp(std::complex<double>(0, 0.4 * t))); };
    double worst = 0;
    for (const Sample& s : out)
        worst = std::max(worst, std::abs(s.spool - (steady(s.t) + (z1 - steady(t1)) * std::exp(-(s.t - t1) / 1.5))));
    qInfo("switched on at t = %g: |z - closed form| at most %.2e", t1, worst);
    QVERIFY2(worst < 1e-10, qPrintable(QString::number(worst)));
}

// tau_v -> 0: the lagged spool's run tends to the ideal spool's, the gap first order in tau_v
// (the spool trails its command by ~tau_v dz/dt). Default stick-slip system, one input period.
void TestValveLag::convergesToIdealSpool()
{
    Parameters ideal;
    ideal.rtol = 1e-10;
    ideal.atol = 1e-12;
    const double duration = 2 * pi / ideal.omega;
    const auto reference = hstest::runSamples(ideal, duration, 0.05);
    std::vector<double> gaps;
    for (double tau : {1e-1, 1e-2, 1e-3}) {
        Parameters p = ideal;
        p.valve_dynamics = ValveDynamics::FirstOrder;
        p.valve_time_constant = tau;
        const auto lagged = hstest::runSamples(p, duration, 0.05);
        QCOMPARE(lagged.size(), reference.size());
        double gap = 0;
        for (std::size_t k = 0; k < lagged.size(); ++k)
            gap =
                std::max({gap, std::abs(lagged[k].y - reference[k].y), std::abs(lagged[k].spool - reference[k].spool)});
        gaps.push_back(gap);
        qInfo("tau_v %g: max |y - y_ideal|, |z - z_ideal| = %.3e", tau, gap);
    }
    // About tau_v itself (measured 0.98 tau_v: the piston's gap after its stick-slip cycle).
    QVERIFY(gaps.back() < 2e-3);
    for (std::size_t i = 1; i < gaps.size(); ++i) {
        const double ratio = gaps[i - 1] / gaps[i];
        QVERIFY2(ratio > 8 && ratio < 12, qPrintable(QString("gap ratio %1 per decade of tau_v").arg(ratio)));
    }
}

// The lag's parameters do nothing while valve_dynamics = ideal: the same samples bit for bit, and
// the spool's states stay 0.
void TestValveLag::idealSpoolUntouched()
{
    Parameters p;
    Parameters q = p;
    q.valve_time_constant = 0.01;
    q.valve_frequency = 77;
    q.valve_damping = 0.05;
    const auto a = hstest::runSamples(p, 40, 0.1), b = hstest::runSamples(q, 40, 0.1);
    QCOMPARE(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        QVERIFY(hstest::sameBits(a[k].y, b[k].y) && hstest::sameBits(a[k].p1, b[k].p1) &&
                hstest::sameBits(a[k].spool, b[k].spool));
        QVERIFY(hstest::sameBits(a[k].spool, std::clamp(a[k].u, -1.0, 1.0)));
    }
    Simulator sim(q);
    std::vector<Sample> out;
    QVERIFY(sim.runTo(10, out).status == AdvanceStatus::Ok);
    QCOMPARE(sim.state()[XS], 0.0);
    QCOMPARE(sim.state()[WS], 0.0);
    // A scenario without the new keys reads the ideal spool; with them, the lag.
    const ScenarioResult old =
        parseScenario(R"({"format": "hydroservo-scenario", "version": 1, "parameters": {"mass": 0.5}})");
    QVERIFY2(old.error.empty(), old.error.c_str());
    QVERIFY(old.scenario.parameters.valve_dynamics == ValveDynamics::Ideal);
    const ScenarioResult lag = parseScenario(R"({"format": "hydroservo-scenario", "version": 1,
        "parameters": {"valve_dynamics": "second_order", "valve_frequency": 3, "valve_damping": 0.4}})");
    QVERIFY2(lag.error.empty(), lag.error.c_str());
    QVERIFY(lag.scenario.parameters.valve_dynamics == ValveDynamics::SecondOrder);
    QCOMPARE(lag.scenario.parameters.valve_frequency, 3.0);
    const ScenarioResult bad = parseScenario(R"({"format": "hydroservo-scenario", "version": 1,
        "parameters": {"valve_dynamics": "third_order"}})");
    QVERIFY2(bad.error.find("first_order") != std::string::npos, bad.error.c_str());
}

// In SI the first-order lag by its bandwidth f_v = 1 / (2 pi tau_v) and the second-order lag by
// its natural frequency f_n = w_v / (2 pi), in Hz: tau_v_bar = 1 / (2 pi f_v T_c), w_v_bar = 2 pi f_n T_c.
void TestValveLag::physicalKeys()
{
    const PhysicalKey* bandwidth = findPhysicalKey("valve_bandwidth");
    const PhysicalKey* natural = findPhysicalKey("valve_natural_frequency");
    QVERIFY(bandwidth && natural);
    PhysicalBase base;
    Parameters p;
    const PhysicalValue values[] = {{bandwidth, 100.0}, {natural, 150.0}};
    QVERIFY(applyPhysical(values, base, p).empty());
    const double tc = computeScales(base).tc;
    QVERIFY(std::abs(p.valve_time_constant - 1 / (2 * pi * 100.0 * tc)) < 1e-14 * p.valve_time_constant);
    QVERIFY(std::abs(p.valve_frequency - 2 * pi * 150.0 * tc) < 1e-14 * p.valve_frequency);
    QVERIFY(std::abs(physicalValue(*bandwidth, base, p) - 100.0) < 1e-10);
    QVERIFY(std::abs(physicalValue(*natural, base, p) - 150.0) < 1e-10);
    // A base change keeps the valve's bandwidth in Hz.
    PhysicalBase faster = base;
    faster.supplyPressure = 210e5;
    const Parameters moved = rebase(base, faster, p);
    QVERIFY(std::abs(physicalValue(*bandwidth, faster, moved) - 100.0) < 1e-9);
    // Out of range: the message names the key, the value and the range in Hz.
    const PhysicalValue tooFast[] = {{bandwidth, 1e12}};
    const std::string error = applyPhysical(tooFast, base, p);
    QVERIFY2(error.find("valve_bandwidth") != std::string::npos && error.find("Hz") != std::string::npos,
             error.c_str());
}

// Random valid parameter sets (every law, input, lap, stop and leakage) with a random lag: each
// run ends Ok, finite, the pressures >= 0, the spool inside its travel, at a bounded cost.
void TestValveLag::randomSetsWithALag()
{
    std::mt19937_64 rng(20261224);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double worst = 0;
    for (int i = 0; i < 120; ++i) {
        Parameters p = hstest::randomValidParameters(rng);
        p.valve_dynamics = unit(rng) < 0.5 ? ValveDynamics::FirstOrder : ValveDynamics::SecondOrder;
        p.valve_time_constant = std::pow(10.0, -2 + 3 * unit(rng)); // 0.01 to 10
        p.valve_frequency = std::pow(10.0, -1 + 3 * unit(rng));     // 0.1 to 100
        p.valve_damping = std::pow(10.0, -1.5 + 2 * unit(rng));     // 0.03 to 3
        QVERIFY(validate(p).empty());
        SimulatorOptions o;
        o.outputStep = 0.05;
        o.recordEvents = false;
        Simulator sim(p, o);
        std::vector<Sample> s;
        const AdvanceResult r = sim.runTo(20, s);
        QVERIFY2(r.status == AdvanceStatus::Ok, r.message.c_str());
        for (const Sample& x : s) {
            for (const auto& sig : signalTable())
                QVERIFY(std::isfinite(sig.read(x)));
            QVERIFY(x.p1 >= 0 && x.p2 >= 0 && std::abs(x.spool) <= 1);
        }
        worst = std::max(worst, static_cast<double>(sim.counters().acceptedSteps + sim.counters().rejectedSteps) / 20);
    }
    qInfo("the costliest run: %.0f step attempts per unit time", worst);
    QVERIFY2(worst < 1e5, qPrintable(QString::number(worst)));
}

QTEST_APPLESS_MAIN(TestValveLag)
#include "tst_valve_lag.moc"
