// Physical units: the scales of docs/model.md section 5 at the paper's Table 1 values (C_d = 0.61,
// D = 5 mm, rho = 870 kg/m^3, beta = 6.67e8 Pa) with A_p = 10 cm^2 and Z_max = 0.5 mm, checked
// against values worked out by hand, and the conversion to nondimensional groups and back.
#include "units.hpp"

#include <QTest>

#include <cmath>
#include <numbers>

using namespace hs;

namespace {

bool closeRel(double a, double b, double rel)
{
    return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

PhysicalBase baseAt(double supplyBar)
{
    PhysicalBase base;
    base.supplyPressure = supplyBar * 1e5;
    return base;
}

} // namespace

class TestUnits : public QObject {
    Q_OBJECT
private slots:
    void scales_data();
    void scales();
    void identities();
    void displayFactors();
    void units();
    void volume();
    void roundTrip_data();
    void roundTrip();
    void physicalLoad();
    void everyDimensionRoundTrips();
};

// Hand calculation at 70 bar:
//   B_v = 0.61 * pi * 5e-3 * sqrt(2/870) = 4.5941e-4
//   Q_max = B_v * 5e-4 * sqrt(35e5) = 4.2974e-4 m^3/s = 25.785 l/min
//   T_c = A_p Z_max / Q_max = 5e-7 / 4.2974e-4 = 1.1635 ms
//   K1 = 6.67e8 / 70e5 = 95.29
// Q_max grows and T_c falls with sqrt(P_s); K1 falls with P_s (paper: 95.3, 47.6, 31.8).
void TestUnits::scales_data()
{
    QTest::addColumn<double>("supplyBar");
    QTest::addColumn<double>("qmaxLitresPerMinute");
    QTest::addColumn<double>("tcMilliseconds");
    QTest::addColumn<double>("k1");
    QTest::newRow("70 bar") << 70.0 << 25.785 << 1.1635 << 95.29;
    QTest::newRow("140 bar") << 140.0 << 25.785 * std::sqrt(2.0) << 1.1635 / std::sqrt(2.0) << 47.64;
    QTest::newRow("210 bar") << 210.0 << 25.785 * std::sqrt(3.0) << 1.1635 / std::sqrt(3.0) << 31.76;
}

void TestUnits::scales()
{
    QFETCH(double, supplyBar);
    QFETCH(double, qmaxLitresPerMinute);
    QFETCH(double, tcMilliseconds);
    QFETCH(double, k1);
    const Scales s = computeScales(baseAt(supplyBar));
    QVERIFY2(closeRel(s.qmax * 6e4, qmaxLitresPerMinute, 1e-3), qPrintable(QString::number(s.qmax * 6e4)));
    QVERIFY2(closeRel(s.tc * 1e3, tcMilliseconds, 1e-3), qPrintable(QString::number(s.tc * 1e3)));
    QVERIFY2(closeRel(s.k1, k1, 1e-3), qPrintable(QString::number(s.k1)));
    // One decimal as in docs/model.md section 5.2 / the paper.
    if (supplyBar == 70.0) {
        QCOMPARE(std::round(s.qmax * 6e4 * 10) / 10, 25.8);
        QCOMPARE(std::round(s.tc * 1e5) / 100, 1.16);
        QCOMPARE(std::round(s.k1 * 10) / 10, 95.3);
    }
}

// The two forms of T_c in docs/model.md (1.4) agree, and the derived scales are consistent.
void TestUnits::identities()
{
    const PhysicalBase base;
    const Scales s = computeScales(base);
    QVERIFY(closeRel(s.bv, 0.61 * std::numbers::pi * 5e-3 * std::sqrt(2.0 / 870.0), 1e-14));
    QVERIFY(closeRel(s.tc, base.pistonArea * base.maxSpoolTravel / s.qmax, 1e-12));
    QVERIFY(closeRel(s.force, 7000.0, 1e-14));
    QVERIFY(closeRel(s.pressure, 70e5, 1e-14));
    QVERIFY(closeRel(s.length, 0.5e-3, 1e-14));
    QVERIFY(closeRel(s.velocity, s.length / s.tc, 1e-14));
}

// factor(dim) gives the display units: kg, N s/m, N/m, N, mm, rad/s, (l/min)/bar, bar.
void TestUnits::displayFactors()
{
    const Scales s = computeScales(PhysicalBase{});
    const double tc = s.tc;
    QVERIFY(closeRel(s.factor(PhysicalDim::Mass), 7000.0 * tc * tc / 0.5e-3, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Mass), 18.95, 1e-3)); // 7000 * 1.1635e-3^2 / 5e-4
    QVERIFY(closeRel(s.factor(PhysicalDim::Viscous), 7000.0 * tc / 0.5e-3, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Spring), 1.4e7, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Force), 7000.0, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::SpoolLength), 0.5, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Displacement), 0.5, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Frequency), 859.5, 1e-3)); // 1 / 1.1635 ms
    QVERIFY(closeRel(s.factor(PhysicalDim::Leakage), 25.785 / 70.0, 1e-3));
    QVERIFY(closeRel(s.factor(PhysicalDim::Pressure), 70.0, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Velocity), 0.5 / tc, 1e-12));
    QVERIFY(closeRel(s.factor(PhysicalDim::Flow), 25.785, 1e-3));
    QVERIFY(closeRel(s.factor(PhysicalDim::Time), tc, 1e-12));
    QCOMPARE(s.factor(PhysicalDim::FeedbackGain), 1.0);
    QCOMPARE(s.factor(PhysicalDim::None), 1.0);
}

