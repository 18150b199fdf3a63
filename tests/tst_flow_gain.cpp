// The valve's flow gain k_Q (parameter flow_gain, docs/model.md (13.17)): the valve's orifice
// coefficient over the base's B_v, multiplying every edge flow. Checked against results derived by
// hand, never from an earlier run: the steady no-load velocity k_Q sqrt(2 / (1 + alpha^3)) of the
// fully open critical valve, tank at 0 ((13.8) times k_Q; in SI v = k_Q (k x / A) sqrt(P_s / 2) for
// the double-rod cylinder), the linear model's flow gain dQ_A/dz = k_Q sqrt(2 (1 - p1)) and the
// pressure gain that does not move with k_Q, the rated flow k_Q Q_N of the physical view, and a fit
// that recovers the rated flow from a record of the independent reference model
// (tests/reference_servo.hpp, where k_Q is a plain multiplier of its valve flows).
#include "fit.hpp"
#include "fit_plan.hpp"
#include "fit_units.hpp"
#include "linear.hpp"
#include "model_support.hpp"
#include "reference_servo.hpp"
#include "scenario.hpp"
#include "servo_model.hpp"
#include "units.hpp"

#include <QtTest>

#include <cmath>
#include <numbers>
#include <random>

using namespace hs;

namespace {

using hstest::fullOpening;

} // namespace

class TestFlowGain : public QObject {
    Q_OBJECT
private slots:
    void tableRow();
    void edgeFlowsScale();
    void steadyVelocity_data();
    void steadyVelocity();
    void linearFlowGain();
    void ratedFlowInPhysicalUnits();
    void scenarioRoundTrip();
    void ratedFlowFromTheReference();
    void fitKeyAlias();
};

void TestFlowGain::tableRow()
{
    const ParamSpec* spec = findParameter("flow_gain");
    QVERIFY(spec);
    QCOMPARE(spec->defaultValue, 1.0);
    QCOMPARE(spec->group, std::string_view("Valve"));
    QCOMPARE(spec->dim, PhysicalDim::RatedFlow);
    QCOMPARE(spec->scale, SliderScale::Log);
    QCOMPARE(Parameters{}.flow_gain, 1.0);
    Parameters p;
    QVERIFY(!setFromText(p, "flow_gain", "0").empty());
    const std::string e = setFromText(p, "flow_gain", "25");
    QVERIFY2(e.find("flow_gain") != std::string::npos && e.find("[0.05, 20]") != std::string::npos, e.c_str());
}

// Each edge's flow is k_Q times the one of the base's valve, at any state and opening (the
// default k_Q = 1 leaves them as they were: tst_single_rod doubleRodBitForBit, every other suite).
void TestFlowGain::edgeFlowsScale()
{
    Parameters p;
    p.underlap = 0.03;
    Parameters q = p;
    q.flow_gain = 2.5;
    const ServoModel base(p), scaled(q);
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> pressure(0.0, 1.2), pos(-150, 150), vel(-2, 2), spool(-1, 1);
    for (int k = 0; k < 500; ++k) {
        const StateVector x{pressure(rng), pressure(rng), pos(rng), vel(rng), 0.0};
        const double z = spool(rng);
        const Mode mode{x[V] >= 0 ? Motion::SlipForward : Motion::SlipBackward, false, false};
        const Evaluation a = base.evaluateAtSpool(mode, z, x), b = scaled.evaluateAtSpool(mode, z, x);
        for (auto [qa, qb] : {std::pair{a.q1, b.q1}, {a.q2, b.q2}, {a.q3, b.q3}, {a.q4, b.q4}})
            QVERIFY2(std::abs(qb - 2.5 * qa) <= 1e-15 * (1 + std::abs(qa)),
                     qPrintable(QString("%1 %2").arg(qa).arg(qb)));
        // The leakage and the load do not move with k_Q.
        QCOMPARE(b.qi, a.qi);
        QCOMPARE(b.drivingForce, a.drivingForce);
    }
}

