// The physical section of a scenario (units.hpp physicalKeys(), scenario.hpp): a servo written in
// SI converts once into the nondimensional parameters, checked against the formulas of docs/model.md
// section 5 worked out here (not by the units module); a scenario with a physical base round-trips
// bit for bit; an SI scenario runs bit for bit like its nondimensional twin; every conflict and bad
// value is refused with the key, the value and what is allowed.
#include "scenario.hpp"
#include "study.hpp"
#include "units.hpp"

#include <QTest>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

using namespace hs;

namespace {

bool contains(const std::string& text, std::string_view part)
{
    return text.find(part) != std::string::npos;
}

bool closeRel(double a, double b, double rel = 1e-12)
{
    return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

bool bitEqual(double a, double b)
{
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

std::string document(const std::string& physical, const std::string& parameters = "{}")
{
    return R"({"format": "hydroservo-scenario", "version": 1, "duration": 20, "output_step": 0.05, "physical": )" +
           physical + R"(, "parameters": )" + parameters + "}";
}

// A servo of its own: 140 bar, 8 cm^2, 0.4 mm spool travel, 6 mm spool, 25 kg, 600 N of Coulomb
// friction, 800 N of stiction, 120 cm^3 of oil, 0.02 mm underlap, a 3 rad/s sine.
constexpr double kPs = 140e5, kAp = 8e-4, kZ = 0.4e-3, kD = 6e-3, kCd = 0.62, kRho = 850, kBeta = 1.2e9;
constexpr double kM = 25, kB = 3000, kK = 2e5, kFc = 600, kFs = 800, kY = 2e-5, kVt = 120e-6, kW = 3;
constexpr double kCi = 1e-12, kCo = 2e-13;

const std::string kServo = R"({"supply_pressure": 140e5, "piston_area": 8e-4, "max_spool_travel": 0.4e-3,
    "spool_diameter": 6e-3, "discharge_coefficient": 0.62, "density": 850, "bulk_modulus": 1.2e9,
    "mass": 25, "viscous": 3000, "spring": 2e5, "coulomb": 600, "stiction": 800, "total_volume": 120e-6,
    "underlap": 2e-5, "omega": 3, "leak_internal": 1e-12, "leak_external": 2e-13})";

} // namespace

class TestPhysical : public QObject {
    Q_OBJECT
private slots:
    void handWorkedConversion();
    void naturalFrequency();
    void portWidthIsPiD();
    void roundTripExact();
    void siRunsLikeItsTwin();
    void defaultBulkModulusSetsK1();
    void refusals_data();
    void refusals();
    void rebaseKeepsTheServo();
};

// docs/model.md (1.2)-(1.4) by hand: B_v = C_d pi D sqrt(2/rho), T_c = sqrt(2) A_p / (B_v sqrt(P_s)),
// Q_max = B_v Z_max sqrt(P_s / 2), then each group of section 5.3.
void TestPhysical::handWorkedConversion()
{
    const ScenarioResult r = parseScenario(document(kServo));
    QVERIFY2(r.error.empty(), r.error.c_str());
    const Parameters& p = r.scenario.parameters;
    const double bv = kCd * std::numbers::pi * kD * std::sqrt(2.0 / kRho);
    const double tc = std::sqrt(2.0) * kAp / (bv * std::sqrt(kPs));
    const double qmax = bv * kZ * std::sqrt(kPs / 2.0);
    // 0.62 pi 6 mm sqrt(2/850) = 5.6690e-4; T_c = 0.53338 ms; Q_max = 5.9994e-4 m^3/s = 35.996 l/min
    QVERIFY(closeRel(tc, 0.53338e-3, 1e-4));
    QVERIFY(closeRel(qmax * 6e4, 35.996, 1e-4));
    QVERIFY(closeRel(computeScales(r.scenario.base()).tc, tc));
    QVERIFY(closeRel(p.mass, kM * kZ / (kPs * kAp * tc * tc)));
    QVERIFY(closeRel(p.viscous, kB * kZ / (kPs * kAp * tc)));
    QVERIFY(closeRel(p.spring, kK * kZ / (kPs * kAp)));
    QVERIFY(closeRel(p.coulomb, kFc / (kPs * kAp)));
    QVERIFY(closeRel(p.stiction, kFs / (kPs * kAp)));
    QVERIFY(closeRel(p.underlap, kY / kZ));
    QVERIFY(closeRel(p.k1, kBeta / kPs));
    QVERIFY(closeRel(p.k2, kVt / (2 * kAp * kZ)));
    QVERIFY(closeRel(p.leak_internal, kCi * kPs / qmax));
    QVERIFY(closeRel(p.leak_external, kCo * kPs / qmax));
    QVERIFY(closeRel(p.omega, kW * tc));
    // What is not in the section keeps its default.
    QCOMPARE(p.amplitude, Parameters{}.amplitude);
    QVERIFY(r.scenario.physical.has_value());
    QCOMPARE(r.scenario.physical->supplyPressure, kPs);
    QVERIFY(closeRel(r.scenario.physical->bulkModulus, kBeta));
}

