// The two Boost.Odeint steppers of the model (model/integrator.*, model/stiff_stepper.*) against
// results that do not come from the program: the order conditions of the Rosenbrock 4 table
// (Hairer and Wanner, Solving ODEs II, IV.7, Table 7.1) computed here from its coefficients, and
// the orders observed with fixed steps on problems whose solutions are known (autonomous and
// time-dependent, one stiff). Boost 1.74's own Rosenbrock table (d4 = +0.0362, stiff_stepper.hpp)
// is run beside the corrected one: first order on every time-dependent problem, which is what
// these tests catch.
#include "integrator.hpp"
#include "stiff_stepper.hpp"

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

using namespace hs;
using stiff_detail::Table;

namespace {

// ---- the table ----

constexpr int kStages = 6;
using Vec = std::array<double, kStages>;
using Mat = std::array<Vec, kStages>;

Vec times(const Mat& m, const Vec& v)
{
    Vec r{};
    for (int i = 0; i < kStages; ++i)
        for (int j = 0; j < kStages; ++j)
            r[i] += m[i][j] * v[j];
    return r;
}

Vec timesLeft(const Vec& v, const Mat& m) // v^T m
{
    Vec r{};
    for (int i = 0; i < kStages; ++i)
        for (int j = 0; j < kStages; ++j)
            r[j] += v[i] * m[i][j];
    return r;
}

Mat product(const Mat& a, const Mat& b)
{
    Mat r{};
    for (int i = 0; i < kStages; ++i)
        for (int j = 0; j < kStages; ++j)
            for (int k = 0; k < kStages; ++k)
                r[i][j] += a[i][k] * b[k][j];
    return r;
}

double dot(const Vec& a, const Vec& b)
{
    double s = 0;
    for (int i = 0; i < kStages; ++i)
        s += a[i] * b[i];
    return s;
}

Vec elementwise(const Vec& a, const Vec& b)
{
    Vec r{};
    for (int i = 0; i < kStages; ++i)
        r[i] = a[i] * b[i];
    return r;
}

const Vec kOnes{1, 1, 1, 1, 1, 1};

// The method in its original form (Hairer and Wanner IV.7): Gamma = (I / gamma - C)^-1 (lower
// triangular, forward substitution), alpha = A Gamma, b = m Gamma; beta' = alpha + Gamma - gamma I
// (strictly lower).
struct Original {
    double gamma = 0;
    Mat Gamma{}, alpha{}, betaPrime{};
    Vec b{};
    Vec weightsAt(const stiff_detail::Tableau& t, double s) const // b(s) of the dense output
    {
        Vec ms{};
        for (int j = 0; j < kStages; ++j)
            ms[j] = s * t.m[j] + s * (1 - s) * (t.e3[j] + s * t.e4[j]);
        return timesLeft(ms, Gamma);
    }
};

Original original(const stiff_detail::Tableau& t)
{
    Original o;
    o.gamma = t.gamma;
    Mat inverse{}; // Gamma^-1 = I / gamma - C
    for (int i = 0; i < kStages; ++i)
        for (int j = 0; j < kStages; ++j)
            inverse[i][j] = (i == j ? 1 / t.gamma : 0) - t.cc[i][j];
    for (int j = 0; j < kStages; ++j)
        for (int i = 0; i < kStages; ++i) {
            double s = i == j ? 1 : 0;
            for (int k = 0; k < i; ++k)
                s -= inverse[i][k] * o.Gamma[k][j];
            o.Gamma[i][j] = s / inverse[i][i];
        }
    o.alpha = product(t.a, o.Gamma);
    for (int i = 0; i < kStages; ++i)
        for (int j = 0; j < i; ++j)
            o.betaPrime[i][j] = o.alpha[i][j] + o.Gamma[i][j];
    o.b = timesLeft(t.m, o.Gamma);
    return o;
}

// The residuals of Hairer and Wanner's Table 7.1 up to `order` for the weights w (the solution
// b, the embedded one, or the dense output's b(s), whose right-hand sides are those of order q
// times s^q; s = 1 for a step).
std::vector<double> orderResiduals(const Original& o, const Vec& w, int order, double s = 1)
{
    const double g = o.gamma;
    const Vec alpha1 = times(o.alpha, kOnes);    // alpha_j
    const Vec beta1 = times(o.betaPrime, kOnes); // beta'_j
    const Vec alpha2 = elementwise(alpha1, alpha1);
    std::vector<double> r;
    r.push_back(dot(w, kOnes) - s);
    if (order >= 2)
        r.push_back(dot(w, beta1) - (s * s / 2 - g * s));
    if (order >= 3) {
        r.push_back(dot(w, alpha2) - s * s * s / 3);
        r.push_back(dot(w, times(o.betaPrime, beta1)) - (s * s * s / 6 - g * s * s + g * g * s));
    }
    if (order >= 4) {
        r.push_back(dot(w, elementwise(alpha2, alpha1)) - 1.0 / 4);
        r.push_back(dot(w, elementwise(alpha1, times(o.alpha, beta1))) - (1.0 / 8 - g / 3));
        r.push_back(dot(w, times(o.betaPrime, alpha2)) - (1.0 / 12 - g / 3));
        r.push_back(dot(w, times(o.betaPrime, times(o.betaPrime, beta1))) -
                    (1.0 / 24 - g / 2 + 1.5 * g * g - g * g * g));
    }
    return r;
}

double maxAbs(const std::vector<double>& r)
{
    double m = 0;
    for (double x : r)
        m = std::max(m, std::abs(x));
    return m;
}

// ---- test problems with known solutions (in the first `dim` entries; the rest stay 0) ----

struct Problem {
    std::string name;
    int dim;
    double t1; // from t = 0
    std::function<void(const StiffState&, StiffState&, double)> f;
    std::function<void(const StiffState&, double, StiffMatrix&, StiffState&)> jacobian; // exact
    std::function<StiffState(double)> exact;
    bool timeDependent;
    int n0 = 8;           // the coarsest run's steps for Rosenbrock 4 (in its asymptotic range) ...
    int n0Dopri = 8;      // ... and for DOPRI5
    bool stiff = false;   // not for the explicit method
    double floor = 1e-12; // errors below are round-off, not the method's (1e-14 where it is damped)
};

// x' = -lambda (x - cos t) - sin t, x(0) = 1: x = cos t (Prothero and Robinson's problem).
Problem proband(double lambda, double t1, int n0)
{
    const QString name = QStringLiteral("x' = -%1 (x - cos t) - sin t").arg(lambda);
    return {
        name.toStdString(),
        1,
        t1,
        [lambda](const StiffState& x, StiffState& d, double t) { d[0] = -lambda * (x[0] - std::cos(t)) - std::sin(t); },
        [lambda](const StiffState&, double t, StiffMatrix& j, StiffState& ft) {
            j[0][0] = -lambda;
            ft[0] = -lambda * std::sin(t) - std::cos(t);
        },
        [](double t) { return StiffState{std::cos(t)}; },
        true,
        n0,
        n0,
        true,
        1e-14};
}

std::vector<Problem> problems()
{
    std::vector<Problem> p;
    p.push_back({"x' = cos t", 1, 8, [](const StiffState&, StiffState& d, double t) { d[0] = std::cos(t); },
                 [](const StiffState&, double t, StiffMatrix&, StiffState& ft) { ft[0] = -std::sin(t); },
                 [](double t) { return StiffState{std::sin(t)}; }, true});
    p.push_back({"x' = x cos t", 1, 8, [](const StiffState& x, StiffState& d, double t) { d[0] = x[0] * std::cos(t); },
                 [](const StiffState& x, double t, StiffMatrix& j, StiffState& ft) {
                     j[0][0] = std::cos(t);
                     ft[0] = -x[0] * std::sin(t);
                 },
                 [](double t) { return StiffState{std::exp(std::sin(t))}; }, true, 256, 32});
    // h lambda = 0.6 at the coarsest of these runs, 0.04 at the finest: order 4 holds once h lambda
    // is below about 1; in the stiff range the error is O(h / lambda) instead (stiffRange).
    p.push_back(proband(100, 2, 320));
    p.push_back({"x' = -x", 1, 8, [](const StiffState& x, StiffState& d, double) { d[0] = -x[0]; },
                 [](const StiffState&, double, StiffMatrix& j, StiffState&) { j[0][0] = -1; },
                 [](double t) { return StiffState{std::exp(-t)}; }, false});
    p.push_back({"x' = y, y' = -x", 2, 8,
                 [](const StiffState& x, StiffState& d, double) {
                     d[0] = x[1];
                     d[1] = -x[0];
                 },
                 [](const StiffState&, double, StiffMatrix& j, StiffState&) {
                     j[0][1] = 1;
                     j[1][0] = -1;
                 },
                 [](double t) {
                     return StiffState{std::cos(t), -std::sin(t)};
                 },
                 false});
    return p;
}

struct System final : StiffSystem {
    explicit System(const Problem& p) : problem(p) {}
    const Problem& problem;
    void rhs(const StiffState& x, StiffState& dxdt, double t) const override
    {
        dxdt.fill(0);
        problem.f(x, dxdt, t);
    }
    void jacobian(const StiffState& x, double t, StiffMatrix& dfdx, StiffState& dfdt) const override
    {
        for (auto& row : dfdx)
            row.fill(0);
        dfdt.fill(0);
        problem.jacobian(x, t, dfdx, dfdt);
    }
};

double distance(const Problem& p, const StiffState& a, const StiffState& b)
{
    double d = 0;
    for (int i = 0; i < p.dim; ++i)
        d = std::max(d, std::abs(a[i] - b[i]));
    return d;
}

enum class Method { Rosenbrock, BoostRosenbrock, Dopri5 };

// k fixed steps of dt from the exact x(t0); with dense, the dense output at t0 + (k - 1 + s) dt,
// else the state at t0 + k dt.
StiffState fixedRun(const Problem& p, Method method, double t0, double dt, int k, double s, bool dense)
{
    StiffState mid{};
    StiffState end{};
    if (method == Method::Dopri5) {
        const integrator_detail::Rhs f = [&](const StateVector& x, StateVector& d, double t) {
            d.fill(0);
            p.f(x, d, t);
        };
        end = integrator_detail::dopri5FixedSteps(f, p.exact(t0), t0, dt, k, s, &mid);
    } else {
        const System system(p);
        end = stiff_detail::fixedSteps(system, p.exact(t0), t0, dt, k,
                                       method == Method::Rosenbrock ? Table::Used : Table::Boost, s, &mid);
    }
    return dense ? mid : end;
}

// What is measured with n fixed steps of dt = t1 / n: the global error of the steps; of the dense
// output (the global error carried into a step plus the interpolant's own); or the dense output's
// local error alone (one step from the exact solution), which is O(h^(p* + 1)) for an interpolant
// of order p*.
enum class Measure { Steps, Dense, LocalDense };

// The largest error at t1 / 4, t1 / 2, 3 t1 / 4 and t1 (n a multiple of 4), or (dense) at s = 1/4,
// 1/2, 3/4 of the step that ends there: the max over several points, so that a zero of the error
// at one point cannot fake an order.
double fixedStepError(const Problem& p, Method method, int n, Measure measure)
{
    const double dt = p.t1 / n;
    const bool dense = measure != Measure::Steps;
    double e = 0;
    for (int q = 1; q <= 4; ++q) {
        const int k = measure == Measure::LocalDense ? 1 : n / 4 * q;
        const double t0 = n / 4 * q * dt - k * dt;
        for (double s : dense ? std::vector<double>{0.25, 0.5, 0.75} : std::vector<double>{1.0})
            e = std::max(e, distance(p, fixedRun(p, method, t0, dt, k, s, dense), p.exact(t0 + (k - 1 + s) * dt)));
    }
    return e;
}

// The orders observed over four halvings of the step from n0 steps: log2 of each error ratio, for
// the pairs whose finer error is above round-off (the problem's floor).
std::vector<double> observedOrders(const Problem& p, Method method, Measure measure, QString* table)
{
    std::vector<double> orders;
    const int n0 = method == Method::Dopri5 ? p.n0Dopri : p.n0;
    double previous = fixedStepError(p, method, n0, measure);
    *table = QStringLiteral("n %1: %2").arg(n0).arg(previous, 0, 'g', 3);
    for (int k = 1; k <= 4; ++k) {
        const int n = n0 << k;
        const double e = fixedStepError(p, method, n, measure);
        *table += QStringLiteral(", %1: %2").arg(n).arg(e, 0, 'g', 3);
        if (e > p.floor)
            orders.push_back(std::log2(previous / e));
        previous = e;
    }
    QString list;
    for (double o : orders)
        list += QStringLiteral(" %1").arg(o, 0, 'f', 2);
    *table += QStringLiteral("; orders") + list;
    return orders;
}

const char* methodName(Method m)
{
    return m == Method::Rosenbrock        ? "rosenbrock4 (corrected)"
           : m == Method::BoostRosenbrock ? "rosenbrock4 (Boost's table)"
                                          : "dopri5";
}

} // namespace