void TestFlowGain::steadyVelocity_data()
{
    QTest::addColumn<double>("alpha");
    QTest::addColumn<double>("gain");
    QTest::addColumn<double>("direction");
    for (double gain : {0.5, 1.3, 2.0})
        for (double alpha : {1.0, 0.5}) {
            QTest::addRow("extend alpha = %g, k_Q = %g", alpha, gain) << alpha << gain << 1.0;
            QTest::addRow("retract alpha = %g, k_Q = %g", alpha, gain) << alpha << gain << -1.0;
        }
}

// Extension: Q_A = k_Q sqrt(2 (1 - p_A)) = v, Q_B = k_Q sqrt(2 p_B) = alpha v, p_A = alpha p_B
// give v_ext = k_Q sqrt(2 / (1 + alpha^3)) and the same pressures as k_Q = 1: p_A = alpha^3 / (1 +
// alpha^3), p_B = alpha^2 / (1 + alpha^3). Retraction: |v_ret| = k_Q sqrt(2 alpha / (1 + alpha^3)),
// p_A = alpha / (1 + alpha^3), p_B = 1 / (1 + alpha^3). For alpha = 1: v = k_Q, i.e. in SI
// k_Q (k x / A) sqrt(P_s / 2).
void TestFlowGain::steadyVelocity()
{
    QFETCH(double, alpha);
    QFETCH(double, gain);
    QFETCH(double, direction);
    const Parameters p = fullOpening(alpha, direction, gain);
    const double a3 = alpha * alpha * alpha;
    const double speed = gain * (direction > 0 ? std::sqrt(2 / (1 + a3)) : std::sqrt(2 * alpha / (1 + a3)));
    const double pA = direction > 0 ? a3 / (1 + a3) : alpha / (1 + a3);
    const double pB = direction > 0 ? alpha * alpha / (1 + a3) : 1 / (1 + a3);
    const double stopTime = (p.stroke * p.k2 + 150) / speed;
    const auto s = hstest::runSamples(p, stopTime + 20, 0.05 / gain);
    int checked = 0;
    double worst = 0;
    for (const Sample& x : s) {
        if (x.t < 0.4 * stopTime || x.t > 0.9 * stopTime)
            continue;
        worst = std::max(worst, std::abs(direction * x.v - speed) / speed);
        QVERIFY2(std::abs(x.p1 - pA) < 1e-9 && std::abs(x.p2 - pB) < 1e-9,
                 qPrintable(QString("t=%1 p1=%2 p2=%3 expected %4 %5").arg(x.t).arg(x.p1).arg(x.p2).arg(pA).arg(pB)));
        ++checked;
    }
    QVERIFY(checked > 500);
    QVERIFY2(worst < 1e-9, qPrintable(QString("velocity off by %1 of %2").arg(worst).arg(speed)));
    qInfo("alpha %g k_Q %g %s: v = %.9f (closed form), max relative deviation %.2e", alpha, gain,
          direction > 0 ? "extend" : "retract", speed, worst);
}

