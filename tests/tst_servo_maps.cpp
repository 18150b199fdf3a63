// The animated servo's drawing maps as functions (render/servomaps.hpp), against values worked
// out by hand from their definitions (docs/model.md section 2 for the flows and forces): piston place
// and chamber lengths in proportion to K2 +- y, the four spool gaps against the openings
// a = max(Y + z, 0), b = max(Y - z, 0), the pressure colour scale with its limits, flow and force
// arrows (size, direction, none at zero, clipped beyond the scale), the state of a sample.
#include "servomaps.hpp"

#include <QTest>

#include <cmath>

using namespace hsui::servo;

class TestServoMaps : public QObject {
    Q_OBJECT
private slots:
    void pistonChambersFollowTheVolumes_data();
    void pistonChambersFollowTheVolumes();
    void pistonStopsAndClamp();
    void spoolGapsAreTheOpenings_data();
    void spoolGapsAreTheOpenings();
    void pressureColourScale_data();
    void pressureColourScale();
    void flowArrows_data();
    void flowArrows();
    void forceArrowsOnOneScale();
    void stateOfAStuckSample();
    void stateOfASlippingSample();
    void netForceAtABreakaway();
    void stateAtAStop();
    void flowsOfTheValve();
    void positionRuler();
    void travelIsMagnifiedToShow();
};

void TestServoMaps::pistonChambersFollowTheVolumes_data()
{
    QTest::addColumn<double>("y");
    QTest::addColumn<double>("left");
    QTest::addColumn<double>("chamber1");
    QTest::addColumn<double>("chamber2");
    // Bore 100..500 px, piston 40 px: 360 px of free length for 2 K2 = 400; left face at
    // 100 + (K2 + y) / 400 * 360.
    QTest::newRow("mid-stroke") << 0.0 << 280.0 << 180.0 << 180.0;
    QTest::newRow("y = K2 / 2: volumes 3:1") << 100.0 << 370.0 << 270.0 << 90.0;
    QTest::newRow("y = -K2 / 2: volumes 1:3") << -100.0 << 190.0 << 90.0 << 270.0;
    QTest::newRow("y = 5 (the default's amplitude)") << 5.0 << 284.5 << 184.5 << 175.5;
}

void TestServoMaps::pistonChambersFollowTheVolumes()
{
    QFETCH(double, y);
    QFETCH(double, left);
    QFETCH(double, chamber1);
    QFETCH(double, chamber2);
    const ServoGeometry g{200, 180, 0, false, false};
    const PistonPlace place = placePiston(y, g, {100, 500, 40});
    QCOMPARE(place.left, left);
    QCOMPARE(place.right, left + 40);
    QCOMPARE(place.chamber1, chamber1);
    QCOMPARE(place.chamber2, chamber2);
    QVERIFY(!place.clamped);
}

void TestServoMaps::travelIsMagnifiedToShow()
{
    // The default regime: sine A = 1, w = 0.2 asks for 2 A / w = 10 of travel (ruler +-10) on a
    // stroke of 0.9 K2 = 180; 60 % of it over the ruler's range is 10.8, so the piston is drawn
    // x10 (the largest 1, 2, 5 x 10^k at or under it).
    hs::Parameters p;
    p.k2 = 200;
    p.stroke = 0.9;
    p.input = hs::InputKind::Sine;
    p.amplitude = 1;
    p.omega = 0.2;
    p.y_initial = 0;
    QCOMPARE(rulerRange(p), 10.0);
    QCOMPARE(travelMagnification(p), 10.0);
    ServoGeometry g = servoGeometryOf(p);
    QCOMPARE(g.travelScale, 10.0);
    // y = 5 drawn as 50: the left face at 100 + (200 + 50) / 400 * 360 = 325 (45 px from mid,
    // where to scale it would move 4.5 px); the stops stay where they are.
    const PistonLayout layout{100, 500, 40};
    QCOMPARE(placePiston(5, g, layout).left, 325.0);
    QCOMPARE(placePiston(0, g, layout).stopLow, 118.0);
    // Over the ruler's whole range the drawn piston stays inside the stops, unclamped.
    QVERIFY(!placePiston(10, g, layout).clamped && !placePiston(-10, g, layout).clamped);
    QVERIFY(placePiston(20, g, layout).clamped);
    // A step to near the stop asks for the stroke: drawn to scale.
    p.input = hs::InputKind::Step;
    p.step = 150;
    QCOMPARE(travelMagnification(p), 1.0);
    // A slower sine (A = 1, w = 0.02: 100 of travel): 0.6 * 180 / 100 = 1.08 < 2, to scale.
    p.input = hs::InputKind::Sine;
    p.omega = 0.02;
    QCOMPARE(travelMagnification(p), 1.0);
    // A small step (0.25: ruler 1 from the floor of 1): 108, drawn x100.
    p.input = hs::InputKind::Step;
    p.step = 0.25;
    QCOMPARE(rulerRange(p), 1.0);
    QCOMPARE(travelMagnification(p), 100.0);
}

