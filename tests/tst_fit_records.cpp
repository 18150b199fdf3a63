// The rig drives the model (issue 24, item 1), on records made by the independent model
// (tests/reference_servo.hpp): nuisance parameters per record fitted with the physical ones (a
// record delayed by 50 ms: time_offset within 2 ms, the friction within 2 %; a y sensor offset and
// the initial pressures), several records fitted at once (each its own command and time offset,
// each reported), and the keys' refusals.
#include "fit.hpp"
#include "fit_reference.hpp"

#include <QTest>

#include <cmath>

using namespace hs;

namespace {

constexpr double kDuration = reference::kFitDuration;
constexpr double kEvery = reference::kFitEvery;

FitProblem problemOf(const reference::ServoSpec& spec, const Measurement& m)
{
    return reference::fitProblem(spec, m, spec.coulomb * 0.8, spec.stiction * 1.2);
}

const FitParameter* find(const FitResult& r, const std::string& key)
{
    for (const FitParameter& p : r.parameters)
        if (p.key == key)
            return &p;
    return nullptr;
}

bool hasWarning(const FitResult& r, const std::string& kind)
{
    for (const FitWarning& w : r.warnings)
        if (w.kind == kind)
            return true;
    return false;
}

void report(const char* what, const FitResult& r)
{
    for (const FitParameter& p : r.parameters)
        qInfo("%s: %s = %.6g (se %.3g)", what, p.key.c_str(), p.value, p.stdError);
    qInfo("%s: cost %.4g, %d evaluations, %.2f s", what, r.cost, r.evaluations, r.seconds);
    for (const FitResult::Start& st : r.starts) {
        std::string values;
        for (double v : st.values)
            values += " " + std::to_string(v);
        qInfo("%s: a local start ended at cost %.5g:%s", what, st.cost, values.c_str());
    }
    for (const FitWarning& w : r.warnings)
        qInfo("%s: warning %s", what, w.kind.c_str());
}

// The command of a record: u(t) at the record's times, not delayed (the rig logs what it sends).
void setCommand(Measurement& m, const std::function<double(double)>& u)
{
    auto trace = std::make_shared<CommandTrace>();
    for (double t : m.t) {
        trace->t.push_back(t);
        trace->u.push_back(u(t));
    }
    m.command = trace;
    m.commandColumn = "z";
}

} // namespace

class TestFitRecords : public QObject {
    Q_OBJECT
private slots:
    void delayFittedAsTimeOffset();
    void sensorOffsetAndInitialState();
    void severalRecordsAtOnce();
    void keysRefused();
};

// The record lags the model by 50 ms (a dead time before the command reaches the spool, at the
// default base T_c = 1.16 ms): with time_offset fitted, the delay comes back within 2 ms, coulomb
// and stiction within 2 %, and the misfit warning of tst_fit_misfit delayIsAMisfit is gone.
void TestFitRecords::delayFittedAsTimeOffset()
{
    reference::ServoSpec spec = reference::truthSpec();
    const double tc = computeScales(PhysicalBase{}).tc;
    spec.delay = 0.050 / tc;
    Measurement m = reference::record(reference::ReferenceServo(spec).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.0, 9);
    FitProblem problem = problemOf(spec, m);
    problem.keys = {"coulomb", "stiction", "time_offset"};
    // The default bounds (+-10 % of the record's span, 18 ms here) do not reach 50 ms: 0 to 70 ms.
    problem.bounds = {{"time_offset", {0.0, 0.070 / tc}}};
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    report("delay", r);
    const FitParameter* tau = find(r, "time_offset");
    QVERIFY(tau);
    const double delayMs = tau->value * tc * 1e3;
    qInfo("delay 50 ms: time_offset %.3f ms, coulomb %+.3f %%, stiction %+.3f %%", delayMs,
          100 * (r.parameters[0].value / spec.coulomb - 1), 100 * (r.parameters[1].value / spec.stiction - 1));
    QVERIFY2(std::abs(delayMs - 50) < 2, std::to_string(delayMs).c_str());
    QVERIFY(std::abs(r.parameters[0].value / spec.coulomb - 1) < 0.02);
    QVERIFY(std::abs(r.parameters[1].value / spec.stiction - 1) < 0.02);
    QVERIFY(!hasWarning(r, "misfit"));
    QVERIFY(std::isfinite(tau->stdError) && tau->stdError > 0);
    QCOMPARE(r.records.size(), std::size_t(1));
}

// A position sensor reading 0.5 (Z_max) high and a start from unequal chamber pressures: y_offset,
// p1_initial and p2_initial fitted with coulomb from their defaults.
void TestFitRecords::sensorOffsetAndInitialState()
{
    reference::ServoSpec spec = reference::truthSpec();
    spec.p1Initial = 0.62;
    spec.p2Initial = 0.41;
    Measurement m = reference::record(reference::ReferenceServo(spec).run(kDuration, kEvery));
    for (double& y : m.values[static_cast<std::size_t>(Measured::Y)])
        y += 0.5;
    FitProblem problem = problemOf(spec, m);
    problem.start.parameters.stiction = spec.stiction;
    problem.keys = {"coulomb", "y_offset", "p1_initial", "p2_initial"};
    problem.bounds = {{"y_offset", {-1.0, 1.0}}};
    problem.options.global = FitGlobal::None;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    report("offset", r);
    QVERIFY(std::abs(find(r, "coulomb")->value / spec.coulomb - 1) < 0.01);
    QVERIFY2(std::abs(find(r, "y_offset")->value - 0.5) < 0.005, std::to_string(find(r, "y_offset")->value).c_str());
    QVERIFY(std::abs(find(r, "p1_initial")->value - 0.62) < 0.01);
    QVERIFY(std::abs(find(r, "p2_initial")->value - 0.41) < 0.01);
    // The fitted scenario carries record 1's initial state; the fitted run is the one compared (y + y_offset).
    QVERIFY(std::abs(r.fitted.parameters.p1_initial - 0.62) < 0.01);
    QVERIFY(r.comparison.channels[static_cast<std::size_t>(Measured::Y)].r2 > 0.9999);
}

