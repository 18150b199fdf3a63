// Profile-likelihood intervals (fit_profile.hpp, issue 24 item 3). Against results that do not
// come from the program: the chi-square quantile of 1 dof is the square of the normal quantile
// (1.959963984540054 at 95 %, 1 at 68.27 %); for a model linear in its parameters with
// independent noise the profile statistic is ((a - a_hat) / se)^2 exactly, so the interval is
// a_hat +- 1.960 se with se from the closed-form covariance s^2 (X^T X)^-1; on a record of the
// independent model (tests/reference_servo.hpp) with small white noise the profile is quadratic
// to first order (the quadratic limit), so the interval is the fit's value +- 1.960 standard
// errors, and it holds the truth.
#include "fit.hpp"
#include "fit_profile.hpp"
#include "parameters.hpp"
#include "reference_servo.hpp"

#include <QTest>

#include <cmath>
#include <random>

using namespace hs;

namespace {

constexpr double kZ95 = 1.959963984540054; // the normal distribution's 97.5 % quantile (tables)

// y = a + b t + noise at t = 0 .. 1: the least-squares line, its SSR, and the SSR with a held at
// a value and b fitted again (closed form).
struct Line {
    std::vector<double> t, y;
    double a = 0, b = 0, ssr = 0, seA = 0;
    explicit Line(unsigned seed)
    {
        std::mt19937 gen(seed);
        std::normal_distribution<double> noise(0, 0.05);
        for (int i = 0; i < 50; ++i) {
            t.push_back(i / 49.0);
            y.push_back(0.7 + 2.0 * t.back() + noise(gen));
        }
        const double n = static_cast<double>(t.size());
        double st = 0, sy = 0, stt = 0, sty = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            st += t[i];
            sy += y[i];
            stt += t[i] * t[i];
            sty += t[i] * y[i];
        }
        const double det = n * stt - st * st;
        b = (n * sty - st * sy) / det;
        a = (sy - b * st) / n;
        ssr = ssrAt(a, b);
        const double s2 = ssr / (n - 2);
        seA = std::sqrt(s2 * stt / det); // (X^T X)^-1 [0][0] = stt / det
    }
    double ssrAt(double a0, double b0) const
    {
        double s = 0;
        for (std::size_t i = 0; i < t.size(); ++i)
            s += (y[i] - a0 - b0 * t[i]) * (y[i] - a0 - b0 * t[i]);
        return s;
    }
    // a held, b fitted again: b = sum t (y - a) / sum t^2.
    double profileSsr(double a0) const
    {
        double num = 0, den = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            num += t[i] * (y[i] - a0);
            den += t[i] * t[i];
        }
        return ssrAt(a0, num / den);
    }
};

} // namespace

class TestFitProfile : public QObject {
    Q_OBJECT
private slots:
    void thresholdIsTheSquaredNormalQuantile();
    void linearModelGivesPlusMinus1960Se();
    void unboundedAndIncompleteSides();
    void servoRecordQuadraticLimit();
    void profilesCoverTheTruth();
    void stickSlipProfiles();
};

void TestFitProfile::thresholdIsTheSquaredNormalQuantile()
{
    QVERIFY(std::abs(profileThreshold(0.95) - kZ95 * kZ95) < 1e-12);
    QVERIFY(std::abs(profileThreshold(0.6826894921370859) - 1.0) < 1e-10); // P(|Z| < 1)
    // The statistic: (n - p) / inflation (C / C_min - 1).
    QVERIFY(std::abs(profileStatistic(1.1, 1.0, 102, 2, 1.0) - 10.0) < 1e-12);
    QVERIFY(std::abs(profileStatistic(1.1, 1.0, 102, 2, 4.0) - 2.5) < 1e-12);
    QVERIFY(std::isnan(profileStatistic(1.1, 1.0, 2, 2, 1.0)));
}

void TestFitProfile::linearModelGivesPlusMinus1960Se()
{
    for (unsigned seed : {1u, 2u, 3u}) {
        const Line line(seed);
        const std::size_t n = line.t.size();
        const auto statistic = [&](double a0) {
            const auto count = static_cast<double>(n);
            return profileStatistic(line.profileSsr(a0) / count, line.ssr / count, n, 2, 1.0);
        };
        const double threshold = profileThreshold(0.95);
        // Steps of one standard error, as profileFit takes them; the bounds far away.
        const ProfileSide up = walkProfileSide(statistic, line.a, line.seA, line.a + 100, threshold, 14);
        const ProfileSide down = walkProfileSide(statistic, line.a, line.seA, line.a - 100, threshold, 14);
        QVERIFY(up.complete && down.complete && !up.unbounded && !down.unbounded);
        qInfo("seed %u: a = %.6f, se %.6f, profile [%.6f, %.6f], +-1.96 se [%.6f, %.6f]", seed, line.a, line.seA,
              down.end, up.end, line.a - kZ95 * line.seA, line.a + kZ95 * line.seA);
        QVERIFY(std::abs(up.end - (line.a + kZ95 * line.seA)) < 1e-9 * line.seA + 1e-12);
        QVERIFY(std::abs(down.end - (line.a - kZ95 * line.seA)) < 1e-9 * line.seA + 1e-12);
        QVERIFY(up.points.size() <= 4); // the first crossing interpolated exactly, one check point
    }
}

