// Regime maps (model/regime_map.hpp, model/map_overlay.hpp): the quadtree refinement on a
// synthetic classifier with a known circular boundary (every finest cell the circle crosses is
// resolved, far fewer evaluations than the full grid, no point twice); every map point's metrics
// and class equal those of the single run at that point, bit for bit; the classes of known cases;
// the axes; the analytic overlay against the program's own linearised model and against a map.
// Model code only (hs_model).
#include "linear.hpp"
#include "map_overlay.hpp"
#include "model_support.hpp"
#include "presets.hpp"
#include "regime_map.hpp"

#include <QtTest>

#include <cmath>
#include <map>
#include <set>

using namespace hs;

namespace {

using hstest::sameBits;

Scenario preset(const char* name)
{
    const ScenarioResult r = loadPreset(HS_PRESET_DIR, name);
    if (!r.error.empty())
        qFatal("preset %s: %s", name, r.error.c_str());
    return r.scenario;
}

// The synthetic map: inside a circle "stick_slip", outside "no_stick"; counts its calls.
struct Circle {
    double cx = 0.52, cy = 0.47, r = 0.31;
    Regime at(double x, double y) const { return std::hypot(x - cx, y - cy) < r ? Regime::StickSlip : Regime::NoStick; }
};

MapOptions unitOptions(int n, int levels)
{
    MapOptions o;
    o.x = {"stiction", 0.0, 1.0, false};
    o.y = {"omega", 0.0, 1.0, false};
    o.n = n;
    o.levels = levels;
    return o;
}

bool sameMetrics(const MapMetrics& a, const MapMetrics& b)
{
    for (const MapMetricSpec& m : mapMetricTable())
        if (!sameBits(m.read(a), m.read(b)))
            return false;
    return true;
}

// The metrics of the single run at a point, made on its own.
MapMetrics singleRun(const Scenario& scenario)
{
    const RunOutcome run = runScenario(scenario);
    return mapMetrics(scenario, analyse(run.samples, scenario.parameters), run.samples);
}

Regime classOf(const Scenario& s)
{
    return classify(s, singleRun(s));
}

// The Stribeck case of the overlay: steady sliding at a held spool (a far step target and a small
// feedback gain), a large cylinder (K2 = 2000 with K1 scaled so that K1/K2 is the default's), so
// that the chamber volumes and the opening hardly change along the run.
Scenario slidingScenario()
{
    Scenario s = preset("default");
    Parameters& p = s.parameters;
    p.input = InputKind::Step;
    p.friction_model = FrictionModel::Stribeck;
    p.coulomb = 0.1;
    p.stiction = 0.2;
    p.stribeck_exponent = 2;
    p.k2 = 2000;
    p.k1 = 953;
    p.step = 1000;
    p.feedback_gain = 0.2 / 1000;
    p.y_initial = -20; // the compared quarters of the run are about y = 0
    s.cycles = 0;
    s.duration = 300;
    return s;
}

// The swing (max - min) over [from, to) of the change of v from one sample to the next: the
// oscillation about a steady sliding, without the slow drift of v that follows the held opening.
double swing(std::span<const Sample> samples, double from, double to)
{
    double lo = 1e300, hi = -1e300;
    for (std::size_t k = 1; k < samples.size(); ++k)
        if (samples[k - 1].t >= from && samples[k].t < to) {
            const double d = samples[k].v - samples[k - 1].v;
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    return hi > lo ? hi - lo : 0.0;
}

} // namespace

class TestRegimeMap : public QObject {
    Q_OBJECT
private slots:
    void axes();
    void refinementResolvesACircle();
    void refinementOnAMetric();
    void pointsEqualSingleRuns();
    void classesOfKnownCases();
    void motionlessSlipsAreNotCounted();
    void overlayAgreesWithTheLinearModel();
    void overlayAgreesWithTheMap();
};

void TestRegimeMap::axes()
{
    MapAxis a;
    QVERIFY(parseMapAxis("stiction=0.18:0.5", a).empty());
    QCOMPARE(a.key, std::string("stiction"));
    QCOMPARE(a.lo, 0.18);
    QCOMPARE(a.hi, 0.5);
    QVERIFY(!a.log);
    QVERIFY(parseMapAxis("omega=0.01:1:log", a).empty());
    QVERIFY(a.log);
    QCOMPARE(axisValue(a, 0.0), 0.01);
    QCOMPARE(axisValue(a, 1.0), 1.0);
    QVERIFY(std::abs(axisValue(a, 0.5) - 0.1) < 1e-15);
    QVERIFY(parseMapAxis("physical.mass=1:10:log", a).empty());
    QVERIFY(parseMapAxis("nonsense=0:1", a).find("unknown key 'nonsense'") != std::string::npos);
    QVERIFY(parseMapAxis("input=0:1", a).find("choice") != std::string::npos);
    QVERIFY(parseMapAxis("omega=0:1:log", a).find("LO > 0") != std::string::npos);
    QVERIFY(parseMapAxis("stiction=0.5:2", a).find("stiction must be in [0, 1]") != std::string::npos);
    QVERIFY(parseMapAxis("omega=1:0.5", a).find("below HI") != std::string::npos);
    QVERIFY(parseMapAxis("omega=a:1", a).find("LO: expected a number, got 'a'") != std::string::npos);
    QVERIFY(parseMapAxis("omega=0.1:1:cubic", a).find("log or lin") != std::string::npos);
    QVERIFY(parseMapAxis("omega", a).find("KEY=LO:HI") != std::string::npos);
    MapOptions o = unitOptions(17, 4);
    QVERIFY(checkMapOptions(o).empty());
    QCOMPARE(finestPoints(o), 257);
    o.metric = "nope";
    QVERIFY(checkMapOptions(o).find("--metric 'nope'") != std::string::npos);
    o = unitOptions(1, 0);
    QVERIFY(checkMapOptions(o).find("--n 1") != std::string::npos);
    bool ran = false;
    const MapResult refused = buildMap(o, [&](std::span<const std::array<double, 2>>) {
        ran = true;
        return std::vector<MapValue>{};
    });
    QVERIFY(!ran && refused.points.empty() && !refused.error.empty());
}

void TestRegimeMap::refinementResolvesACircle()
{
    // 17 x 17 coarse points refined 4 times: the class boundary as fine as a 257 x 257 grid.
    const MapOptions o = unitOptions(17, 4);
    const Circle circle;
    std::size_t calls = 0;
    const MapEvaluator evaluate = [&](std::span<const std::array<double, 2>> points) {
        ++calls;
        std::vector<MapValue> out(points.size());
        for (std::size_t k = 0; k < points.size(); ++k)
            out[k].regime = circle.at(points[k][0], points[k][1]);
        return out;
    };
    std::vector<std::size_t> progress;
    const MapResult map = buildMap(o, evaluate, [&](std::size_t done) { progress.push_back(done); });
    QVERIFY(!map.cancelled);
    const int n = finestPoints(o);
    std::set<std::pair<int, int>> seen;
    for (const MapPoint& p : map.points) {
        QVERIFY2(seen.insert({p.i, p.j}).second, "a point was run twice");
        QCOMPARE(p.x, axisValue(o.x, p.i / double(n - 1)));
        QCOMPARE(p.y, axisValue(o.y, p.j / double(n - 1)));
    }
    // Every finest cell the circle crosses (its exact corners disagree) has all four corners run.
    std::size_t crossed = 0;
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const auto at = [&](int a, int b) { return circle.at(a / double(n - 1), b / double(n - 1)); };
            const Regime c = at(i, j);
            if (at(i + 1, j) == c && at(i, j + 1) == c && at(i + 1, j + 1) == c)
                continue;
            ++crossed;
            for (const auto& q : {std::pair{i, j}, std::pair{i + 1, j}, std::pair{i, j + 1}, std::pair{i + 1, j + 1}})
                QVERIFY2(seen.count(q), qPrintable(QString("finest cell (%1, %2) not resolved").arg(i).arg(j)));
        }
    QVERIFY(crossed > 400);
    const double share = double(map.points.size()) / (double(n) * n);
    qInfo("circle: %zu evaluations of %d (%.1f %%), %zu calls, %zu finest cells crossed", map.points.size(), n * n,
          100 * share, calls, crossed);
    QVERIFY(share < 0.15);
    // One call per round: the coarse grid, then at least one per level.
    QCOMPARE(map.runsPerLevel.size(), std::size_t(5));
    QCOMPARE(map.runsPerLevel[0], std::size_t(17 * 17));
    QVERIFY(calls >= 5 && calls < 40);
    QCOMPARE(progress.size(), calls);
    QCOMPARE(progress.back(), map.points.size());
    // A cancel before the start runs nothing.
    std::atomic<bool> cancel{true};
    const MapResult none = buildMap(o, evaluate, {}, &cancel);
    QVERIFY(none.cancelled);
    QVERIFY(none.points.empty());
}

