// The integrator inside one mode of the hybrid Simulator (simulator.cpp): a dense-output stepper
// with error control over the model's right-hand side in a fixed mode.
//
//   coulomb, stribeck   Boost.Odeint's Dormand-Prince 5(4) (runge_kutta_dopri5, explicit; FSAL:
//                       6 right-hand sides per attempt). The calls are those the Simulator made
//                       before this file existed, so these runs are the same bit for bit.
//   lugre               Boost.Odeint's Rosenbrock 4 (rosenbrock4 with rosenbrock4_controller and
//                       its dense output; ublas vector and matrix), linearly implicit: the bristle
//                       state relaxes at a rate sigma0 |v| / g(v) (up to ~1e5 at sigma0 = 1e4),
//                       where the explicit method is held to its stability limit (docs/friction.md:
//                       8x, 55x, 380x the Coulomb cycle at sigma0 = 100, 1e3, 1e4; Rosenbrock 4:
//                       39x, 46x, 31x, flat). Its Jacobian: the load and bristle rows exact
//                       (friction.hpp), the chamber rows forward differences (integrator.cpp).
//                       Not Boost 1.74's coefficient table: its d4 has the wrong sign, which made
//                       any time-dependent input (sine, dither) first order, off by 2e-5 to 1e-4 of
//                       range at the default tolerances; the corrected table (stiff_stepper.hpp) is
//                       order 4 and within 1.1e-7 of range of a tight run (tst_lugre, tst_steppers).
//                       In a held mode the dense output's y, v and z are the step's (constant) end
//                       values: Rosenbrock's interpolant is not exact for a constant (calcState).
//
// (decision) One class with both steppers, chosen at configure(): the Simulator keeps one code
// path for events, samples and work guards; an attempt is one step try of either method.
#pragma once

#include "servo_model.hpp"

#include <cstdint>
#include <functional>
#include <memory>

namespace hs {

class ModeIntegrator {
public:
    ModeIntegrator();
    ~ModeIntegrator();
    ModeIntegrator(ModeIntegrator&&) noexcept;
    ModeIntegrator& operator=(ModeIntegrator&&) noexcept;

    // Tolerances, largest step and the method (stiff: Rosenbrock 4, otherwise DOPRI5); with
    // spoolLagged false the spool's states x_s, w_s stay 0 and out of Rosenbrock's error norm.
    void configure(double atol, double rtol, double maxDt, bool stiff, bool spoolLagged = false);
    bool stiff() const;

    void initialize(const StateVector& x, double t, double dt0);
    // One accepted step of the model in `mode`; each right-hand side evaluation (Jacobian
    // differences included) is counted in *evaluations. Returns the attempts it took (accepted
    // and rejected) for the stiff method, 1 for DOPRI5 (whose attempts the Simulator derives from
    // the evaluations, 6 each).
    std::uint64_t doStep(const ServoModel& model, const Mode& mode, std::uint64_t* evaluations);

    double currentTime() const;
    double previousTime() const;
    StateVector currentState() const;
    // The dense output between previousTime() and currentTime().
    void calcState(double t, StateVector& x) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

// Test hook (tests/tst_steppers.cpp): n steps of dt from (x, t0) with the bare DOPRI5 step that
// ModeIntegrator uses (no error control); when dense is not null it is set to the dense output of
// the last step at t0 + (n - 1 + s) dt. (The Rosenbrock 4 hooks are in stiff_stepper.hpp.)
namespace integrator_detail {
using Rhs = std::function<void(const StateVector& x, StateVector& dxdt, double t)>;
StateVector dopri5FixedSteps(const Rhs& f, StateVector x, double t0, double dt, int n, double s = 0.5,
                             StateVector* dense = nullptr);
} // namespace integrator_detail

} // namespace hs
