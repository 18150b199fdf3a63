// The linearised servo at an operating point: the small-signal model behind the hydraulic
// natural frequency, its damping, and the frequency response that the describing function of
// study.hpp is compared with.
//
// The smooth part of the model is linearised: the load slipping (mode SlipForward, no end stop,
// no cavitation) with the Coulomb and stiction terms set aside (f_c = f_s = 0). A constant Coulomb
// force would not change the Jacobian anyway; it only moves the equilibrium. What the friction law
// does change is added from its slope (friction.hpp, slidingFrictionSlope): the row
// -(dF_f/dx) / M in dv/dt, i.e. the local slope of the Stribeck curve at the operating velocity
// as a (negative) damping and the seal friction's c (p1 + p2) with the sign of the velocity; with
// friction_model = coulomb and no seal friction the row is zero and A is unchanged. Where the law
// makes the linear model meaningless (the stick band at v = 0, the falling Stribeck branch that
// is negative damping) Linearisation::frictionNote says so. With the state
// x = (p1, p2, y, v), the spool position z as the input and f(x, z) the right-hand side of
// servo_model.hpp,
//
//     d(dx)/dt = A dx + B dz,   A = df/dx (n x n),  B = df/dz (n), n = kLinearStates = 4 (without LuGre's z),
//     H(jw) = C (jw I - A)^-1 B with C = I: the response of p1, p2, y and v to z.
//
// A and B are central differences of ServoModel::evaluateAtSpool (the spool held at z), so the
// linear model is always the one of the equations the simulator integrates (no second,
// hand-written copy of the Jacobian to keep in step; the analytic entries are checked against it
// in tests/tst_linear.cpp). Steps are 1e-6 max(1, |x_j|), which leaves a relative error near
// 1e-9. At a kink of the valve (an edge
// opening exactly at z0, i.e. z0 = +-Y) the difference is the mean of the slopes either side: at a
// critical valve (Y = 0, z0 = 0) with p = 0.5 both sides have the same flow gain, so it is exact.
//
// Default operating point: p1 = alpha / (1 + alpha), p2 = 1 / (1 + alpha) (the no-load balance
// p1 = alpha p2; 0.5 both for alpha = 1), y = y_initial (mid-stroke by default), v = 0, z = 0. At
// z = 0 the flows of an open edge have a square-root singularity in p where p = 0 or p = 1; an
// operating point there is refused.
//
// A spool behind a lag (valve_dynamics, docs/model.md section 13.6) is a linear block in front of
// the valve: z = G_v(s) u with G_v = 1 / (1 + s tau_v) or w_v^2 / (s^2 + 2 zeta_v w_v s + w_v^2),
// which the servo does not feed back (the linear model's input is open loop). Its poles are listed
// apart (Linearisation::spoolPoles), A stays the matrix of (p1, p2, y, v), and the frequency
// response is then that of the command u: H(jw) G_v(jw) (transferAt). With the ideal spool
// G_v = 1 and the response is that of z, as before.
//
// From the eigenvalues of A (Eigen::EigenSolver), the oscillatory pair lambda gives the natural
// frequency |lambda| and the damping ratio -Re(lambda) / |lambda|. For the critical valve with no
// leakage and no viscous friction the pair is +-j w_h with
// w_h = sqrt((K1/M)(1/(K2+y)+alpha^2/(r K2-alpha y))) (docs/model.md (13.6)).
#pragma once

#include "parameters.hpp"
#include "servo_model.hpp"

#include <array>
#include <complex>
#include <span>
#include <string>
#include <vector>

namespace hs {

struct OperatingPoint {
    StateVector x{0.5, 0.5, 0.0, 0.0}; // p1, p2, y, v
    double spool = 0.0;                // spool position z, inside (-1, 1)
};

// (alpha / (1 + alpha), 1 / (1 + alpha), y_initial, 0) with z = 0.
OperatingPoint defaultOperatingPoint(const Parameters& p);

// The linear model's states: (p1, p2, y, v). LuGre's bristle state z (the fifth entry of
// StateVector) is left out: its slope enters as the steady-state curve's (frictionNote says so).
inline constexpr int kLinearStates = 4;
using Matrix4 = std::array<std::array<double, kLinearStates>, kLinearStates>; // row i, column j: d f_i / d x_j

// The spool's lag z / u (docs/model.md (13.15)): 1 for the ideal spool.
struct SpoolLag {
    ValveDynamics kind = ValveDynamics::Ideal;
    double timeConstant = 0; // tau_v (first_order)
    double frequency = 0;    // w_v (second_order)
    double damping = 0;      // zeta_v (second_order)

    std::complex<double> at(double omega) const;     // G_v(j omega)
    std::vector<std::complex<double>> poles() const; // none, -1 / tau_v, or the pair of w_v, zeta_v
};
SpoolLag spoolLag(const Parameters& p);

struct Linearisation {
    OperatingPoint point;
    SpoolLag spool;                               // G_v between the command u and the spool position z (1: ideal spool)
    std::vector<std::complex<double>> spoolPoles; // spool.poles(): the lag's poles, beside A's
    Matrix4 a{};                                  // A = df/dx
    StateVector b{};                              // B = df/dz
    StateVector f0{}; // f at the point, with the sliding friction of the branch when v != 0 (zero at an equilibrium)
    std::array<std::complex<double>, kLinearStates> eigenvalues{}; // sorted by |lambda|, then by imaginary part
    bool oscillatory = false;                                      // a complex pair exists
    double naturalFrequency = 0; // |lambda| of the pair with the largest imaginary part
    double dampingRatio = 0;     // -Re(lambda) / |lambda| of that pair
    std::string error;           // empty on success; the point or the parameters that were refused
    // Empty when the friction law leaves the linear model meaningful; otherwise why not, in words
    // (the stick band at v = 0, the negative damping of a Stribeck branch).
    std::string frictionNote;
};

Linearisation linearise(const Parameters& p);
Linearisation linearise(const Parameters& p, const OperatingPoint& point);

// Amplitude ratio and phase (radians, negative = lag) of one output against the input sine.
struct Gain {
    double amplitude = 0;
    double phase = 0;
};

// The response of the four outputs at one frequency.
struct ResponsePoint {
    double omega = 0;
    Gain velocity, displacement, pressure1, pressure2;
};

// H(jw) G_v(jw) for the outputs (p1, p2, y, v), indexed like the state: the response to the
// spool command (to the spool position for the ideal spool). Where jw I - A is singular (an
// undamped pole at exactly this frequency) the entries are infinite.
std::array<std::complex<double>, kLinearStates> transferAt(const Linearisation& lin, double omega);

// The linear response over a list of frequencies, the phases unwrapped along the list (starting
// from the principal value at the first frequency).
std::vector<ResponsePoint> linearResponse(const Linearisation& lin, std::span<const double> omegas);

// Frequencies from `from` to `to` (inclusive), n points, logarithmic or linear spacing.
std::vector<double> frequencyGrid(double from, double to, int n, bool logarithmic = true);

// Unwrap the phases of each output along the list, the one rule for the linear and the measured
// responses (CLI and GUI): each step between neighbours is brought into (-3 pi / 2, pi / 2] by
// multiples of 2 pi, i.e. a rise of more than pi / 2 is taken as a lag of a pole passed (the phase
// of a stable lumped system falls through its resonances; at an undamped pole the step is +-pi
// and its sign is round-off).
void unwrapPhases(std::vector<ResponsePoint>& points);

} // namespace hs