void TestRegimeMap::refinementOnAMetric()
{
    // One class everywhere and a metric that jumps across x = 0.3: only a metric refines.
    MapOptions o = unitOptions(9, 3);
    const MapEvaluator evaluate = [](std::span<const std::array<double, 2>> points) {
        std::vector<MapValue> out(points.size());
        for (std::size_t k = 0; k < points.size(); ++k) {
            out[k].regime = Regime::StickSlip;
            out[k].metrics.stuckFraction = points[k][0] < 0.3 ? 0.1 : 0.5;
        }
        return out;
    };
    QCOMPARE(buildMap(o, evaluate).points.size(), std::size_t(81));
    o.metric = "stuck_fraction";
    o.tolerance = 0.2;
    const MapResult map = buildMap(o, evaluate);
    QVERIFY(map.points.size() > 81);
    for (const MapPoint& p : map.points)
        if (p.level > 0)
            QVERIFY(std::abs(p.x - 0.3) <= 0.125 + 1e-12);
    o.tolerance = 0.5;
    QCOMPARE(buildMap(o, evaluate).points.size(), std::size_t(81));
}

void TestRegimeMap::pointsEqualSingleRuns()
{
    // A small refined map of the default sine over (stiction, omega): each point as its own run.
    Scenario base = preset("default");
    base.cycles = 4;
    MapOptions o;
    QVERIFY(parseMapAxis("stiction=0.18:0.6", o.x).empty());
    QVERIFY(parseMapAxis("omega=0.2:3:log", o.y).empty());
    o.n = 4;
    o.levels = 1;
    BatchOptions batch;
    batch.threads = 2;
    const MapResult map = buildMap(o, scenarioEvaluator(base, o, batch));
    QVERIFY(map.points.size() >= 16);
    std::set<Regime> classes;
    for (const MapPoint& p : map.points) {
        const BatchCase c = mapCase(base, o, p.x, p.y);
        QVERIFY(c.error.empty());
        QCOMPARE(c.scenario.parameters.stiction, p.x);
        QCOMPARE(c.scenario.parameters.omega, p.y);
        QCOMPARE(p.value.status, RunStatus::Ok);
        const MapMetrics single = singleRun(c.scenario);
        QVERIFY2(sameMetrics(p.value.metrics, single), qPrintable(QString("point (%1, %2)").arg(p.x).arg(p.y)));
        QCOMPARE(p.value.regime, classify(c.scenario, single));
        classes.insert(p.value.regime);
    }
    // The map has both sides of the boundary, and refined it.
    QVERIFY(classes.count(Regime::StickSlip) && classes.count(Regime::NoStick));
    QVERIFY(map.runsPerLevel.size() == 2 && map.runsPerLevel[1] > 0);

    // A refused point keeps its message and the class "none", and stops nothing.
    MapOptions bad = o;
    QVERIFY(parseMapAxis("coulomb=0.1:0.5", bad.x).empty()); // coulomb > stiction = 0.18 is refused
    bad.levels = 0;
    bad.n = 2;
    const MapResult refused = buildMap(bad, scenarioEvaluator(base, bad, batch));
    QCOMPARE(refused.points.size(), std::size_t(4));
    QCOMPARE(refused.points[1].value.status, RunStatus::Refused);
    QCOMPARE(refused.points[1].value.regime, Regime::None);
    QVERIFY(!refused.points[1].value.message.empty());
    QCOMPARE(refused.points[0].value.status, RunStatus::Ok);
}

