// The single-rod cylinder (area ratio alpha = A_B / A_A, docs/model.md section 13), checked against
// results derived by hand, never from an earlier run: the steady no-load velocities of extension
// and retraction (13.8), (13.9) and their ratio sqrt(alpha); the chamber pressures at rest under a
// spring load (13.10); the position-dependent hydraulic natural frequency (13.6), from a simulated
// oscillation and from the linear model; the seal friction of both chambers' forces (13.4); and
// alpha = 1 giving the double-rod equations (2.8), (2.9), (2.10) bit for bit.
#include "fit_case.hpp"
#include "friction.hpp"
#include "linear.hpp"
#include "model_support.hpp"
#include "presets.hpp"
#include "servo_model.hpp"
#include "simulator.hpp"
#include "units.hpp"

#include <QtTest>

#include <cmath>
#include <numbers>
#include <random>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

using hstest::fullOpening;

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

class TestSingleRod : public QObject {
    Q_OBJECT
private slots:
    void steadyVelocity_data();
    void steadyVelocity();
    void velocityRatio();
    void pressuresAtRest_data();
    void pressuresAtRest();
    void naturalFrequency_data();
    void naturalFrequency();
    void linearNaturalFrequency();
    void volumeRatioRefused();
    void sealFriction();
    void doubleRodBitForBit();
    void datasheetValve();
    void rodDiameter();
    void scenarioKeys();
    void industrialPreset();
    void fitAreaRatio();
    void cavitationUnderOverrunningLoad();
};

void TestSingleRod::steadyVelocity_data()
{
    QTest::addColumn<double>("alpha");
    QTest::addColumn<double>("direction");
    QTest::addColumn<double>("r");
    for (double alpha : {1.0, 0.6864, 0.5, 0.25}) {
        QTest::addRow("extend alpha = %g", alpha) << alpha << 1.0 << 1.0;
        QTest::addRow("retract alpha = %g", alpha) << alpha << -1.0 << 1.0;
    }
    // The steady state does not depend on the dead volumes (dp/dt = 0 whatever they are).
    QTest::addRow("extend alpha = 0.5, r = 0.7") << 0.5 << 1.0 << 0.7;
    QTest::addRow("retract alpha = 0.5, r = 2") << 0.5 << -1.0 << 2.0;
}

// With tank at 0 and no load, extension (z = 1): Q_A = sqrt(2 (1 - p_A)) = v, Q_B = sqrt(2 p_B) =
// alpha v and p_A = alpha p_B give v_ext = sqrt(2 / (1 + alpha^3)), p_B = alpha^2 v^2 / 2, p_A = alpha p_B.
// Retraction (z = -1): sqrt(2 p_A) = |v|, sqrt(2 (1 - p_B)) = alpha |v|, p_A = alpha p_B give
// |v_ret| = sqrt(2 alpha / (1 + alpha^3)), p_A = v^2 / 2. (In SI: v = (k x / A_A) sqrt(P_s / (1 + alpha^3)),
// k x = B_v Z_max the orifice coefficient at full opening, and sqrt(2) of the scales.) Then the
// piston runs into the stop and is held there: p_A -> 1, p_B -> 0 extending, p_A -> 0, p_B -> 1 retracting.
void TestSingleRod::steadyVelocity()
{
    QFETCH(double, alpha);
    QFETCH(double, direction);
    QFETCH(double, r);
    Parameters p = fullOpening(alpha, direction);
    p.volume_ratio = r;
    const double a3 = alpha * alpha * alpha;
    const double speed = direction > 0 ? std::sqrt(2 / (1 + a3)) : std::sqrt(2 * alpha / (1 + a3));
    const double pA = direction > 0 ? a3 * speed * speed / 2 : speed * speed / 2;
    const double pB = direction > 0 ? alpha * alpha * speed * speed / 2 : pA / alpha;
    const double stopTime = (p.stroke * p.k2 + 150) / speed;
    const auto s = hstest::runSamples(p, stopTime + 20, 0.05);
    int checked = 0;
    double worst = 0;
    for (const Sample& x : s) {
        if (x.t < 0.4 * stopTime || x.t > 0.9 * stopTime)
            continue;
        QCOMPARE(x.spool, direction);
        worst = std::max(worst, std::abs(direction * x.v - speed) / speed);
        QVERIFY2(std::abs(x.p1 - pA) < 1e-9 && std::abs(x.p2 - pB) < 1e-9,
                 qPrintable(QString("t=%1 p1=%2 p2=%3 expected %4 %5").arg(x.t).arg(x.p1).arg(x.p2).arg(pA).arg(pB)));
        ++checked;
    }
    QVERIFY(checked > 500);
    QVERIFY2(worst < 1e-9, qPrintable(QString("velocity off by %1 of %2").arg(worst).arg(speed)));
    qInfo("alpha %g %s: v = %.9f, closed form %.9f, max relative deviation %.2e", alpha,
          direction > 0 ? "extend" : "retract", speed, speed, worst);
    const Sample& end = s.back();
    QCOMPARE(end.motion, direction > 0 ? Motion::StopHigh : Motion::StopLow);
    QVERIFY(std::abs(end.p1 - (direction > 0 ? 1.0 : 0.0)) < 1e-6);
    QVERIFY(std::abs(end.p2 - (direction > 0 ? 0.0 : 1.0)) < 1e-6);
}

