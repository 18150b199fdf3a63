// The fit (model/fit.hpp) against results that do not come from it: the covariance of a straight
// line fitted by least squares (closed form), and parameters recovered from synthetic records of
// the model with known values (tests/fit_case.hpp), noiseless and with 1 % noise, from a start 30 %
// off; every refusal with its message; a cancel and a time limit that end the fit at once, the
// time limit holding for every stage (no run starts after it, a run going on is stopped).
#include "fit_case.hpp"
#include "timing_support.hpp"

#include <QTest>

#include <chrono>
#include <cmath>
#include <optional>

using namespace hs;

namespace {

// Under AddressSanitizer or ThreadSanitizer (.ci/run's asan and tsan presets) a run costs 2 to 15
// times more: the wall-time target is not asserted there, and one noise seed stands for three.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

const std::vector<std::string> kFive{"coulomb", "stiction", "viscous", "mass", "k1"};

FitProblem problemFor(const std::vector<std::string>& keys, unsigned seed)
{
    const Scenario t = fitcase::truth();
    FitProblem problem;
    problem.start = fitcase::start(t, keys);
    problem.keys = keys;
    problem.measurement = fitcase::record(t, seed);
    return problem;
}

double relativeError(const FitResult& r, const std::string& key)
{
    const double truth = getValue(fitcase::truth().parameters, *findParameter(key));
    for (const FitParameter& p : r.parameters)
        if (p.key == key)
            return std::abs(p.value - truth) / truth;
    return INFINITY;
}

bool hasWarning(const FitResult& r, const std::string& part)
{
    for (const hs::FitWarning& w : r.warnings)
        if (w.message.find(part) != std::string::npos)
            return true;
    return false;
}

} // namespace

class TestFit : public QObject {
    Q_OBJECT
private slots:
    void statisticsOfAStraightLine();
    void singularJacobianIsReported();
    void boundsText_data();
    void boundsText();
    void refusals_data();
    void refusals();
    void recoversFiveParametersNoiseless();
    void recoversWithNoise_data();
    void recoversWithNoise();
    void threeParametersWithinHalfAPercent();
    void stictionNeverBelowCoulomb();
    void valueOnABoundIsReported();
    void cancelEndsTheFit();
    void timeLimitEndsTheFit();
    void timeLimitStopsEveryStage();
    void timeLimitStopsARunInProgress();
};

// y = a + b x at x = 0..n-1: Cov = s^2 (X^T X)^-1 with X^T X = [[n, Sx], [Sx, Sxx]], worked out here.
void TestFit::statisticsOfAStraightLine()
{
    const std::vector<double> x{0, 1, 2, 3, 4, 5, 6};
    const std::vector<double> r{0.1, -0.2, 0.05, 0.3, -0.15, -0.05, 0.12};
    std::vector<double> J;
    for (double xi : x) {
        J.push_back(1);
        J.push_back(xi);
    }
    const double n = 7, sx = 21, sxx = 91, det = n * sxx - sx * sx;
    double ssr = 0;
    for (double ri : r)
        ssr += ri * ri;
    const double s2 = ssr / (n - 2);
    const double varA = s2 * sxx / det, varB = s2 * n / det, covAB = -s2 * sx / det;
    const LeastSquaresStatistics st = leastSquaresStatistics(J, 2, r);
    QVERIFY(!st.singular);
    QVERIFY(std::abs(st.stdErrors[0] - std::sqrt(varA)) < 1e-12);
    QVERIFY(std::abs(st.stdErrors[1] - std::sqrt(varB)) < 1e-12);
    QVERIFY(std::abs(st.covariance[0][1] - covAB) < 1e-12);
    QVERIFY(std::abs(st.correlation[0][1] - covAB / std::sqrt(varA * varB)) < 1e-12);
    QCOMPARE(st.correlation[0][0], 1.0);
}

void TestFit::singularJacobianIsReported()
{
    // Two identical columns: the parameters cannot be told apart.
    const std::vector<double> J{1, 1, 2, 2, 3, 3, 4, 4};
    const std::vector<double> r{0.1, -0.1, 0.2, 0.0};
    const LeastSquaresStatistics st = leastSquaresStatistics(J, 2, r);
    QVERIFY(st.singular);
    QVERIFY(std::isnan(st.stdErrors[0]));
}

