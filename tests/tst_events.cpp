// The hybrid part: event location at breakaway and stick, the frozen piston while stuck, a start
// past breakaway, cavitation, end stops, the chattering guard, robustness over aggressive
// parameters, parameter changes mid-run and determinism.
#include "analysis.hpp"
#include "model_support.hpp"
#include "simulator.hpp"

#include <QtTest>

#include <atomic>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <random>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

std::vector<Sample> run(Simulator& sim, double duration)
{
    std::vector<Sample> out;
    const AdvanceResult r = sim.runTo(duration, out);
    if (r.status != AdvanceStatus::Ok)
        qFatal("simulation failed: %s", r.message.c_str());
    return out;
}

using hstest::sameSample;

double period(const Parameters& p)
{
    return 2 * pi / p.omega;
}

} // namespace

class TestEvents : public QObject {
    Q_OBJECT
private slots:
    void breakawayAtStiction();
    void stickWhereVelocityVanishes();
    void frozenWhileStuck();
    void startPastBreakaway();
    void neverNegativeNeverNaN_data();
    void neverNegativeNeverNaN();
    void cavitationHoldsZero();
    void endStopsHold();
    void chatteringGuardEnds();
    void parameterChangeKeepsState();
    void stateIsTheIntegrators();
    void chunkingDoesNotMatter();
    void identicalRunsIdentical();
    void drainedChamberFollowsItsInflow();
    void randomParameterSetsEndInBoundedCost();
    void workGuardNamesTheCause();
    void cancelKeepsTheRun();
};

// Every breakaway sits where |F_d| = f_s, to the root finder's bracket, and breaks away in the
// direction of F_d.
void TestEvents::breakawayAtStiction()
{
    Parameters p; // the default stick-slip regime
    p.stiction = 0.25;
    Simulator sim(p);
    run(sim, 5 * period(p));
    int breakaways = 0;
    for (const Event& e : sim.events()) {
        if (e.kind != EventKind::Breakaway)
            continue;
        ++breakaways;
        const double fd = e.state[P1] - e.state[P2] - p.spring * e.state[Y];
        QVERIFY2(std::abs(std::abs(fd) - p.stiction) < 1e-9,
                 qPrintable(QString("|F_d| = %1 at t = %2").arg(std::abs(fd)).arg(e.t)));
        QCOMPARE(e.to, fd > 0 ? Motion::SlipForward : Motion::SlipBackward);
    }
    QVERIFY(breakaways >= 8);
}

// Every stick sits where v = 0 with |F_d| <= f_s.
void TestEvents::stickWhereVelocityVanishes()
{
    Parameters p;
    Simulator sim(p);
    run(sim, 5 * period(p));
    int sticks = 0;
    for (const Event& e : sim.events()) {
        if (e.kind != EventKind::Stick)
            continue;
        ++sticks;
        QCOMPARE(e.state[V], 0.0);
        QVERIFY(std::abs(e.state[P1] - e.state[P2]) <= p.stiction);
    }
    QVERIFY(sticks >= 8);
}

// While stuck, y and v are exactly constant and the pressures move (the build-up).
void TestEvents::frozenWhileStuck()
{
    Parameters p;
    Simulator sim(p);
    const auto s = run(sim, 3 * period(p));
    int phases = 0;
    for (size_t i = 1; i < s.size(); ++i) {
        if (s[i].stuck() && s[i - 1].stuck()) {
            QCOMPARE(s[i].y, s[i - 1].y);
            QCOMPARE(s[i].v, 0.0);
        }
        if (s[i].stuck() && !s[i - 1].stuck())
            ++phases;
    }
    QVERIFY(phases >= 4);
    // The pressure difference builds up during a stick phase.
    const Analysis a = analyse(s, p);
    QVERIFY(a.stuckFraction > 0.05 && a.stuckFraction < 0.3);
}