// Two records of the same servo, each driven by its own logged command (input = measured), the
// second one 30 time units late: one parameter set, a time offset each, every record's R^2.
void TestFitRecords::severalRecordsAtOnce()
{
    reference::ServoSpec a = reference::truthSpec();
    a.command = [](double t) { return 0.8 * std::sin(0.13 * t) + 0.4 * std::sin(0.47 * t + 1); };
    reference::ServoSpec b = a;
    const auto commandB = [](double t) { return std::sin(0.3 * t + 0.5); };
    b.command = commandB;
    b.delay = 30;
    Measurement ma = reference::record(reference::ReferenceServo(a).run(kDuration, kEvery), true);
    Measurement mb = reference::record(reference::ReferenceServo(b).run(kDuration, 0.2));
    setCommand(mb, commandB);
    ma.source = "a.csv";
    mb.source = "b.csv";
    reference::addAr1Noise(ma, 0.01, 0.0, 31);
    reference::addAr1Noise(mb, 0.01, 0.0, 32);
    FitProblem problem = problemOf(a, ma);
    problem.moreMeasurements = {mb};
    problem.start.parameters.input = InputKind::Measured;
    problem.start.parameters.viscous = a.viscous * 0.7;
    problem.keys = {"coulomb", "stiction", "viscous", "time_offset"};
    problem.bounds = {{"time_offset@2", {-5.0, 40.0}}};
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    report("two records", r);
    QCOMPARE(r.parameters.size(), std::size_t(5));
    QCOMPARE(r.parameters[3].key, std::string("time_offset@1"));
    QCOMPARE(r.parameters[4].key, std::string("time_offset@2"));
    QCOMPARE(r.parameters[4].bounds.hi, 40.0);
    QCOMPARE(r.parameters[3].bounds.hi, 0.1 * (ma.t.back() - ma.t.front())); // the default: +-10 % of the span
    QVERIFY(std::abs(r.parameters[3].value) < 0.5);
    QVERIFY2(std::abs(r.parameters[4].value - 30) < 0.5, std::to_string(r.parameters[4].value).c_str());
    const double truth[] = {a.coulomb, a.stiction, a.viscous};
    for (std::size_t j = 0; j < 3; ++j)
        QVERIFY2(std::abs(r.parameters[j].value / truth[j] - 1) < 0.02, r.parameters[j].key.c_str());
    QCOMPARE(r.records.size(), std::size_t(2));
    QCOMPARE(r.records[1].source, std::string("b.csv"));
    QCOMPARE(r.records[1].rows, mb.size());
    std::size_t points = 0;
    for (const FitResult::Record& rec : r.records)
        for (Measured k : {Measured::Y, Measured::P1, Measured::P2}) {
            const SignalComparison& c = rec.comparison.channels[static_cast<std::size_t>(k)];
            qInfo("%s %s: RMS %.4g, R^2 %.6f", rec.source.c_str(), std::string(measuredKey(k)).c_str(), c.rms, c.r2);
            QVERIFY(c.r2 > 0.99);
            points += c.points;
        }
    QCOMPARE(r.residuals, points); // the standard errors from the stacked residuals of both records
    QCOMPARE(r.records[1].diagnostics.size(), std::size_t(3));
    QVERIFY(!hasWarning(r, "misfit"));
}

void TestFitRecords::keysRefused()
{
    const Measurement m = reference::record(reference::ReferenceServo(reference::truthSpec()).run(20, kEvery));
    FitProblem problem = problemOf(reference::truthSpec(), m);
    const auto refused = [&](std::vector<std::string> keys, const std::string& part) {
        problem.keys = std::move(keys);
        const std::string e = checkFitProblem(problem);
        QVERIFY2(e.find(part) != std::string::npos, e.c_str());
    };
    refused({"coulomb@1"}, "only a per-record key");
    refused({"time_offset@2"}, "there is 1 record");
    refused({"time_offset@0"}, "whole number from 1");
    refused({"time_ofset"}, "unknown parameter 'time_ofset'");
    refused({"time_offset", "time_offset@1"}, "named twice");
    problem.moreMeasurements = {m};
    refused({"time_offset@3"}, "are 2 records");
    Measurement noY = m;
    noY.values[static_cast<std::size_t>(Measured::Y)].clear();
    problem.moreMeasurements = {noY};
    refused({"y_offset"}, "record 2 (reference model): y_offset is fitted, but the record has no y");
    problem.keys = {"coulomb", "time_offset"};
    problem.bounds = {{"time_offset@2", {0.0, 30.0}}};
    const std::string e = checkFitProblem(problem);
    QVERIFY2(e.find("time_offset's upper bound 30 reaches past the record's end") != std::string::npos, e.c_str());
    problem.bounds = {{"viscous", {0.0, 1.0}}};
    QVERIFY(checkFitProblem(problem).find("not among the parameters to fit") != std::string::npos);
    QCOMPARE(&fitKeySpec("time_offset@2"), parseFitKey("time_offset").spec);
    QCOMPARE(fitKeySpec("time_offset").dim, PhysicalDim::Time);
    QCOMPARE(&fitKeySpec("y_initial@2"), findParameter("y_initial"));
}

QTEST_GUILESS_MAIN(TestFitRecords)
#include "tst_fit_records.moc"
