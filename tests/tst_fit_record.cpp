// The fit and the comparison against records made by an independent model
// (tests/reference_servo.hpp: fixed-step RK4 and a stick-slip switch, no code of model/): the
// comparison at the record's own times (a perfect model scores R^2 = 1 whatever the output step),
// a record outside the run refused naming both ranges, unknown columns named, and three friction
// parameters fitted back from 30 % off.
#include "fit.hpp"
#include "fit_plan.hpp"
#include "record_run.hpp"
#include "reference_servo.hpp"

#include <QTest>

#include <cmath>
#include <sstream>

using namespace hs;

namespace {

Scenario scenarioOf(const reference::ServoSpec& s, double duration)
{
    Scenario sc;
    sc.name = "reference";
    sc.duration = duration;
    sc.parameters.coulomb = s.coulomb;
    sc.parameters.stiction = s.stiction;
    sc.parameters.viscous = s.viscous;
    sc.parameters.mass = s.mass;
    sc.parameters.k1 = s.k1;
    sc.parameters.k2 = s.k2;
    sc.parameters.amplitude = s.amplitude;
    sc.parameters.omega = s.omega;
    return sc;
}

// 5 input cycles (157.08 time units) sampled every 0.1234: off the simulator's output grid.
constexpr double kDuration = 157.0;
constexpr double kEvery = 0.1234;

const Measurement& truthRecord()
{
    static const Measurement m =
        reference::record(reference::ReferenceServo(reference::truthSpec()).run(kDuration, kEvery));
    return m;
}

} // namespace

class TestFitRecord : public QObject {
    Q_OBJECT
private slots:
    void perfectModelScoresOneAtTheRecordTimes();
    void recordOutsideTheRunIsRefused();
    void unknownColumnsAreNamed();
    void threeFrictionParametersWithinATenthOfAPercent();
    void defaultBoundsAndStepsFollowTheStart();
    void measuredCommandIsReplayed();
    void areaRatioFromTheReference();
};

void TestFitRecord::perfectModelScoresOneAtTheRecordTimes()
{
    // A coarse output step (2 time units): interpolating between its samples costs accuracy, the
    // samples at the record's times do not.
    Scenario s = scenarioOf(reference::truthSpec(), kDuration);
    s.outputStep = 2.0;
    const RecordRun atRecord = runAtRecordTimes(s, truthRecord());
    QVERIFY(atRecord.outcome.ok());
    QCOMPARE(atRecord.outcome.samples.size(), truthRecord().size()); // t = 0 and every record time > 0
    const MeasurementComparison onGrid = compareToMeasurement(runScenario(s).samples, truthRecord());
    for (Measured k : {Measured::Y, Measured::P1, Measured::P2}) {
        const SignalComparison& c = atRecord.comparison.channels[static_cast<std::size_t>(k)];
        QCOMPARE(c.points, truthRecord().size());
        qInfo("%s: R^2 %.8f at the record's times, %.6f interpolated from an output step of 2",
              std::string(measuredKey(k)).c_str(), c.r2, onGrid.channels[static_cast<std::size_t>(k)].r2);
        QVERIFY2(c.r2 > 0.99999, std::to_string(c.r2).c_str());
        QVERIFY(c.rms < onGrid.channels[static_cast<std::size_t>(k)].rms);
    }
    QVERIFY(onGrid.channels[static_cast<std::size_t>(Measured::P1)].r2 < 0.999);
}