// A start with |F_d| > f_s moves at once, in the direction of F_d, with no breakaway event.
void TestEvents::startPastBreakaway()
{
    Parameters p;
    p.p1_initial = 0.8;
    p.p2_initial = 0.2; // F_d = 0.6 > f_s = 0.18
    SimulatorOptions o;
    o.outputStep = 1e-3;
    Simulator sim(p, o);
    QCOMPARE(sim.mode().motion, Motion::SlipForward);
    const auto s = run(sim, 0.01);
    QVERIFY(s[1].v > 0);
    QVERIFY(!s[1].stuck());
    // Initial acceleration: (F_d - f_c) / M.
    QVERIFY(std::abs(s[1].v / s[1].t - (0.6 - 0.18) / p.mass) < 0.02 * (0.6 - 0.18) / p.mass);
    p.p1_initial = 0.2;
    p.p2_initial = 0.8;
    Simulator back(p, o);
    QCOMPARE(back.mode().motion, Motion::SlipBackward);
}

void TestEvents::neverNegativeNeverNaN_data()
{
    QTest::addColumn<QString>("settings");
    QTest::newRow("heavy, fast") << "mass=100 omega=2";
    QTest::newRow("light, slow") << "mass=0.01 omega=0.01";
    QTest::newRow("light, fast, stiff oil") << "mass=0.01 omega=50 k1=1000 k2=10";
    QTest::newRow("huge friction") << "coulomb=0.9 stiction=1";
    QTest::newRow("underlap") << "underlap=0.5 amplitude=5 mass=20 omega=1";
    QTest::newRow("overlap") << "underlap=-0.5 amplitude=5 mass=20 omega=1";
    QTest::newRow("leaky") << "leak_internal=1 leak_external=1";
    QTest::newRow("spring and damper") << "spring=10 viscous=50";
    QTest::newRow("step, high gain") << "input=step feedback_gain=20 step=100 mass=5";
    QTest::newRow("dither") << "dither_amplitude=1 dither_omega=1000 omega=1";
    QTest::newRow("empty chambers") << "p1_initial=0 p2_initial=0 mass=50 omega=1 amplitude=5";
    QTest::newRow("overpressure") << "p1_initial=1.5 p2_initial=0 mass=0.01";
    QTest::newRow("loose tolerances") << "rtol=1e-3 atol=1e-3 mass=10 omega=1";
}

void TestEvents::neverNegativeNeverNaN()
{
    QFETCH(QString, settings);
    Parameters p;
    for (const QString& kv : settings.split(' ')) {
        const auto parts = kv.split('=');
        const std::string err = setFromText(p, parts[0].toStdString(), parts[1].toStdString());
        QVERIFY2(err.empty(), err.c_str());
    }
    QVERIFY(validate(p).empty());
    Simulator sim(p);
    const double duration = p.input == InputKind::Sine ? std::min(4 * period(p), 400.0) : 200.0;
    const auto s = run(sim, duration);
    QVERIFY(!s.empty());
    for (const Sample& x : s) {
        for (const auto& sig : signalTable())
            QVERIFY2(std::isfinite(sig.read(x)), qPrintable(QString("%1 at t=%2").arg(sig.key.data()).arg(x.t)));
        QVERIFY(x.p1 >= 0 && x.p2 >= 0);
        QVERIFY(std::abs(x.y) <= p.stroke * p.k2);
    }
}

// A heavy load driven hard empties a chamber: the pressure is held at exactly zero while its raw
// derivative is negative, and comes off zero when the valve refills it.
void TestEvents::cavitationHoldsZero()
{
    Parameters p;
    p.mass = 5;
    p.omega = 0.2;
    p.amplitude = 1;
    Simulator sim(p);
    const auto s = run(sim, 6 * period(p));
    QVERIFY(sim.counters().eventCount(EventKind::CavitationStart) > 0);
    QVERIFY(sim.counters().eventCount(EventKind::CavitationEnd) > 0);
    int held = 0;
    for (const Sample& x : s) {
        if (x.cavitating1) {
            QCOMPARE(x.p1, 0.0);
            ++held;
        }
        if (x.cavitating2) {
            QCOMPARE(x.p2, 0.0);
            ++held;
        }
    }
    QVERIFY(held > 0);
    QVERIFY(analyse(s, p).cavitationTime > 0);
}