// At the no-load balance of the double-rod cylinder (p1 = p2 = 1/2, z = 0, y = 0), critical valve:
// dQ_A/dz = k_Q sqrt(2 (1 - 1/2)) = k_Q, so B = df/dz has dp1/dt: (K1 / K2) k_Q and dp2/dt:
// -(K1 / K2) k_Q; the pressure-flow slope dQ/dp is 0 at z = 0 (the edges closed), so A does not
// move with k_Q and neither does the natural frequency sqrt(2 K1 / (M K2)). The velocity response's
// low-frequency gain |v / z| -> k_Q (the steady no-load velocity per opening) scales with it.
void TestFlowGain::linearFlowGain()
{
    for (double gain : {1.0, 0.4, 1.3, 3.0}) {
        Parameters p;
        p.coulomb = p.stiction = 0;
        p.flow_gain = gain;
        const Linearisation lin = linearise(p);
        QVERIFY2(lin.error.empty(), lin.error.c_str());
        const double b = p.k1 / p.k2 * gain;
        QVERIFY2(std::abs(lin.b[P1] - b) < 1e-6 * b, qPrintable(QString("%1 vs %2").arg(lin.b[P1]).arg(b)));
        QVERIFY2(std::abs(lin.b[P2] + b) < 1e-6 * b, qPrintable(QString("%1 vs %2").arg(lin.b[P2]).arg(-b)));
        const double wh = std::sqrt(2 * p.k1 / (p.mass * p.k2));
        QVERIFY(std::abs(lin.naturalFrequency - wh) < 1e-6 * wh);
        // |v / z| at w << w_h: the integrator of the piston's flow balance, v = k_Q z (viscous 0).
        const double w = 1e-3 * wh;
        const double v = std::abs(transferAt(lin, w)[V]);
        QVERIFY2(std::abs(v - gain) < 1e-4 * gain, qPrintable(QString("k_Q %1: |v/z| = %2").arg(gain).arg(v)));
        qInfo("k_Q %g: B[p1] = %.9g (closed form %.9g), w_n = %.9g, |v/z|(w -> 0) = %.7f", gain, lin.b[P1], b,
              lin.naturalFrequency, v);
    }
}

// flow_gain in physical units is the valve's rated flow k_Q Q_N at the base's dp_N, in l/min.
void TestFlowGain::ratedFlowInPhysicalUnits()
{
    PhysicalBase datasheet;
    datasheet.ratedFlow = 40.0 / 6e4; // 40 l/min at 70 bar
    QVERIFY(std::abs(computeScales(datasheet).factor(PhysicalDim::RatedFlow) - 40.0) < 1e-12);
    QCOMPARE(physicalUnit(PhysicalDim::RatedFlow), std::string_view("l/min"));
    // The paper's valve (no Q_N given): B_v Z_max sqrt(dp_N / 2) = 0.61 pi 5 mm sqrt(2 / 870)
    // 0.5 mm sqrt(35 bar) = 25.8 l/min, Q_max since dp_N = P_s = 70 bar.
    const double paper = 0.61 * std::numbers::pi * 5e-3 * std::sqrt(2.0 / 870.0) * 0.5e-3 * std::sqrt(35e5) * 6e4;
    QVERIFY(std::abs(paper - 25.8) < 0.05);
    QVERIFY(std::abs(computeScales(PhysicalBase{}).factor(PhysicalDim::RatedFlow) - paper) < 1e-12 * paper);
    PhysicalBase at140 = PhysicalBase{};
    at140.ratedPressureDrop = 140e5; // the same valve rated at 140 bar: sqrt(2) times the flow
    QVERIFY(std::abs(computeScales(at140).factor(PhysicalDim::RatedFlow) - std::sqrt(2.0) * paper) < 1e-12 * paper);
}

void TestFlowGain::scenarioRoundTrip()
{
    Scenario s;
    s.parameters.flow_gain = 1.3;
    const ScenarioResult back = parseScenario(serializeScenario(s));
    QVERIFY2(back.error.empty(), back.error.c_str());
    QCOMPARE(back.scenario.parameters.flow_gain, 1.3);
    // An older file without the key reads k_Q = 1.
    const ScenarioResult old =
        parseScenario(R"({"format": "hydroservo-scenario", "version": 1, "parameters": {"mass": 0.5}})");
    QVERIFY2(old.error.empty(), old.error.c_str());
    QCOMPARE(old.scenario.parameters.flow_gain, 1.0);
}

