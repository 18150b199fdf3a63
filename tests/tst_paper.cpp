// The paper's studies (figs 5-14, valve lap, dither): each preset in resources/presets shows the
// effect it was made for, as a measured property of its own run. The assertions state the physics
// claim with a margin (orderings, ratios, thresholds), never numbers copied from an earlier run;
// docs/paper-figures.md lists the measured values and the regimes.
#include "analysis.hpp"
#include "presets.hpp"
#include "simulator.hpp"
#include "study.hpp"

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;
constexpr int kSteadyCycles = 5; // sine analyses use the last five input periods

Scenario preset(const std::string& name)
{
    const ScenarioResult r = loadPreset(HS_PRESET_DIR, name);
    if (!r.error.empty())
        qFatal("preset %s: %s", name.c_str(), r.error.c_str());
    return r.scenario;
}

// Every member of a preset (a single-run preset is its own only member).
std::vector<Scenario> members(const Scenario& s)
{
    if (s.family.empty())
        return {s};
    std::vector<Scenario> out;
    for (std::size_t i = 0; i < s.family.values.size(); ++i)
        out.push_back(s.member(i));
    return out;
}

std::vector<Sample> run(const Scenario& s)
{
    RunOutcome r = runScenario(s);
    if (!r.ok())
        qFatal("%s: simulation failed: %s", s.name.c_str(), r.message.c_str());
    return std::move(r.samples);
}

double period(const Parameters& p)
{
    return 2 * pi / p.omega;
}

// Analysis of a sine run over its last kSteadyCycles periods (past the start-up transient).
Analysis steady(const std::vector<Sample>& s, const Parameters& p)
{
    return analyse(s, p, AnalysisWindow{s.back().t - kSteadyCycles * period(p) - 1e-9, 0});
}

Analysis from(const std::vector<Sample>& s, const Parameters& p, double t0)
{
    return analyse(s, p, AnalysisWindow{t0, 0});
}

double readP1(const Sample& x)
{
    return x.p1;
}

// Harmonic distortion of a signal over the analysis window: RMS of what is left after removing
// the mean and the fundamental, over the RMS of the fundamental (0 for a pure sine).
double distortion(const std::vector<Sample>& s, const Parameters& p, const Analysis& a, double (*read)(const Sample&),
                  const Fundamental& f)
{
    double mean = 0, n = 0;
    for (const Sample& x : s)
        if (x.t >= a.windowFrom && x.t <= a.windowTo) {
            mean += read(x);
            ++n;
        }
    mean /= n;
    double residual = 0;
    for (const Sample& x : s)
        if (x.t >= a.windowFrom && x.t <= a.windowTo) {
            const double e = read(x) - mean - f.a1 * std::sin(p.omega * x.t) - f.b1 * std::cos(p.omega * x.t);
            residual += e * e;
        }
    return std::sqrt(residual / n) / (f.amplitude / std::sqrt(2.0));
}

struct StickPhase {
    double start = 0, duration = 0;
    double y = 0, z = 0;
};

// Stick phases that end in a breakaway inside the run, in time order.
std::vector<StickPhase> stickPhases(const std::vector<Sample>& s)
{
    std::vector<StickPhase> phases;
    const Sample* start = nullptr;
    for (std::size_t i = 1; i < s.size(); ++i) {
        if (!s[i - 1].stuck() && s[i].stuck())
            start = &s[i];
        if (s[i - 1].stuck() && !s[i].stuck() && start) {
            phases.push_back({start->t, s[i].t - start->t, start->y, start->spool});
            start = nullptr;
        }
    }
    return phases;
}

// Step input: stick phases that begin before the piston first reaches 90 % of the target (the
// staircase of stick-slip steps on the approach), and where the first stick happens, as a
// fraction of r.
struct Approach {
    int stepsBefore90 = 0;
    double firstStickFraction = 1;
};

Approach approach(const std::vector<Sample>& s, double r)
{
    Approach a;
    bool firstSeen = false;
    bool reached = false;
    for (std::size_t i = 1; i < s.size(); ++i) {
        reached = reached || std::abs(s[i].y) >= 0.9 * std::abs(r);
        if (!s[i - 1].stuck() && s[i].stuck()) {
            if (!firstSeen)
                a.firstStickFraction = s[i].y / r;
            firstSeen = true;
            if (!reached)
                ++a.stepsBefore90;
        }
    }
    return a;
}

