// The analysis against synthetic signals whose answers are known in closed form.
#include "analysis.hpp"

#include <QtTest>

#include <cmath>
#include <numbers>

using namespace hs;

namespace {

constexpr double pi = std::numbers::pi;

// Samples of v = offset + amp sin(w t + phase) + harmonic sin(3 w t), with a stuck flag.
std::vector<Sample> synthetic(double w, double amp, double phase, double offset, double harmonic, int cycles,
                              int perCycle, bool (*stuck)(double t, double w) = nullptr)
{
    std::vector<Sample> s;
    const double h = 2 * pi / w / perCycle;
    for (int k = 0; k <= cycles * perCycle; ++k) {
        Sample x;
        x.t = k * h;
        x.v = offset + amp * std::sin(w * x.t + phase) + harmonic * std::sin(3 * w * x.t);
        x.y = x.v;
        x.p1 = 0.5 + 0.1 * std::cos(w * x.t);
        x.p2 = 1.0 - x.p1;
        x.motion = stuck && stuck(x.t, w) ? Motion::Stuck : Motion::SlipForward;
        s.push_back(x);
    }
    return s;
}

} // namespace

class TestAnalysis : public QObject {
    Q_OBJECT
private slots:
    void fundamentalOfSine_data();
    void fundamentalOfSine();
    void cosineLeadsByQuarterPeriod();
    void stuckFractionAndPhases();
    void steadyStateDetected();
    void windowTrimmedToWholeCycles();
};

void TestAnalysis::fundamentalOfSine_data()
{
    QTest::addColumn<double>("phase");
    QTest::addColumn<double>("harmonic");
    QTest::newRow("in phase") << 0.0 << 0.0;
    QTest::newRow("lag 0.3 rad") << -0.3 << 0.0;
    QTest::newRow("lag 2 rad with 3rd harmonic") << -2.0 << 0.4;
    QTest::newRow("lead 1 rad") << 1.0 << 0.2;
}

// a1 = (2/T) int x sin(w t), b1 = (2/T) int x cos(w t): for x = A sin(w t + phi) + c + h sin(3 w t),
// a1 = A cos(phi), b1 = A sin(phi): amplitude A and phase phi; offset and harmonic drop out.
void TestAnalysis::fundamentalOfSine()
{
    QFETCH(double, phase);
    QFETCH(double, harmonic);
    const double w = 0.2;
    const auto s = synthetic(w, 2.0, phase, 0.7, harmonic, 4, 200);
    const Fundamental f = fundamental(s, w, 0.0, 4, [](const Sample& x) { return x.v; });
    QVERIFY(std::abs(f.amplitude - 2.0) < 1e-4);
    QVERIFY(std::abs(f.phase - phase) < 1e-4);
}

void TestAnalysis::cosineLeadsByQuarterPeriod()
{
    const double w = 1.0;
    const auto s = synthetic(w, 1.0, 0.0, 0.0, 0.0, 2, 400);
    const Fundamental f = fundamental(s, w, 0.0, 2, [](const Sample& x) { return x.p1; }); // 0.5 + 0.1 cos
    QVERIFY(std::abs(f.amplitude - 0.1) < 1e-6);
    QVERIFY(std::abs(f.phase - pi / 2) < 1e-4);
}

// Stuck during the first quarter of each period: fraction 1/4, one stick phase and one breakaway
// per period.
void TestAnalysis::stuckFractionAndPhases()
{
    Parameters p;
    p.omega = 0.5;
    auto stuck = [](double t, double w) {
        const double phase = std::fmod(t * w / (2 * pi), 1.0);
        return phase > 0.1 && phase < 0.35;
    };
    const auto s = synthetic(p.omega, 1, 0, 0, 0, 10, 400, stuck);
    const Analysis a = analyse(s, p);
    QCOMPARE(a.wholeCycles, 10);
    QVERIFY(std::abs(a.stuckFraction - 0.25) < 0.005);
    QCOMPARE(a.stickPhases, 10);
    QCOMPARE(a.breakaways, 10);
    QCOMPARE(a.cavitationTime, 0.0);
}

// A decaying transient on a steady sine: steady once the transient change per cycle is below tolerance.
void TestAnalysis::steadyStateDetected()
{
    Parameters p;
    p.omega = 1.0;
    auto s = synthetic(p.omega, 1, 0, 0, 0, 30, 200);
    const double period = 2 * pi;
    for (auto& x : s) {
        x.v += 0.5 * std::exp(-x.t / period) * std::sin(p.omega * x.t); // transient e^-1 per cycle
        x.p1 = x.v;
    }
    const Analysis a = analyse(s, p, {}, 1e-3);
    QVERIFY(a.steady.reached);
    // Change between cycles k and k+1 ~ 0.5 e^-k (1 - e^-1) / 1 < 1e-3 from k = 6 on.
    QVERIFY2(a.steady.afterCycles >= 6 && a.steady.afterCycles <= 8, qPrintable(QString::number(a.steady.afterCycles)));
}

void TestAnalysis::windowTrimmedToWholeCycles()
{
    Parameters p;
    p.omega = 1.0;
    const auto s = synthetic(p.omega, 1, 0, 0, 0, 5, 200);
    const Analysis a = analyse(s, p, {1.0, 0.0});
    QCOMPARE(a.wholeCycles, 4);
    QVERIFY(std::abs(a.windowFrom - (5 * 2 * pi - 4 * 2 * pi)) < 1e-12);
    QVERIFY(std::abs(a.velocity.amplitude - 1.0) < 1e-4);
}

QTEST_APPLESS_MAIN(TestAnalysis)
#include "tst_analysis.moc"