// v_ret / v_ext = sqrt(alpha): the measured velocities' ratio, mid-stroke.
void TestSingleRod::velocityRatio()
{
    for (double alpha : {1.0, 0.6864, 0.5, 0.25, 0.05}) {
        double v[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            const double direction = k == 0 ? 1.0 : -1.0;
            const Parameters p = fullOpening(alpha, direction);
            const auto s = hstest::runSamples(p, 150, 0.5);
            v[k] = std::abs(s.back().v);
            QVERIFY(std::abs(s.back().y) < p.stroke * p.k2);
        }
        const double ratio = v[1] / v[0];
        qInfo("alpha %g: v_ret / v_ext = %.12f, sqrt(alpha) = %.12f, deviation %.2e", alpha, ratio, std::sqrt(alpha),
              std::abs(ratio - std::sqrt(alpha)));
        QVERIFY(std::abs(ratio - std::sqrt(alpha)) < 1e-9);
    }
}

void TestSingleRod::pressuresAtRest_data()
{
    QTest::addColumn<double>("alpha");
    QTest::newRow("double rod") << 1.0;
    QTest::newRow("alpha = 0.69") << 0.69;
    QTest::newRow("alpha = 0.3") << 0.3;
}

// An underlapped valve (Y = 0.1) holds the position loop against a spring K: at rest v = 0, no
// leakage, so each chamber's two edges pass the same flow. Chamber A: (Y + z) sqrt(2 (1 - p_A)) =
// (Y - z) sqrt(2 p_A), so p_A = a^2 / (a^2 + b^2) with a = Y + z, b = Y - z; chamber B likewise
// p_B = b^2 / (a^2 + b^2). The load balances when p_A - alpha p_B = K y with z = K_R (r - y): one
// equation in y, solved here by bisection (monotone: the left side falls and K y rises with y).
void TestSingleRod::pressuresAtRest()
{
    QFETCH(double, alpha);
    Parameters p;
    p.area_ratio = alpha;
    p.coulomb = p.stiction = 0;
    p.underlap = 0.1;
    p.spring = 0.02;
    p.viscous = 0.5;
    p.mass = 0.1;
    p.input = InputKind::Step;
    p.step = 20;
    p.feedback_gain = 1;
    const auto balance = [&](double y) {
        const double z = p.feedback_gain * (p.step - y), a = p.underlap + z, b = p.underlap - z;
        const double pA = a * a / (a * a + b * b), pB = b * b / (a * a + b * b);
        return std::array<double, 3>{pA - alpha * pB - p.spring * y, pA, pB};
    };
    double lo = p.step - p.underlap, hi = p.step + p.underlap;
    for (int k = 0; k < 200; ++k)
        (balance(0.5 * (lo + hi))[0] > 0 ? lo : hi) = 0.5 * (lo + hi);
    const double y = 0.5 * (lo + hi);
    const auto [residual, pA, pB] = balance(y);
    Q_UNUSED(residual);
    const auto s = hstest::runSamples(p, 3000, 10);
    const Sample& end = s.back();
    QVERIFY2(std::abs(end.v) < 1e-9, qPrintable(QString("not at rest: v = %1").arg(end.v)));
    QVERIFY2(std::abs(end.y - y) < 1e-7, qPrintable(QString("y = %1, expected %2").arg(end.y).arg(y)));
    QVERIFY2(std::abs(end.p1 - pA) < 1e-7 && std::abs(end.p2 - pB) < 1e-7,
             qPrintable(QString("p1 = %1, p2 = %2, expected %3, %4").arg(end.p1).arg(end.p2).arg(pA).arg(pB)));
    // The force balance itself: p_A A_A - p_B A_B = K y (in P_s A_A: p_A - alpha p_B = K y).
    QVERIFY(std::abs(end.p1 - alpha * end.p2 - p.spring * end.y) < 1e-8);
    if (alpha < 1)
        QVERIFY(std::abs(end.p1 - end.p2 - p.spring * end.y) > 1e-3); // the annulus matters
}

