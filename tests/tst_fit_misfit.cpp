// When the fit cannot be trusted (issue 24, item 4), on records made by the independent model
// (tests/reference_servo.hpp) with 1 % noise: the right model gives residuals at the noise level
// the record shows by itself and no misfit warning; a Stribeck record fitted with the Coulomb
// law, and a record delayed by 50 ms, each give a keyed "misfit" warning with its figures; AR(1)
// sensor noise shows as correlated residuals, with corrected standard errors.
#include "fit.hpp"
#include "reference_servo.hpp"

#include <QTest>

#include <cmath>

using namespace hs;

namespace {

constexpr double kDuration = 157.0;
constexpr double kEvery = 0.1234;

reference::ServoSpec truthSpec()
{
    reference::ServoSpec s;
    s.coulomb = 0.18;
    s.stiction = 0.24;
    s.viscous = 0.3;
    return s;
}

FitProblem problemOf(const reference::ServoSpec& spec, const Measurement& m)
{
    FitProblem problem;
    problem.start.duration = kDuration;
    problem.start.parameters.coulomb = 0.18 * 0.8;
    problem.start.parameters.stiction = 0.24 * 1.2;
    problem.start.parameters.viscous = spec.viscous;
    problem.keys = {"coulomb", "stiction"};
    problem.measurement = m;
    return problem;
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
};

void TestFitMisfit::rightModelNoMisfit()
{
    Measurement m = reference::record(reference::ReferenceServo(truthSpec()).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.0, 7);
    const FitResult r = fitToMeasurement(problemOf(truthSpec(), m));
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
    reference::ServoSpec spec = truthSpec();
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
    reference::ServoSpec spec = truthSpec();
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
    Measurement m = reference::record(reference::ReferenceServo(truthSpec()).run(kDuration, kEvery));
    reference::addAr1Noise(m, 0.01, 0.8, 10);
    const FitResult r = fitToMeasurement(problemOf(truthSpec(), m));
    QVERIFY2(r.ok(), r.error.c_str());
    report("AR(1) 0.8", r);
    const FitWarning* w = findWarning(r, "residuals_correlated");
    QVERIFY(w);
    for (const FitParameter& p : r.parameters)
        QVERIFY(p.stdErrorCorrected > 2.5 * p.stdError); // (1 + 0.8) / (1 - 0.8) = 9: about 3 times
}

QTEST_GUILESS_MAIN(TestFitMisfit)
#include "tst_fit_misfit.moc"
