// Rosenbrock 4 of Boost.Odeint (see stiff_stepper.hpp). C++17: see the decision there.
#include "stiff_stepper.hpp"

#include <boost/numeric/odeint.hpp>

#include <utility>

namespace hs {

namespace {

namespace odeint = boost::numeric::odeint;
namespace ublas = boost::numeric::ublas;

using Vector = ublas::vector<double>;
using Matrix = ublas::matrix<double>;
using Controller = odeint::rosenbrock4_controller<odeint::rosenbrock4<double>>;
using Dense = odeint::rosenbrock4_dense_output<Controller>;

StiffState toArray(const Vector& v)
{
    StiffState x{};
    for (int i = 0; i < kStiffStates; ++i)
        x[i] = v(i);
    return x;
}

Vector toVector(const StiffState& x)
{
    Vector v(kStiffStates);
    for (int i = 0; i < kStiffStates; ++i)
        v(i) = x[i];
    return v;
}

struct Deriv {
    const StiffSystem* system;
    void operator()(const Vector& x, Vector& dxdt, double t) const
    {
        StiffState f{};
        system->rhs(toArray(x), f, t);
        for (int i = 0; i < kStiffStates; ++i)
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
        for (int r = 0; r < kStiffStates; ++r) {
            for (int c = 0; c < kStiffStates; ++c)
                jac(r, c) = j[r][c];
            dfdt(r) = ft[r];
        }
    }
};

} // namespace

struct StiffDenseStepper::Impl {
    explicit Impl(double atol, double rtol, double maxDt) : dense(Controller(atol, rtol, maxDt)) {}
    Dense dense;
    std::uint64_t jacobians = 0;
};

StiffDenseStepper::StiffDenseStepper(double atol, double rtol, double maxDt)
    : m(std::make_unique<Impl>(atol, rtol, maxDt))
{
}

StiffDenseStepper::~StiffDenseStepper() = default;

void StiffDenseStepper::initialize(const StiffState& x, double t, double dt0) { m->dense.initialize(toVector(x), t, dt0); }

std::uint64_t StiffDenseStepper::doStep(const StiffSystem& system)
{
    const std::uint64_t before = m->jacobians;
    m->dense.do_step(std::make_pair(Deriv{&system}, Jacobi{&system, &m->jacobians}));
    return m->jacobians - before;
}

double StiffDenseStepper::currentTime() const { return m->dense.current_time(); }
double StiffDenseStepper::previousTime() const { return m->dense.previous_time(); }
StiffState StiffDenseStepper::currentState() const { return toArray(m->dense.current_state()); }

void StiffDenseStepper::calcState(double t, StiffState& x) const
{
    Vector v(kStiffStates);
    m->dense.calc_state(t, v);
    x = toArray(v);
}

} // namespace hs