void TestSingleRod::naturalFrequency_data()
{
    QTest::addColumn<double>("alpha");
    QTest::addColumn<double>("r");
    QTest::addColumn<double>("y0");
    for (double alpha : {0.69, 0.4})
        for (double y0 : {-120.0, 0.0, 120.0})
            QTest::addRow("alpha = %g, y0 = %g", alpha, y0) << alpha << 1.0 << y0;
    // Dead volumes given per chamber: chamber 2 with 0.6 and 2.5 times chamber 1's oil.
    QTest::addRow("alpha = 0.69, r = 0.6, y0 = 100") << 0.69 << 0.6 << 100.0;
    QTest::addRow("alpha = 0.69, r = 2.5, y0 = -100") << 0.69 << 2.5 << -100.0;
}

// Blocked ports (z = 0, Y = 0), no friction or leakage: a displacement dy changes p_A by
// -K1 dy / (K2 + y) and p_B by +K1 alpha dy / (r K2 - alpha y), the force p_A - alpha p_B by -k_h dy,
// k_h(y) = K1 (1 / (K2 + y) + alpha^2 / (r K2 - alpha y)), and the load oscillates at sqrt(k_h / M).
void TestSingleRod::naturalFrequency()
{
    QFETCH(double, alpha);
    QFETCH(double, r);
    QFETCH(double, y0);
    Parameters p;
    p.area_ratio = alpha;
    p.volume_ratio = r;
    p.coulomb = p.stiction = 0;
    p.amplitude = 0;
    p.y_initial = y0;
    const double dp = 1e-5;
    p.p1_initial = alpha / (1 + alpha) + dp; // the balance p1 = alpha p2, slightly disturbed
    p.p2_initial = 1 / (1 + alpha) - dp;
    const double wh = std::sqrt(p.k1 / p.mass * (1 / (p.k2 + y0) + alpha * alpha / (r * p.k2 - alpha * y0)));
    const double period = 2 * pi / wh;
    const auto s = hstest::runSamples(p, 20.5 * period, period / 400);
    const auto t = downCrossings(s);
    QVERIFY(t.size() >= 15);
    const double measured = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    QVERIFY2(std::abs(measured - period) < 1e-4 * period,
             qPrintable(QString("period %1, expected %2").arg(measured).arg(period)));
    QVERIFY(std::abs(ServoModel(p).hydraulicNaturalFrequency(y0) - wh) < 1e-12 * wh);
}

