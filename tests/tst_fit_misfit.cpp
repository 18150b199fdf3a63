// When the fit cannot be trusted (issue 24, item 4), on records made by the independent model
// (tests/reference_servo.hpp) with 1 % noise: the right model gives residuals at the noise level
// the record shows by itself and no misfit warning; a Stribeck record fitted with the Coulomb
// law, and a record delayed by 50 ms, each give a keyed "misfit" warning with its figures; AR(1)
// sensor noise shows as correlated residuals, with corrected standard errors.
#include "fit.hpp"
#include "fit_reference.hpp"

#include <QTest>

#include <cmath>

using namespace hs;

namespace {

constexpr double kDuration = reference::kFitDuration;
constexpr double kEvery = reference::kFitEvery;

// From the default preset's friction 20 % off (0.18 and 0.24 are the truth's of most records here).
FitProblem problemOf(const reference::ServoSpec& spec, const Measurement& m)
{
    return reference::fitProblem(spec, m, 0.18 * 0.8, 0.24 * 1.2);
}

const FitWarning* findWarning(const FitResult& r, const std::string& kind)
{
    for (const FitWarning& w : r.warnings)
        if (w.kind == kind)
            return &w;
    return nullptr;
}

void report(const char* what, const FitResult& r)
{
    for (const SignalDiagnostics& d : r.diagnostics)
        qInfo("%s: %s noise %.3g (phi %.2f), residual RMS %.3g, ratio %.2f, lag-1 %.2f", what,
              std::string(measuredKey(d.signal)).c_str(), d.noise, d.noisePhi, d.residualRms, d.ratio, d.lag1);
    for (const FitParameter& p : r.parameters)
        qInfo("%s: %s = %.5g (se %.3g, corrected %.3g)", what, p.key.c_str(), p.value, p.stdError, p.stdErrorCorrected);
    for (const FitWarning& w : r.warnings)
        qInfo("%s: warning %s", what, w.kind.c_str());
}

} // namespace

class TestFitMisfit : public QObject {
    Q_OBJECT
private slots:
    void rightModelNoMisfit();
    void stribeckFittedWithCoulombIsAMisfit();
    void delayIsAMisfit();
    void correlatedNoiseIsNamed();
    void correctedErrorsCoverTheTruth();
    void stickSlipRecord_data();
    void stickSlipRecord();
};

void TestFitMisfit::rightModelNoMisfit()
{
    Measurement m = reference::record(reference::ReferenceServo(reference::truthSpec()).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.0, 7);
    const FitResult r = fitToMeasurement(problemOf(reference::truthSpec(), m));
    QVERIFY2(r.ok(), r.error.c_str());
    report("right model", r);
    QVERIFY(!findWarning(r, "misfit"));
    QVERIFY(!findWarning(r, "residuals_correlated"));
    QVERIFY(!findWarning(r, "local_minimum"));
    QVERIFY(!findWarning(r, "starts_disagree"));
    for (const SignalDiagnostics& d : r.diagnostics)
        QVERIFY2(d.ratio > 0.7 && d.ratio < 1.5, std::to_string(d.ratio).c_str());
    QVERIFY2(r.starts.size() >= 2, r.message.c_str()); // several local starts from the global stage's points
}

void TestFitMisfit::stribeckFittedWithCoulombIsAMisfit()
{
    reference::ServoSpec spec = reference::truthSpec();
    spec.stribeck = true;
    spec.stiction = 0.3;
    spec.stribeckVelocity = 0.5;
    Measurement m = reference::record(reference::ReferenceServo(spec).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.0, 8);
    const FitResult r = fitToMeasurement(problemOf(spec, m));
    QVERIFY2(r.ok(), r.error.c_str());
    report("stribeck", r);
    const FitWarning* w = findWarning(r, "misfit");
    QVERIFY(w);
    QVERIFY2(w->message.find("times the noise the record shows by itself") != std::string::npos, w->message.c_str());
    QCOMPARE(w->figures.at(2).first, std::string("ratio"));
    QVERIFY(w->figures.at(2).second > kMisfitRatio);
}

void TestFitMisfit::delayIsAMisfit()
{
    reference::ServoSpec spec = reference::truthSpec();
    spec.delay = 0.050 / computeScales(PhysicalBase{}).tc; // 50 ms at the default base (T_c = 1.16 ms)
    Measurement m = reference::record(reference::ReferenceServo(spec).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.0, 9);
    const FitResult r = fitToMeasurement(problemOf(spec, m));
    QVERIFY2(r.ok(), r.error.c_str());
    report("delay", r);
    QVERIFY(findWarning(r, "misfit"));
}