void TestFit::boundsText_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("error"); // empty: accepted
    QTest::newRow("ok") << "mass=0.2:2"
                        << "";
    QTest::newRow("negative") << "underlap=-0.1:0.1"
                              << "";
    QTest::newRow("lo >= hi") << "mass=2:1"
                              << "LO must be below HI";
    QTest::newRow("equal") << "mass=1:1"
                           << "LO must be below HI";
    QTest::newRow("not a number") << "mass=a:2"
                                  << "must be numbers";
    QTest::newRow("no range") << "mass"
                              << "expected KEY=LO:HI";
    QTest::newRow("no colon") << "mass=2"
                              << "expected KEY=LO:HI";
}

void TestFit::boundsText()
{
    QFETCH(QString, text);
    QFETCH(QString, error);
    const BoundsText b = parseBoundsText(text.toStdString());
    if (error.isEmpty()) {
        QVERIFY2(b.error.empty(), b.error.c_str());
        QVERIFY(b.bounds.lo < b.bounds.hi);
    } else {
        QVERIFY2(b.error.find(error.toStdString()) != std::string::npos, b.error.c_str());
    }
}

void TestFit::refusals_data()
{
    QTest::addColumn<QString>("keys");
    QTest::addColumn<QString>("bounds");  // KEY=LO:HI
    QTest::addColumn<QString>("weights"); // y,v,p1,p2 (empty: default; -1: default)
    QTest::addColumn<QString>("message");
    QTest::newRow("no keys") << ""
                             << ""
                             << ""
                             << "no parameters to fit";
    QTest::newRow("unknown key") << "masss"
                                 << ""
                                 << ""
                                 << "unknown parameter 'masss'";
    QTest::newRow("choice") << "friction_model"
                            << ""
                            << ""
                            << "is a choice (coulomb|stribeck|lugre), not a number";
    QTest::newRow("twice") << "mass,mass"
                           << ""
                           << ""
                           << "named twice";
    QTest::newRow("bounds outside the table") << "mass"
                                              << "mass=0.001:2"
                                              << ""
                                              << "inside the table's range [0.01, 100]";
    QTest::newRow("bounds of an unfitted key") << "mass"
                                               << "k1=10:100"
                                               << ""
                                               << "not among the parameters to fit";
    QTest::newRow("coulomb above stiction") << "coulomb,stiction"
                                            << "coulomb=0:0.5"
                                            << ""
                                            << "";
    QTest::newRow("coulomb HI above stiction HI") << "coulomb,stiction"
                                                  << "stiction=0.1:0.3;coulomb=0:0.5"
                                                  << ""
                                                  << "coulomb's HI <= stiction's HI";
    // Default bounds (start / 10 to start x 10) give way to the other's given ones.
    QTest::newRow("default coulomb bounds follow stiction's") << "coulomb,stiction"
                                                              << "stiction=0.1:0.3"
                                                              << ""
                                                              << "";
    QTest::newRow("no signals") << "mass"
                                << ""
                                << "0,-1,0,0"
                                << "no signals to match";
    QTest::newRow("absent signal") << "mass"
                                   << ""
                                   << "-1,1,-1,-1"
                                   << "weight given for v";
    QTest::newRow("negative weight") << "mass"
                                     << ""
                                     << "-1,-1,-2,-1"
                                     << "weight of p1 -2";
}

void TestFit::refusals()
{
    QFETCH(QString, keys);
    QFETCH(QString, bounds);
    QFETCH(QString, weights);
    QFETCH(QString, message);
    FitProblem problem = problemFor({}, 0);
    for (const QString& k : keys.split(',', Qt::SkipEmptyParts))
        problem.keys.push_back(k.toStdString());
    for (const QString& text : bounds.split(';', Qt::SkipEmptyParts)) {
        const BoundsText b = parseBoundsText(text.toStdString());
        QVERIFY(b.error.empty());
        problem.bounds.emplace_back(b.key, b.bounds);
    }
    const QStringList w = weights.split(',', Qt::SkipEmptyParts);
    for (int k = 0; k < w.size(); ++k)
        if (w[k] != "-1")
            problem.weights[static_cast<std::size_t>(k)] = w[k].toDouble();
    const std::string error = checkFitProblem(problem);
    if (message.isEmpty()) {
        QVERIFY2(error.empty(), error.c_str());
        return;
    }
    QVERIFY2(error.find(message.toStdString()) != std::string::npos, error.c_str());
    const FitResult r = fitToMeasurement(problem);
    QCOMPARE(r.error, error);
    QCOMPARE(r.evaluations, 0);
}