void TestFitProfile::unboundedAndIncompleteSides()
{
    const auto quadratic = [](double v) { return v * v; };
    // The bound at 1.5 with the crossing at 1.96: unbounded.
    const ProfileSide side = walkProfileSide(quadratic, 0, 1, 1.5, profileThreshold(0.95), 14);
    QVERIFY(side.complete && side.unbounded && std::isnan(side.end));
    QCOMPARE(side.points.back().first, 1.5);
    // A point that cannot be fitted: incomplete, and why.
    const ProfileSide broken =
        walkProfileSide([](double v) { return v > 1.5 ? std::nan("") : v * v; }, 0, 1, 10, profileThreshold(0.95), 14);
    QVERIFY(!broken.complete);
    QVERIFY2(broken.why.find("could not be fitted") != std::string::npos, broken.why.c_str());
    // A flat profile within the point limit: incomplete.
    const ProfileSide flat = walkProfileSide([](double) { return 0.0; }, 0, 1, 1e9, 3.84, 5);
    QVERIFY(!flat.complete && flat.why.find("no crossing") != std::string::npos);
}

// coulomb and stiction from the independent model's record with 0.2 % white noise: each profile
// interval is the value +- 1.96 standard errors within 10 % of its half-width, and holds the truth.
void TestFitProfile::servoRecordQuadraticLimit()
{
    const reference::ServoSpec spec = reference::truthSpec();
    Measurement m = reference::record(reference::ReferenceServo(spec).run(157.0, 0.1234));
    reference::addAr1Noise(m, 0.002, 0.0, 21);
    FitProblem problem;
    problem.start.duration = 157.0;
    problem.start.parameters.coulomb = spec.coulomb * 0.9;
    problem.start.parameters.stiction = spec.stiction * 1.1;
    problem.start.parameters.viscous = spec.viscous;
    problem.start.parameters.amplitude = spec.amplitude;
    problem.keys = {"coulomb", "stiction"};
    problem.measurement = m;
    problem.options.global = FitGlobal::None;
    problem.options.localStarts = 1;
    FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    int progressCalls = 0;
    const ProfileOutcome o = profileFit(problem, r, {}, [&](int, int) {
        ++progressCalls;
        return true;
    });
    QVERIFY2(o.ok(), o.error.c_str());
    QVERIFY(!o.cancelled && !o.timedOut);
    const double truth[] = {spec.coulomb, spec.stiction};
    const double inflation = profileInflation(r);
    QVERIFY(inflation >= 1 && inflation < 1.5); // white noise: little correlation left
    for (std::size_t j = 0; j < 2; ++j) {
        const FitParameter& p = r.parameters[j];
        const FitProfile& pr = p.profile;
        QVERIFY(pr.done && !pr.lowerUnbounded && !pr.upperUnbounded);
        const double half = kZ95 * p.stdError * std::sqrt(inflation);
        qInfo("%s = %.6g (truth %.6g), se %.3g: profile [%.6g, %.6g], +-1.96 se [%.6g, %.6g], %zu points",
              p.key.c_str(), p.value, truth[j], p.stdError, pr.lower, pr.upper, p.value - half, p.value + half,
              pr.points.size());
        QVERIFY2(std::abs((pr.upper - p.value) / half - 1) < 0.1, p.key.c_str());
        QVERIFY2(std::abs((p.value - pr.lower) / half - 1) < 0.1, p.key.c_str());
        QVERIFY(pr.lower < truth[j] && truth[j] < pr.upper);
        QVERIFY(std::is_sorted(pr.points.begin(), pr.points.end()));
    }
    for (const FitWarning& w : r.warnings)
        QVERIFY2(w.kind.rfind("profile", 0) != 0, w.message.c_str());
    qInfo("profiles: %d evaluations in %.1f s", o.evaluations, o.seconds);
}