// The linear model's oscillatory pair (central differences of the right-hand side) against the
// closed form, over the stroke; the single-rod frequency is lowest off centre, towards the bore end.
void TestSingleRod::linearNaturalFrequency()
{
    Parameters p;
    p.area_ratio = 0.5;
    p.coulomb = p.stiction = 0;
    for (double y0 : {-170.0, -100.0, -40.0, 0.0, 40.0, 100.0, 170.0}) {
        p.y_initial = y0;
        const Linearisation lin = linearise(p);
        QVERIFY2(lin.error.empty(), lin.error.c_str());
        const double wh = std::sqrt(p.k1 / p.mass * (1 / (p.k2 + y0) + 0.25 / (p.k2 - 0.5 * y0)));
        QVERIFY2(std::abs(lin.naturalFrequency - wh) < 1e-6 * wh,
                 qPrintable(QString("y0 = %1: %2, expected %3").arg(y0).arg(lin.naturalFrequency).arg(wh)));
        QVERIFY(std::abs(lin.dampingRatio) < 1e-6);
        // The operating point balances the load: p1 = alpha p2, f0 = 0.
        QVERIFY(std::abs(lin.point.x[P1] - 0.5 * lin.point.x[P2]) < 1e-15);
    }
    // d k_h / dy = 0 at (K2 - alpha y)^2 = alpha^3 (K2 + y)^2: y* = K2 (1 - alpha^1.5) / (alpha + alpha^1.5),
    // 151.5 for alpha = 0.5 (the double-rod minimum is at mid-stroke).
    const double yStar = p.k2 * (1 - std::pow(0.5, 1.5)) / (0.5 + std::pow(0.5, 1.5));
    const auto frequencyAt = [&](double y0) {
        p.y_initial = y0;
        return linearise(p).naturalFrequency;
    };
    QVERIFY(frequencyAt(yStar) < frequencyAt(yStar - 5) && frequencyAt(yStar) < frequencyAt(yStar + 5));
}

// Seal friction grows with both chambers' pressure forces: c (p1 + alpha p2) (13.4).
// A chamber 2 too small to reach the upper stop is refused, naming both parameters and the bound.
void TestSingleRod::volumeRatioRefused()
{
    Parameters p;
    p.area_ratio = 0.5;
    p.stroke = 0.9;
    p.volume_ratio = 0.4;
    const auto problems = validate(p);
    QCOMPARE(problems.size(), std::size_t{1});
    QVERIFY2(problems[0].find("volume_ratio must be > area_ratio * stroke = 0.45, got 0.4") != std::string::npos,
             problems[0].c_str());
    p.volume_ratio = 0.46;
    QVERIFY(validate(p).empty());
}

void TestSingleRod::sealFriction()
{
    Parameters p;
    p.area_ratio = 0.6;
    p.seal_friction = 0.1;
    p.coulomb = 0.05;
    p.stiction = 0.08;
    const StateVector x{0.7, 0.3, 0.0, 0.0, 0.0};
    QCOMPARE(stictionLimit(p, x), 0.08 + 0.1 * (0.7 + 0.6 * 0.3));
    StateVector sliding = x;
    sliding[V] = 0.2;
    const Evaluation e = ServoModel(p).evaluateAtSpool(Mode{Motion::SlipForward, false, false}, 0.0, sliding);
    QVERIFY(std::abs(e.friction - (0.05 + 0.1 * (0.7 + 0.6 * 0.3))) < 1e-15);
    QVERIFY(std::abs(e.drivingForce - (0.7 - 0.6 * 0.3)) < 1e-15);
}