void TestFitRecord::recordOutsideTheRunIsRefused()
{
    Measurement late = truthRecord();
    for (double& t : late.t)
        t += 1000;
    late.source = "late.csv";
    const RecordSpan span = recordSpan(late, 100, computeScales(PhysicalBase{}));
    QCOMPARE(span.inside, std::size_t(0));
    QVERIFY2(span.error.find("late.csv spans t = 1000 to 1156.96") != std::string::npos, span.error.c_str());
    QVERIFY2(span.error.find("the run spans t = 0 to 100") != std::string::npos, span.error.c_str());
    QVERIFY2(span.error.find(" s to ") != std::string::npos, span.error.c_str()); // and in seconds
    const RecordSpan part = recordSpan(truthRecord(), 100, computeScales(PhysicalBase{}));
    QVERIFY(part.error.empty());
    QVERIFY2(part.notice.find("after it") != std::string::npos, part.notice.c_str());

    // The fit refuses a record that starts before t = 0.
    Measurement early = truthRecord();
    for (double& t : early.t)
        t -= 10;
    FitProblem problem;
    problem.start = scenarioOf(reference::truthSpec(), kDuration);
    problem.keys = {"coulomb"};
    problem.measurement = early;
    const std::string e = checkFitProblem(problem);
    QVERIFY2(e.find("starts at t >= 0") != std::string::npos, e.c_str());
}

void TestFitRecord::unknownColumnsAreNamed()
{
    std::istringstream csv("t,y,p_1,z,friction,temp[C]\n0,0,0.5,0,0,20\n1,0.1,0.6,0.1,0,20\n");
    const Measurement m = readMeasurementCsv(csv, PhysicalBase{}, "rig.csv");
    QCOMPARE(m.unknownColumns, (std::vector<std::string>{"p_1", "temp"})); // z, friction: outputs of the CLI
    const std::string notice = unusedColumnsNotice(m);
    QVERIFY2(notice.find("rig.csv: columns \"p_1\", \"temp\" not used") != std::string::npos, notice.c_str());
    QVERIFY2(notice.find("accepted columns are t, y, v, p1 and p2") != std::string::npos, notice.c_str());
    // The spool command: z preferred to u; in mm (Z_max = 0.5 mm at the default base) or in %.
    std::istringstream both("t,y,u[%],z[mm]\n0,0,50,0.25\n2,0.1,,0.5\n4,0.2,100,0.1\n");
    const Measurement withBoth = readMeasurementCsv(both, PhysicalBase{}, "both.csv");
    QVERIFY(withBoth.command && withBoth.unknownColumns.empty());
    QCOMPARE(withBoth.command->u, (std::vector<double>{0.5, 1.0, 0.2}));
    QCOMPARE(withBoth.command->at(1.0), 0.75);
    QCOMPARE(withBoth.command->at(9.0), 0.2); // held after the last sample
    std::istringstream percent("t,y,u[%]\n0,0,50\n2,0.1,\n4,0.2,100\n");
    const Measurement withU = readMeasurementCsv(percent, PhysicalBase{}, "u.csv");
    QCOMPARE(withU.command->t, (std::vector<double>{0, 4})); // a missing value is skipped
    QCOMPARE(withU.command->at(2.0), 0.75);
    std::istringstream badUnit("t,y,u[V]\n0,0,1\n1,1,1\n");
    try {
        readMeasurementCsv(badUnit, PhysicalBase{}, "volts.csv");
        QFAIL("u[V] accepted");
    } catch (const MeasurementError& e) {
        QVERIFY2(std::string(e.what()).find("unknown unit \"V\" for u (known: m, mm, um, % of the full spool travel") !=
                     std::string::npos,
                 e.what());
    }
    std::istringstream clean("t,y\n0,0\n1,1\n");
    QVERIFY(unusedColumnsNotice(readMeasurementCsv(clean, PhysicalBase{}, "clean.csv")).empty());
}