double peakPressure(const Analysis& a)
{
    return std::max(a.peakP1, a.peakP2);
}
double lag(const Fundamental& f)
{
    return -f.phase;
}

} // namespace

class TestPaper : public QObject {
    Q_OBJECT
private slots:
    void presetsLoadAndSay_data();
    void presetsLoadAndSay();
    void sineRunsReachSteadyState_data();
    void sineRunsReachSteadyState();
    void fig05StickSlipWithPressureJumpAtEachReversal();
    void fig06StickPhasesGrowAsTheErrorShrinks();
    void fig07PhaseLagAndPeakPressureGrowWithInertia();
    void fig08PeakPressureAboveSupplyWithCavitation();
    void fig09ViscositySmallerMoreTriangularSamePhase();
    void fig10to12InputFrequency();
    void fig13StickSlipStepsWithSmallerGain();
    void fig14StickSlipFromFartherOutWithSmallerMagnitude();
    void lapUnderlapLowersPeakPressureALittle();
    void ditherActsMoreUnderStepThanUnderSine();
};

void TestPaper::presetsLoadAndSay_data()
{
    QTest::addColumn<QString>("name");
    for (const char* n :
         {"fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13", "fig14", "lap", "dither"})
        QTest::newRow(n) << QString(n);
}

// Every study preset loads, names itself, tells what to look for and keeps the friction of
// the stick-slip regime of docs/model.md section 6.7 (f_c = f_s = 0.18, K1 = 95.3, K2 = 200).
void TestPaper::presetsLoadAndSay()
{
    QFETCH(QString, name);
    const Scenario s = preset(name.toStdString());
    QVERIFY(!s.name.empty());
    QVERIFY(s.description.size() > 80);
    QVERIFY(s.effectiveDuration() > 0);
    for (const Scenario& m : members(s)) {
        QVERIFY(validate(m.parameters).empty());
        QCOMPARE(m.parameters.coulomb, 0.18);
        QCOMPARE(m.parameters.stiction, 0.18);
        QCOMPARE(m.parameters.k1, 95.3);
        QCOMPARE(m.parameters.k2, 200.0);
    }
}

void TestPaper::sineRunsReachSteadyState_data()
{
    QTest::addColumn<QString>("name");
    for (const char* n : {"fig05", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "lap"})
        QTest::newRow(n) << QString(n);
}

// A sine preset runs long enough that the cycle-to-cycle change has died out before the last
// kSteadyCycles periods that the other tests (and the docs) analyse.
void TestPaper::sineRunsReachSteadyState()
{
    QFETCH(QString, name);
    for (const Scenario& m : members(preset(name.toStdString()))) {
        const auto s = run(m);
        const Analysis a = analyse(s, m.parameters);
        QVERIFY2(a.steady.reached, m.name.c_str());
        QVERIFY(a.steady.afterCycles + kSteadyCycles <= a.wholeCycles);
        QCOMPARE(a.endStopContacts, 0);
    }
}

// Fig. 5: the piston sticks at every reversal; while it is stuck the valve has reversed and the
// pressure difference swings across the stiction band within a small part of the period.
void TestPaper::fig05StickSlipWithPressureJumpAtEachReversal()
{
    const Scenario sc = preset("fig05");
    const Parameters& p = sc.parameters;
    const auto s = run(sc);
    const Analysis a = steady(s, p);
    QVERIFY(a.stuckFraction > 0.03);
    QVERIFY(a.stuckFraction < 0.5);
    QVERIFY(a.stickPhases >= 2 * kSteadyCycles - 1); // one stick phase per reversal
    // Valve reversals at t = k pi / w; the pressure difference changes by more than f_s within
    // 1/20 of a period after each (a sine of the same amplitude would change by a third of that).
    const double T = period(p);
    int reversals = 0;
    for (int k = 1; k * T / 2 < a.windowTo - T / 20; ++k) {
        const double t0 = k * T / 2;
        if (t0 < a.windowFrom)
            continue;
        double lo = 1e9, hi = -1e9;
        bool stuck = false;
        for (const Sample& x : s)
            if (x.t >= t0 && x.t <= t0 + T / 20) {
                lo = std::min(lo, x.p1 - x.p2);
                hi = std::max(hi, x.p1 - x.p2);
                stuck = stuck || x.stuck();
            }
        QVERIFY2(hi - lo > p.stiction, qPrintable(QString("reversal at t = %1: swing %2").arg(t0).arg(hi - lo)));
        QVERIFY(stuck);
        ++reversals;
    }
    QVERIFY(reversals >= 2 * kSteadyCycles - 1);
}