// alpha = 1: the right-hand side is the double-rod one of (2.8), (2.9), (2.11) bit for bit, at random
// states, openings and modes (the presets' CSV output unchanged follows from it).
void TestSingleRod::doubleRodBitForBit()
{
    Parameters p;
    QCOMPARE(p.area_ratio, 1.0);
    p.leak_internal = 0.013;
    p.leak_external = 0.007;
    p.seal_friction = 0.03;
    p.underlap = 0.02;
    p.spring = 0.3;
    p.viscous = 0.2;
    const ServoModel model(p);
    std::mt19937_64 rng(25);
    std::uniform_real_distribution<double> pressure(0.0, 1.2), pos(-150, 150), vel(-2, 2), spool(-1, 1);
    for (int k = 0; k < 2000; ++k) {
        const StateVector x{pressure(rng), pressure(rng), pos(rng), vel(rng), 0.0};
        const double z = spool(rng);
        const Motion motion = x[V] >= 0 ? Motion::SlipForward : Motion::SlipBackward;
        const Evaluation e = model.evaluateAtSpool(Mode{motion, false, false}, z, x);
        const double dp1 = p.k1 / (p.k2 + x[Y]) * (e.qa - e.qi - e.qo1 - x[V]);
        const double dp2 = p.k1 / (p.k2 - x[Y]) * (-e.qb + e.qi - e.qo2 + x[V]);
        const double fd = x[P1] - x[P2] - p.spring * x[Y];
        const double ff = (motion == Motion::SlipForward ? 1 : -1) * (p.coulomb + p.seal_friction * (x[P1] + x[P2]));
        QVERIFY(hstest::sameBits(e.dxdt[P1], dp1));
        QVERIFY(hstest::sameBits(e.dxdt[P2], dp2));
        QVERIFY(hstest::sameBits(e.drivingForce, fd));
        QVERIFY(hstest::sameBits(e.friction, ff));
        QVERIFY(hstest::sameBits(e.dxdt[V], (fd - p.viscous * x[V] - ff) / p.mass));
        QVERIFY(hstest::sameBits(model.hydraulicNaturalFrequency(x[Y]),
                                 std::sqrt(p.k1 / p.mass * (1.0 / (p.k2 + x[Y]) + 1.0 / (p.k2 - x[Y])))));
    }
    const Linearisation lin = linearise(p);
    QVERIFY(lin.point.x[P1] == 0.5 && lin.point.x[P2] == 0.5);
}

// The valve by its datasheet (13.11): Q_N at the total drop dp_N, dp_N / 2 per land. Independent
// check: with P_s = dp_N, a double-rod cylinder with no load runs at v = 1 with the valve fully
// open (13.8), each land dropping P_s / 2, so the flow it passes, v (Z_max / T_c) A_p, is Q_N.
void TestSingleRod::datasheetValve()
{
    PhysicalBase base;
    base.supplyPressure = 70e5;
    base.ratedPressureDrop = 70e5;
    base.ratedFlow = 40.0 / 6e4; // 40 l/min
    base.maxSpoolTravel = 0.5e-3;
    const Scales s = computeScales(base);
    QVERIFY(std::abs(s.bv - base.ratedFlow / (0.5e-3 * std::sqrt(35e5))) < 1e-15);
    const auto run = hstest::runSamples(fullOpening(1.0, 1.0), 150, 0.5);
    const double flow = run.back().v * s.velocity * base.pistonArea;
    QVERIFY2(std::abs(flow - base.ratedFlow) < 1e-9 * base.ratedFlow,
             qPrintable(QString("flow %1 m^3/s, rated %2").arg(flow).arg(base.ratedFlow)));
    // At 210 bar the same valve passes sqrt(3) times more: Q_max = Q_N sqrt(P_s / dp_N).
    base.supplyPressure = 210e5;
    QVERIFY(std::abs(computeScales(base).qmax - std::sqrt(3.0) * base.ratedFlow) < 1e-12 * base.ratedFlow);
    // Q_N = 0: the valve from C_d, D, rho as before, bit for bit.
    QCOMPARE(computeScales(PhysicalBase{}).bv, 0.61 * pi * 5e-3 * std::sqrt(2.0 / 870.0));
}