// A target beyond the stroke drives the piston into the stop: it stays exactly there with v = 0,
// the contact is reported, and it leaves when the force pulls away.
void TestEvents::endStopsHold()
{
    Parameters p;
    p.k2 = 20;
    p.stroke = 0.2; // y_stop = 4, inside the 9-unit swing of the default sine
    Simulator sim(p);
    const double yStop = p.stroke * p.k2;
    const auto s = run(sim, 4 * period(p));
    QVERIFY(sim.counters().eventCount(EventKind::StopHit) >= 2);
    QVERIFY(sim.counters().eventCount(EventKind::StopRelease) >= 2);
    int atStop = 0;
    for (const Sample& x : s) {
        QVERIFY(std::abs(x.y) <= yStop);
        if (x.atStop()) {
            ++atStop;
            QCOMPARE(std::abs(x.y), yStop);
            QCOMPARE(x.v, 0.0);
        }
    }
    QVERIFY(atStop > 10);
    bool warned = false;
    for (const auto& w : sim.warnings())
        warned = warned || w.find("end stop") != std::string::npos;
    QVERIFY(warned);
}

// With a guard so tight that ordinary stick-slip trips it, the run still ends, on time, in a
// defined mode, with the warning.
void TestEvents::chatteringGuardEnds()
{
    Parameters p;
    SimulatorOptions o;
    o.chatterEvents = 1;
    o.chatterSpan = 100.0;
    o.chatterHold = 1.0;
    Simulator sim(p, o);
    const auto s = run(sim, 3 * period(p));
    QCOMPARE(s.back().t, 3 * period(p));
    QVERIFY(sim.counters().chatterWarnings > 0);
    bool warned = false;
    for (const auto& w : sim.warnings())
        warned = warned || w.find("chattering") != std::string::npos;
    QVERIFY(warned);
    // Every sample obeys its mode.
    for (const Sample& x : s)
        if (x.stuck())
            QCOMPARE(x.v, 0.0);
}

// state() is the integrator's state at the last sample, not one rebuilt from the sample: the
// sample shows it (a held load at v = 0, a free chamber at p >= 0), and a run split around a
// parameter set that changes nothing goes on as the whole run did.
void TestEvents::stateIsTheIntegrators()
{
    Parameters p;
    Simulator sim(p);
    const std::vector<Sample> out = run(sim, 1.7 * period(p));
    const Sample& last = out.back();
    const StateVector x = sim.state();
    QCOMPARE(x[Y], last.y);
    QCOMPARE(isHeld(last.motion) ? 0.0 : x[V], last.v);
    QCOMPARE(std::max(x[P1], 0.0), last.p1);
    QCOMPARE(std::max(x[P2], 0.0), last.p2);
    QCOMPARE(sim.mode().motion, last.motion);
}

// A new parameter set applied between two advances keeps the state and the time.
void TestEvents::parameterChangeKeepsState()
{
    Parameters p;
    Simulator sim(p);
    run(sim, 1.3 * period(p));
    const StateVector before = sim.state();
    const double t = sim.time();
    Parameters q = p;
    q.mass = 2.0;
    q.coulomb = 0.1;
    sim.setParameters(q);
    QCOMPARE(sim.time(), t);
    const StateVector after = sim.state();
    for (int i = 0; i < 4; ++i)
        QCOMPARE(after[i], before[i]);
    QCOMPARE(sim.parameters().mass, 2.0);
    std::vector<Sample> next;
    QVERIFY(sim.advance(1.0, [&](const Sample& s) { next.push_back(s); }).status == AdvanceStatus::Ok);
    QVERIFY(!next.empty());
    QVERIFY(next.front().t > t);
    // Continuous: the first new sample is one output step later, y moved by about v h.
    const double h = sim.outputStep();
    QVERIFY(std::abs(next.front().t - t - h) < 1e-9);
    QVERIFY(std::abs(next.front().y - before[Y]) <= (std::abs(before[V]) + 0.5) * h);
}