class TestSteppers : public QObject {
    Q_OBJECT
private slots:
    void rosenbrockTableIsConsistent();
    void boostTableHasTheWrongD4();
    void fixedStepOrder_data();
    void fixedStepOrder();
    void stiffRange();
    void boostTableIsFirstOrderWithTime();
};

// The conditions computed from the table the stiff stepper uses: d_i = gamma_i (the row sums of
// Gamma; 0 for stages 5 and 6, which take no df/dt) and c_i = alpha_i (the row sums of alpha; 1
// for stages 5 and 6, evaluated at t + h), Table 7.1 to order 4 for the solution, to order 3 for
// the embedded one (x_new - g_6, the error estimate being g_6), whose order-4 residuals do not
// all vanish, and the dense output's conditions to order 3 at s = 1/4, 1/2, 3/4.
void TestSteppers::rosenbrockTableIsConsistent()
{
    const stiff_detail::Tableau t = stiff_detail::tableau(Table::Used);
    const Original o = original(t);
    const Vec gammaRow = times(o.Gamma, kOnes);
    const Vec alphaRow = times(o.alpha, kOnes);
    for (int i = 0; i < kStages; ++i) {
        qInfo("stage %d: d = %.16g, gamma_i = %.16g; c = %.16g, alpha_i = %.16g", i + 1, t.d[i], gammaRow[i], t.c[i],
              alphaRow[i]);
        QVERIFY2(std::abs(t.d[i] - gammaRow[i]) < 1e-14, qPrintable(QString::number(i + 1)));
        QVERIFY2(std::abs(t.c[i] - alphaRow[i]) < 1e-14, qPrintable(QString::number(i + 1)));
    }
    // RODAS's values (Hairer and Wanner's rodas.f): 0.25, -0.1043, 0.1035, -0.0362.
    const double rodas[4] = {0.25, -0.1043, 0.1035, -0.3620000000000023e-01};
    for (int i = 0; i < 4; ++i)
        QVERIFY(std::abs(t.d[i] - rodas[i]) < 1e-15);

    const std::vector<double> solution = orderResiduals(o, o.b, 4);
    qInfo("order conditions 1-8 of the solution: max residual %.3g", maxAbs(solution));
    QVERIFY(maxAbs(solution) < 1e-13);

    Vec embeddedM = t.m;
    embeddedM[5] = 0;
    const Vec embedded = timesLeft(embeddedM, o.Gamma);
    const std::vector<double> third = orderResiduals(o, embedded, 3);
    const std::vector<double> fourth = orderResiduals(o, embedded, 4);
    qInfo("embedded: conditions 1-4 max residual %.3g, 1-8 %.3g", maxAbs(third), maxAbs(fourth));
    QVERIFY(maxAbs(third) < 1e-13);
    QVERIFY(maxAbs(fourth) > 1e-3);

    for (double s : {0.25, 0.5, 0.75}) {
        const std::vector<double> r = orderResiduals(o, o.weightsAt(t, s), 3, s);
        qInfo("dense output at s = %g: conditions 1-4 max residual %.3g", s, maxAbs(r));
        QVERIFY(maxAbs(r) < 1e-13);
    }
}