// The hydraulic natural frequency of a symmetric piston at mid-stroke, blocked ports:
// omega_h = sqrt(4 beta A_p^2 / (V_t M)) = sqrt(4 * 1.2e9 * 6.4e-7 / (1.2e-4 * 25)) = 1011.9 rad/s.
void TestPhysical::naturalFrequency()
{
    const ScenarioResult r = parseScenario(document(kServo));
    QVERIFY2(r.error.empty(), r.error.c_str());
    const double expected = std::sqrt(4 * kBeta * kAp * kAp / (kVt * kM));
    QVERIFY(closeRel(expected, 1011.9, 1e-4));
    QVERIFY(closeRel(hydraulicNaturalFrequency(r.scenario.base(), r.scenario.parameters), expected, 1e-12));
}

void TestPhysical::portWidthIsPiD()
{
    const ScenarioResult d = parseScenario(document(R"({"spool_diameter": 6e-3})"));
    const ScenarioResult w = parseScenario(document(R"({"port_width": 0.018849555921538759})"));
    QVERIFY2(d.error.empty() && w.error.empty(), (d.error + w.error).c_str());
    QVERIFY(closeRel(w.scenario.physical->spoolDiameter, 6e-3, 1e-15));
    QVERIFY(closeRel(computeScales(w.scenario.base()).tc, computeScales(d.scenario.base()).tc, 1e-15));
}

// Physical -> nondimensional -> written -> read: the same scenario, bit for bit, and written again
// the same text.
void TestPhysical::roundTripExact()
{
    const ScenarioResult first = parseScenario(document(kServo));
    QVERIFY2(first.error.empty(), first.error.c_str());
    const std::string text = serializeScenario(first.scenario);
    QVERIFY(contains(text, "\"physical\""));
    QVERIFY(contains(text, "\"supply_pressure\": 14000000.0"));
    const ScenarioResult second = parseScenario(text);
    QVERIFY2(second.error.empty(), second.error.c_str());
    QVERIFY(second.scenario == first.scenario);
    for (const ParamSpec& spec : parameterTable())
        QVERIFY2(bitEqual(getValue(second.scenario.parameters, spec), getValue(first.scenario.parameters, spec)),
                 std::string(spec.key).c_str());
    QCOMPARE(serializeScenario(second.scenario), text);
    // The physical values shown back are the ones written in SI (to rounding).
    for (const auto& [key, value] : {std::pair{"mass", kM},
                                     {"coulomb", kFc},
                                     {"total_volume", kVt},
                                     {"bulk_modulus", kBeta},
                                     {"omega", kW},
                                     {"leak_internal", kCi}})
        QVERIFY2(closeRel(physicalValue(*findPhysicalKey(key), second.scenario.base(), second.scenario.parameters),
                          value, 1e-14),
                 key);
}

// The SI scenario and the nondimensional one its conversion gives (no physical section) are the
// same run, bit for bit.
void TestPhysical::siRunsLikeItsTwin()
{
    const ScenarioResult si = parseScenario(document(kServo));
    QVERIFY2(si.error.empty(), si.error.c_str());
    Scenario twin = si.scenario;
    twin.physical.reset();
    const ScenarioResult nondimensional = parseScenario(serializeScenario(twin));
    QVERIFY2(nondimensional.error.empty(), nondimensional.error.c_str());
    QVERIFY(!contains(serializeScenario(twin), "physical"));
    const RunOutcome a = runScenario(si.scenario);
    const RunOutcome b = runScenario(nondimensional.scenario);
    QVERIFY(a.ok() && b.ok());
    QVERIFY(a.samples.size() > 100);
    QCOMPARE(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
        const Sample& x = a.samples[i];
        const Sample& y = b.samples[i];
        QVERIFY(bitEqual(x.t, y.t) && bitEqual(x.y, y.y) && bitEqual(x.v, y.v) && bitEqual(x.p1, y.p1) &&
                bitEqual(x.p2, y.p2));
    }
}

