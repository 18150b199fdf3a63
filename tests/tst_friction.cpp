// The friction home (model/friction.hpp) and the mode table (servo_model.hpp): the force of every
// mode equals the law of docs/model.md section 3 at sampled states, the table describes every Motion
// once and consistently, the event kinds of every transition are those of the event table of
// docs/model.md section 8.5, and the characteristic that the views draw is the law's.
#include "friction.hpp"
#include "servo_model.hpp"
#include "simulator.hpp"

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace hs;

namespace {

std::vector<Motion> allMotions()
{
    std::vector<Motion> m;
    for (int i = 0; i < kMotionCount; ++i)
        m.push_back(static_cast<Motion>(i));
    return m;
}

bool has(const ModeSpec& spec, Guard g)
{
    const auto guards = spec.guards();
    return std::find(guards.begin(), guards.end(), g) != guards.end();
}

// docs/model.md (3.1) and (3.2) written out: slipping F_f = f_c sgn(v) (the branch's sign), stuck
// F_f = F_d; at a stop the stop takes the force (section 4.2).
double lawOfModelMd(const Parameters& p, Motion m, const StateVector& x)
{
    switch (m) {
    case Motion::SlipForward: return p.coulomb;
    case Motion::SlipBackward: return -p.coulomb;
    case Motion::Stuck: return x[P1] - x[P2] - p.spring * x[Y];
    case Motion::StopHigh:
    case Motion::StopLow: return 0.0;
    }
    return std::nan("");
}

// The event names of docs/model.md section 8.5 / simulator.hpp for a change of motion.
EventKind expectedKind(Motion from, Motion to)
{
    const auto stop = [](Motion m) { return m == Motion::StopHigh || m == Motion::StopLow; };
    if (stop(to))
        return EventKind::StopHit;
    if (stop(from))
        return EventKind::StopRelease;
    if (to == Motion::Stuck)
        return EventKind::Stick;
    if (from == Motion::Stuck)
        return EventKind::Breakaway;
    return EventKind::Reversal;
}

} // namespace

class TestFriction : public QObject {
    Q_OBJECT
private slots:
    void forceOfEachModeIsTheLaw();
    void fromRestByTheThreshold();
    void breakawayMarginIsTheGuard();
    void tableCoversEveryMotion();
    void tableGuardsAndSnaps();
    void transitionKinds();
    void characteristicIsTheLaw();
};

// At random states and parameters, evaluate()'s friction in every mode equals the law, and a
// held mode freezes y and v.
void TestFriction::forceOfEachModeIsTheLaw()
{
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 500; ++k) {
        Parameters p;
        p.coulomb = 0.5 * u(rng);
        p.stiction = p.coulomb + 0.3 * u(rng);
        p.spring = 2.0 * u(rng);
        const ServoModel model(p);
        const StateVector x{1.2 * u(rng), 1.2 * u(rng), (2 * u(rng) - 1) * 100.0, (2 * u(rng) - 1) * 3.0};
        for (Motion m : allMotions()) {
            const Evaluation e = model.evaluate(Mode{m, false, false}, 0.3, x);
            QCOMPARE(e.friction, lawOfModelMd(p, m, x));
            QCOMPARE(e.drivingForce, x[P1] - x[P2] - p.spring * x[Y]);
            if (isHeld(m)) {
                QCOMPARE(e.dxdt[Y], 0.0);
                QCOMPARE(e.dxdt[V], 0.0);
            } else {
                QCOMPARE(e.dxdt[Y], x[V]);
            }
        }
    }
}

// From rest away from the stops: forward beyond +f_s, backward beyond -f_s, stuck inside.
void TestFriction::fromRestByTheThreshold()
{
    Parameters p;
    p.coulomb = 0.1;
    p.stiction = 0.2;
    const ServoModel model(p);
    const StateVector x{0.5, 0.5, 0.0, 0.0};
    for (double fd : {-0.5, -0.2000001, -0.2, -0.1, 0.0, 0.1, 0.2, 0.2000001, 0.5}) {
        const Motion expected = fd > 0.2 ? Motion::SlipForward : fd < -0.2 ? Motion::SlipBackward : Motion::Stuck;
        QCOMPARE(motionFromRest(p, fd, x), expected);
        const StateVector at{0.5 + fd, 0.5, 0.0, 0.0};
        QCOMPARE(model.decideMode(0.0, at).motion, motionFromRest(p, model.drivingForce(at), at));
    }
    QCOMPARE(stictionLimit(p, x), 0.2);
}