void TestServoMaps::pistonStopsAndClamp()
{
    const ServoGeometry g{200, 180, 0, false, false};
    const PistonLayout layout{100, 500, 40};
    // Stops: the left face at y = -180 is at 100 + 20 / 400 * 360 = 118; the right face at
    // y = +180 is at 100 + 380 / 400 * 360 + 40 = 482.
    const PistonPlace mid = placePiston(0, g, layout);
    QCOMPARE(mid.stopLow, 118.0);
    QCOMPARE(mid.stopHigh, 482.0);
    // At the stops, the faces touch them; beyond, the piston is drawn at the stop and marked.
    QCOMPARE(placePiston(-180, g, layout).left, 118.0);
    QCOMPARE(placePiston(180, g, layout).right, 482.0);
    const PistonPlace beyond = placePiston(250, g, layout);
    QVERIFY(beyond.clamped);
    QCOMPARE(beyond.right, 482.0);
}

void TestServoMaps::spoolGapsAreTheOpenings_data()
{
    QTest::addColumn<double>("z");
    QTest::addColumn<double>("lap");
    QTest::addColumn<double>("plus");  // Y + z by hand
    QTest::addColumn<double>("minus"); // Y - z by hand
    QTest::newRow("critical centre, z = 0") << 0.0 << 0.0 << 0.0 << 0.0;
    QTest::newRow("critical centre, z = 0.4") << 0.4 << 0.0 << 0.4 << -0.4;
    QTest::newRow("underlap 0.1, z = 0.3") << 0.3 << 0.1 << 0.4 << -0.2;
    QTest::newRow("underlap 0.2, z = -0.5") << -0.5 << 0.2 << -0.3 << 0.7;
    QTest::newRow("open centre 0.25 at rest") << 0.0 << 0.25 << 0.25 << 0.25;
    QTest::newRow("overlap 0.25 at rest") << 0.0 << -0.25 << -0.25 << -0.25;
    QTest::newRow("overlap 0.25, z = 0.1: still closed") << 0.1 << -0.25 << -0.15 << -0.35;
    QTest::newRow("full stroke, underlap 0.5") << 1.0 << 0.5 << 1.5 << -0.5;
}

void TestServoMaps::spoolGapsAreTheOpenings()
{
    QFETCH(double, z);
    QFETCH(double, lap);
    QFETCH(double, plus);
    QFETCH(double, minus);
    const double scale = 10.0, centre = 200.0;
    const SpoolPlace s = placeSpool(z, lap, scale, centre);
    const double tolerance = 1e-9;
    // P -> A and B -> T open by a = Y + z; A -> T and P -> B by b = Y - z (negative: land over port).
    QVERIFY(std::abs(s.gapSupplyA - scale * plus) < tolerance);
    QVERIFY(std::abs(s.gapBReturn - scale * plus) < tolerance);
    QVERIFY(std::abs(s.gapAReturn - scale * minus) < tolerance);
    QVERIFY(std::abs(s.gapSupplyB - scale * minus) < tolerance);
    // The lands are 1.5 - 2 Y wide and move with z; the ports are fixed, symmetric about the centre.
    QVERIFY(std::abs(s.landARight - s.landALeft - scale * (1.5 - 2 * lap)) < tolerance);
    QVERIFY(std::abs(s.landBRight - s.landBLeft - scale * (1.5 - 2 * lap)) < tolerance);
    QVERIFY(std::abs((s.portALeft + s.portBRight) / 2 - centre) < tolerance);
    QVERIFY(std::abs((s.landALeft + s.landBRight) / 2 - (centre + scale * z)) < tolerance);
}

