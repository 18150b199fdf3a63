// The integrator inside one mode (see integrator.hpp).
#include "integrator.hpp"

#include "friction.hpp"
#include "stiff_stepper.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace hs {

namespace odeint = boost::numeric::odeint;

namespace {

using Stepper = odeint::runge_kutta_dopri5<StateVector>;
using DenseStepper = odeint::result_of::make_dense_output<Stepper>::type;

// The right-hand side handed to Odeint: the model in a fixed mode, counting evaluations.
struct Rhs {
    const ServoModel* model;
    const Mode* mode;
    std::uint64_t* evaluations;
    void operator()(const StateVector& x, StateVector& dxdt, double t) const
    {
        ++*evaluations;
        model->derivatives(*mode, t, x, dxdt);
    }
};

static_assert(kStiffStates == kStateCount, "the stiff stepper's state is the model's");

// The model for Rosenbrock 4 (LuGre) with its Jacobian. The load and bristle rows are exact
// (friction.hpp's lugreRateGradient; zero while held at a stop): dy/dt = v, dz/dt = r(x) and
// M dv/dt = p1 - alpha p2 - K y - B v - sigma0 z - sigma1 r(x). The chamber rows, which hold the valve's
// orifices, are forward differences: column j from one more evaluation at x + h_j e_j,
// h_j = 1e-7 max(|x_j|, 1e-3) (the step represented in double); they do not depend on z. df/dt
// likewise, for the input's time dependence. A spool behind a lag (valve_dynamics) adds its rows
// x_s, w_s and its columns to the differences (the chambers see x_s through the openings, the lag
// sees y through a feedback command); the ideal spool's rows and columns are zero, as before.
struct StiffModel final : StiffSystem {
    explicit StiffModel(const Rhs& rhs) : f(rhs) {}
    Rhs f;
    void rhs(const StiffState& x, StiffState& dxdt, double t) const override { f(x, dxdt, t); }
    void jacobian(const StiffState& x, double t, StiffMatrix& dfdx, StiffState& dfdt) const override
    {
        StateVector f0{}, f1{};
        f(x, f0, t);
        for (auto& row : dfdx)
            row.fill(0.0);
        const bool lagged = f.model->spoolLagged();
        constexpr std::array<int, 6> columns{P1, P2, Y, V, XS, WS};
        constexpr std::array<int, 4> rows{P1, P2, XS, WS};
        for (std::size_t c = 0; c < (lagged ? 6u : 4u); ++c) {
            const int j = columns[c];
            StateVector xp = x;
            xp[j] = x[j] + 1e-7 * std::max(std::abs(x[j]), 1e-3);
            const double h = xp[j] - x[j];
            f(xp, f1, t);
            for (std::size_t r = 0; r < (lagged ? 4u : 2u); ++r)
                dfdx[rows[r]][j] = (f1[rows[r]] - f0[rows[r]]) / h;
        }
        if (!isHeld(f.mode->motion)) {
            const Parameters& p = f.model->parameters();
            const StateVector dr = friction_detail::lugreRateGradient(p, x);
            dfdx[Y][V] = 1.0;
            for (int j = 0; j < kStateCount; ++j) {
                dfdx[Z][j] = dr[j];
                dfdx[V][j] = -p.lugre_damping * dr[j] / p.mass;
            }
            dfdx[V][P1] += 1.0 / p.mass;
            dfdx[V][P2] -= p.area_ratio / p.mass; // the annulus: alpha p2
            dfdx[V][Y] -= p.spring / p.mass;
            dfdx[V][V] -= p.viscous / p.mass;
            dfdx[V][Z] -= p.lugre_stiffness / p.mass;
        }
        const double tp = t + 1e-7 * std::max(std::abs(t), 1.0);
        f(x, f1, tp);
        for (int i = 0; i < kStateCount; ++i)
            dfdt[i] = (f1[i] - f0[i]) / (tp - t);
    }
};

} // namespace

struct ModeIntegrator::Impl {
    bool stiff = false;
    bool held = false; // the last step's mode holds y, v and z (at a stop, or stuck)
    DenseStepper dense;
    std::unique_ptr<StiffDenseStepper> stiffDense;
};

ModeIntegrator::ModeIntegrator() : m(std::make_unique<Impl>()) {}
ModeIntegrator::~ModeIntegrator() = default;
ModeIntegrator::ModeIntegrator(ModeIntegrator&&) noexcept = default;
ModeIntegrator& ModeIntegrator::operator=(ModeIntegrator&&) noexcept = default;

void ModeIntegrator::configure(double atol, double rtol, double maxDt, bool stiff, bool spoolLagged)
{
    m->stiff = stiff;
    // Without a spool lag x_s and w_s stay 0 and are left out of Rosenbrock's RMS error norm.
    if (stiff)
        m->stiffDense = std::make_unique<StiffDenseStepper>(atol, rtol, maxDt, spoolLagged ? kStateCount : XS);
    else
        m->dense = odeint::make_dense_output(atol, rtol, maxDt, Stepper());
}

bool ModeIntegrator::stiff() const
{
    return m->stiff;
}

void ModeIntegrator::initialize(const StateVector& x, double t, double dt0)
{
    if (!m->stiff) {
        m->dense.initialize(x, t, dt0);
        return;
    }
    m->stiffDense->initialize(x, t, dt0);
    m->held = false;
}

std::uint64_t ModeIntegrator::doStep(const ServoModel& model, const Mode& mode, std::uint64_t* evaluations)
{
    const Rhs rhs{&model, &mode, evaluations};
    m->held = isHeld(mode.motion);
    if (!m->stiff) {
        m->dense.do_step(rhs);
        return 1;
    }
    return m->stiffDense->doStep(StiffModel(rhs));
}

double ModeIntegrator::currentTime() const
{
    return m->stiff ? m->stiffDense->currentTime() : m->dense.current_time();
}

double ModeIntegrator::previousTime() const
{
    return m->stiff ? m->stiffDense->previousTime() : m->dense.previous_time();
}

StateVector ModeIntegrator::currentState() const
{
    return m->stiff ? m->stiffDense->currentState() : m->dense.current_state();
}

void ModeIntegrator::calcState(double t, StateVector& x) const
{
    if (!m->stiff) {
        m->dense.calc_state(t, x);
        return;
    }
    m->stiffDense->calcState(t, x);
    // Held entries are constant over the step (their stage increments are exactly 0: zero rows
    // of f, df/dt and the Jacobian), but Rosenbrock 4's interpolant (1 - s) x_old + s x_new + ...
    // is not exact for a constant: it can put y a rounding error past its stop. They are the
    // step's end values, as DOPRI5's interpolant (x_old + dt sum b_i(s) k_i) gives them.
    if (m->held) {
        const StateVector end = m->stiffDense->currentState();
        for (int i : {Y, V, Z})
            x[i] = end[i];
    }
}

namespace integrator_detail {

StateVector dopri5FixedSteps(const Rhs& f, StateVector x, double t0, double dt, int n, double s, StateVector* dense)
{
    if (n < 1)
        return x;
    Stepper stepper;
    StateVector from = x, to{}, dfrom{}, dto{};
    f(from, dfrom, t0);
    double t = t0;
    for (int k = 0; k < n; ++k) {
        t = t0 + k * dt;
        stepper.do_step(f, from, dfrom, t, to, dto, dt);
        if (k + 1 < n) {
            from = to;
            dfrom = dto;
        }
    }
    if (dense)
        stepper.calc_state(t + s * dt, *dense, from, dfrom, t, to, dto, t + dt);
    return to;
}

} // namespace integrator_detail

} // namespace hs