// Boost 1.74's table: every condition above holds but d4 = gamma_4, whose sign is flipped.
void TestSteppers::boostTableHasTheWrongD4()
{
    const stiff_detail::Tableau boost = stiff_detail::tableau(Table::Boost);
    const stiff_detail::Tableau used = stiff_detail::tableau(Table::Used);
    const Vec gammaRow = times(original(boost).Gamma, kOnes);
    qInfo("Boost's d4 = %.16g, gamma_4 = %.16g", boost.d[3], gammaRow[3]);
    QVERIFY(std::abs(boost.d[3] + gammaRow[3]) < 1e-15);
    QVERIFY(std::abs(boost.d[3] - gammaRow[3]) > 0.07);
    for (int i : {0, 1, 2})
        QVERIFY(std::abs(boost.d[i] - used.d[i]) < 1e-15);
    QCOMPARE(boost.a, used.a);
    QCOMPARE(boost.cc, used.cc);
    QCOMPARE(boost.m, used.m);
    QCOMPARE(boost.c, used.c);
    QCOMPARE(boost.e3, used.e3);
    QCOMPARE(boost.e4, used.e4);
}

void TestSteppers::fixedStepOrder_data()
{
    QTest::addColumn<int>("problem");
    QTest::addColumn<int>("method");
    QTest::addColumn<int>("measure");
    QTest::addColumn<double>("minimumOrder");
    const std::vector<Problem> all = problems();
    const char* measureName[] = {"steps", "dense output", "dense output, local"};
    for (int i = 0; i < static_cast<int>(all.size()); ++i) {
        for (Method m : {Method::Rosenbrock, Method::Dopri5}) {
            if (m == Method::Dopri5 && all[i].stiff)
                continue;
            // Rosenbrock 4: order 4, its interpolant order 3, so the dense output's error is
            // O(h^4) both globally and locally. DOPRI5: order 5, its interpolant order 4: O(h^5).
            const double order = m == Method::Dopri5 ? 5 : 4;
            for (Measure measure : {Measure::Steps, Measure::Dense, Measure::LocalDense})
                QTest::addRow("%s, %s, %s", all[i].name.c_str(), methodName(m), measureName[static_cast<int>(measure)])
                    << i << static_cast<int>(m) << static_cast<int>(measure) << order - 0.5;
        }
    }
}