void TestUnits::units()
{
    QCOMPARE(physicalUnit(PhysicalDim::Mass), std::string_view("kg"));
    QCOMPARE(physicalUnit(PhysicalDim::Viscous), std::string_view("N s/m"));
    QCOMPARE(physicalUnit(PhysicalDim::Spring), std::string_view("N/m"));
    QCOMPARE(physicalUnit(PhysicalDim::Force), std::string_view("N"));
    QCOMPARE(physicalUnit(PhysicalDim::SpoolLength), std::string_view("mm"));
    QCOMPARE(physicalUnit(PhysicalDim::Displacement), std::string_view("mm"));
    QCOMPARE(physicalUnit(PhysicalDim::Frequency), std::string_view("rad/s"));
    QCOMPARE(physicalUnit(PhysicalDim::Leakage), std::string_view("(l/min)/bar"));
    QCOMPARE(physicalUnit(PhysicalDim::Pressure), std::string_view("bar"));
}

// K2 = V_t / (2 A_p Z_max): K2 = 200 is V_t = 2 * 1e-3 * 5e-4 * 200 = 2e-4 m^3 (0.2 l).
void TestUnits::volume()
{
    const PhysicalBase base;
    QVERIFY(closeRel(totalVolumeFromK2(base, 200.0), 2e-4, 1e-12));
    QVERIFY(closeRel(k2FromTotalVolume(base, 2e-4), 200.0, 1e-12));
}

void TestUnits::roundTrip_data()
{
    QTest::addColumn<double>("supplyBar");
    QTest::addColumn<double>("mass");
    QTest::addColumn<double>("viscous");
    QTest::addColumn<double>("coulomb");
    QTest::newRow("defaults") << 70.0 << 0.5 << 0.0 << 0.18;
    QTest::newRow("heavy viscous") << 140.0 << 20.0 << 3.5 << 0.05;
    QTest::newRow("light") << 210.0 << 0.01 << 0.25 << 0.9;
}

// Nondimensional -> physical -> nondimensional gives the same groups.
void TestUnits::roundTrip()
{
    QFETCH(double, supplyBar);
    QFETCH(double, mass);
    QFETCH(double, viscous);
    QFETCH(double, coulomb);
    const PhysicalBase base = baseAt(supplyBar);
    Parameters p;
    p.mass = mass;
    p.viscous = viscous;
    p.spring = 0.3;
    p.coulomb = coulomb;
    p.stiction = coulomb * 1.5;
    p.underlap = -0.02;
    p.k2 = 150;
    p.leak_internal = 0.01;
    p.leak_external = 0.002;
    p.omega = 0.7;
    const Parameters back = toNondimensional(base, toPhysical(base, p), p);
    for (const auto& [a, b] : {std::pair{back.mass, p.mass},
                               {back.viscous, p.viscous},
                               {back.spring, p.spring},
                               {back.coulomb, p.coulomb},
                               {back.stiction, p.stiction},
                               {back.underlap, p.underlap},
                               {back.k2, p.k2},
                               {back.leak_internal, p.leak_internal},
                               {back.leak_external, p.leak_external},
                               {back.omega, p.omega}})
        QVERIFY2(std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)),
                 qPrintable(QString("%1 vs %2").arg(a, 0, 'g', 17).arg(b, 0, 'g', 17)));
}

// A load given physically: 1000 N of Coulomb friction on 7000 N of P_s A_p is f_c = 1/7; a
// 0.05 mm underlap on Z_max = 0.5 mm is Y = 0.1; 100 rad/s is w = 100 T_c.
void TestUnits::physicalLoad()
{
    const PhysicalBase base;
    const Scales s = computeScales(base);
    PhysicalLoad load;
    load[&Parameters::mass] = 18.95;
    load[&Parameters::coulomb] = 1000;
    load[&Parameters::stiction] = 1400;
    load[&Parameters::underlap] = 0.05e-3;
    load[&Parameters::k2] = 2e-4; // the total volume V_t
    load[&Parameters::omega] = 100;
    const Parameters p = toNondimensional(base, load);
    QVERIFY(closeRel(p.coulomb, 1.0 / 7.0, 1e-12));
    QVERIFY(closeRel(p.stiction, 0.2, 1e-12));
    QVERIFY(closeRel(p.underlap, 0.1, 1e-12));
    QVERIFY(closeRel(p.k2, 200.0, 1e-12));
    QVERIFY(closeRel(p.omega, 100 * s.tc, 1e-12));
    QVERIFY(closeRel(p.mass, 1.0, 1e-3));
}