void TestFitMisfit::correlatedNoiseIsNamed()
{
    Measurement m = reference::record(reference::ReferenceServo(reference::truthSpec()).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.8, 10);
    const FitResult r = fitToMeasurement(problemOf(reference::truthSpec(), m));
    QVERIFY2(r.ok(), r.error.c_str());
    report("AR(1) 0.8", r);
    const FitWarning* w = findWarning(r, "residuals_correlated");
    QVERIFY(w);
    for (const FitParameter& p : r.parameters)
        QVERIFY(p.stdErrorCorrected > 2 * p.stdError); // a variance (1 + 0.8) / (1 - 0.8) = 9 times at most
}

// 1 % AR(1) noise (phi = 0.8) over 20 seeds: the share of truths within one corrected standard
// error should be near 68 % (the issue accepts 50 % to 85 %); the uncorrected errors cover far
// fewer. The local stage alone from 10 % off (the global stage is tested elsewhere), to stay quick.
void TestFitMisfit::correctedErrorsCoverTheTruth()
{
    const reference::ServoSpec spec = reference::truthSpec();
    const Measurement clean = reference::record(reference::ReferenceServo(spec).run(kDuration, kEvery));
    const double truth[] = {spec.coulomb, spec.stiction, spec.viscous};
    int inside = 0, insideRaw = 0, total = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
        Measurement m = clean;
        reference::addAr1Noise(m, 0.01, 0.8, 100 + seed);
        FitProblem problem = problemOf(spec, m);
        problem.keys = {"coulomb", "stiction", "viscous"};
        problem.start.parameters.coulomb = spec.coulomb * 0.9;
        problem.start.parameters.stiction = spec.stiction * 1.1;
        problem.start.parameters.viscous = spec.viscous * 0.9;
        problem.options.global = FitGlobal::None;
        problem.options.localStarts = 1;
        const FitResult r = fitToMeasurement(problem);
        QVERIFY2(r.ok(), r.error.c_str());
        for (std::size_t j = 0; j < 3; ++j) {
            const FitParameter& p = r.parameters[j];
            inside += std::abs(p.value - truth[j]) <= p.stdErrorCorrected;
            insideRaw += std::abs(p.value - truth[j]) <= p.stdError;
            ++total;
        }
    }
    const double share = static_cast<double>(inside) / total, shareRaw = static_cast<double>(insideRaw) / total;
    qInfo("AR(1) 0.8, 20 seeds: %.0f %% of the truths within 1 corrected standard error, %.0f %% within 1 uncorrected",
          100 * share, 100 * shareRaw);
    QVERIFY2(share >= 0.5 && share <= 0.85, std::to_string(share).c_str());
    QVERIFY(shareRaw < share);
}

// The stick-slip regime (issue 24, item 7): records stuck 54 % and 64 % of the time (amplitude
// 0.14 and 0.1, stiction 0.3, viscous 0.1), three friction parameters from 30 % off (stiction
// above the record's largest driving force: the start's piston never breaks away), 1 % white
// noise. The cost is a narrow valley in stiction between two plateaus (bench/fit_stickslip.cpp,
// docs/fitting.md); the stick-slip start (fit_stickslip.cpp) finds it: all three within 5 %.
void TestFitMisfit::stickSlipRecord_data()
{
    QTest::addColumn<double>("amplitude");
    QTest::addColumn<double>("stuckAtLeast");
    QTest::newRow("54 % stuck") << 0.14 << 0.53;
    QTest::newRow("64 % stuck") << 0.1 << 0.63;
}

void TestFitMisfit::stickSlipRecord()
{
    QFETCH(double, amplitude);
    QFETCH(double, stuckAtLeast);
    reference::ServoSpec spec = reference::truthSpec();
    spec.stiction = 0.3;
    spec.viscous = 0.1;
    spec.amplitude = amplitude;
    const std::vector<reference::Point> points = reference::ReferenceServo(spec).run(kDuration, kEvery);
    const double stuck = reference::stuckFraction(points);
    QVERIFY(stuck > stuckAtLeast);
    Measurement m = reference::record(points);
    reference::addAr1Noise(m, 0.01, 0.0, 21);
    FitProblem problem = problemOf(spec, m);
    problem.keys = {"coulomb", "stiction", "viscous"};
    problem.start.parameters.coulomb = spec.coulomb * 0.7;
    problem.start.parameters.stiction = spec.stiction * 1.3;
    problem.start.parameters.viscous = spec.viscous * 0.7;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    report("stick-slip", r);
    const double truth[] = {spec.coulomb, spec.stiction, spec.viscous};
    for (std::size_t j = 0; j < 3; ++j) {
        const double error = r.parameters[j].value / truth[j] - 1;
        qInfo("stuck %.1f %%: %s %+.2f %% (%.2f s)", 100 * stuck, r.parameters[j].key.c_str(), 100 * error, r.seconds);
        QVERIFY2(std::abs(error) < 0.05, r.parameters[j].key.c_str());
    }
    QVERIFY2(r.message.find("stick-slip start") != std::string::npos, r.message.c_str());
    QVERIFY(!findWarning(r, "misfit"));
}

QTEST_GUILESS_MAIN(TestFitMisfit)
#include "tst_fit_misfit.moc"