// With a physical section and no k1, K1 = beta / P_s with the default beta (6.67e8 Pa): 47.64 at
// 140 bar, the paper's value; a k1 among the parameters is kept.
void TestPhysical::defaultBulkModulusSetsK1()
{
    const ScenarioResult r = parseScenario(document(R"({"supply_pressure": 140e5})"));
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(closeRel(r.scenario.parameters.k1, 6.67e8 / 140e5));
    const ScenarioResult kept = parseScenario(document(R"({"supply_pressure": 140e5})", R"({"k1": 60})"));
    QVERIFY2(kept.error.empty(), kept.error.c_str());
    QCOMPARE(kept.scenario.parameters.k1, 60.0);
    // Without a section the default base is the scenario's base.
    const ScenarioResult plain = parseScenario(R"({"format": "hydroservo-scenario", "version": 1})");
    QVERIFY(!plain.scenario.physical);
    QCOMPARE(plain.scenario.base().supplyPressure, PhysicalBase{}.supplyPressure);
}

void TestPhysical::refusals_data()
{
    QTest::addColumn<QString>("physical");
    QTest::addColumn<QString>("parameters");
    QTest::addColumn<QStringList>("expected");
    QTest::newRow("unknown key") << R"({"mas": 3})"
                                 << "{}" << QStringList{"physical.mas", "allowed", "mass"};
    QTest::newRow("not an object") << "12"
                                   << "{}" << QStringList{"physical must be an object"};
    QTest::newRow("string value") << R"({"mass": "3 kg"})"
                                  << "{}" << QStringList{"physical.mass", "finite number in kg", "string"};
    QTest::newRow("both D and W") << R"({"spool_diameter": 5e-3, "port_width": 0.0157})"
                                  << "{}" << QStringList{"spool_diameter", "port_width", "one of them"};
    QTest::newRow("mass twice") << R"({"mass": 3})"
                                << R"({"mass": 0.5})"
                                << QStringList{"physical.mass and parameters.mass", "give it once"};
    QTest::newRow("beta and k1") << R"({"bulk_modulus": 1e9})"
                                 << R"({"k1": 90})" << QStringList{"physical.bulk_modulus and parameters.k1"};
    QTest::newRow("V_t and k2") << R"({"total_volume": 1e-4})"
                                << R"({"k2": 90})" << QStringList{"physical.total_volume and parameters.k2"};
    QTest::newRow("P_s out of range") << R"({"supply_pressure": 5e9})"
                                      << "{}"
                                      << QStringList{"physical.supply_pressure", "[100000, 1e+08] (Pa)", "5e+09"};
    QTest::newRow("mass out of range") << R"({"mass": 1e7})"
                                       << "{}" << QStringList{"physical.mass = 1e+07 kg", "nondimensional", "(kg)"};
    QTest::newRow("stiction below coulomb") << R"({"coulomb": 800, "stiction": 600})"
                                            << "{}" << QStringList{"stiction must be >= coulomb"};
}

void TestPhysical::refusals()
{
    QFETCH(QString, physical);
    QFETCH(QString, parameters);
    QFETCH(QStringList, expected);
    const ScenarioResult r = parseScenario(document(physical.toStdString(), parameters.toStdString()), "rig.json");
    QVERIFY(!r.error.empty());
    QVERIFY2(contains(r.error, "rig.json: "), r.error.c_str());
    for (const QString& part : expected)
        QVERIFY2(contains(r.error, part.toStdString()), (r.error + "  [missing: " + part.toStdString() + "]").c_str());
}

// A base edit keeps the servo: the load in SI, beta and V_t stay, the groups follow the scales.
void TestPhysical::rebaseKeepsTheServo()
{
    const ScenarioResult r = parseScenario(document(kServo));
    QVERIFY2(r.error.empty(), r.error.c_str());
    const PhysicalBase from = r.scenario.base();
    PhysicalBase to = from;
    to.supplyPressure = 210e5;
    to.pistonArea = 12e-4;
    const Parameters q = rebase(from, to, r.scenario.parameters);
    for (const auto& [key, value] : {std::pair{"mass", kM}, {"stiction", kFs}, {"total_volume", kVt}, {"omega", kW}})
        QVERIFY2(closeRel(physicalValue(*findPhysicalKey(key), to, q), value, 1e-13), key);
    QVERIFY(closeRel(q.k1, kBeta / 210e5));
    QVERIFY(closeRel(q.stiction, kFs / (210e5 * 12e-4)));
}

QTEST_GUILESS_MAIN(TestPhysical)
#include "tst_physical.moc"