void TestFit::recoversFiveParametersNoiseless()
{
    const FitResult r = fitToMeasurement(problemFor(kFive, 0));
    QVERIFY2(r.ok(), r.error.c_str());
    QVERIFY2(r.converged, r.message.c_str());
    for (const std::string& key : kFive)
        QVERIFY2(relativeError(r, key) < 0.005,
                 (key + " off by " + std::to_string(100 * relativeError(r, key)) + " %").c_str());
    QVERIFY(r.cost < 1e-8 * r.initialCost);
    QCOMPARE(r.parameters.size(), kFive.size());
    QCOMPARE(r.correlation.size(), kFive.size());
    for (const FitParameter& p : r.parameters)
        QVERIFY(std::isfinite(p.stdError) && p.stdError >= 0);
    // The history is the best cost so far: never rising, from the start's cost down to the fit's.
    QVERIFY(!r.history.empty());
    QCOMPARE(r.history.front(), r.initialCost);
    for (std::size_t i = 1; i < r.history.size(); ++i)
        QVERIFY(r.history[i] <= r.history[i - 1]);
    QVERIFY(r.evaluations > static_cast<int>(r.history.size()));
    QVERIFY(!r.run.empty());
    QVERIFY(r.comparison.channels[static_cast<std::size_t>(Measured::P1)].r2 > 0.999999);
}

void TestFit::recoversWithNoise_data()
{
    QTest::addColumn<unsigned>("seed");
    QTest::newRow("seed 1") << 1u;
    QTest::newRow("seed 2") << 2u;
    QTest::newRow("seed 3") << 3u;
}

void TestFit::recoversWithNoise()
{
    QFETCH(unsigned, seed);
    if (kSanitized && seed != 1)
        QSKIP("one noise seed under a sanitizer (the three take minutes there)");
    const FitResult r = fitToMeasurement(problemFor(kFive, seed));
    QVERIFY2(r.ok(), r.error.c_str());
    for (const auto& [key, tolerance] :
         {std::pair{"coulomb", 0.05}, {"stiction", 0.05}, {"mass", 0.05}, {"viscous", 0.10}})
        QVERIFY2(relativeError(r, key) < tolerance,
                 (std::string(key) + " off by " + std::to_string(100 * relativeError(r, key)) + " %").c_str());
    // The noise is 1 % of each range: the weighted mean square settles near 1e-4.
    QVERIFY(r.cost > 0.5e-4 && r.cost < 2e-4);
}

void TestFit::threeParametersWithinHalfAPercent()
{
    const FitResult r = fitToMeasurement(problemFor({"coulomb", "stiction", "mass"}, 0));
    QVERIFY2(r.ok(), r.error.c_str());
    // The target, on this project's 2-core machine (docs/fitting.md: 3 to 10 s): a wall
    // time, printed, and asserted only in the perf mode (HS_PERF_FULL=1, timing_support.hpp).
    qInfo("3-parameter fit: %d evaluations in %.1f s; load %s", r.evaluations, r.seconds,
          hstest::loadAverage().constData());
    if (hstest::perfMode() && !kSanitized)
        QVERIFY2(r.seconds < 20, std::to_string(r.seconds).c_str());
    for (const char* key : {"coulomb", "stiction", "mass"})
        QVERIFY(relativeError(r, key) < 0.005);
}

// The default system has stiction = coulomb: the fit keeps stiction >= coulomb and says it sits there.
void TestFit::stictionNeverBelowCoulomb()
{
    Scenario t = fitcase::truth();
    t.parameters.stiction = t.parameters.coulomb;
    FitProblem problem;
    problem.keys = {"coulomb", "stiction"};
    problem.start = fitcase::start(t, problem.keys, 0.2);
    problem.measurement = fitcase::record(t, 0);
    problem.options.maxEvaluations = 300;
    const FitResult r = fitToMeasurement(problem, [&](int, double) { return true; });
    QVERIFY2(r.ok(), r.error.c_str());
    QVERIFY(r.fitted.parameters.stiction >= r.fitted.parameters.coulomb);
    QVERIFY(std::abs(r.fitted.parameters.coulomb - 0.18) < 0.18 * 0.005);
    QVERIFY2(r.fitted.parameters.stiction - r.fitted.parameters.coulomb < 0.005,
             std::to_string(r.fitted.parameters.stiction - r.fitted.parameters.coulomb).c_str());
}

// The true mass 0.5 above the bounds: the fit stops on the upper bound and says so.
void TestFit::valueOnABoundIsReported()
{
    FitProblem problem = problemFor({"mass"}, 0);
    problem.bounds = {{"mass", {0.1, 0.4}}};
    problem.options.maxEvaluations = 200;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    QVERIFY(r.parameters.at(0).atBound);
    QVERIFY(std::abs(r.parameters.at(0).value - 0.4) < 1e-6);
    QVERIFY(hasWarning(r, "mass = 0.4 sits on a bound of 0.1:0.4"));
    QVERIFY(hasWarning(r, "the start mass = 0.35") == false);
}