// The observed order over four halvings of a fixed step, each ratio.
void TestSteppers::fixedStepOrder()
{
    QFETCH(int, problem);
    QFETCH(int, method);
    QFETCH(int, measure);
    QFETCH(double, minimumOrder);
    const Problem p = problems()[problem];
    QString table;
    const std::vector<double> orders =
        observedOrders(p, static_cast<Method>(method), static_cast<Measure>(measure), &table);
    qInfo("%s", qPrintable(table));
    QVERIFY2(orders.size() >= 3, qPrintable(table));
    for (double o : orders)
        QVERIFY2(o >= minimumOrder, qPrintable(table));
}

// Prothero and Robinson's problem in the stiff range (h lambda from 250 to 16 at lambda = 1e3, to
// 1.6e4 at lambda = 1e6): the error is O(h / lambda) (measured below 0.025 h / lambda), the order
// reduction of a method of stage order 1 (Hairer and Wanner IV.15), small and vanishing as lambda
// grows. With Boost's table it does not fall with h (about 8e-4 at lambda = 1e3, 8e-7 at 1e6).
void TestSteppers::stiffRange()
{
    for (double lambda : {1e3, 1e6}) {
        const Problem p = proband(lambda, 2, 8);
        for (int n = 8; n <= 128; n *= 2) {
            const double h = p.t1 / n;
            const double e = fixedStepError(p, Method::Rosenbrock, n, Measure::Steps);
            const double boost = fixedStepError(p, Method::BoostRosenbrock, n, Measure::Steps);
            qInfo("lambda %g, n %d (h lambda %g): error %.3g = %.3g h / lambda; Boost's table %.3g", lambda, n,
                  h * lambda, e, e * lambda / h, boost);
            QVERIFY(e <= 0.05 * h / lambda);
            QVERIFY(boost >= 2 * h / lambda);
        }
    }
}

// What the corrected table fixes: with Boost's d4 the time-dependent problems converge at first
// order, the autonomous ones (df/dt = 0) at fourth, bit for bit as with the corrected table.
void TestSteppers::boostTableIsFirstOrderWithTime()
{
    for (const Problem& p : problems()) {
        QString table;
        const std::vector<double> orders = observedOrders(p, Method::BoostRosenbrock, Measure::Steps, &table);
        qInfo("%s, Boost's table: %s", p.name.c_str(), qPrintable(table));
        QVERIFY(!orders.empty());
        if (p.timeDependent) {
            for (double o : orders)
                QVERIFY2(o < 1.5, qPrintable(table));
        } else {
            for (int n : {8, 32, 128})
                QCOMPARE(fixedStepError(p, Method::BoostRosenbrock, n, Measure::Steps),
                         fixedStepError(p, Method::Rosenbrock, n, Measure::Steps));
        }
    }
}

QTEST_APPLESS_MAIN(TestSteppers)
#include "tst_steppers.moc"