void TestServoMaps::pressureColourScale_data()
{
    QTest::addColumn<double>("p");
    QTest::addColumn<bool>("cavitating");
    QTest::addColumn<int>("band");
    QTest::addColumn<int>("r");
    QTest::addColumn<int>("g");
    QTest::addColumn<int>("b");
    const int normal = int(PressureBand::Normal), above = int(PressureBand::AboveSupply),
              cav = int(PressureBand::Cavitation);
    // Stops (49,54,149) (116,173,209) (255,255,191) (244,109,67) (165,0,38) at 0, 0.25 .. 1.
    QTest::newRow("p = 0.125: halfway between the first two stops") << 0.125 << false << normal << 83 << 114 << 179;
    QTest::newRow("p = 0.5: the middle stop") << 0.5 << false << normal << 255 << 255 << 191;
    QTest::newRow("p = 0.875") << 0.875 << false << normal << 205 << 55 << 53;
    QTest::newRow("p = 1: supply") << 1.0 << false << normal << 165 << 0 << 38;
    QTest::newRow("p = 1.0001: above supply") << 1.0001 << false << above << 120 << 0 << 150;
    QTest::newRow("p = 3: above supply") << 3.0 << false << above << 120 << 0 << 150;
    QTest::newRow("p = 1e-6: still a pressure") << 1e-6 << false << normal << 49 << 54 << 149;
    QTest::newRow("p = 0 cavitating") << 0.0 << true << cav << 255 << 255 << 255;
    QTest::newRow("p = 0 (drained)") << 0.0 << false << cav << 255 << 255 << 255;
}

void TestServoMaps::pressureColourScale()
{
    QFETCH(double, p);
    QFETCH(bool, cavitating);
    QFETCH(int, band);
    QFETCH(int, r);
    QFETCH(int, g);
    QFETCH(int, b);
    const PressureColour c = pressureColour(p, cavitating);
    QCOMPARE(int(c.band), band);
    QCOMPARE(c.rgb.r, r);
    QCOMPARE(c.rgb.g, g);
    QCOMPARE(c.rgb.b, b);
}

void TestServoMaps::flowArrows_data()
{
    QTest::addColumn<double>("q");
    QTest::addColumn<bool>("shown");
    QTest::addColumn<int>("direction");
    QTest::addColumn<double>("length");
    QTest::addColumn<bool>("clipped");
    // 4 px at the smallest flow, 40 px at the reference flow 1: 4 + 36 |q|.
    QTest::newRow("q = 0.5") << 0.5 << true << 1 << 22.0 << false;
    QTest::newRow("q = -0.25: backwards") << -0.25 << true << -1 << 13.0 << false;
    QTest::newRow("q = 1") << 1.0 << true << 1 << 40.0 << false;
    QTest::newRow("q = 3: clipped") << 3.0 << true << 1 << 40.0 << true;
    QTest::newRow("q = 0: no arrow") << 0.0 << false << 0 << 0.0 << false;
    QTest::newRow("q = 1e-7: no arrow") << 1e-7 << false << 0 << 0.0 << false;
    QTest::newRow("q = -1e-7: no arrow") << -1e-7 << false << 0 << 0.0 << false;
}

void TestServoMaps::flowArrows()
{
    QFETCH(double, q);
    QFETCH(bool, shown);
    QFETCH(int, direction);
    QFETCH(double, length);
    QFETCH(bool, clipped);
    const Arrow a = flowArrow(q, 4, 40);
    QCOMPARE(a.shown, shown);
    QCOMPARE(a.direction, direction);
    QVERIFY2(std::abs(a.length - length) < 1e-12, qPrintable(QString::number(a.length)));
    QCOMPARE(a.clipped, clipped);
}

