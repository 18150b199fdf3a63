// The equations of the servovalve, the double-acting cylinder and the load (docs/model.md sections 2-4),
// nondimensional, state x = (p1, p2, y, v) (with LuGre's z and the spool's x_s, w_s: see StateVector).
//
//   spool      ideal: z = clamp(u, -1, 1); behind a lag (docs/model.md section 13.6) z = clamp(x_s, -1, 1)
//              first_order:  dx_s/dt = (clamp(u, -1, 1) - x_s) / tau_v
//              second_order: dx_s/dt = w_s, dw_s/dt = w_v^2 (clamp(u, -1, 1) - x_s) - 2 zeta_v w_v w_s
//              (x_s = w_s = 0 at t = 0: the spool at rest in the centre)
//              sine: u = A sin(w t) + A_d sin(w_d t)
//              step: u = K_R (r - y) + A_d sin(w_d t)
//              measured: u = the record's command at t (CommandTrace, linear between its samples,
//              held at its first and last value outside them) + A_d sin(w_d t); 0 without a trace
//   valve      a = max(Y + z, 0), b = max(Y - z, 0)
//              Q1 = a sgn(1 - p1) sqrt(2 |1 - p1|)   Q2 = b sqrt(2 p1)
//              Q3 = b sgn(1 - p2) sqrt(2 |1 - p2|)   Q4 = a sqrt(2 p2)
//              QA = Q1 - Q2, QB = Q4 - Q3
//   leakage    Qi = C_i (p1 - p2), Qo1 = C_o p1, Qo2 = C_o p2
//   chambers   dp1/dt = K1 / (K2 + y) ( QA - Qi - Qo1 - v)
//              dp2/dt = K1 / (r K2 - alpha y) (-QB + Qi - Qo2 + alpha v)   (alpha = A_B / A_A,
//              r = V_B0 / V_A0, docs/model.md section 13)
//   load       dy/dt = v,  M dv/dt = p1 - alpha p2 - B v - K y - F_f
//   friction   F_d = p1 - alpha p2 - K y;  the branch of the mode's ModeSpec, the law in friction.hpp
//              (slipping: F_f = f_c sgn(v); stuck: F_f = F_d, v = dv/dt = 0)
//   cavitation a chamber held at p = 0 has dp/dt = 0 while its refill rate r_i <= 0, where r_i is
//              the raw dp_i/dt with p_i = p_drained (kDrainedPressure); a free chamber is held when
//              p_i falls to p_drained with r_i <= 0, and released when r_i > 0 (decision, see below)
//   end stops  |y| <= y_stop = stroke K2, held with v = 0 while the force pushes into the stop
//
// The mode (which branch of the friction law and of the stops applies, which chamber cavitates)
// is decided by the Simulator; here it is an input, so each mode's right-hand side is smooth.
// What each Motion means (held or not, friction branch, event functions, snap, event kinds) is
// written once, in the mode table (modeTable() below); servo_model.cpp and simulator.cpp read it.
#pragma once

#include "parameters.hpp"

#include <array>
#include <memory>
#include <vector>
#include <cstddef>
#include <span>
#include <string_view>

namespace hs {

// x = (p1, p2, y, v, z, x_s, w_s): z is LuGre's bristle deflection (friction.hpp), constant 0 with
// zero derivative for the hybrid laws, so that their error norms and steps are those of
// (p1, p2, y, v). x_s and w_s are the spool's position and velocity behind its lag (valve_dynamics,
// docs/model.md section 13.6), likewise constant 0 for the ideal spool (w_s also for first order).
inline constexpr int kStateCount = 7;
using StateVector = std::array<double, kStateCount>;

// The pressure below which a chamber counts as drained (1e-9 of the supply pressure).
// (decision) The return orifice's flow b sqrt(2 p) has an infinite slope at p = 0, so a chamber
// that drains while fed by a small flow q settles at p* ~ (q / b)^2 / 2 at a rate ~ 1/sqrt(p*):
// as q -> 0 (a piston creeping to rest) the equation becomes arbitrarily stiff and an explicit
// integrator crawls, and below the integrator's tolerance the pressure's sign is noise (a cycle of
// cavitation starts and ends every 1e-6 time units was seen). A chamber whose inflow cannot hold
// it above p_drained is therefore held at exactly 0, as cavitation is: the error is below 1e-9 P_s
// (7 mPa at 70 bar), far below what the orifice law means at such pressures.
inline constexpr double kDrainedPressure = 1e-9;
enum StateIndex { P1 = 0, P2 = 1, Y = 2, V = 3, Z = 4, XS = 5, WS = 6 };

// Mechanical mode of the load.
enum class Motion {
    SlipForward,  // v >= 0 branch, F_f = +f_c
    SlipBackward, // v <= 0 branch, F_f = -f_c
    Stuck,        // held by stiction: v = 0, |F_d| <= f_s
    StopHigh,     // held at y = +y_stop, force pushing outwards
    StopLow       // held at y = -y_stop, force pushing inwards
};
inline constexpr int kMotionCount = 5;

// What the Simulator records at a mode transition.
enum class EventKind { Stick, Breakaway, Reversal, StopHit, StopRelease, CavitationStart, CavitationEnd, Count };

// Which branch of the friction law (friction.hpp) a mode applies.
enum class FrictionBranch {
    Sliding,  // F_f of the sliding direction
    Sticking, // F_f = F_d: the load is held by stiction
    None      // F_f = 0: an end stop takes the force
};

// The event functions of the Simulator (each fires on an upward zero crossing):
//   Velocity     -s v          the sliding velocity reaches zero
//   Stop         s y - y_stop  the load reaches the stop ahead
//   Breakaway    |F_d| - f_s   (friction.hpp, breakawayMargin)
//   StopRelease  -s F_d        the force pulls away from the stop
//   Cavitation1/2: free chamber min(p_drained - p_i, -r_i); held chamber its refill rate r_i
enum class Guard { Velocity, Stop, Breakaway, StopRelease, Cavitation1, Cavitation2 };
inline constexpr std::size_t kMaxGuards = 4; // event functions of one mode, at most

// The snap applied to the state at an event that leaves a mode, before the next mode is decided
// from it: the constraint that the mode's crossing reached.
enum class LeaveSnap {
    RestAndStops, // sliding: a velocity past zero becomes 0; a position past a stop is clamped to it, v = 0
    Rest          // held: v = 0
};

// One description per mode: the only place that says what a Motion means.
struct ModeSpec {
    Motion motion;
    std::string_view name;
    bool held;     // y and v frozen (dy/dt = dv/dt = 0, v read as 0)
    int direction; // s: +1 forward / upper stop, -1 backward / lower stop, 0 stuck
    FrictionBranch friction;
    std::array<Guard, kMaxGuards> guardList;
    std::size_t guardCount;
    LeaveSnap snap;
    // A transition is named by the more constrained of its two modes (0 sliding, 1 stuck, 2 at a
    // stop; the new one on a tie): `entered` when it is the new mode, `left` when it is the old one.
    int constraint;
    EventKind entered, left;