void TestRegimeMap::classesOfKnownCases()
{
    Scenario s = preset("default");
    s.cycles = 10;
    QCOMPARE(classOf(s), Regime::StickSlip); // two stick phases per cycle (docs/model.md 6.7)
    Scenario free = s;
    free.parameters.coulomb = free.parameters.stiction = 0;
    QCOMPARE(classOf(free), Regime::NoStick);

    // Hunting is a late oscillation that does not die out, with or without stick. The swing of y
    // over [from, to), from the samples alone, shows which runs die out.
    const auto ySwing = [](std::span<const Sample> samples, double from, double to) {
        double lo = 1e300, hi = -1e300;
        for (const Sample& x : samples)
            if (x.t >= from && x.t < to) {
                lo = std::min(lo, x.y);
                hi = std::max(hi, x.y);
            }
        return hi > lo ? hi - lo : 0.0;
    };
    // f_s > f_c: each stick leaves an error that the feedback builds up to f_s again, for ever (on a
    // run twice as long, the second half's last quarter swings as much as the first's).
    Scenario sticky = preset("map-hunting");
    sticky.parameters.stiction = 0.3;
    sticky.parameters.feedback_gain = 0.16;
    const MapMetrics ms = singleRun(sticky);
    QVERIFY(ms.huntingAmplitude > 1e-3 * 20);
    QVERIFY(ms.lateStickPhases >= 1);
    QCOMPARE(classify(sticky, ms), Regime::Hunting);
    Scenario longer = sticky;
    longer.duration = 2 * sticky.duration;
    const std::vector<Sample> ls = runScenario(longer).samples;
    QVERIFY(ySwing(ls, 450, 600) >= 0.9 * ySwing(ls, 150, 300));
    // f_s = f_c (the step-hunting preset): the load still sticks and breaks away around r in the
    // last quarter, but every stick error is smaller than the one before: a decaying transient.
    const Scenario dying = preset("step-hunting");
    const MapMetrics md = singleRun(dying);
    QVERIFY(md.lateStickPhases >= 1);
    QVERIFY(md.huntingAmplitude > 1e-3 * 20);
    const std::vector<Sample> ds = runScenario(dying).samples;
    QVERIFY(ySwing(ds, 225, 301) < 0.8 * ySwing(ds, 150, 225));
    QCOMPARE(classify(dying, md), Regime::Settled);
    Scenario damped = dying;
    damped.parameters.viscous = 5; // stuck short of the target for good
    QCOMPARE(classOf(damped), Regime::Settled);
    // No friction: the linearised loop is unstable for K_R > B / M (docs/model.md 12.5) and hunts
    // in a limit cycle without ever sticking; above the line the oscillation dies out.
    Scenario smooth = preset("map-hunting");
    smooth.parameters.coulomb = smooth.parameters.stiction = 0;
    smooth.parameters.feedback_gain = 0.8;
    smooth.parameters.viscous = 0.3; // B / M = 0.6 < K_R
    const MapMetrics mf = singleRun(smooth);
    QCOMPARE(mf.lateStickPhases, 0);
    QCOMPARE(classify(smooth, mf), Regime::Hunting);
    smooth.parameters.viscous = 0.5; // B / M = 1 > K_R
    QCOMPARE(classOf(smooth), Regime::Settled);

    Scenario pumped = s; // a slow, large sine drives the piston into a stop
    pumped.parameters.amplitude = 2;
    pumped.parameters.omega = 0.005;
    pumped.cycles = 1;
    const MapMetrics mp = singleRun(pumped);
    QVERIFY(mp.endStopFraction > 0.01);
    QVERIFY(mp.cavitationFraction > 0.01); // held at a stop, the draining chamber cavitates
    QCOMPARE(classify(pumped, mp), Regime::Cavitating);
    MapThresholds noCavitation;
    noCavitation.cavitation = 1;
    QCOMPARE(classify(pumped, mp, noCavitation), Regime::EndStops);
}

