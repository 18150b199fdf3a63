// Boost.Odeint's Rosenbrock 4 with step control and dense output (rosenbrock4,
// rosenbrock4_controller, rosenbrock4_dense_output) on a fixed-size state, behind a header that
// names no Boost type. Used by integrator.cpp for the stiff LuGre mode.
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

inline constexpr int kStiffStates = 5; // = kStateCount (checked in integrator.cpp)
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
    StiffDenseStepper(double atol, double rtol, double maxDt);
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

} // namespace hs