    std::span<const Guard> guards() const { return {guardList.data(), guardCount}; }
};

// The mode table, indexed by Motion.
std::span<const ModeSpec, kMotionCount> modeTable();
const ModeSpec& modeSpec(Motion m);
// The event kind of a change of motion from -> to (from != to).
EventKind transitionKind(Motion from, Motion to);

struct Mode {
    Motion motion = Motion::Stuck;
    bool cavitating1 = false; // chamber 1 held at p1 = 0
    bool cavitating2 = false; // chamber 2 held at p2 = 0
    bool operator==(const Mode&) const = default;
};

bool isHeld(Motion m); // Stuck or at a stop: y and v frozen
std::string_view motionName(Motion m);

// Everything the equations compute at one instant, for output and for event functions.
struct Evaluation {
    double u = 0, spool = 0; // spool command and saturated spool position z
    double q1 = 0, q2 = 0, q3 = 0, q4 = 0, qa = 0, qb = 0;
    double qi = 0, qo1 = 0, qo2 = 0;
    double drivingForce = 0;       // F_d = p1 - alpha p2 - K y
    double friction = 0;           // F_f
    double dp1Raw = 0, dp2Raw = 0; // before the cavitation hold
    StateVector dxdt{};            // the derivative actually integrated
};

// A new parameter set's spool state from the old one's (Simulator::setParameters): a lag switched on
// starts from the position z the spool had (x_s = z, w_s = 0); the ideal spool has x_s = w_s = 0,
// a first-order lag w_s = 0.
void carrySpoolState(const Parameters& to, double z, bool wasLagged, StateVector& x);

// A measured spool command (input = measured): u at the times t (increasing), nondimensional.
struct CommandTrace {
    std::vector<double> t, u;
    double at(double time) const; // linear between the samples, held outside them
    // A step bound for the integrator: twice the median spacing of the samples (at most 1), so
    // that no event function crosses twice unseen between two samples of the command.
    double stepBound() const;
};

class ServoModel {
public:
    explicit ServoModel(const Parameters& p, std::shared_ptr<const CommandTrace> command = {});

    const Parameters& parameters() const { return m_p; }
    double strokeLimit() const { return m_yStop; } // y_stop = stroke * K2

    double spoolCommand(double t, double y) const;
    static double saturate(double u);

    // Right-hand side for the given mode.
    void derivatives(const Mode& mode, double t, const StateVector& x, StateVector& dxdt) const;
    Evaluation evaluate(const Mode& mode, double t, const StateVector& x) const;
    // The same with the spool held at position z (saturated to [-1, 1]) instead of the input's
    // command at a time, whatever valve_dynamics says: the linearisation's input (linear.hpp).
    Evaluation evaluateAtSpool(const Mode& mode, double z, const StateVector& x) const;
    // The spool behind a lag (valve_dynamics first_order or second_order): x_s and w_s are states.
    bool spoolLagged() const { return m_p.valve_dynamics != ValveDynamics::Ideal; }

    // F_d = p1 - alpha p2 - K y: the pressures on the bore (area 1) and the annulus (area alpha).
    double drivingForce(const StateVector& x) const { return x[P1] - m_p.area_ratio * x[P2] - m_p.spring * x[Y]; }

    // The refill rate of chamber `chamber` (P1 or P2): its raw dp/dt were its pressure at
    // kDrainedPressure, the rest of the state as it is. A drained chamber is held while it is <= 0.
    double refillRate(StateIndex chamber, const Mode& mode, double t, const StateVector& x) const;

    // The mode a state starts in (docs/model.md section 8.3): decided from the velocity, then from
    // the force against stiction and the stops, then from the sign of the raw pressure derivative.
    Mode decideMode(double t, const StateVector& x) const;

    // Small-signal frequency of the trapped oil column at position y with mass M:
    // w_h = sqrt( (K1 / M) (1/(K2 + y) + alpha^2/(r K2 - alpha y)) ) (docs/model.md (13.6)).
    double hydraulicNaturalFrequency(double y) const;

private:
    Evaluation evaluateWithCommand(const Mode& mode, double u, const StateVector& x, bool heldSpool) const;

    Parameters m_p;
    double m_yStop;
    std::shared_ptr<const CommandTrace> m_command;
};

} // namespace hs