// Bore and rod diameters (13.12): alpha = 1 - (d / D)^2, 0.6864 for 50/28 mm, and back.
void TestSingleRod::rodDiameter()
{
    PhysicalBase base;
    Parameters p;
    const PhysicalValue given[] = {{findPhysicalKey("bore_diameter"), 0.05}, {findPhysicalKey("rod_diameter"), 0.028}};
    QVERIFY(given[0].key && given[1].key);
    QVERIFY(applyPhysical(given, base, p).empty());
    QVERIFY(std::abs(base.pistonArea - pi * 0.05 * 0.05 / 4) < 1e-18);
    QVERIFY(std::abs(p.area_ratio - 0.6864) < 1e-14);
    QVERIFY(std::abs(physicalValue(*given[1].key, base, p) - 0.028) < 1e-15);
    QVERIFY(std::abs(physicalValue(*given[0].key, base, p) - 0.05) < 1e-15);
    // A rod as wide as the bore leaves no annulus: refused, with the range in SI.
    Parameters q;
    PhysicalBase b2 = base;
    const std::string error = setPhysical(*given[1].key, 0.05, b2, q);
    QVERIFY2(error.find("rod_diameter") != std::string::npos && error.find("must be in [0, ") != std::string::npos,
             error.c_str());
    // A base change other than the bore keeps alpha exactly; a bigger bore with the same rod raises it.
    Parameters r = rebase(base,
                          PhysicalBase{base.dischargeCoefficient, base.spoolDiameter, base.density, 140e5,
                                       base.pistonArea, base.maxSpoolTravel, base.bulkModulus},
                          p);
    QCOMPARE(r.area_ratio, p.area_ratio);
    PhysicalBase wider = base;
    wider.pistonArea = pi * 0.063 * 0.063 / 4;
    r = rebase(base, wider, p);
    QVERIFY(std::abs(r.area_ratio - (1 - (0.028 / 0.063) * (0.028 / 0.063))) < 1e-12);
}

// Scenario files: the new keys read, older files (no area_ratio) load as double-rod, a quantity
// given twice is refused, and the writer's file reads back to the same scenario.
void TestSingleRod::scenarioKeys()
{
    const ScenarioResult old = loadPreset(HS_PRESET_DIR, "default");
    QVERIFY2(old.error.empty(), old.error.c_str());
    QCOMPARE(old.scenario.parameters.area_ratio, 1.0);
    const ScenarioResult both = parseScenario(R"({"format": "hydroservo-scenario", "version": 1,
        "physical": {"rod_diameter": 0.01}, "parameters": {"area_ratio": 0.5}})");
    QVERIFY2(both.error.find("physical.rod_diameter and parameters.area_ratio both set alpha") != std::string::npos,
             both.error.c_str());
    const ScenarioResult bore = parseScenario(R"({"format": "hydroservo-scenario", "version": 1,
        "physical": {"piston_area": 1e-3, "bore_diameter": 0.05}})");
    QVERIFY2(bore.error.find("piston_area and physical.bore_diameter") != std::string::npos, bore.error.c_str());
    const ScenarioResult industrial = loadPreset(HS_PRESET_DIR, "industrial");
    QVERIFY2(industrial.error.empty(), industrial.error.c_str());
    const ScenarioResult again = parseScenario(serializeScenario(industrial.scenario));
    QVERIFY2(again.error.empty(), again.error.c_str());
    QVERIFY(again.scenario.parameters == industrial.scenario.parameters);
    QVERIFY(again.scenario.base() == industrial.scenario.base());
}