void TestServoMaps::forceArrowsOnOneScale()
{
    hs::Parameters p;
    p.stiction = 0.18;
    p.coulomb = 0.18;
    QVERIFY(std::abs(forceFullScale(p) - 0.54) < 1e-12); // f_s at a third of the longest arrow
    p.stiction = 0.3;
    p.coulomb = 0.2;
    QVERIFY(std::abs(forceFullScale(p) - 0.9) < 1e-12);
    p.stiction = p.coulomb = 0.05;
    QCOMPARE(forceFullScale(p), 0.5); // at least half of P_s A_p
    // 0.54 -> 108 px: 200 px per unit of force.
    QVERIFY(std::abs(forceArrow(0.18, 0.54, 108).length - 36) < 1e-12);
    const Arrow back = forceArrow(-0.27, 0.54, 108);
    QCOMPARE(back.direction, -1);
    QVERIFY(std::abs(back.length - 54) < 1e-12);
    const Arrow big = forceArrow(1.08, 0.54, 108);
    QVERIFY(big.clipped);
    QCOMPARE(big.length, 108.0);
    QVERIFY(!forceArrow(0.0, 0.54, 108).shown);
}

void TestServoMaps::stateOfAStuckSample()
{
    // Stuck: p1 - p2 = 0.1, K y = 0.01 * 2: F_d = 0.08 = F_f; the forces balance, net 0.
    hs::Parameters p;
    p.spring = 0.01;
    p.stiction = 0.18;
    hs::Sample s;
    s.p1 = 0.6;
    s.p2 = 0.5;
    s.y = 2.0;
    s.motion = hs::Motion::Stuck;
    s.drivingForce = 0.08;
    s.friction = 0.08;
    const ServoState st = servoStateOf(s, p);
    QVERIFY(st.stuck());
    QVERIFY(std::abs(st.pressureForce - 0.1) < 1e-12);
    QVERIFY(std::abs(st.springForce + 0.02) < 1e-12);
    QCOMPARE(st.netForce, 0.0);
    QCOMPARE(st.stictionLimit, 0.18);
    QVERIFY(std::abs(stictionUse(st) - 0.08 / 0.18) < 1e-12);
    const auto forces = forcesOn(st, servoGeometryOf(p));
    double sum = 0;
    for (const ForceItem& f : forces)
        if (f.present && f.which != Force::Net)
            sum += f.value;
    QVERIFY2(std::abs(sum) < 1e-12, qPrintable(QString::number(sum)));
    QVERIFY(forces[int(Force::Spring)].present);
    QVERIFY(!forces[int(Force::Damper)].present); // B = 0
    QVERIFY(!forces[int(Force::Stop)].present);
    QCOMPARE(forces[int(Force::Friction)].value, -0.08); // opposes the driving force
}

void TestServoMaps::stateOfASlippingSample()
{
    // Slipping forward at v = 0.5 against f_c = 0.18 with B = 0.2: net = 0.4 - 0.1 - 0.18 = 0.12.
    hs::Parameters p;
    p.viscous = 0.2;
    hs::Sample s;
    s.p1 = 0.7;
    s.p2 = 0.3;
    s.v = 0.5;
    s.motion = hs::Motion::SlipForward;
    s.drivingForce = 0.4;
    s.friction = 0.18;
    const ServoState st = servoStateOf(s, p);
    QVERIFY(!st.stuck());
    QVERIFY(std::abs(st.damperForce + 0.1) < 1e-12);
    QVERIFY(std::abs(st.netForce - 0.12) < 1e-12);
    const auto forces = forcesOn(st, servoGeometryOf(p));
    QVERIFY(forces[int(Force::Damper)].present);
    QVERIFY(!forces[int(Force::Spring)].present);
    QVERIFY(forces[int(Force::Friction)].value < 0); // against the motion
}

void TestServoMaps::netForceAtABreakaway()
{
    // Just after a breakaway onto f_c = f_s the pressure force and the friction are equal: the net
    // force is 0, not the round-off of p1 - p2 - F_f; a small real net force stays.
    hs::Parameters p;
    hs::Sample s;
    s.p1 = 0.55;
    s.p2 = 0.37;
    s.friction = 0.18;
    s.drivingForce = 0.18;
    s.motion = hs::Motion::SlipForward;
    QVERIFY((s.p1 - s.p2) - s.friction != 0.0);  // the round-off is there
    QVERIFY(servoStateOf(s, p).netForce == 0.0); // exactly (QCOMPARE would take 5e-17 for 0)
    s.friction = 0.18 - 1e-9;
    QVERIFY(std::abs(servoStateOf(s, p).netForce - 1e-9) < 1e-15);
}