// Fig. 6: hunting around a step target; each stick phase begins with a smaller valve opening
// K_R |r - y| and lasts longer than the one before.
void TestPaper::fig06StickPhasesGrowAsTheErrorShrinks()
{
    const Scenario sc = preset("fig06");
    const auto s = run(sc);
    const auto phases = stickPhases(s);
    QVERIFY(phases.size() >= 8);
    const double dt = sc.effectiveOutputStep();
    for (std::size_t i = 1; i < phases.size(); ++i) {
        QVERIFY2(
            phases[i].duration > phases[i - 1].duration - dt,
            qPrintable(QString("stick %1: %2 after %3").arg(i).arg(phases[i].duration).arg(phases[i - 1].duration)));
        QVERIFY(std::abs(phases[i].z) < std::abs(phases[i - 1].z));
    }
    QVERIFY(phases.back().duration > 10 * phases[1].duration);
    // The piston sticks on alternate sides of the target: it hunts, it does not creep.
    int sideChanges = 0;
    for (std::size_t i = 1; i < phases.size(); ++i)
        sideChanges += (phases[i].y - sc.parameters.step) * (phases[i - 1].y - sc.parameters.step) < 0;
    QVERIFY(sideChanges >= static_cast<int>(phases.size()) - 2);
}

// Fig. 7 / conclusion 1: the phase lag of the velocity fundamental and the peak chamber pressure
// grow with the inertia; the heaviest load drives a chamber above supply, cavitates the other and
// moves less.
void TestPaper::fig07PhaseLagAndPeakPressureGrowWithInertia()
{
    const auto family = members(preset("fig07"));
    QVERIFY(family.size() >= 3);
    std::vector<Analysis> a;
    for (const Scenario& m : family)
        a.push_back(steady(run(m), m.parameters));
    for (std::size_t i = 1; i < a.size(); ++i) {
        QVERIFY(family[i].parameters.mass > family[i - 1].parameters.mass);
        QVERIFY2(lag(a[i].velocity) > 1.2 * lag(a[i - 1].velocity), qPrintable(QString("member %1").arg(i)));
        QVERIFY2(peakPressure(a[i]) > 1.02 * peakPressure(a[i - 1]), qPrintable(QString("member %1").arg(i)));
    }
    QVERIFY(lag(a.front().velocity) > 0);
    QVERIFY(peakPressure(a.front()) < 1.0);
    QCOMPARE(a.front().cavitationTime, 0.0);
    QVERIFY(peakPressure(a.back()) > 1.0);
    QVERIFY(a.back().cavitationTime > 0);
    QVERIFY(a.back().displacement.amplitude < 0.95 * a.front().displacement.amplitude);
}

// Fig. 8: a sharp pressure peak above supply pressure while the other chamber cavitates.
void TestPaper::fig08PeakPressureAboveSupplyWithCavitation()
{
    const Scenario sc = preset("fig08");
    const Analysis a = steady(run(sc), sc.parameters);
    QVERIFY(peakPressure(a) > 1.1);
    QCOMPARE(std::min(a.minP1, a.minP2), 0.0);
    const double span = a.windowTo - a.windowFrom;
    QVERIFY(a.cavitationTime > 0.05 * span);
    QVERIFY(a.cavitationTime < 0.5 * span);
}

// Fig. 9 / conclusion 3: with more viscous friction the displacement is smaller and more
// triangular (half its peak-to-peak over its fundamental amplitude rises from about 1 for a sine
// towards pi^2 / 8 = 1.23 for a triangle), while its phase changes little.
void TestPaper::fig09ViscositySmallerMoreTriangularSamePhase()
{
    const auto family = members(preset("fig09"));
    QVERIFY(family.size() >= 3);
    std::vector<Analysis> a;
    for (const Scenario& m : family)
        a.push_back(steady(run(m), m.parameters));
    auto crest = [](const Analysis& x) {
        return (x.peakDisplacement - x.minDisplacement) / 2 / x.displacement.amplitude;
    };
    for (std::size_t i = 1; i < a.size(); ++i) {
        QVERIFY(family[i].parameters.viscous > family[i - 1].parameters.viscous);
        QVERIFY(a[i].displacement.amplitude < 0.8 * a[i - 1].displacement.amplitude);
        QVERIFY(crest(a[i]) > crest(a[i - 1]));
    }
    QVERIFY(a.back().displacement.amplitude < 0.4 * a.front().displacement.amplitude);
    QVERIFY(crest(a.back()) > crest(a.front()) + 0.05);
    // "Their phase does not alter": below 15 degrees across the family.
    QVERIFY(std::abs(a.back().displacement.phase - a.front().displacement.phase) < 15 * pi / 180);
}

