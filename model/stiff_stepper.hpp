// Boost.Odeint's Rosenbrock 4 with step control and dense output (rosenbrock4,
// rosenbrock4_controller, rosenbrock4_dense_output) on a fixed-size state, behind a header that
// names no Boost type. Used by integrator.cpp for the stiff LuGre mode.
//
// The coefficient table is not Boost's own. Boost 1.74's default_rosenbrock_coefficients (the
// RODAS table of Hairer and Wanner in the transformed form) has d4 = +0.0362 where consistency
// requires d4 = gamma_4 = -0.0362 (the row sum of Gamma = (I/gamma - C)^-1, which is also RODAS's
// value): stage 4 took df/dt with the wrong sign, so a right-hand side that depends on time (the
// sine input, the dither) was integrated to first order only. The steps of an autonomous system
// (df/dt = 0: the step input with feedback) never used d_i and are unchanged bit for bit.
// stiff_stepper.cpp passes Boost's table with d1..d4 derived from gamma and C (the condition is
// written out there) as rosenbrock4's Coefficients parameter, which its controller and dense
// output use through the stepper. tests/tst_steppers.cpp checks the table's conditions and the
// orders (4 for steps, 3 for the dense output) with fixed steps, through the hooks at the end.
//
// (decision) This header and stiff_stepper.cpp are C++17: Boost 1.74's ublas, which rosenbrock4
// needs for its vectors, matrices and LU factorisation, calls std::allocator::construct, removed
// in C++20, so stiff_stepper.cpp alone is compiled as C++17 (model/CMakeLists.txt) and includes
// nothing of the model.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

namespace hs {

inline constexpr int kStiffStates = 7; // = kStateCount (checked in integrator.cpp)
using StiffState = std::array<double, kStiffStates>;
using StiffMatrix = std::array<StiffState, kStiffStates>; // row i, column j: d f_i / d x_j

// The system: its right-hand side f(x, t), and its Jacobian df/dx with df/dt.
struct StiffSystem {
    virtual ~StiffSystem() = default;
    virtual void rhs(const StiffState& x, StiffState& dxdt, double t) const = 0;
    virtual void jacobian(const StiffState& x, double t, StiffMatrix& dfdx, StiffState& dfdt) const = 0;
};

class StiffDenseStepper {
public:
    // size: the leading states integrated (the rest stay 0). Its error norm is the RMS over them
    // (rosenbrock4_controller), so the servo without a spool lag integrates its first 5 states
    // only and its steps are the ones from before the spool states existed (integrator.cpp).
    StiffDenseStepper(double atol, double rtol, double maxDt, int size = kStiffStates);
    ~StiffDenseStepper();
    StiffDenseStepper(const StiffDenseStepper&) = delete;
    StiffDenseStepper& operator=(const StiffDenseStepper&) = delete;

    void initialize(const StiffState& x, double t, double dt0);
    // One accepted step; returns the attempts it took (one Jacobian each).
    std::uint64_t doStep(const StiffSystem& system);
    double currentTime() const;
    double previousTime() const;
    StiffState currentState() const;
    void calcState(double t, StiffState& x) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

// Test hooks (tests/tst_steppers.cpp): the method without step control, and its table.
namespace stiff_detail {

// The table StiffDenseStepper uses, or Boost 1.74's own (d4 = +0.0362), to show what was wrong.
enum class Table { Used, Boost };

// The coefficients in Boost's (transformed, Hairer and Wanner IV.7) form, stages i, j = 0..5
// (Boost's names count from 1: d[3] is d4, cc[5][4] is c65):
// (I / (gamma dt) - J) g_i = f(x + sum_j a[i][j] g_j, t + c[i] dt) + sum_j c_[i][j] g_j / dt
// + dt d[i] df/dt; x_new = x + sum_j m[j] g_j, the error estimate g_5; the dense output
// x(t_old + s dt) = (1 - s) x_old + s (x_new + (1 - s) (sum_j e3[j] g_j + s sum_j e4[j] g_j)).
struct Tableau {
    double gamma = 0;
    std::array<double, 6> d{}, c{}, m{}, e3{}, e4{};
    std::array<std::array<double, 6>, 6> a{}, cc{};
};
Tableau tableau(Table table);

// n steps of dt from (x, t0) with the bare rosenbrock4 step (no error control); when dense is not
// null it is set to the dense output of the last step at t0 + (n - 1 + s) dt.
StiffState fixedSteps(const StiffSystem& system, StiffState x, double t0, double dt, int n, Table table = Table::Used,
                      double s = 0.5, StiffState* dense = nullptr);

} // namespace stiff_detail

} // namespace hs