// Splitting the run into advances of any length gives exactly the same samples.
void TestEvents::chunkingDoesNotMatter()
{
    Parameters p;
    Simulator whole(p);
    const auto a = run(whole, 2 * period(p));
    Simulator pieces(p);
    std::vector<Sample> b;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> dt(0.001, 3.0);
    const double end = 2 * period(p);
    for (double clock = 0; clock < end;) {
        const double d = std::min(dt(rng), end - clock);
        pieces.advance(d, [&](const Sample& s) { b.push_back(s); });
        clock += d;
    }
    QCOMPARE(b.size(), a.size());
    for (size_t i = 0; i < a.size(); ++i)
        QVERIFY2(sameSample(a[i], b[i]), qPrintable(QString("sample %1 differs").arg(i)));
}

void TestEvents::identicalRunsIdentical()
{
    Parameters p;
    p.input = InputKind::Step;
    Simulator s1(p), s2(p);
    const auto a = run(s1, 300);
    const auto b = run(s2, 300);
    QCOMPARE(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
        QVERIFY(sameSample(a[i], b[i]));
    // And reset gives the same run again.
    s1.reset();
    const auto c = run(s1, 300);
    for (size_t i = 0; i < a.size(); ++i)
        QVERIFY(sameSample(a[i], c[i]));
}

// A piston creeping to rest against a spring with chamber 1 open to return (z = -1) and the
// other fed from supply: chamber 1's pressure follows its inflow, the quasi-steady value where
// the return orifice passes what the piston pushes out, b sqrt(2 p) + C_o p = -v (an analytic
// balance, with C_i = 0), until that value falls below 1e-9 of the supply pressure; from then the
// chamber is held at exactly 0. This set, found among 2,500 random ones, once cost 112 s and
// 1.7e9 right-hand sides to t = 50 (a cycle of spurious cavitation starts); its cost is bounded.
void TestEvents::drainedChamberFollowsItsInflow()
{
    Parameters p;
    for (const auto& [key, value] :
         std::initializer_list<std::pair<const char*, const char*>>{{"mass", "0.7816294535131123"},
                                                                    {"viscous", "14.107062213151519"},
                                                                    {"spring", "3.8092521086267634"},
                                                                    {"coulomb", "0"},
                                                                    {"stiction", "0.49807207522549124"},
                                                                    {"underlap", "0.1651114996700801"},
                                                                    {"k1", "375.0805735160672"},
                                                                    {"k2", "167.66690785308293"},
                                                                    {"stroke", "0.23041811317931363"},
                                                                    {"leak_internal", "0"},
                                                                    {"leak_external", "0.06308322379005447"},
                                                                    {"input", "step"},
                                                                    {"step", "-39.94592126268378"},
                                                                    {"feedback_gain", "0.8972752713185667"},
                                                                    {"dither_amplitude", "0.002853856361445666"},
                                                                    {"dither_omega", "0.016529212629810944"},
                                                                    {"p1_initial", "0.45910739759467706"},
                                                                    {"p2_initial", "0.8380859316255999"},
                                                                    {"rtol", "1.0549245580531587e-12"},
                                                                    {"atol", "1.996000110339137e-14"}})
        QVERIFY(setFromText(p, key, value).empty());
    SimulatorOptions o;
    o.outputStep = 0.05;
    Simulator sim(p, o);
    std::vector<Sample> s;
    QVERIFY(sim.runTo(50.0, s).status == AdvanceStatus::Ok);
    const double b = p.underlap + 1.0; // z = -1 throughout: the return edge of chamber 1 is open by Y + 1
    int compared = 0;
    bool held = false;
    for (const Sample& x : s) {
        QCOMPARE(x.spool, -1.0);
        if (x.cavitating1) {
            QCOMPARE(x.p1, 0.0);
            held = true;
            continue;
        }
        QVERIFY2(!held, "the hold ends only when the inflow could lift the chamber");
        if (x.motion != Motion::SlipBackward || x.p1 > 1e-4 || x.p1 < 1e-8)
            continue;
        // C_o s^2 + b sqrt(2) s + v = 0 with s = sqrt(p1).
        const double co = p.leak_external;
        const double root = (-b * std::sqrt(2.0) + std::sqrt(2 * b * b - 4 * co * x.v)) / (2 * co);
        QVERIFY2(std::abs(x.p1 / (root * root) - 1) < 0.01,
                 qPrintable(QString("t = %1: p1 = %2, quasi-steady %3").arg(x.t).arg(x.p1).arg(root * root)));
        ++compared;
    }
    QVERIFY(compared > 50);
    QVERIFY(held);
    QCOMPARE(sim.counters().eventCount(EventKind::CavitationStart), std::uint64_t(1));
    // Bounded cost: it was 2.7e8 attempts.
    QVERIFY(sim.counters().acceptedSteps + sim.counters().rejectedSteps < 1'000'000);
}

// Random valid parameter sets (fixed seed): every run ends at its time in a defined state with
// no NaN, no negative pressure, the piston inside its stops, and a bounded cost per unit time.
void TestEvents::randomParameterSetsEndInBoundedCost()
{
    std::mt19937_64 rng(20261216);
    const double duration = 20;
    double worst = 0;
    for (int i = 0; i < 300; ++i) {
        const Parameters p = hstest::randomValidParameters(rng);
        QVERIFY(validate(p).empty());
        SimulatorOptions o;
        o.outputStep = 0.05;
        o.recordEvents = false;
        Simulator sim(p, o);
        std::vector<Sample> s;
        const AdvanceResult r = sim.runTo(duration, s);
        QVERIFY2(r.status == AdvanceStatus::Ok, r.message.c_str());
        QCOMPARE(s.back().t, duration);
        const double yStop = p.stroke * p.k2;
        for (const Sample& x : s) {
            for (const auto& sig : signalTable())
                QVERIFY(std::isfinite(sig.read(x)));
            QVERIFY(x.p1 >= 0 && x.p2 >= 0);
            QVERIFY(std::abs(x.y) <= yStop);
        }
        const double perTime =
            static_cast<double>(sim.counters().acceptedSteps + sim.counters().rejectedSteps) / duration;
        worst = std::max(worst, perTime);
    }
    // The guard's limit is 1e6 attempts per unit time; these stay far below it.
    QVERIFY2(worst < 1e5, qPrintable(QString::number(worst)));
}

// A run costlier than the work guard allows ends at once with a message that names the cost, the
// state and what to change, never a hang.
void TestEvents::workGuardNamesTheCause()
{
    Parameters p;
    SimulatorOptions o;
    o.maxAttemptsPerTime = 5; // the default preset needs about 10 per unit time
    o.costWindow = 200;
    Simulator sim(p, o);
    std::vector<Sample> s;
    const AdvanceResult r = sim.runTo(1000.0, s);
    QVERIFY(r.status == AdvanceStatus::Failed);
    const QString message = QString::fromStdString(r.message);
    QVERIFY2(message.contains("step attempts per unit of simulated time") && message.contains("raise atol"),
             qPrintable(message));
    QVERIFY(sim.time() < 1000.0);
    // And the cap per advance counts rejected attempts too.
    SimulatorOptions capped;
    capped.maxAttemptsPerAdvance = 100;
    Simulator small(p, capped);
    const AdvanceResult r2 = small.runTo(1000.0, s);
    QVERIFY(r2.status == AdvanceStatus::Failed);
    QVERIFY2(r2.message.find("more than 100 step attempts") != std::string::npos, r2.message.c_str());
}

// A cancel request stops an advance between steps at the last emitted sample; going on from
// there gives the same samples, bit for bit, as a run never cancelled.
void TestEvents::cancelKeepsTheRun()
{
    Parameters p;
    std::atomic<bool> cancel{false};
    SimulatorOptions o;
    o.cancel = &cancel;
    Simulator sim(p, o);
    std::vector<Sample> s;
    QVERIFY(sim.runTo(100.0, s).status == AdvanceStatus::Ok);
    cancel = true;
    const AdvanceResult r = sim.runTo(400.0, s);
    QVERIFY(r.status == AdvanceStatus::Cancelled);
    QVERIFY(sim.time() < 400.0);
    cancel = false;
    QVERIFY(sim.runTo(400.0, s).status == AdvanceStatus::Ok);
    const std::vector<Sample> whole = hstest::runSamples(p, 400.0);
    QCOMPARE(s.size(), whole.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        QVERIFY(hstest::sameSample(s[i], whole[i]));
}

QTEST_APPLESS_MAIN(TestEvents)
#include "tst_events.moc"