// Figs. 10-12 / conclusion 4: stick-slip and strongly distorted pressures at low frequency; no
// sticking and nearly sinusoidal pressures at the middle frequency; at the high frequency the
// velocity almost vanishes with a large phase lag and the pressures are nearly sinusoidal.
void TestPaper::fig10to12InputFrequency()
{
    struct Run {
        Scenario sc;
        std::vector<Sample> s;
        Analysis a;
        double pressureDistortion;
    };
    std::vector<Run> r;
    for (const char* n : {"fig10", "fig11", "fig12"}) {
        Run x{preset(n), {}, {}, 0};
        x.s = run(x.sc);
        x.a = steady(x.s, x.sc.parameters);
        x.pressureDistortion = distortion(x.s, x.sc.parameters, x.a, readP1, x.a.pressure1);
        r.push_back(std::move(x));
    }
    const Run &low = r[0], &mid = r[1], &high = r[2];
    QVERIFY(low.sc.parameters.omega < mid.sc.parameters.omega);
    QVERIFY(mid.sc.parameters.omega < high.sc.parameters.omega);
    for (const Run& x : r) {
        QCOMPARE(x.sc.parameters.coulomb, 0.18);
        QCOMPARE(x.sc.parameters.stiction, 0.18);
    }
    // low: stick-slip at every reversal, pressures far from a sine
    QVERIFY(low.a.stuckFraction > 0.03);
    QVERIFY(low.a.stickPhases >= 2 * kSteadyCycles - 1);
    QVERIFY(low.pressureDistortion > 0.3);
    // middle: no stick phase, pressures close to a sine
    QCOMPARE(mid.a.stickPhases, 0);
    QCOMPARE(mid.a.stuckFraction, 0.0);
    QVERIFY(mid.pressureDistortion < 0.25 * low.pressureDistortion);
    QVERIFY(mid.pressureDistortion < 0.1);
    // high: velocity far below the low-frequency one, lagging by more than 90 degrees
    QVERIFY(high.a.velocity.amplitude < 0.25 * low.a.velocity.amplitude);
    QVERIFY(lag(high.a.velocity) > pi / 2);
    QVERIFY(lag(high.a.velocity) > 5 * lag(low.a.velocity));
    QVERIFY(high.pressureDistortion < 0.1);
}

// Fig. 13 / conclusion 5 (gain): the smaller the feedback gain, the more stick-slip steps on the
// way to a step target; the largest gain of the family reaches it without a stick phase.
void TestPaper::fig13StickSlipStepsWithSmallerGain()
{
    const auto family = members(preset("fig13"));
    QVERIFY(family.size() >= 3);
    std::vector<Approach> a;
    for (const Scenario& m : family) {
        QCOMPARE(m.parameters.input, InputKind::Step);
        a.push_back(approach(run(m), m.parameters.step));
    }
    for (std::size_t i = 1; i < a.size(); ++i) {
        QVERIFY(family[i].parameters.feedback_gain > family[i - 1].parameters.feedback_gain);
        QVERIFY2(
            a[i].stepsBefore90 < a[i - 1].stepsBefore90 || a[i - 1].stepsBefore90 == 0,
            qPrintable(
                QString("member %1: %2 steps after %3").arg(i).arg(a[i].stepsBefore90).arg(a[i - 1].stepsBefore90)));
        QVERIFY(a[i].firstStickFraction > a[i - 1].firstStickFraction);
    }
    QVERIFY(a.front().stepsBefore90 >= 3);
    QVERIFY(a.front().stepsBefore90 >= 2 * a[a.size() / 2].stepsBefore90);
    QCOMPARE(a.back().stepsBefore90, 0);
}

