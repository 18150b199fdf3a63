// The friction ladder (docs/model.md section 7), checked against results that do not come from the
// program: the Stribeck formula written out here, the breakaway threshold |F_d| = f_s (+ c (p1 + p2)
// with seal friction) at the located events, the limits f_s = f_c (a Stribeck run is the Coulomb
// run bit for bit) and v_s -> infinity (the Coulomb run with f_c raised to f_s, with the error
// falling as v_s^-delta), the slope of the Stribeck curve against the derivative of the formula and
// its place in the linearised model, the validation messages and the physical unit of c.
#include "cli_support.hpp"
#include "friction.hpp"
#include "linear.hpp"
#include "model_support.hpp"
#include "presets.hpp"
#include "scenario.hpp"
#include "simulator.hpp"
#include "units.hpp"

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

using namespace hs;
using hstest::runSamples;
using hstest::sameSample;

namespace {

// docs/model.md (7.3) written out: the Stribeck sliding force of direction s at |v|.
double stribeckOfModelMd(double fc, double fs, double vs, double delta, int s, double v)
{
    return s * (fc + (fs - fc) * std::exp(-std::pow(std::abs(v) / vs, delta)));
}

// The derivative of that formula in v (by hand: d/dv exp(-(|v|/v_s)^delta) on either branch).
double stribeckSlopeOfModelMd(double fc, double fs, double vs, double delta, double v)
{
    const double r = std::abs(v) / vs;
    return -(fs - fc) * delta / vs * std::pow(r, delta - 1.0) * std::exp(-std::pow(r, delta));
}

int directionOf(Motion m)
{
    return m == Motion::SlipForward ? +1 : m == Motion::SlipBackward ? -1 : 0;
}

// A slow sine with a Stribeck dip: f_c = 0.1, f_s = 0.2, v_s = 0.05.
Parameters stribeckSystem(double delta)
{
    Parameters p;
    p.friction_model = FrictionModel::Stribeck;
    p.coulomb = 0.1;
    p.stiction = 0.2;
    p.stribeck_velocity = 0.05;
    p.stribeck_exponent = delta;
    p.amplitude = 0.3;
    return p;
}

double period(const Parameters& p)
{
    return 2 * std::numbers::pi / p.omega;
}

std::vector<Event> eventsOfRun(const Parameters& p, double duration)
{
    Simulator sim(p);
    std::vector<Sample> out;
    if (sim.runTo(duration, out).status != AdvanceStatus::Ok)
        qFatal("simulation failed");
    return sim.events();
}

double maxAbsDifference(const std::vector<Sample>& a, const std::vector<Sample>& b, double Sample::*member)
{
    double d = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        d = std::max(d, std::abs(a[i].*member - b[i].*member));
    return d;
}

} // namespace

class TestFrictionLadder : public QObject {
    Q_OBJECT
private slots:
    void stribeckForceIsTheFormula_data();
    void stribeckForceIsTheFormula();
    void stribeckBreakawayAtStiction();
    void flatStribeckIsCoulombBitForBit_data();
    void flatStribeckIsCoulombBitForBit();
    void largeStribeckVelocityIsCoulombAtStiction();
    void sealFrictionBreakaway_data();
    void sealFrictionBreakaway();
    void sealFrictionThresholdAndForce();
    void slopeIsTheDerivative();
    void linearModelTakesTheSlope();
    void characteristicDrawsTheDip();
    void validationNamesTheKey();
    void oldScenariosLoadAsCoulomb();
    void sealFrictionUnit();
    void presetsShowTheirClaims();
    void cliTakesTheNewKeys();
};

void TestFrictionLadder::stribeckForceIsTheFormula_data()
{
    QTest::addColumn<double>("delta");
    QTest::newRow("delta = 2") << 2.0;
    QTest::newRow("delta = 1") << 1.0;
    QTest::newRow("delta = 0.7") << 0.7;
    QTest::newRow("delta = 3.5") << 3.5;
}