// A valve that passes 30 % more than the start's datasheet (40 l/min at 70 bar): the reference
// model's flows times 1.3, the fit of rated_flow from 40 l/min finds 52 l/min within 1 %.
void TestFlowGain::ratedFlowFromTheReference()
{
    reference::ServoSpec truth = reference::truthSpec();
    truth.flowGain = 1.3;
    const double duration = 63.0; // two input cycles
    FitProblem problem;
    problem.start.name = "reference";
    problem.start.duration = duration;
    Parameters& p = problem.start.parameters;
    p.coulomb = truth.coulomb;
    p.stiction = truth.stiction;
    p.viscous = truth.viscous;
    p.mass = truth.mass;
    p.k1 = truth.k1;
    p.k2 = truth.k2;
    p.amplitude = truth.amplitude;
    p.omega = truth.omega;
    PhysicalBase base;
    base.ratedFlow = 40.0 / 6e4;
    problem.start.physical = base;
    problem.keys = {"rated_flow"};
    problem.measurement = reference::record(reference::ReferenceServo(truth).run(duration, 0.1234));
    problem.options.maxEvaluations = 200;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    QCOMPARE(r.parameters.size(), std::size_t(1));
    QCOMPARE(r.parameters[0].key, std::string("rated_flow"));
    QCOMPARE(r.fitted.parameters.flow_gain, r.parameters[0].value); // --save-scenario keeps the base, k_Q fitted
    QVERIFY(r.fitted.physical && *r.fitted.physical == base);
    const FitUnits units = fitUnits(problem.start, true);
    const std::vector<FitParameter> shown = parametersInUnits(r, units);
    qInfo("rated flow %.5f l/min (true 52), k_Q %.7f, std error %.3g l/min, start %.4g l/min", shown[0].value,
          r.parameters[0].value, shown[0].stdError, shown[0].initial);
    QVERIFY2(std::abs(shown[0].value - 52.0) < 0.01 * 52.0, std::to_string(shown[0].value).c_str());
    QVERIFY(std::abs(shown[0].initial - 40.0) < 1e-9);
    QVERIFY(std::abs(shown[0].stdError - 40.0 * r.parameters[0].stdError) < 1e-12 * shown[0].stdError + 1e-300);
    QCOMPARE(units.unit(fitKeySpec("rated_flow")), std::string("l/min"));
    for (Measured k : {Measured::Y, Measured::P1, Measured::P2})
        QVERIFY(r.comparison.channels[static_cast<std::size_t>(k)].r2 > 0.9999);
}

// rated_flow names flow_gain: bounds in l/min through the base, named twice refused, and
// nondimensional units show k_Q itself.
void TestFlowGain::fitKeyAlias()
{
    const FitKeyName name = parseFitKey("rated_flow");
    QVERIFY2(name.spec, name.error.c_str());
    QCOMPARE(name.spec, &specOf(&Parameters::flow_gain));
    QCOMPARE(fitTableSpec("rated_flow"), &specOf(&Parameters::flow_gain));
    QVERIFY(!parseFitKey("rated_flow@1").spec); // one for all the records
    Scenario s;
    PhysicalBase base;
    base.ratedFlow = 40.0 / 6e4;
    s.physical = base;
    FitBounds out;
    QVERIFY(boundsFromUnits(*name.spec, {20.0, 100.0}, fitUnits(s, true), out).empty());
    QVERIFY(std::abs(out.lo - 0.5) < 1e-12 && std::abs(out.hi - 2.5) < 1e-12);
    const std::string e = boundsFromUnits(*name.spec, {1.0, 1000.0}, fitUnits(s, true), out);
    QVERIFY2(e.find("[2, 800] l/min") != std::string::npos, e.c_str()); // 0.05 and 20 times 40 l/min
    QVERIFY(boundsFromUnits(*name.spec, {0.5, 2.5}, fitUnits(s, false), out).empty());
    QCOMPARE(out.lo, 0.5);
    FitProblem problem;
    problem.start = s;
    problem.keys = {"flow_gain", "rated_flow"};
    problem.measurement = reference::record(reference::ReferenceServo(reference::truthSpec()).run(10, 0.5));
    const std::string twice = checkFitProblem(problem);
    QVERIFY2(twice.find("named twice") != std::string::npos, twice.c_str());
}

QTEST_GUILESS_MAIN(TestFlowGain)
#include "tst_flow_gain.moc"