void TestFit::cancelEndsTheFit()
{
    int calls = 0;
    const FitResult r = fitToMeasurement(problemFor(kFive, 0), [&](int evaluations, double best) {
        ++calls;
        return evaluations < 10 && std::isfinite(best);
    });
    QVERIFY(r.ok());
    QVERIFY(r.cancelled);
    QVERIFY(!r.converged);
    QCOMPARE(calls, 10);
    QVERIFY(r.history.size() <= 11);
    QVERIFY(r.cost <= r.initialCost);
}

void TestFit::timeLimitEndsTheFit()
{
    FitProblem problem = problemFor(kFive, 0);
    problem.options.maxSeconds = 1;
    // The search's evaluations that end after the limit, counted (a loaded machine stretches the
    // second, not this count): those reported more than a second after the first one, which comes
    // after the fit's start, so each of them ended past the deadline. At most the one under way
    // then ends (the watchdog cuts a run short, and then none is reported); without the limit the
    // search would go on to the end of its evaluation budget.
    using Clock = std::chrono::steady_clock;
    std::optional<Clock::time_point> first;
    int late = 0;
    const FitResult r = fitToMeasurement(problem, [&](int, double) {
        const Clock::time_point now = Clock::now();
        if (!first)
            first = now;
        else if (now - *first > std::chrono::seconds(1))
            ++late;
        return true;
    });
    QVERIFY(r.ok());
    QVERIFY(!r.converged);
    QVERIFY(hasWarning(r, "time limit"));
    QVERIFY2(late <= 1, qPrintable(QStringLiteral("%1 evaluations ended after the limit").arg(late)));
    // 1 s: every stage stops there (timeLimitStopsEveryStage); the wall time is printed, and
    // bounded in the perf mode (HS_PERF_FULL=1).
    qInfo("fit with a 1 s limit: %d evaluations in %.2f s (%d after the limit); load %s", r.evaluations, r.seconds,
          late, hstest::loadAverage().constData());
    if (hstest::perfMode())
        QVERIFY2(r.seconds < 5, std::to_string(r.seconds).c_str());
}

// The time limit holds for the whole fit (issue 27): cut in the search, nothing runs after it (the
// best point is not run again, the Jacobian not at all), and the fit says where it stopped. Asserted
// through counts, not the clock: every evaluation counted is one of the search's, and no run began
// after the deadline.
void TestFit::timeLimitStopsEveryStage()
{
    FitProblem problem = problemFor(kFive, 0);
    problem.options.maxSeconds = 0.3; // five parameters take 10 s and more here
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    QVERIFY(r.timedOut);
    QVERIFY(!r.converged);
    QVERIFY2(r.message.find("stopped at the time limit of 0.3 s") != std::string::npos, r.message.c_str());
    QCOMPARE(r.runsStartedLate, 0);
    QCOMPARE(r.evaluations, static_cast<int>(r.history.size()));
    QVERIFY(hasWarning(r, "ran out before the Jacobian at the best point: no standard errors"));
    for (const FitParameter& p : r.parameters)
        QVERIFY(std::isnan(p.stdError));
    // The best point the search evaluated is reported, with its own run.
    QVERIFY(!r.run.empty());
    QCOMPARE(r.cost, r.history.back());
    QVERIFY(r.cost <= r.initialCost);
}

// One run far longer than the limit (a stiff LuGre start at rtol 1e-12: about 1,500 steps per time
// unit over the record's 157, 0.3 s and more, against a limit of 0.05 s) is stopped in progress at the deadline, between its steps: the fit ends without an
// evaluation and says why, instead of finishing that run (and the Jacobian's) first.
void TestFit::timeLimitStopsARunInProgress()
{
    FitProblem problem = problemFor({"coulomb"}, 0);
    Parameters& p = problem.start.parameters;
    p.friction_model = FrictionModel::LuGre;
    p.lugre_stiffness = 1e4;
    p.rtol = 1e-12;
    p.atol = 1e-14;
    problem.options.maxSeconds = 0.05;
    const FitResult r = fitToMeasurement(problem);
    QVERIFY2(r.ok(), r.error.c_str());
    QVERIFY(r.timedOut);
    QVERIFY(r.runsStopped >= 1);
    QCOMPARE(r.runsStartedLate, 0);
    QVERIFY(r.run.empty());
    QVERIFY(hasWarning(r, "ran out during the first run"));
    QVERIFY2(r.message.find("stopped at the time limit of 0.05 s") != std::string::npos, r.message.c_str());
}

QTEST_GUILESS_MAIN(TestFit)
#include "tst_fit.moc"