// The coverage figure for the intervals: 1 % AR(1) noise (phi = 0.8) over 20 seeds,
// coulomb, stiction and viscous (as tst_fit_misfit correctedErrorsCoverTheTruth), profiles at the
// level of one standard error (68.27 %): the share of the 60 truths inside their intervals should
// be near 68 % (the issue accepts 50 % to 85 %).
void TestFitProfile::profilesCoverTheTruth()
{
    const reference::ServoSpec spec = reference::truthSpec();
    const Measurement clean = reference::record(reference::ReferenceServo(spec).run(157.0, 0.1234));
    const double truth[] = {spec.coulomb, spec.stiction, spec.viscous};
    int inside = 0, insideSe = 0, total = 0;
    ProfileOptions po;
    po.level = 0.6826894921370859;
    for (unsigned seed = 1; seed <= 20; ++seed) {
        Measurement m = clean;
        reference::addAr1Noise(m, 0.01, 0.8, 100 + seed);
        FitProblem problem;
        problem.start.duration = 157.0;
        problem.start.parameters.coulomb = spec.coulomb * 0.9;
        problem.start.parameters.stiction = spec.stiction * 1.1;
        problem.start.parameters.viscous = spec.viscous * 0.9;
        problem.start.parameters.amplitude = spec.amplitude;
        problem.keys = {"coulomb", "stiction", "viscous"};
        problem.measurement = m;
        problem.options.global = FitGlobal::None;
        problem.options.localStarts = 1;
        FitResult r = fitToMeasurement(problem);
        QVERIFY2(r.ok(), r.error.c_str());
        const ProfileOutcome o = profileFit(problem, r, po);
        QVERIFY2(o.ok(), o.error.c_str());
        for (std::size_t j = 0; j < 3; ++j) {
            const FitProfile& pr = r.parameters[j].profile;
            const bool in = (pr.lowerUnbounded || pr.lower <= truth[j]) && (pr.upperUnbounded || truth[j] <= pr.upper);
            inside += in;
            insideSe += std::abs(r.parameters[j].value - truth[j]) <= r.parameters[j].stdErrorCorrected;
            ++total;
        }
    }
    const double share = static_cast<double>(inside) / total;
    qInfo("AR(1) 0.8, 20 seeds: %.0f %% of the truths within their 68 %% profile intervals (%.0f %% within 1 corrected "
          "standard error)",
          100 * share, 100.0 * insideSe / total);
    QVERIFY2(share >= 0.5 && share <= 0.85, std::to_string(share).c_str());
}

// The stick-slip record of tst_fit_misfit (stuck 64 % of the time, stiction 0.3, viscous 0.1, 1 %
// white noise), three parameters from 30 % off: the fit ends in a local minimum (viscous on its
// upper bound, coulomb about -36 %, a misfit warning). Its profiles, walking from there with the
// others fitted again at each point, find a cost far below the fit's ("profile_lower_cost"), and
// a local fit from that point finds the truths within the 5 %: the cause is a local
// minimum, not the weighting of the stuck phases.
void TestFitProfile::stickSlipProfiles()
{
    reference::ServoSpec spec = reference::truthSpec();
    spec.stiction = 0.3;
    spec.viscous = 0.1;
    spec.amplitude = 0.1;
    const std::vector<reference::Point> points = reference::ReferenceServo(spec).run(157.0, 0.1234);
    Measurement m = reference::record(points);
    reference::addAr1Noise(m, 0.01, 0.0, 21);
    FitProblem problem;
    problem.start.duration = 157.0;
    problem.start.parameters.coulomb = spec.coulomb * 0.7;
    problem.start.parameters.stiction = spec.stiction * 1.3;
    problem.start.parameters.viscous = spec.viscous * 0.7;
    problem.start.parameters.amplitude = spec.amplitude;
    problem.keys = {"coulomb", "stiction", "viscous"};
    problem.measurement = m;
    FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    const ProfileOutcome o = profileFit(problem, r);
    QVERIFY2(o.ok(), o.error.c_str());
    const double truth[] = {spec.coulomb, spec.stiction, spec.viscous};
    for (std::size_t j = 0; j < 3; ++j) {
        const FitParameter& p = r.parameters[j];
        qInfo("%s = %.5g (truth %.5g) se %.3g profile [%s%.5g, %s%.5g] %zu points", p.key.c_str(), p.value, truth[j],
              p.stdError, p.profile.lowerUnbounded ? "unbounded " : "", p.profile.lower,
              p.profile.upperUnbounded ? "unbounded " : "", p.profile.upper, p.profile.points.size());
    }
    for (const FitWarning& w : r.warnings)
        qInfo("warning %s: %s", w.kind.c_str(), w.message.c_str());
    qInfo("%d evaluations, %.1f s", o.evaluations, o.seconds);
    // The fit's stick-slip start (fit_stickslip.cpp) leaves the local minimum the profiles found
    // on this record before it existed (docs/fitting.md): the fit ends within 5 % of the truth, no
    // profile finds a lower cost, and every interval holds the fitted value with the truth inside
    // or within 5 % of it.
    for (const FitWarning& w : r.warnings) {
        QVERIFY2(w.kind != "profile_lower_cost", w.message.c_str());
        QVERIFY2(w.kind != "misfit", w.message.c_str());
    }
    QVERIFY(o.lowestValues.empty() || o.lowestCost >= r.cost * (1 - 1e-6));
    for (std::size_t j = 0; j < 3; ++j) {
        const FitParameter& p = r.parameters[j];
        QVERIFY2(std::abs(p.value / truth[j] - 1) < 0.05, p.key.c_str());
        QVERIFY2((p.profile.lowerUnbounded || p.profile.lower <= p.value) &&
                     (p.profile.upperUnbounded || p.profile.upper >= p.value),
                 p.key.c_str());
        const double lo = p.profile.lowerUnbounded ? -1e300 : p.profile.lower,
                     hi = p.profile.upperUnbounded ? 1e300 : p.profile.upper;
        QVERIFY2(truth[j] >= lo - 0.05 * truth[j] && truth[j] <= hi + 0.05 * truth[j], p.key.c_str());
    }
}

QTEST_GUILESS_MAIN(TestFitProfile)
#include "tst_fit_profile.moc"