void TestFitRecord::threeFrictionParametersWithinATenthOfAPercent()
{
    const reference::ServoSpec truth = reference::truthSpec();
    FitProblem problem;
    problem.start = scenarioOf(truth, kDuration);
    problem.start.parameters.coulomb = truth.coulomb * 0.7;
    problem.start.parameters.stiction = truth.stiction * 1.3;
    problem.start.parameters.viscous = truth.viscous * 0.7;
    problem.keys = {"coulomb", "stiction", "viscous"};
    problem.measurement = truthRecord();
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    const double want[] = {truth.coulomb, truth.stiction, truth.viscous};
    for (std::size_t j = 0; j < 3; ++j) {
        const double error = std::abs(r.parameters[j].value / want[j] - 1);
        qInfo("%s: %.7g (true %.7g, %+.4f %%), std error %.3g", r.parameters[j].key.c_str(), r.parameters[j].value,
              want[j], 100 * (r.parameters[j].value / want[j] - 1), r.parameters[j].stdError);
        QVERIFY2(error < 0.001, (r.parameters[j].key + " off by " + std::to_string(100 * error) + " %").c_str());
    }
    for (Measured k : {Measured::Y, Measured::P1, Measured::P2})
        QVERIFY(r.comparison.channels[static_cast<std::size_t>(k)].r2 > 0.99999);
    QCOMPARE(r.run.size(), truthRecord().size()); // the fitted run is sampled at the record's times
}

// Bounds not given: start / 10 to start x 10 on a log scale, clipped to the table's range (coulomb:
// 0.018 to 1.8, clipped to 1 and to the fixed stiction); the table's range for a start at 0 (viscous). The local stage's first step is a
// share of the value (a factor 1.1 on the log scale), not of the bounds' width.
void TestFitRecord::defaultBoundsAndStepsFollowTheStart()
{
    FitProblem problem;
    problem.start = scenarioOf(reference::truthSpec(), kDuration);
    problem.start.parameters.viscous = 0;
    problem.keys = {"mass", "coulomb", "viscous"};
    problem.measurement = truthRecord();
    problem.options.global = FitGlobal::None;
    problem.options.local = FitLocal::None;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    QCOMPARE(r.parameters[0].bounds.lo, 0.05);
    QCOMPARE(r.parameters[0].bounds.hi, 5.0);
    QVERIFY(r.parameters[0].logScale);
    QCOMPARE(r.parameters[1].bounds.lo, 0.018);
    QCOMPARE(r.parameters[1].bounds.hi, 0.24); // 1.8, clipped to the table's 1, then to the fixed stiction
    QVERIFY(r.parameters[1].logScale);
    QCOMPARE(r.parameters[2].bounds.lo, 0.0);
    QCOMPARE(r.parameters[2].bounds.hi, 50.0);
    QVERIFY(!r.parameters[2].logScale);

    // Coulomb alone at the fixed stiction (0.18 = 0.18): its start is the upper end of a log-scale
    // coordinate, whose round trip must not step above stiction (the first run was refused).
    FitProblem atStiction = problem;
    atStiction.keys = {"coulomb"};
    atStiction.start.parameters.stiction = atStiction.start.parameters.coulomb;
    const FitResult first = fitToMeasurement(atStiction);
    QVERIFY2(first.ok(), first.error.c_str());
    QVERIFY(first.initialCost < kFailedCost);

    const fit_detail::Plan plan = fit_detail::makePlan(problem);
    std::vector<double> x0;
    for (const fit_detail::Coordinate& c : plan.coords)
        x0.push_back(c.x0);
    const std::vector<double> steps = fit_detail::initialSteps(plan, x0, 0.1);
    QVERIFY(std::abs(steps[0] - std::log(1.1) / std::log(100.0)) < 1e-12);        // mass: x 1.1
    QVERIFY(std::abs(steps[1] - std::log(1.1) / std::log(0.24 / 0.018)) < 1e-12); // coulomb: x 1.1
    QCOMPARE(steps[2], 0.01);                                                     // viscous at 0
    // A given linear range: a tenth of the value, whatever the width (viscous 20 in [0, 50]).
    problem.start.parameters.viscous = 20;
    problem.bounds = {{"viscous", {0, 50}}};
    const fit_detail::Plan wide = fit_detail::makePlan(problem);
    std::vector<double> xw;
    for (const fit_detail::Coordinate& c : wide.coords)
        xw.push_back(c.x0);
    QVERIFY(std::abs(fit_detail::initialSteps(wide, xw, 0.1)[2] - 0.1 * 20 / 50) < 1e-12);
}