void TestRegimeMap::motionlessSlipsAreNotCounted()
{
    // f_s = f_c, K_R = 0.3: the hunting dies out, the load comes to rest at r to round-off, and
    // then it "breaks away" at |F_d| = f_s with no net force, creeps by round-off and sticks again,
    // over and over. From the samples: every slip, its largest |y - y_stuck| and whether it counts.
    Scenario s = preset("map-hunting");
    s.parameters.feedback_gain = 0.3;
    const RunOutcome run = runScenario(s);
    const std::vector<Sample>& x = run.samples;
    const Analysis a = analyse(x, s.parameters);
    const double late = x.back().t - 0.25 * (x.back().t - x.front().t);
    int slips = 0, motionless = 0, lateMoved = 0, lateMotionless = 0, roundoff = 0;
    for (std::size_t k = 1; k < x.size(); ++k) {
        if (!(x[k - 1].stuck() && !x[k].stuck()))
            continue;
        const double y0 = x[k - 1].y;
        double excursion = 0;
        std::size_t e = k;
        for (; e < x.size() && !x[e].stuck(); ++e)
            excursion = std::max(excursion, std::abs(x[e].y - y0));
        if (e == x.size())
            break;
        excursion = std::max(excursion, std::abs(x[e].y - y0));
        ++slips;
        const bool moved = excursion > s.parameters.atol + s.parameters.rtol * std::abs(y0);
        motionless += moved ? 0 : 1;
        if (x[e].t >= late) {
            ++(moved ? lateMoved : lateMotionless);
            roundoff += excursion < 1e-12 ? 1 : 0;
        }
    }
    // It is real: the slips of the last quarter move nothing at all (below 1e-12, round-off of
    // y = 20); earlier ones that move less than the integrator's tolerance are not resolved either.
    QVERIFY2(
        roundoff >= 5 && roundoff == lateMotionless,
        qPrintable(QString("%1 slips late without motion, %2 within the tolerance").arg(roundoff).arg(lateMotionless)));
    QCOMPARE(slips, a.stickPhases);
    const MapMetrics m = mapMetrics(s, a, x);
    QCOMPARE(m.lateStickPhases, lateMoved);
    QCOMPARE(m.stickPhasesPerCycle, double(a.stickPhases - motionless));
    QCOMPARE(m.breakaways, a.breakaways - motionless);
    QCOMPARE(classify(s, m), Regime::Settled);
    // Where every slip moves the load (stick-slip hunting, f_s > f_c; the default sine), the counts
    // are the analysis's.
    Scenario sticky = s;
    sticky.parameters.stiction = 0.3;
    Scenario sine = preset("default");
    sine.cycles = 6;
    for (const Scenario& c : {sticky, sine}) {
        const RunOutcome r = runScenario(c);
        const Analysis ca = analyse(r.samples, c.parameters);
        const MapMetrics cm = mapMetrics(c, ca, r.samples);
        QVERIFY(ca.stickPhases > 5);
        QCOMPARE(cm.breakaways, ca.breakaways);
        QCOMPARE(cm.stickPhasesPerCycle, c.parameters.input == InputKind::Step
                                             ? double(ca.stickPhases)
                                             : double(ca.stickPhases) / double(ca.wholeCycles));
    }
}

