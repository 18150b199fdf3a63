// Rosenbrock 4 of Boost.Odeint with a corrected coefficient table (see stiff_stepper.hpp). C++17:
// see the decision there.
#include "stiff_stepper.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>

namespace hs {

namespace {

namespace odeint = boost::numeric::odeint;
namespace ublas = boost::numeric::ublas;

using Vector = ublas::vector<double>;
using Matrix = ublas::matrix<double>;
using BoostCoefficients = odeint::default_rosenbrock_coefficients<double>;

// Boost 1.74's table with d1..d4 derived as consistency requires. In the transformed form (Hairer
// and Wanner, Solving ODEs II, IV.7) a stage reads
//
//   (I / (gamma h) - J) g_i = f(x + sum_j a_ij g_j, t + c_i h) + sum_j c_ij g_j / h + h d_i df/dt
//
// with Gamma = (gamma_ij) the original method's lower triangular matrix, Gamma^-1 = I / gamma - C
// (C = (c_ij), strictly lower), and A = alpha Gamma^-1. The method must do the same to x' = f(x, t)
// as to its autonomous form (x, t)' = (f, 1): there every stage increment of t is h, so stage i
// evaluates f at t + h sum_j alpha_ij and meets the df/dt column of the Jacobian through
// h sum_j gamma_ij. Hence c_i = alpha_i = sum_j alpha_ij and
//
//   d_i = gamma_i = sum_j gamma_ij,   i.e.  d = Gamma 1 = (I / gamma - C)^-1 1,
//
// solved here by forward substitution: d_i = gamma (1 + sum_{j < i} c_ij d_j). From Boost's gamma
// and c_ij this gives 0.25, -0.1043, 0.1035, -0.0362 (RODAS's d1..d4, to rounding); Boost has d4 =
// +0.0362, so stage 4 took df/dt with the wrong sign and a time-dependent input was integrated to
// first order. Stages 5 and 6 take no df/dt: gamma_5 = gamma_6 = 0 (tst_steppers checks this, the
// other conditions of the table and the orders). The derived d1..d4 hide the base's; rosenbrock4
// reads m_coef.d1..d4 of its Coefficients type, so the controller and the dense output, which
// step through the stepper, use them too.
struct CorrectedCoefficients : BoostCoefficients {
    CorrectedCoefficients()
        : d1(gammaRow(*this, 1)), d2(gammaRow(*this, 2)), d3(gammaRow(*this, 3)), d4(gammaRow(*this, 4))
    {
    }
    const double d1, d2, d3, d4;