// In every slipping sample of a run, F_f is the formula at the sample's v to round-off; the run
// does slip at speeds across the dip (a few v_s) and sticks.
void TestFrictionLadder::stribeckForceIsTheFormula()
{
    QFETCH(double, delta);
    const Parameters p = stribeckSystem(delta);
    const std::vector<Sample> samples = runSamples(p, 3 * period(p));
    int slipping = 0, inDip = 0, stuck = 0;
    for (const Sample& s : samples) {
        const int dir = directionOf(s.motion);
        if (s.stuck())
            ++stuck;
        if (dir == 0)
            continue;
        ++slipping;
        if (std::abs(s.v) > 0.2 * p.stribeck_velocity && std::abs(s.v) < 3 * p.stribeck_velocity)
            ++inDip;
        const double expected = stribeckOfModelMd(p.coulomb, p.stiction, p.stribeck_velocity, delta, dir, s.v);
        QVERIFY2(std::abs(s.friction - expected) <= 1e-15, qPrintable(QString("F_f = %1, formula %2 at v = %3")
                                                                          .arg(s.friction, 0, 'g', 17)
                                                                          .arg(expected, 0, 'g', 17)
                                                                          .arg(s.v)));
    }
    QVERIFY(slipping > 100);
    QVERIFY(inDip > 10);
    QVERIFY(stuck > 10);
}

// Every breakaway sits where |F_d| = f_s to 1e-9, and the Stribeck force starts there at f_s.
void TestFrictionLadder::stribeckBreakawayAtStiction()
{
    const Parameters p = stribeckSystem(2.0);
    const ServoModel model(p);
    int breakaways = 0;
    for (const Event& e : eventsOfRun(p, 4 * period(p))) {
        if (e.kind != EventKind::Breakaway)
            continue;
        ++breakaways;
        const double fd = e.state[P1] - e.state[P2] - p.spring * e.state[Y];
        QVERIFY2(std::abs(std::abs(fd) - p.stiction) < 1e-9,
                 qPrintable(QString("|F_d| = %1").arg(std::abs(fd), 0, 'g', 15)));
        const double friction = model.evaluate(Mode{e.to, false, false}, e.t, e.state).friction;
        QVERIFY(std::abs(std::abs(friction) - p.stiction) < 1e-12);
    }
    QVERIFY(breakaways >= 6);
}

void TestFrictionLadder::flatStribeckIsCoulombBitForBit_data()
{
    QTest::addColumn<QString>("preset");
    QTest::newRow("default") << "default";
    QTest::newRow("step-hunting") << "step-hunting";
    QTest::newRow("fig05") << "fig05";
}