void TestRegimeMap::overlayAgreesWithTheLinearModel()
{
    // The margin (12.3) against the eigenvalues of the program's own linearisation (linear.hpp)
    // at the steady sliding point: the same sign, and zero where the pair crosses the axis.
    const Scenario s = slidingScenario();
    int stable = 0, unstable = 0;
    for (double vs : {0.05, 0.1, 0.2, 0.3, 0.5, 1.0})
        for (double b : {0.0, 0.02, 0.05, 0.1, 0.2}) {
            Parameters p = s.parameters;
            p.stribeck_velocity = vs;
            p.viscous = b;
            const double z0 = 0.2;
            const SlidingStability st = slidingStability(p, z0);
            QVERIFY(st.exists);
            OperatingPoint op;
            const double p2 = st.velocity * st.velocity / (2 * z0 * z0);
            op.x = {1 - p2, p2, 0.0, st.velocity, 0.0};
            op.spool = z0;
            const Linearisation lin = linearise(p, op);
            QVERIFY2(lin.error.empty(), lin.error.c_str());
            // The steady sliding of (12.1) is an equilibrium of the full right-hand side: the
            // pressures hold and the load force (viscous and Stribeck friction) balances p1 - p2.
            QVERIFY2(std::abs(lin.f0[P1]) < 1e-9 && std::abs(lin.f0[P2]) < 1e-9 && std::abs(lin.f0[V]) < 1e-9,
                     qPrintable(QString("f0 %1 %2 %3").arg(lin.f0[P1]).arg(lin.f0[P2]).arg(lin.f0[V])));
            double maxRe = -1e300;
            for (const auto& l : lin.eigenvalues)
                if (std::abs(l.imag()) > 1e-9)
                    maxRe = std::max(maxRe, l.real());
            QVERIFY(lin.oscillatory);
            // The pair's real part is -margin / (2 M) (the trace of the (d, v) block over 2).
            QVERIFY2(std::abs(maxRe + st.margin / (2 * p.mass)) < 1e-5,
                     qPrintable(QString("v_s %1 B %2: Re %3, margin %4").arg(vs).arg(b).arg(maxRe).arg(st.margin)));
            (st.margin > 0 ? stable : unstable)++;
        }
    QVERIFY(stable > 3 && unstable > 3);
    Parameters coulombOnly = s.parameters;
    coulombOnly.friction_model = FrictionModel::Coulomb;
    QVERIFY(slidingStability(coulombOnly, 0.2).margin > 0); // no falling branch: always stable
    Parameters leaky = s.parameters;
    leaky.leak_internal = 0.01;
    QVERIFY(!slidingStability(leaky, 0.2).why.empty());
}