    // gamma_i = sum_j gamma_ij for stage i = 1..4, from the base's gamma and c_ij.
    static double gammaRow(const BoostCoefficients& k, int i)
    {
        const double g1 = k.gamma;
        const double g2 = k.gamma * (1 + k.c21 * g1);
        const double g3 = k.gamma * (1 + k.c31 * g1 + k.c32 * g2);
        const double g4 = k.gamma * (1 + k.c41 * g1 + k.c42 * g2 + k.c43 * g3);
        return i == 1 ? g1 : i == 2 ? g2 : i == 3 ? g3 : g4;
    }
};

template <class Coefficients> using StepperOf = odeint::rosenbrock4<double, Coefficients>;
using Stepper = StepperOf<CorrectedCoefficients>;
using Controller = odeint::rosenbrock4_controller<Stepper>;
using Dense = odeint::rosenbrock4_dense_output<Controller>;

// The first v.size() entries (the rest 0): the stepper integrates the leading `size` states only.
StiffState toArray(const Vector& v)
{
    StiffState x{};
    for (std::size_t i = 0; i < v.size(); ++i)
        x[i] = v(i);
    return x;
}

Vector toVector(const StiffState& x, std::size_t size = kStiffStates)
{
    Vector v(size);
    for (std::size_t i = 0; i < size; ++i)
        v(i) = x[i];
    return v;
}

struct Deriv {
    const StiffSystem* system;
    void operator()(const Vector& x, Vector& dxdt, double t) const
    {
        StiffState f{};
        system->rhs(toArray(x), f, t);
        for (std::size_t i = 0; i < x.size(); ++i)
            dxdt(i) = f[i];
    }
};

struct Jacobi {
    const StiffSystem* system;
    std::uint64_t* calls;
    void operator()(const Vector& x, Matrix& jac, double t, Vector& dfdt) const
    {
        ++*calls;
        StiffMatrix j{};
        StiffState ft{};
        system->jacobian(toArray(x), t, j, ft);
        for (std::size_t r = 0; r < x.size(); ++r) {
            for (std::size_t c = 0; c < x.size(); ++c)
                jac(r, c) = j[r][c];
            dfdt(r) = ft[r];
        }
    }
};

} // namespace

struct StiffDenseStepper::Impl {
    Impl(double atol, double rtol, double maxDt, std::size_t n) : dense(Controller(atol, rtol, maxDt)), size(n) {}
    Dense dense;
    std::size_t size;
    std::uint64_t jacobians = 0;
};

StiffDenseStepper::StiffDenseStepper(double atol, double rtol, double maxDt, int size)
    : m(std::make_unique<Impl>(atol, rtol, maxDt, static_cast<std::size_t>(std::clamp(size, 1, kStiffStates))))
{
}

StiffDenseStepper::~StiffDenseStepper() = default;

void StiffDenseStepper::initialize(const StiffState& x, double t, double dt0)
{
    m->dense.initialize(toVector(x, m->size), t, dt0);
}

std::uint64_t StiffDenseStepper::doStep(const StiffSystem& system)
{
    const std::uint64_t before = m->jacobians;
    m->dense.do_step(std::make_pair(Deriv{&system}, Jacobi{&system, &m->jacobians}));
    return m->jacobians - before;
}

double StiffDenseStepper::currentTime() const
{
    return m->dense.current_time();
}
double StiffDenseStepper::previousTime() const
{
    return m->dense.previous_time();
}
StiffState StiffDenseStepper::currentState() const
{
    return toArray(m->dense.current_state());
}

void StiffDenseStepper::calcState(double t, StiffState& x) const
{
    Vector v(m->size);
    m->dense.calc_state(t, v);
    x = toArray(v);
}

namespace stiff_detail {

namespace {

template <class Coefficients> Tableau tableauOf(const Coefficients& k)
{
    Tableau t;
    t.gamma = k.gamma;
    t.d = {k.d1, k.d2, k.d3, k.d4, 0, 0};
    t.c = {0, k.c2, k.c3, k.c4, 1, 1};
    t.a[1] = {k.a21};
    t.a[2] = {k.a31, k.a32};
    t.a[3] = {k.a41, k.a42, k.a43};
    t.a[4] = {k.a51, k.a52, k.a53, k.a54};
    t.a[5] = {k.a51, k.a52, k.a53, k.a54, 1}; // Boost: the last stage from x + sum_j a5j g_j + g5
    t.cc[1] = {k.c21};
    t.cc[2] = {k.c31, k.c32};
    t.cc[3] = {k.c41, k.c42, k.c43};
    t.cc[4] = {k.c51, k.c52, k.c53, k.c54};
    t.cc[5] = {k.c61, k.c62, k.c63, k.c64, k.c65};
    t.m = {k.a51, k.a52, k.a53, k.a54, 1, 1};
    t.e3 = {k.d21, k.d22, k.d23, k.d24, k.d25, 0};
    t.e4 = {k.d31, k.d32, k.d33, k.d34, k.d35, 0};
    return t;
}

template <class AnyStepper>
StiffState fixedStepsOf(const StiffSystem& system, StiffState x, double t0, double dt, int n, double s,
                        StiffState* dense)
{
    if (n < 1)
        return x;
    AnyStepper stepper;
    std::uint64_t jacobians = 0;
    Vector from = toVector(x), to(kStiffStates);
    double t = t0;
    for (int k = 0; k < n; ++k) {
        t = t0 + k * dt;
        stepper.do_step(std::make_pair(Deriv{&system}, Jacobi{&system, &jacobians}), from, t, to, dt);
        if (k + 1 < n)
            from = to;
    }
    if (dense) {
        stepper.prepare_dense_output();
        Vector v(kStiffStates);
        stepper.calc_state(t + s * dt, v, from, t, to, t + dt);
        *dense = toArray(v);
    }
    return toArray(to);
}

} // namespace

Tableau tableau(Table table)
{
    return table == Table::Used ? tableauOf(Stepper::rosenbrock_coefficients()) : tableauOf(BoostCoefficients());
}

StiffState fixedSteps(const StiffSystem& system, StiffState x, double t0, double dt, int n, Table table, double s,
                      StiffState* dense)
{
    if (table == Table::Used)
        return fixedStepsOf<Stepper>(system, x, t0, dt, n, s, dense);
    return fixedStepsOf<StepperOf<BoostCoefficients>>(system, x, t0, dt, n, s, dense);
}

} // namespace stiff_detail

} // namespace hs