// Every parameter with a physical dimension, nondimensional -> SI -> nondimensional, against the
// scale of its dimension written out here from docs/model.md (1.2)-(1.4), (5.1)-(5.9) and (13.11)
// on an uneven base (not the scales the program computes): through Scales::toSi/fromSi, and for a
// parameter with a physical key also through the key (physicalValue, applyPhysical).
void TestUnits::everyDimensionRoundTrips()
{
    PhysicalBase base;
    base.dischargeCoefficient = 0.67;
    base.spoolDiameter = 6e-3;
    base.density = 850.0;
    base.supplyPressure = 140e5;
    base.pistonArea = 8e-4;
    base.maxSpoolTravel = 0.4e-3;
    base.ratedPressureDrop = 35e5;
    const double ps = base.supplyPressure, ap = base.pistonArea, zmax = base.maxSpoolTravel;
    const double bv = base.dischargeCoefficient * std::numbers::pi * base.spoolDiameter * std::sqrt(2.0 / base.density);
    const double qmax = bv * zmax * std::sqrt(ps / 2.0);
    const double tc = std::sqrt(2.0) * ap / (bv * std::sqrt(ps));
    // SI per nondimensional 1, by dimension.
    const auto siPerUnit = [&](PhysicalDim dim) -> double {
        switch (dim) {
        case PhysicalDim::Mass: return ps * ap * tc * tc / zmax; // (5.1)
        case PhysicalDim::Viscous: return ps * ap * tc / zmax;   // (5.2)
        case PhysicalDim::Spring: return ps * ap / zmax;         // (5.3)
        case PhysicalDim::Force: return ps * ap;                 // (5.4)
        case PhysicalDim::SpoolLength:
        case PhysicalDim::Displacement: return zmax;                                             // (5.5)
        case PhysicalDim::Leakage: return qmax / ps;                                             // (5.6)
        case PhysicalDim::Frequency: return 1.0 / tc;                                            // (5.7)
        case PhysicalDim::Pressure: return ps;                                                   // p in P_s
        case PhysicalDim::SealFriction: return ap;                                               // (5.9), N/Pa
        case PhysicalDim::Velocity: return zmax / tc;                                            // Z_max / T_c
        case PhysicalDim::Flow: return qmax;                                                     // Q_max
        case PhysicalDim::Time: return tc;                                                       // T_c
        case PhysicalDim::RatedFlow: return bv * zmax * std::sqrt(base.ratedPressureDrop / 2.0); // (13.11)
        case PhysicalDim::FeedbackGain:
        case PhysicalDim::None: return 1.0;
        }
        return 0.0;
    };
    const Scales s = computeScales(base);
    int dimensioned = 0, keyed = 0;
    for (const ParamSpec& spec : parameterTable()) {
        if (spec.isChoice() || spec.dim == PhysicalDim::None)
            continue;
        ++dimensioned;
        // A value inside the range, not at a round number.
        const double x = spec.minimum + 0.37 * (spec.maximum - spec.minimum);
        const double si = s.toSi(spec.dim, x);
        QVERIFY2(closeRel(si, x * siPerUnit(spec.dim), 1e-13), spec.key.data());
        QVERIFY2(closeRel(s.fromSi(spec.dim, si), x, 1e-15), spec.key.data());
        if (!spec.hasPhysicalKey())
            continue;
        ++keyed;
        const PhysicalKey* key = findPhysicalKey(spec.key);
        QVERIFY2(key && key->parameter == spec.member && key->unit == siUnit(spec.dim), spec.key.data());
        Parameters p;
        p.*spec.member = x;
        QVERIFY2(closeRel(physicalValue(*key, base, p), x * siPerUnit(spec.dim), 1e-13), spec.key.data());
        PhysicalBase to = base;
        Parameters q;
        const PhysicalValue given[] = {{key, x * siPerUnit(spec.dim)}};
        QVERIFY2(applyPhysical(given, to, q).empty(), spec.key.data());
        QVERIFY2(closeRel(q.*spec.member, x, 1e-13), spec.key.data());
    }
    QVERIFY(dimensioned >= 20 && keyed >= 9);
}

QTEST_APPLESS_MAIN(TestUnits)
#include "tst_units.moc"