void TestFriction::breakawayMarginIsTheGuard()
{
    Parameters p;
    p.stiction = 0.25;
    const StateVector x{0.7, 0.2, 0.0, 0.0};
    for (double fd : {-1.0, -0.25, 0.0, 0.1, 0.25, 0.3})
        QCOMPARE(breakawayMargin(p, fd, x), std::abs(fd) - 0.25);
}

// One row per Motion, in order, with distinct names; held exactly for stuck and the stops.
void TestFriction::tableCoversEveryMotion()
{
    const auto table = modeTable();
    QCOMPARE(static_cast<int>(table.size()), kMotionCount);
    std::set<std::string_view> names;
    for (Motion m : allMotions()) {
        const ModeSpec& spec = modeSpec(m);
        QCOMPARE(spec.motion, m);
        QCOMPARE(&spec, &table[static_cast<std::size_t>(m)]);
        QVERIFY(!spec.name.empty());
        QCOMPARE(motionName(m), spec.name);
        names.insert(spec.name);
        QCOMPARE(isHeld(m), m == Motion::Stuck || m == Motion::StopHigh || m == Motion::StopLow);
        QCOMPARE(spec.held, spec.friction != FrictionBranch::Sliding);
    }
    QCOMPARE(static_cast<int>(names.size()), kMotionCount);
    QCOMPARE(modeSpec(Motion::SlipForward).direction, +1);
    QCOMPARE(modeSpec(Motion::SlipBackward).direction, -1);
    QCOMPARE(modeSpec(Motion::StopHigh).direction, +1);
    QCOMPARE(modeSpec(Motion::StopLow).direction, -1);
}

// Each mode watches the events that can end it (docs/model.md section 8.1) and both chambers'
// cavitation.
void TestFriction::tableGuardsAndSnaps()
{
    for (Motion m : allMotions()) {
        const ModeSpec& spec = modeSpec(m);
        QVERIFY(spec.guardCount <= kMaxGuards);
        QVERIFY(has(spec, Guard::Cavitation1) && has(spec, Guard::Cavitation2));
        switch (spec.friction) {
        case FrictionBranch::Sliding:
            QVERIFY(has(spec, Guard::Velocity) && has(spec, Guard::Stop));
            QCOMPARE(spec.snap, LeaveSnap::RestAndStops);
            break;
        case FrictionBranch::Sticking:
            QVERIFY(has(spec, Guard::Breakaway));
            QCOMPARE(spec.snap, LeaveSnap::Rest);
            break;
        case FrictionBranch::None:
            QVERIFY(has(spec, Guard::StopRelease));
            QCOMPARE(spec.snap, LeaveSnap::Rest);
            break;
        }
    }
}

void TestFriction::transitionKinds()
{
    for (Motion from : allMotions())
        for (Motion to : allMotions())
            if (from != to)
                QVERIFY2(transitionKind(from, to) == expectedKind(from, to),
                         (std::string(motionName(from)) + " -> " + std::string(motionName(to))).c_str());
}

// Coulomb: two constant branches of two points each and the stick band at v = 0.
void TestFriction::characteristicIsTheLaw()
{
    Parameters p;
    p.coulomb = 0.12;
    p.stiction = 0.3;
    const StateVector x{0.5, 0.5, 0.0, 0.0};
    const FrictionCharacteristic c = frictionCharacteristic(p, -2.0, 3.0, x);
    QCOMPARE(c.backward.size(), std::size_t(2));
    QCOMPARE(c.forward.size(), std::size_t(2));
    QCOMPARE(c.backward.front(), (FrictionCharacteristic::Point{-2.0, -0.12}));
    QCOMPARE(c.backward.back(), (FrictionCharacteristic::Point{0.0, -0.12}));
    QCOMPARE(c.forward.front(), (FrictionCharacteristic::Point{0.0, 0.12}));
    QCOMPARE(c.forward.back(), (FrictionCharacteristic::Point{3.0, 0.12}));
    QCOMPARE(c.stick.size(), std::size_t(2));
    QCOMPARE(c.stick.front(), (FrictionCharacteristic::Point{0.0, -0.3}));
    QCOMPARE(c.stick.back(), (FrictionCharacteristic::Point{0.0, 0.3}));
    // Every point of a branch is the sliding force of its direction at that velocity.
    const ServoModel model(p);
    for (const auto& [v, f] : c.forward)
        QCOMPARE(f,
                 model.evaluate(Mode{Motion::SlipForward, false, false}, 0.0, StateVector{0.5, 0.5, 0.0, v}).friction);
    for (const auto& [v, f] : c.backward)
        QCOMPARE(f,
                 model.evaluate(Mode{Motion::SlipBackward, false, false}, 0.0, StateVector{0.5, 0.5, 0.0, v}).friction);
}

QTEST_APPLESS_MAIN(TestFriction)
#include "tst_friction.moc"
