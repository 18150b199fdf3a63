// The frictionless limit of a regime map (model/map_overlay.hpp frictionlessStability, docs/model.md
// 12.5): the Hurwitz criterion of the linearised step loop against the eigenvalues of the
// program's own linearisation (linear.hpp) closed with the feedback, and against refined maps whose
// hunting / settled boundary (regime_map.hpp classify) must lie within one finest cell of the line.
// Model code only (hs_model; Eigen for the closed loop's eigenvalues).
#include "linear.hpp"
#include "map_overlay.hpp"
#include "presets.hpp"
#include "regime_map.hpp"

#include <QtTest>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <map>

using namespace hs;

namespace {

Scenario preset(const char* name)
{
    const ScenarioResult r = loadPreset(HS_PRESET_DIR, name);
    if (!r.error.empty())
        qFatal("preset %s: %s", name, r.error.c_str());
    return r.scenario;
}

// The parameters without friction (the limit the line is about).
Parameters frictionless(Parameters p)
{
    p.friction_model = FrictionModel::Coulomb;
    p.coulomb = p.stiction = p.seal_friction = 0;
    return p;
}

// The largest real part of the closed loop's eigenvalues: the program's linearisation at the target
// (p*, p*, r, 0) with the spool at 0, closed with dz = -K_R dy (the column b K_R taken from the y
// column of A). The neutral mode of a critical valve (the sum of the pressures, an eigenvalue 0)
// is left out: only eigenvalues with |lambda| > 1e-7 count.
double closedLoopGrowth(const Parameters& p, double pressure, double gain, std::string* error = nullptr)
{
    OperatingPoint op;
    op.x = {pressure, pressure, p.step, 0.0, 0.0};
    op.spool = 0;
    const Linearisation lin = linearise(frictionless(p), op);
    if (error)
        *error = lin.error;
    Eigen::Matrix4d a;
    for (int i = 0; i < kLinearStates; ++i)
        for (int j = 0; j < kLinearStates; ++j)
            a(i, j) = lin.a[i][j] - (j == Y ? gain * lin.b[i] : 0.0);
    const Eigen::EigenSolver<Eigen::Matrix4d> solver(a, false);
    double growth = -1e300;
    for (int k = 0; k < 4; ++k) {
        const std::complex<double> l = solver.eigenvalues()[k];
        if (std::abs(l) > 1e-7)
            growth = std::max(growth, l.real());
    }
    return growth;
}

// The gain where the closed loop's growth crosses zero, by bisection on the eigenvalues alone.
double eigenCriticalGain(const Parameters& p, double pressure)
{
    double lo = 0, hi = 1e-3;
    while (closedLoopGrowth(p, pressure, hi) < 0 && hi < 1e6)
        hi *= 2;
    for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (lo + hi);
        (closedLoopGrowth(p, pressure, mid) < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

} // namespace

class TestMapOverlay : public QObject {
    Q_OBJECT
private slots:
    void criterionAgreesWithTheLinearModel();
    void refusals();
    void lineAgreesWithTheMap_data();
    void lineAgreesWithTheMap();
};

void TestMapOverlay::criterionAgreesWithTheLinearModel()
{
    // Parameter sets across the cases the criterion handles: the critical valve (the cubic with the
    // neutral sum), internal leakage, an underlapped valve, external leakage with it (p* < 1/2), a
    // spring (about r = 0), unequal chambers (r far from mid-stroke), another mass and oil.
    struct Set {
        double mass, viscous, spring, underlap, ci, co, k1, k2, step;
    };
    const Set sets[] = {
        {0.5, 0.2, 0, 0, 0, 0, 95.3, 200, 20},
        {0.5, 0.05, 0, 0, 0.02, 0, 95.3, 200, 20},
        {2.0, 0.3, 0, 0, 0.1, 0, 95.3, 200, 0},
        {0.5, 0, 0, 0.05, 0, 0, 95.3, 200, 20},
        {0.5, 0.1, 0, 0.02, 0.01, 0, 95.3, 200, 0},
        {0.5, 0.1, 0, 0.02, 0, 0.05, 95.3, 200, 20},
        {1.0, 0.2, 0, 0.1, 0.02, 0.1, 47.6, 500, 100},
        {0.5, 0.1, 2.0, 0, 0.05, 0, 95.3, 200, 0},
        {0.5, 0.4, 5.0, 0.03, 0, 0.02, 95.3, 200, 0},
        {0.5, 0.2, 0, 0, 0.05, 0, 95.3, 200, 150},
        {0.5, 0.2, 0, 0.05, 0.02, 0.03, 95.3, 200, -160},
        {0.05, 0.01, 0, 0, 0.01, 0, 300, 50, 10},
    };
    const Parameters base = preset("step-hunting").parameters;
    double worst = 0;
    int checked = 0;
    for (const Set& t : sets) {
        Parameters p = base;
        p.mass = t.mass;
        p.viscous = t.viscous;
        p.spring = t.spring;
        p.underlap = t.underlap;
        p.leak_internal = t.ci;
        p.leak_external = t.co;
        p.k1 = t.k1;
        p.k2 = t.k2;
        p.step = t.step;
        p.feedback_gain = 1;
        const FrictionlessStability s = frictionlessStability(p);
        const QString name = QString("M %1 B %2 K %3 Y %4 Ci %5 Co %6 K1 %7 K2 %8 r %9")
                                 .arg(t.mass)
                                 .arg(t.viscous)
                                 .arg(t.spring)
                                 .arg(t.underlap)
                                 .arg(t.ci)
                                 .arg(t.co)
                                 .arg(t.k1)
                                 .arg(t.k2)
                                 .arg(t.step);
        QVERIFY2(s.exists, qPrintable(name + ": " + QString::fromStdString(s.why)));
        QVERIFY2(s.criticalGain > 0, qPrintable(name));
        // The target is an equilibrium of the program's own right-hand side at p* (f0 = 0).
        OperatingPoint op;
        op.x = {s.pressure, s.pressure, p.step, 0.0, 0.0};
        const Linearisation lin = linearise(frictionless(p), op);
        QVERIFY2(lin.error.empty(), qPrintable(name + ": " + QString::fromStdString(lin.error)));
        for (int i = 0; i < kLinearStates; ++i)
            QVERIFY2(std::abs(lin.f0[i]) < 1e-12, qPrintable(name + QString(": f0[%1] = %2").arg(i).arg(lin.f0[i])));
        // The critical gain of the Hurwitz criterion against the eigenvalues' crossing.
        const double eigen = eigenCriticalGain(p, s.pressure);
        const double rel = std::abs(eigen - s.criticalGain) / s.criticalGain;
        QVERIFY2(rel < 1e-5, qPrintable(name + QString(": K_R,crit %1 (Hurwitz), %2 (eigenvalues)")
                                                   .arg(s.criticalGain, 0, 'g', 10)
                                                   .arg(eigen, 0, 'g', 10)));
        worst = std::max(worst, rel);
        // On both sides of it, the sign of the determinant is the sign of stability.
        for (const double f : {0.5, 0.99, 1.01, 2.0}) {
            p.feedback_gain = f * s.criticalGain;
            const FrictionlessStability at = frictionlessStability(p);
            QVERIFY(at.exists);
            const double growth = closedLoopGrowth(p, s.pressure, p.feedback_gain);
            QVERIFY2((at.hurwitz > 0) == (growth < 0),
                     qPrintable(name +
                                QString(" at %1 K_R,crit: hurwitz %2, growth %3").arg(f).arg(at.hurwitz).arg(growth)));
        }
        // At mid-stroke the quartic's factor (s + a c1) is the sum of the pressures, and the rest is
        // the cubic of (10.3) with the spring: K_R,crit = ((B + a c_d M)(K + a (2 + c_d B)) - a c_d M K) / (2 a K_q M).
        if (t.step == 0) {
            const double a = p.k1 / p.k2, cd = s.pressureCoefficient + 2 * t.ci + t.co;
            const double byHand =
                ((t.viscous + a * cd * t.mass) * (t.spring + a * (2 + cd * t.viscous)) - a * cd * t.mass * t.spring) /
                (2 * a * s.flowGain * t.mass);
            QVERIFY2(std::abs(byHand - s.criticalGain) < 1e-9 * byHand,
                     qPrintable(name + QString(": %1 by hand, %2").arg(byHand).arg(s.criticalGain)));
        }
        ++checked;
    }
    qInfo("frictionless criterion: %d sets, largest relative difference of K_R,crit from the eigenvalues %.2g", checked,
          worst);
    // The critical valve without leakage: K_R,crit = B / M whatever the oil and the chambers.
    Parameters p = base;
    p.viscous = 0.3;
    p.mass = 0.5;
    p.step = 120;
    QVERIFY(std::abs(frictionlessStability(p).criticalGain - 0.6) < 1e-12);
}

void TestMapOverlay::refusals()
{
    const Parameters base = preset("step-hunting").parameters;
    const auto why = [&](auto change) {
        Parameters p = base;
        change(p);
        const FrictionlessStability s = frictionlessStability(p);
        return s.exists ? std::string() : s.why;
    };
    QVERIFY(why([](Parameters&) {}).empty());
    QVERIFY(why([](Parameters& p) { p.underlap = -0.01; }).find("dead band") != std::string::npos);
    QVERIFY(why([](Parameters& p) { p.leak_external = 0.01; }).find("no equilibrium") != std::string::npos);
    QVERIFY(why([](Parameters& p) { p.spring = 1; }).find("spring") != std::string::npos);
    QVERIFY(why([](Parameters& p) { p.dither_amplitude = 0.1; }).find("dither") != std::string::npos);
    QVERIFY(why([](Parameters& p) { p.input = InputKind::Sine; }).find("step input") != std::string::npos);
    QVERIFY(why([](Parameters& p) { p.step = 190; }).find("end stops") != std::string::npos);
    // The overlay of a sine map says why it has no line.
    Scenario sine = preset("default");
    MapOptions o;
    QVERIFY(parseMapAxis("stiction=0.18:0.6", o.x).empty());
    QVERIFY(parseMapAxis("omega=0.05:2:log", o.y).empty());
    const std::vector<OverlayLine> lines = mapOverlays(sine, o);
    QCOMPARE(lines.size(), std::size_t(2));
    QCOMPARE(lines[1].name, std::string("frictionless"));
    QVERIFY(lines[1].segments.empty());
    QVERIFY(lines[1].why.find("step input") != std::string::npos);
}

void TestMapOverlay::lineAgreesWithTheMap_data()
{
    QTest::addColumn<QString>("yAxis");
    QTest::addColumn<double>("underlap");
    // B against K_R: the line is B = M K_R (a critical valve without leakage: (B)(2) = 2 K_R M).
    QTest::newRow("viscous") << "viscous=0:0.8" << 0.0;
    // C_i against K_R with B = 0: the line is K_R = a c_d = 2 a C_i, through the oil.
    QTest::newRow("leak_internal") << "leak_internal=0:1" << 0.0;
}

void TestMapOverlay::lineAgreesWithTheMap()
{
    // The map-hunting system without friction (f_c = f_s = 0), its own classes (regime_map.hpp):
    // hunting where the loop oscillates on, settled where it dies out, cavitating where the growing
    // oscillation drains a chamber (deep below the line). More than a finest cell below the line
    // every point must oscillate (hunting or cavitating), more than a cell above it settle, and in
    // every column the boundary between the two must lie within one finest cell of the line.
    QFETCH(QString, yAxis);
    Scenario base = preset("map-hunting");
    base.parameters.coulomb = base.parameters.stiction = 0;
    MapOptions o;
    QVERIFY(parseMapAxis("feedback_gain=0.05:1.2", o.x).empty());
    QVERIFY(parseMapAxis(yAxis.toStdString(), o.y).empty());
    o.n = 9;
    o.levels = 2;
    BatchOptions batch;
    batch.threads = 2;
    const MapResult map = buildMap(o, scenarioEvaluator(base, o, batch));
    const int n = finestPoints(o);
    std::map<int, std::map<int, Regime>> columns;
    std::map<Regime, int> counts;
    for (const MapPoint& p : map.points) {
        QCOMPARE(p.value.status, RunStatus::Ok);
        columns[p.i][p.j] = p.value.regime;
        ++counts[p.value.regime];
    }
    const std::vector<std::array<double, 2>> line = frictionlessBoundary(base, o, n, 512);
    const double h = (o.y.hi - o.y.lo) / (n - 1);
    int compared = 0;
    double farthest = 0, middle = 0; // the line outside the boundary's cell; from the cell's middle
    for (const auto& [i, column] : columns) {
        const double x = axisValue(o.x, i / double(n - 1));
        std::vector<double> analytic;
        for (const auto& q : line)
            if (q[0] == x)
                analytic.push_back(q[1]);
        QVERIFY(analytic.size() <= 1); // the determinant rises with B and C_i: one crossing at most
        if (analytic.empty())
            continue;
        const double b = analytic.front();
        // The highest oscillating point, and the lowest settled one above it.
        const auto oscillates = [](Regime r) { return r == Regime::Hunting || r == Regime::Cavitating; };
        double top = o.y.lo - h, bottom = o.y.hi + h;
        for (const auto& [j, regime] : column)
            if (oscillates(regime))
                top = o.y.lo + j * h;
        for (const auto& [j, regime] : column)
            if (regime == Regime::Settled && o.y.lo + j * h > top) {
                bottom = o.y.lo + j * h;
                break;
            }
        for (const auto& [j, regime] : column) {
            const double y = o.y.lo + j * h;
            const QString where = QString("K_R %1, %2 %3 (line %4): %5")
                                      .arg(x)
                                      .arg(QString::fromStdString(o.y.key))
                                      .arg(y)
                                      .arg(b)
                                      .arg(QString::fromUtf8(regimeName(regime).data()));
            if (y < b - h)
                QVERIFY2(oscillates(regime), qPrintable(where));
            if (y > b + h)
                QVERIFY2(regime == Regime::Settled, qPrintable(where));
        }
        QVERIFY2(bottom - top <= h * (1 + 1e-9), qPrintable(QString("K_R %1: the boundary is not resolved").arg(x)));
        const double off = std::max({0.0, top - b, b - bottom}) / h;
        middle = std::max(middle, std::abs(b - 0.5 * (top + bottom)) / h);
        QVERIFY2(off <= 1,
                 qPrintable(QString("K_R %1: map boundary in [%2, %3], line %4").arg(x).arg(top).arg(bottom).arg(b)));
        farthest = std::max(farthest, off);
        ++compared;
    }
    qInfo("frictionless line, %s: %d columns, the line at most %.2f finest cells outside the boundary's cell and %.2f "
          "from its middle; %zu runs of %d (%d hunting, %d settled, %d cavitating)",
          qPrintable(yAxis), compared, farthest, middle, map.points.size(), n * n, counts[Regime::Hunting],
          counts[Regime::Settled], counts[Regime::Cavitating]);
    QVERIFY(compared >= n / 2);
    QVERIFY(counts[Regime::Hunting] > 20 && counts[Regime::Settled] > 20);
}

QTEST_GUILESS_MAIN(TestMapOverlay)
#include "tst_map_overlay.moc"