// The preset `industrial`: 50/28 mm, 210 bar, 40 l/min at 70 bar, 60 kg, as the datasheets give
// them, and its stick-slip at slow motion.
void TestSingleRod::industrialPreset()
{
    const ScenarioResult r = loadPreset(HS_PRESET_DIR, "industrial");
    QVERIFY2(r.error.empty(), r.error.c_str());
    const Parameters& p = r.scenario.parameters;
    const PhysicalBase base = r.scenario.base();
    QVERIFY(std::abs(p.area_ratio - 0.6864) < 1e-12);
    QCOMPARE(base.supplyPressure, 210e5);
    QVERIFY(std::abs(computeScales(base).bv - (40.0 / 6e4) / (0.5e-3 * std::sqrt(35e5))) < 1e-15);
    QVERIFY(std::abs(p.mass * computeScales(base).factor(PhysicalDim::Mass) - 60) < 1e-9);
    // 200 mm stroke: the stops at +-100 mm from mid-stroke; 30 cm^3 of dead volume in each chamber
    // beyond its swept half: V_A0 = A_A 100 mm + 30 cm^3, V_B0 = A_B 100 mm + 30 cm^3.
    QVERIFY(std::abs(p.stroke * p.k2 * base.maxSpoolTravel - 0.1) < 1e-12);
    const double aA = pi * 0.05 * 0.05 / 4, aB = aA - pi * 0.028 * 0.028 / 4;
    const double vA0 = p.k2 * base.pistonArea * base.maxSpoolTravel, vB0 = p.volume_ratio * vA0;
    QVERIFY(std::abs(vA0 - (aA * 0.1 + 30e-6)) < 1e-12);
    QVERIFY(std::abs(vB0 - (aB * 0.1 + 30e-6)) < 1e-12);
    const RunOutcome run = runScenario(r.scenario);
    QVERIFY2(run.ok(), run.message.c_str());
    const int sticks = static_cast<int>(run.counters.eventCount(EventKind::Stick));
    int stuck = 0;
    for (const Sample& x : run.samples)
        stuck += x.stuck() ? 1 : 0;
    qInfo("industrial: %d sticks in %g cycles, stuck in %d of %zu samples", sticks, r.scenario.cycles, stuck,
          run.samples.size());
    QVERIFY(sticks >= 40 * r.scenario.cycles); // stick-slip, many times a cycle
    QVERIFY(stuck > static_cast<int>(run.samples.size()) / 5);
    QCOMPARE(run.counters.eventCount(EventKind::StopHit), std::uint64_t{0});
}

// alpha is fittable like any numeric key: recovered from a noiseless record of a run at 0.6.
void TestSingleRod::fitAreaRatio()
{
    Scenario truth = fitcase::truth();
    truth.cycles = 2;
    truth.parameters.area_ratio = 0.6;
    truth.parameters.p1_initial = 0.6 / 1.6;
    truth.parameters.p2_initial = 1 / 1.6;
    FitProblem problem;
    problem.start = truth;
    problem.start.parameters.area_ratio = 0.85;
    problem.keys = {"area_ratio"};
    problem.measurement = fitcase::record(truth, 0);
    problem.options.maxEvaluations = 200;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    QVERIFY2(std::abs(r.parameters[0].value - 0.6) < 1e-3,
             qPrintable(QString("alpha fitted %1").arg(r.parameters[0].value)));
}

// An overrunning load: the valve held fully open for extension (z = 1, critical centre) while a
// spring pulls the piston back (viscous damping). The annulus (chamber 2, open to the return)
// expands and cavitates;
// the bore side is pushed above the supply. At rest no edge passes flow, so p1 = 1 (the supply),
// chamber 2 drained and held at p2 = 0, and the spring balances the bore's force alone:
// K y = p1 - alpha p2 = 1, y = 1 / K, whatever alpha.
void TestSingleRod::cavitationUnderOverrunningLoad()
{
    for (double alpha : {1.0, 0.5, 0.2}) {
        Parameters p = fullOpening(alpha, 1.0);
        p.spring = 0.05; // y_eq = 20
        p.y_initial = 60;
        p.p1_initial = p.p2_initial = 0.5;
        p.mass = 0.5;
        p.viscous = 0.3; // the load creeps to rest at the rate K / B
        p.rtol = 1e-8;
        p.atol = 1e-10;
        Simulator sim(p);
        std::vector<Sample> s;
        QVERIFY(sim.runTo(150, s).status == AdvanceStatus::Ok);
        QVERIFY(sim.counters().eventCount(EventKind::CavitationStart) >= 1);
        bool cavitated2 = false;
        for (const Sample& x : s)
            cavitated2 = cavitated2 || (x.cavitating2 && x.v < 0);
        QVERIFY2(cavitated2, "the annulus did not cavitate while the load overran the valve");
        const Sample& end = s.back();
        qInfo("alpha %g: y %.9f (1/K = 20), p1 %.9f, p2 %g, v %.2e", alpha, end.y, end.p1, end.p2, end.v);
        QVERIFY(std::abs(end.y - 20) < 1e-6 && std::abs(end.p1 - 1) < 1e-6 && end.p2 == 0 && std::abs(end.v) < 1e-6);
    }
}

QTEST_APPLESS_MAIN(TestSingleRod)
#include "tst_single_rod.moc"