// With f_s = f_c the Stribeck term vanishes: every signal of the run equals the Coulomb run's.
void TestFrictionLadder::flatStribeckIsCoulombBitForBit()
{
    QFETCH(QString, preset);
    const ScenarioResult s = loadPreset(HS_PRESET_DIR, preset.toStdString());
    QVERIFY2(s.error.empty(), s.error.c_str());
    Parameters coulomb = s.scenario.parameters;
    coulomb.stiction = coulomb.coulomb;
    Parameters stribeck = coulomb;
    stribeck.friction_model = FrictionModel::Stribeck;
    stribeck.stribeck_velocity = 0.01;
    const double duration = coulomb.input == InputKind::Sine ? 2 * period(coulomb) : 100.0;
    const std::vector<Sample> a = runSamples(coulomb, duration);
    const std::vector<Sample> b = runSamples(stribeck, duration);
    QCOMPARE(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        QVERIFY2(sameSample(a[i], b[i]), qPrintable(QString("sample %1 differs").arg(i)));
}

// As v_s grows the Stribeck run approaches the Coulomb run with f_c raised to f_s: at |v| <= V the
// force differs by at most (f_s - f_c) (V / v_s)^2 (delta = 2), so a tenfold v_s divides the
// distance by about a hundred.
void TestFrictionLadder::largeStribeckVelocityIsCoulombAtStiction()
{
    Parameters limit = stribeckSystem(2.0);
    limit.amplitude = 1.0;
    limit.friction_model = FrictionModel::Coulomb;
    limit.coulomb = limit.stiction;
    const double duration = 2 * period(limit);
    const std::vector<Sample> reference = runSamples(limit, duration);
    const double yScale = maxAbsDifference(reference, std::vector<Sample>(reference.size()), &Sample::y);
    std::vector<double> distance;
    for (double vs : {10.0, 100.0}) {
        Parameters p = stribeckSystem(2.0);
        p.amplitude = 1.0;
        p.stribeck_velocity = vs;
        distance.push_back(maxAbsDifference(runSamples(p, duration), reference, &Sample::y) / yScale);
    }
    qInfo("relative distance in y: %.3g at v_s = 10, %.3g at v_s = 100", distance[0], distance[1]);
    QVERIFY(distance[1] < 1e-3);
    QVERIFY(distance[1] < distance[0] / 30);
    QVERIFY(distance[0] > 0);
}

void TestFrictionLadder::sealFrictionBreakaway_data()
{
    QTest::addColumn<int>("law");
    QTest::addColumn<int>("input");
    QTest::newRow("coulomb, sine") << int(FrictionModel::Coulomb) << int(InputKind::Sine);
    QTest::newRow("stribeck, sine") << int(FrictionModel::Stribeck) << int(InputKind::Sine);
    QTest::newRow("coulomb, step") << int(FrictionModel::Coulomb) << int(InputKind::Step);
}

// While the piston is held the pressures move the seal friction's threshold; each located
// breakaway sits where |F_d| = f_s + c (p1 + p2) of the event's own pressures, which differs from
// f_s alone by far more than the tolerance (so the test would see the threshold ignored).
void TestFrictionLadder::sealFrictionBreakaway()
{
    QFETCH(int, law);
    QFETCH(int, input);
    // The sine in the Stribeck system, the step in the hunting system of the default preset.
    Parameters p = input == int(InputKind::Sine) ? stribeckSystem(2.0) : Parameters{};
    p.friction_model = static_cast<FrictionModel>(law);
    p.input = static_cast<InputKind>(input);
    p.seal_friction = 0.05;
    int breakaways = 0;
    double seal = 1e300;
    for (const Event& e : eventsOfRun(p, p.input == InputKind::Sine ? 3 * period(p) : 200.0)) {
        if (e.kind != EventKind::Breakaway)
            continue;
        ++breakaways;
        const double fd = e.state[P1] - e.state[P2] - p.spring * e.state[Y];
        const double threshold = p.stiction + p.seal_friction * (e.state[P1] + e.state[P2]);
        QVERIFY2(std::abs(std::abs(fd) - threshold) < 1e-9, qPrintable(QString("|F_d| = %1, f_s + c (p1 + p2) = %2")
                                                                           .arg(std::abs(fd), 0, 'g', 15)
                                                                           .arg(threshold, 0, 'g', 15)));
        seal = std::min(seal, std::abs(fd) - p.stiction);
    }
    QVERIFY(breakaways >= 3);
    QVERIFY(seal > 1e-3);
}

// The law's threshold and sliding force at a state: both grow by c (p1 + p2).
void TestFrictionLadder::sealFrictionThresholdAndForce()
{
    Parameters p;
    p.coulomb = 0.1;
    p.stiction = 0.15;
    p.seal_friction = 0.04;
    const StateVector x{0.9, 0.35, 3.0, 0.2};
    const double seal = 0.04 * (0.9 + 0.35);
    QCOMPARE(stictionLimit(p, x), 0.15 + seal);
    QCOMPARE(breakawayMargin(p, -0.3, x), 0.3 - (0.15 + seal));
    QCOMPARE(frictionForce(p, FrictionBranch::Sliding, +1, 0.0, x), 0.1 + seal);
    QCOMPARE(frictionForce(p, FrictionBranch::Sliding, -1, 0.0, x), -(0.1 + seal));
    QCOMPARE(motionFromRest(p, 0.15 + seal - 1e-9, x), Motion::Stuck);
    QCOMPARE(motionFromRest(p, -(0.15 + seal + 1e-9), x), Motion::SlipBackward);
    p.friction_model = FrictionModel::Stribeck;
    QVERIFY(std::abs(frictionForce(p, FrictionBranch::Sliding, +1, 0.0, x) -
                     (seal + stribeckOfModelMd(0.1, 0.15, p.stribeck_velocity, 2.0, +1, 0.2))) < 1e-15);
}

// slidingFrictionSlope against the hand derivative of the formula and against central differences
// of the force.
void TestFrictionLadder::slopeIsTheDerivative()
{
    for (double delta : {0.7, 1.0, 2.0, 3.0}) {
        Parameters p = stribeckSystem(delta);
        p.seal_friction = 0.03;
        for (double v : {-0.3, -0.05, -0.01, 0.004, 0.03, 0.05, 0.12}) {
            const StateVector x{0.6, 0.4, 0.0, v};
            const StateVector slope = slidingFrictionSlope(p, x);
            const double expected = stribeckSlopeOfModelMd(p.coulomb, p.stiction, p.stribeck_velocity, delta, v);
            QVERIFY(std::abs(slope[V] - expected) <= 1e-12 * std::max(1.0, std::abs(expected)));
            const int s = v > 0 ? 1 : -1;
            const double h = 1e-7;
            StateVector up = x, down = x;
            up[V] += h;
            down[V] -= h;
            const double numeric = (frictionForce(p, FrictionBranch::Sliding, s, 0, up) -
                                    frictionForce(p, FrictionBranch::Sliding, s, 0, down)) /
                                   (2 * h);
            QVERIFY2(std::abs(slope[V] - numeric) <= 1e-5 * std::max(1.0, std::abs(expected)),
                     qPrintable(QString("delta %1 v %2: %3 vs %4").arg(delta).arg(v).arg(slope[V]).arg(numeric)));
            QCOMPARE(slope[P1], s * 0.03);
            QCOMPARE(slope[P2], s * 0.03);
            QCOMPARE(slope[Y], 0.0);
        }
        // At v = 0: the mean of both branches.
        const StateVector rest = slidingFrictionSlope(p, StateVector{0.6, 0.4, 0.0, 0.0});
        QCOMPARE(rest[P1], 0.0);
        const double atZero = delta > 1    ? 0.0
                              : delta == 1 ? -(p.stiction - p.coulomb) / p.stribeck_velocity
                                           : -std::numeric_limits<double>::infinity();
        QCOMPARE(rest[V], atZero);
    }
}

// The linear model's dv/dt row carries -(B + dF_f/dv) / M at the operating velocity: a viscous
// B = -dF_f/dv cancels the slope exactly; the note names the negative damping of the dip.
void TestFrictionLadder::linearModelTakesTheSlope()
{
    Parameters p = stribeckSystem(2.0);
    OperatingPoint op = defaultOperatingPoint(p);
    op.x[V] = 0.04;
    const double slope = stribeckSlopeOfModelMd(p.coulomb, p.stiction, p.stribeck_velocity, 2.0, 0.04);
    QVERIFY(slope < -1.0);
    const Linearisation lin = linearise(p, op);
    QVERIFY2(lin.error.empty(), lin.error.c_str());
    QVERIFY(std::abs(lin.a[V][V] - (-(p.viscous + slope) / p.mass)) < 1e-6 * std::abs(slope / p.mass));
    QVERIFY(lin.frictionNote.find("negative damping") != std::string::npos);
    // The slope cancelled by viscous damping: the same A as the Coulomb model without viscosity.
    Parameters damped = p;
    damped.viscous = -slope;
    const Linearisation cancelled = linearise(damped, op);
    Parameters plain = p;
    plain.friction_model = FrictionModel::Coulomb;
    const Linearisation coulomb = linearise(plain, op);
    QVERIFY(std::abs(cancelled.a[V][V]) < 1e-6);
    QCOMPARE(coulomb.a[V][V], 0.0);
    // A Coulomb system without friction needs no note; with stiction at v = 0 it gets one.
    plain.coulomb = plain.stiction = 0;
    QVERIFY(linearise(plain).frictionNote.empty());
    QVERIFY(!linearise(Parameters{}).frictionNote.empty());
}

// The drawn characteristic: the forward branch starts at f_s and falls to f_c (the dip), every
// point the formula; the stick band moves with the pressures under seal friction.
void TestFrictionLadder::characteristicDrawsTheDip()
{
    Parameters p = stribeckSystem(2.0);
    const StateVector x{0.5, 0.5, 0.0, 0.0};
    const FrictionCharacteristic c = frictionCharacteristic(p, -1.0, 1.0, x);
    QCOMPARE(c.forward.front(), (FrictionCharacteristic::Point{0.0, 0.2}));
    QCOMPARE(c.backward.back(), (FrictionCharacteristic::Point{0.0, -0.2}));
    QVERIFY(std::abs(c.forward.back()[1] - 0.1) < 1e-12);
    int inDip = 0;
    for (const auto& [v, f] : c.forward) {
        QVERIFY(std::abs(f - stribeckOfModelMd(0.1, 0.2, 0.05, 2.0, +1, v)) <= 1e-15);
        inDip += v > 0 && v < 2 * p.stribeck_velocity;
    }
    for (const auto& [v, f] : c.backward)
        QVERIFY(std::abs(f - stribeckOfModelMd(0.1, 0.2, 0.05, 2.0, -1, v)) <= 1e-15);
    QVERIFY2(inDip >= 16, qPrintable(QString("%1 points in the dip").arg(inDip)));
    p.seal_friction = 0.1;
    const FrictionCharacteristic sealed = frictionCharacteristic(p, -1.0, 1.0, StateVector{0.8, 0.6, 0.0, 0.0});
    QCOMPARE(sealed.stick.back()[1], 0.2 + 0.1 * (0.8 + 0.6));
    QVERIFY(std::abs(sealed.forward.back()[1] - (0.1 + 0.1 * 1.4)) < 1e-12);
}

// Each new key's range is in its message; the law's choices are listed.
void TestFrictionLadder::validationNamesTheKey()
{
    Parameters p;
    const std::string vs = setFromText(p, "stribeck_velocity", "0");
    QVERIFY2(vs.find("stribeck_velocity") != std::string::npos && vs.find("[0.001, 100]") != std::string::npos,
             vs.c_str());
    QVERIFY(setFromText(p, "stribeck_velocity", "-1").find("got -1") != std::string::npos);
    const std::string c = setFromText(p, "seal_friction", "-0.1");
    QVERIFY2(c.find("seal_friction") != std::string::npos && c.find("[0, 0.5]") != std::string::npos, c.c_str());
    const std::string law = setFromText(p, "friction_model", "dahl");
    QVERIFY2(law.find("friction_model must be one of coulomb|stribeck|lugre") != std::string::npos, law.c_str());
    QVERIFY(setFromText(p, "friction_model", "stribeck").empty());
    QCOMPARE(p.friction_model, FrictionModel::Stribeck);
    QVERIFY(setFromText(p, "stribeck_exponent", "1.5").empty());
    QCOMPARE(p.stribeck_exponent, 1.5);
    QVERIFY(validate(p).empty());
    p.stribeck_velocity = 0;
    const auto problems = validate(p);
    QCOMPARE(problems.size(), std::size_t(1));
    QVERIFY(problems.front().find("stribeck_velocity") != std::string::npos);
}

// A scenario written before the ladder (no friction keys) loads as today's law; the new keys
// round-trip through the writer.
void TestFrictionLadder::oldScenariosLoadAsCoulomb()
{
    const ScenarioResult old = loadPreset(HS_PRESET_DIR, "step-hunting");
    QVERIFY2(old.error.empty(), old.error.c_str());
    QCOMPARE(old.scenario.parameters.friction_model, FrictionModel::Coulomb);
    QCOMPARE(old.scenario.parameters.seal_friction, 0.0);
    Scenario s;
    s.parameters = stribeckSystem(1.5);
    s.parameters.seal_friction = 0.02;
    s.duration = 10;
    const ScenarioResult back = parseScenario(serializeScenario(s), "x.json");
    QVERIFY2(back.error.empty(), back.error.c_str());
    QVERIFY(back.scenario.parameters == s.parameters);
}

// c in N/bar: F = c A_p (p_A + p_B), so one unit of c is A_p = 10 cm^2 = 1e-3 m^2 = 100 N/bar.
void TestFrictionLadder::sealFrictionUnit()
{
    const Scales s = computeScales(PhysicalBase{});
    QVERIFY(std::abs(s.factor(PhysicalDim::SealFriction) - 100.0) < 1e-9);
    QCOMPARE(physicalUnit(PhysicalDim::SealFriction), std::string_view("N/bar"));
    QCOMPARE(specOf(&Parameters::seal_friction).dim, PhysicalDim::SealFriction);
    QCOMPARE(specOf(&Parameters::stribeck_velocity).dim, PhysicalDim::Velocity);
}

// The presets' descriptions, as claims with margins: the Stribeck dip sticks the piston in mid-stroke
// (more than the two stick phases per cycle of the reversals, which Coulomb + stiction with the same
// f_c and f_s gives, and a longer dwell); seal friction lets the first breakaway of the nearly empty
// chambers come at a threshold well below the later ones.
void TestFrictionLadder::presetsShowTheirClaims()
{
    const ScenarioResult stribeck = loadPreset(HS_PRESET_DIR, "stribeck");
    QVERIFY2(stribeck.error.empty(), stribeck.error.c_str());
    Parameters p = stribeck.scenario.parameters;
    QCOMPARE(p.friction_model, FrictionModel::Stribeck);
    const double cycles = 6;
    const auto stickPhasesAndDwell = [&](const Parameters& q) {
        int phases = 0, stuck = 0, n = 0;
        bool previous = false;
        for (const Sample& s : runSamples(q, cycles * period(q))) {
            phases += s.stuck() && !previous;
            previous = s.stuck();
            stuck += s.stuck();
            ++n;
        }
        return std::pair{phases, static_cast<double>(stuck) / n};
    };
    const auto [dipPhases, dipDwell] = stickPhasesAndDwell(p);
    p.friction_model = FrictionModel::Coulomb;
    const auto [flatPhases, flatDwell] = stickPhasesAndDwell(p);
    qInfo("stick phases per cycle %.2f (stribeck) and %.2f (coulomb), stuck %.2f and %.2f", dipPhases / cycles,
          flatPhases / cycles, dipDwell, flatDwell);
    QVERIFY(dipPhases >= 3 * cycles);
    QVERIFY(flatPhases <= 2 * cycles + 1);
    QVERIFY(dipDwell > 1.5 * flatDwell);

    const ScenarioResult seal = loadPreset(HS_PRESET_DIR, "seal-friction");
    QVERIFY2(seal.error.empty(), seal.error.c_str());
    const Parameters q = seal.scenario.parameters;
    std::vector<double> thresholds;
    for (const Event& e : eventsOfRun(q, 3 * period(q)))
        if (e.kind == EventKind::Breakaway)
            thresholds.push_back(std::abs(e.state[P1] - e.state[P2]));
    QVERIFY(thresholds.size() >= 4);
    QVERIFY(thresholds.front() < q.stiction + q.seal_friction * 0.3);
    for (std::size_t i = 1; i < thresholds.size(); ++i)
        QVERIFY(thresholds[i] > q.stiction + q.seal_friction * 0.9);
}

// The CLI: the keys are listed and set through the table, a bad v_s is refused with the key and
// its range, and freqresp states why the linear model means little with the Stribeck dip.
void TestFrictionLadder::cliTakesTheNewKeys()
{
    const hstest::CliRun list = hstest::runCli({"--list-params"});
    QCOMPARE(list.exitCode, 0);
    for (const char* key : {"friction_model", "stribeck_velocity", "stribeck_exponent", "seal_friction"})
        QVERIFY2(list.out.contains(key), key);
    QVERIFY(list.out.contains("coulomb|stribeck"));
    const hstest::CliRun bad = hstest::runCli({"--preset", "stribeck", "--set", "stribeck_velocity=0", "--csv", "-"});
    QVERIFY(bad.exitCode != 0);
    QVERIFY2(bad.err.contains("stribeck_velocity must be in [0.001, 100]"), bad.err.constData());
    QTemporaryDir dir;
    const hstest::CliRun fr = hstest::runCli({"freqresp", "--preset", "stribeck", "--omega-from", "0.1", "--omega-to",
                                              "1", "--points", "2", "--csv", dir.filePath("fr.csv")});
    QCOMPARE(fr.exitCode, 0);
    // The notices go to standard output when the CSV goes to a file.
    const QByteArray notice = fr.out + fr.err;
    QVERIFY2(notice.contains("friction: ") && notice.contains("negative damping"), notice.constData());
}

QTEST_APPLESS_MAIN(TestFrictionLadder)
#include "tst_friction_ladder.moc"