// A rig's own command (two sines, not the scenario's sine) in the record's z column: input =
// measured replays it, in the comparison and in the fit, which finds the friction from 30 % off.
void TestFitRecord::measuredCommandIsReplayed()
{
    reference::ServoSpec spec = reference::truthSpec();
    spec.command = [](double t) { return 0.8 * std::sin(0.13 * t) + 0.4 * std::sin(0.47 * t + 1); };
    const Measurement m = reference::record(reference::ReferenceServo(spec).run(kDuration, kEvery), true);
    QVERIFY(m.command);
    Scenario s = scenarioOf(spec, kDuration);
    s.parameters.input = InputKind::Measured;
    const RecordRun replayed = runAtRecordTimes(s, m);
    QVERIFY(replayed.outcome.ok());
    QVERIFY(replayed.outcome.warnings.empty());
    s.parameters.input = InputKind::Sine;
    const RecordRun sine = runAtRecordTimes(s, m);
    for (Measured k : {Measured::Y, Measured::P1, Measured::P2}) {
        const double r2 = replayed.comparison.channels[static_cast<std::size_t>(k)].r2;
        qInfo("%s: R^2 %.7f replayed, %.4f with the built-in sine", std::string(measuredKey(k)).c_str(), r2,
              sine.comparison.channels[static_cast<std::size_t>(k)].r2);
        QVERIFY2(r2 > 0.9999, std::to_string(r2).c_str());
        QVERIFY(sine.comparison.channels[static_cast<std::size_t>(k)].r2 < 0.9);
    }

    FitProblem problem;
    problem.start = scenarioOf(spec, kDuration);
    problem.start.parameters.input = InputKind::Measured;
    problem.start.parameters.coulomb = spec.coulomb * 0.7;
    problem.start.parameters.stiction = spec.stiction * 1.3;
    problem.keys = {"coulomb", "stiction"};
    problem.measurement = m;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    for (std::size_t j = 0; j < 2; ++j) {
        const double want = j == 0 ? spec.coulomb : spec.stiction;
        const double error = std::abs(r.parameters[j].value / want - 1);
        qInfo("measured command: %s %.7g (true %.7g, %+.3f %%)", r.parameters[j].key.c_str(), r.parameters[j].value,
              want, 100 * (r.parameters[j].value / want - 1));
        QVERIFY2(error < 0.005, (r.parameters[j].key + " off by " + std::to_string(100 * error) + " %").c_str());
    }
    // Without a command column the fit is refused, naming the columns that would do.
    problem.measurement.command.reset();
    const std::string e = checkFitProblem(problem);
    QVERIFY2(e.find("has no command column: add a column z") != std::string::npos, e.c_str());
}

// alpha fitted like any numeric key from a record of the independent reference model of a
// single-rod cylinder (alpha = 0.6, the no-load balance p1 = alpha p2 at the start), from 0.85.
void TestFitRecord::areaRatioFromTheReference()
{
    reference::ServoSpec truth = reference::truthSpec();
    truth.areaRatio = 0.6;
    truth.p1Initial = 0.6 / 1.6;
    truth.p2Initial = 1 / 1.6;
    const double duration = 63.0; // two input cycles
    FitProblem problem;
    problem.start = scenarioOf(truth, duration);
    problem.start.parameters.p1_initial = truth.p1Initial;
    problem.start.parameters.p2_initial = truth.p2Initial;
    problem.start.parameters.area_ratio = 0.85;
    problem.keys = {"area_ratio"};
    problem.measurement = reference::record(reference::ReferenceServo(truth).run(duration, kEvery));
    problem.options.maxEvaluations = 200;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    qInfo("alpha %.7f (true 0.6), std error %.3g", r.parameters[0].value, r.parameters[0].stdError);
    QVERIFY2(std::abs(r.parameters[0].value - 0.6) < 1e-3, std::to_string(r.parameters[0].value).c_str());
    for (Measured k : {Measured::Y, Measured::P1, Measured::P2})
        QVERIFY(r.comparison.channels[static_cast<std::size_t>(k)].r2 > 0.9999);
}

QTEST_GUILESS_MAIN(TestFitRecord)
#include "tst_fit_record.moc"