void TestServoMaps::stateAtAStop()
{
    // Held at the upper stop by F_d = 0.3: the stop pushes back with -0.3, net 0, no friction.
    hs::Parameters p;
    hs::Sample s;
    s.p1 = 0.8;
    s.p2 = 0.5;
    s.y = 180;
    s.motion = hs::Motion::StopHigh;
    s.drivingForce = 0.3;
    s.friction = 0;
    const ServoState st = servoStateOf(s, p);
    QVERIFY(st.atStopHigh());
    QVERIFY(std::abs(st.stopForce + 0.3) < 1e-12);
    QCOMPARE(st.netForce, 0.0);
    QVERIFY(forcesOn(st, servoGeometryOf(p))[int(Force::Stop)].present);
}

void TestServoMaps::flowsOfTheValve()
{
    // z = 0.5, Y = 0: a = 0.5, b = 0. p1 = p2 = 0.5: Q1 = 0.5 sqrt(2 * 0.5) = 0.5, Q4 = 0.5.
    hs::Parameters p;
    p.leak_internal = 0.1;
    p.leak_external = 0.2;
    hs::Sample s;
    s.spool = 0.5;
    s.p1 = 0.5;
    s.p2 = 0.5;
    s.motion = hs::Motion::SlipForward;
    ServoState st = servoStateOf(s, p);
    QVERIFY(std::abs(st.q1 - 0.5) < 1e-12);
    QVERIFY(std::abs(st.q4 - 0.5) < 1e-12);
    QCOMPARE(st.q2, 0.0);
    QCOMPARE(st.q3, 0.0);
    QCOMPARE(st.qi, 0.0);
    QVERIFY(std::abs(st.qo1 - 0.1) < 1e-12);
    // Above supply the flow goes back: p1 = 1.5, Q1 = 0.5 * -sqrt(2 * 0.5) = -0.5; Qi = 0.1 * 1.
    s.p1 = 1.5;
    st = servoStateOf(s, p);
    QVERIFY(std::abs(st.q1 + 0.5) < 1e-12);
    QVERIFY(std::abs(st.qi - 0.1) < 1e-12);
    QVERIFY(std::abs(st.qo2 - 0.1) < 1e-12);
    // Reversed spool with an underlap 0.1: z = -0.3, a = 0, b = 0.4; p1 = 0.5: Q2 = 0.4.
    p.underlap = 0.1;
    s.spool = -0.3;
    s.p1 = 0.5;
    st = servoStateOf(s, p);
    QCOMPARE(st.q1, 0.0);
    QVERIFY(std::abs(st.q2 - 0.4) < 1e-12);
    QVERIFY(std::abs(st.q3 - 0.4) < 1e-12);
}

void TestServoMaps::positionRuler()
{
    hs::Parameters p; // sine A = 1, w = 0.2: travel 2 A / w = 10
    QCOMPARE(rulerRange(p), 10.0);
    p.amplitude = 0.5; // 5
    QCOMPARE(rulerRange(p), 5.0);
    p.amplitude = 1;
    p.omega = 0.03; // 66.7 -> 100
    QCOMPARE(rulerRange(p), 100.0);
    p.amplitude = 5;
    p.omega = 0.001; // 10000, beyond the stop 0.9 * 200 = 180
    QCOMPARE(rulerRange(p), 180.0);
    p.input = hs::InputKind::Step; // r = 20: 1.25 * 20 = 25
    QCOMPARE(rulerRange(p), 25.0);
    p.y_initial = 15; // 40 -> 50
    QCOMPARE(rulerRange(p), 50.0);
    p.step = 0;
    p.y_initial = 0; // at least 1
    QCOMPARE(rulerRange(p), 1.0);
    // On a ruler 0 .. 200 px for -10 .. 10: y = 5 at 150, beyond the end at the end.
    QCOMPARE(rulerPosition(5, 10, 0, 200), 150.0);
    QCOMPARE(rulerPosition(-20, 10, 0, 200), 0.0);
    QCOMPARE(rulerPosition(0, 10, 0, 200), 100.0);
}

QTEST_APPLESS_MAIN(TestServoMaps)
#include "tst_servo_maps.moc"