// Fig. 14 / conclusion 5 (magnitude): with a small step the spool stays unsaturated and the
// stick-slip steps begin far from the target; with a large step the spool saturates for most of
// the stroke and stick-slip appears only close to the target.
void TestPaper::fig14StickSlipFromFartherOutWithSmallerMagnitude()
{
    const auto family = members(preset("fig14"));
    QVERIFY(family.size() >= 3);
    std::vector<Approach> a;
    for (const Scenario& m : family)
        a.push_back(approach(run(m), m.parameters.step));
    for (std::size_t i = 1; i < a.size(); ++i) {
        QVERIFY(family[i].parameters.step > family[i - 1].parameters.step);
        QVERIFY(a[i].stepsBefore90 <= a[i - 1].stepsBefore90);
        QVERIFY(a[i].firstStickFraction > a[i - 1].firstStickFraction - 0.02);
    }
    QVERIFY(a.front().stepsBefore90 >= 3);
    QCOMPARE(a.back().stepsBefore90, 0);
    QVERIFY(a.front().firstStickFraction < 0.6);
    QVERIFY(a.back().firstStickFraction > 0.9);
}

// Conclusion 2: the underlapped valve has a slightly lower peak pressure than the critical-centre
// and the overlapped valve, and a visibly different pressure wave.
void TestPaper::lapUnderlapLowersPeakPressureALittle()
{
    const auto family = members(preset("lap"));
    QCOMPARE(family.size(), std::size_t(3));
    std::vector<std::vector<Sample>> s;
    std::vector<Analysis> a;
    for (const Scenario& m : family) {
        s.push_back(run(m));
        a.push_back(steady(s.back(), m.parameters));
    }
    QVERIFY(family[0].parameters.underlap > 0);
    QCOMPARE(family[1].parameters.underlap, 0.0);
    QVERIFY(family[2].parameters.underlap < 0);
    const double under = peakPressure(a[0]), critical = peakPressure(a[1]), over = peakPressure(a[2]);
    QVERIFY(under < 0.995 * critical);
    QVERIFY(under < 0.995 * over);
    QVERIFY(under > 0.9 * std::min(critical, over)); // "a little"
    // Same output step and duration: samples align in time. The pressure waves differ by more
    // than a twentieth of P_s somewhere in the last period.
    QCOMPARE(s[0].size(), s[1].size());
    const double T = period(family[0].parameters);
    double maxDiff = 0;
    for (std::size_t i = 0; i < s[0].size(); ++i)
        if (s[0][i].t >= s[0].back().t - T)
            maxDiff = std::max(maxDiff, std::abs(s[0][i].p1 - s[1][i].p1));
    QVERIFY(maxDiff > 0.05);
}

// Conclusion 6: the same dither changes the step response much more than the sine response.
// Effect = change of the stuck fraction caused by the dither, against the same run without it:
// for the sine over the last periods, for the step after the approach (t >= 100), where the
// dither-free run hunts around the target.
void TestPaper::ditherActsMoreUnderStepThanUnderSine()
{
    const auto family = members(preset("dither"));
    QCOMPARE(family.size(), std::size_t(2));
    const Scenario& sine = family[0];
    const Scenario& step = family[1];
    QCOMPARE(sine.parameters.input, InputKind::Sine);
    QCOMPARE(step.parameters.input, InputKind::Step);
    QVERIFY(sine.parameters.dither_amplitude > 0);
    QCOMPARE(step.parameters.dither_amplitude, sine.parameters.dither_amplitude);
    QCOMPARE(step.parameters.dither_omega, sine.parameters.dither_omega);
    auto without = [](Scenario s) {
        s.parameters.dither_amplitude = 0;
        return s;
    };
    const Analysis sineOn = steady(run(sine), sine.parameters);
    const Analysis sineOff = steady(run(without(sine)), sine.parameters);
    const double settle = 100;
    const Analysis stepOn = from(run(step), step.parameters, settle);
    const Analysis stepOff = from(run(without(step)), step.parameters, settle);

    const double sineEffect = std::abs(sineOn.stuckFraction - sineOff.stuckFraction);
    const double stepEffect = std::abs(stepOn.stuckFraction - stepOff.stuckFraction);
    QVERIFY(stepEffect > 0.05);
    QVERIFY(stepEffect > 3 * sineEffect);
    // Under the sine the velocity fundamental changes by a few percent only.
    QVERIFY(std::abs(sineOn.velocity.amplitude - sineOff.velocity.amplitude) < 0.1 * sineOff.velocity.amplitude);
    // Under the step the hunting (repeated breakaways) is changed qualitatively.
    QVERIFY(stepOff.breakaways >= 3);
    QVERIFY(stepOn.breakaways <= stepOff.breakaways / 3);
}

QTEST_GUILESS_MAIN(TestPaper)
#include "tst_paper.moc"