void TestRegimeMap::overlayAgreesWithTheMap()
{
    // A map over (v_s, B) of sliding at a held opening z0 = K_R (r - y0) = 0.1: a point is
    // "oscillating" (StickSlip here) when the velocity's swing over the last quarter of the run is
    // at least 0.95 times its swing over the third quarter (a growing or saturated oscillation),
    // else "steady" (NoStick: the start's transient decays). The evaluator is the batch runner's,
    // with its reduce hook, so the refinement is the one of a real map.
    Scenario base = slidingScenario();
    base.parameters.feedback_gain = 0.1 / 1000;
    MapOptions o;
    QVERIFY(parseMapAxis("stribeck_velocity=0.02:1:log", o.x).empty());
    QVERIFY(parseMapAxis("viscous=0:0.8", o.y).empty());
    o.n = 9;
    o.levels = 2;
    const MapEvaluator evaluate = [&](std::span<const std::array<double, 2>> points) {
        std::vector<BatchCase> cases;
        for (const auto& q : points)
            cases.push_back(mapCase(base, o, q[0], q[1]));
        std::vector<MapValue> out(points.size());
        BatchOptions batch;
        batch.threads = 2;
        batch.reduce = [&](std::size_t index, const Scenario&, std::span<const Sample> samples, const BatchRun&) {
            const double end = samples.back().t;
            const double third = swing(samples, 0.5 * end, 0.75 * end), fourth = swing(samples, 0.75 * end, end);
            out[index].regime = fourth > 1e-6 && fourth >= 0.95 * third ? Regime::StickSlip : Regime::NoStick;
        };
        const BatchResult r = runBatch(cases, batch);
        for (std::size_t k = 0; k < out.size(); ++k)
            out[k].status = r.runs[k].summary.status;
        return out;
    };
    const MapResult map = buildMap(o, evaluate);
    const int n = finestPoints(o);
    QVERIFY(map.points.size() < std::size_t(n * n) / 2);
    std::map<int, std::map<int, Regime>> columns;
    for (const MapPoint& p : map.points) {
        QCOMPARE(p.value.status, RunStatus::Ok);
        columns[p.i][p.j] = p.value.regime;
    }
    // The analytic line at the opening of the compared quarters' middle (y = 0).
    const std::vector<std::array<double, 2>> line = slidingBoundary(base, o, 0.0, n, 512);
    const double h = (o.y.hi - o.y.lo) / (n - 1);
    int compared = 0, subcritical = 0;
    for (const auto& [i, column] : columns) {
        const double x = axisValue(o.x, i / double(n - 1));
        std::vector<double> analytic;
        for (const auto& q : line)
            if (q[0] == x)
                analytic.push_back(q[1]);
        QVERIFY(analytic.size() <= 1); // the margin grows with B: one crossing at most
        // The numerical boundary: the highest oscillating point and the lowest steady one above it.
        double oscillating = -1, steady = -1;
        for (const auto& [j, regime] : column)
            if (regime == Regime::StickSlip)
                oscillating = o.y.lo + j * h;
        for (const auto& [j, regime] : column)
            if (regime == Regime::NoStick && o.y.lo + j * h > oscillating) {
                steady = o.y.lo + j * h;
                break;
            }
        if (analytic.empty())
            continue;
        const double b = analytic.front();
        // Below the line steady sliding is linearly unstable: every point there oscillates.
        for (const auto& [j, regime] : column)
            if (o.y.lo + j * h < b - h)
                QVERIFY2(
                    regime == Regime::StickSlip,
                    qPrintable(QString("v_s %1, B %2 below the line %3 is steady").arg(x).arg(o.y.lo + j * h).arg(b)));
        // Where steady sliding sits on the rising side of the slope's magnitude (v0 <= v_s) the
        // instability is born small (supercritical): the map's boundary is the line, within one
        // finest cell. Beyond (v0 > v_s, the falling branch's tail) the breakaway's large swing
        // reaches the steeper slope at lower speed, and stick-slip goes on above the line
        // (subcritical, stable sliding and a limit cycle side by side): the map's boundary lies higher.
        Parameters p = mapCase(base, o, x, b).scenario.parameters;
        const SlidingStability st = slidingStability(p, heldSpool(p, 0.0));
        QVERIFY(st.exists);
        if (st.velocity > p.stribeck_velocity) {
            QVERIFY(oscillating < 0 || oscillating >= b - h);
            ++subcritical;
            continue;
        }
        ++compared;
        const double top = oscillating < 0 ? o.y.lo : oscillating;
        const double bottom = steady < 0 ? o.y.hi : steady;
        QVERIFY2(bottom - top <= h * (1 + 1e-9), qPrintable(QString("v_s %1: the boundary is not resolved").arg(x)));
        QVERIFY2(
            b >= top - h && b <= bottom + h,
            qPrintable(QString("v_s %1: map boundary in [%2, %3], analytic %4").arg(x).arg(top).arg(bottom).arg(b)));
    }
    qInfo("overlay: %d columns within one finest cell of the line, %d subcritical columns above it, %zu runs of %d",
          compared, subcritical, map.points.size(), n * n);
    QVERIFY(compared >= 10);
}

QTEST_GUILESS_MAIN(TestRegimeMap)
#include "tst_regime_map.moc"
