// The equations of docs/model.md sections 2-4 (listed in servo_model.hpp), one smooth right-hand side
// per mode, the mode table, and the rule that decides which mode a state is in.
#include "servo_model.hpp"

#include "friction.hpp"

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

// Turbulent orifice flow from a pressure difference dp: sgn(dp) sqrt(2 |dp|).
double orifice(double dp)
{
    return dp >= 0 ? std::sqrt(2.0 * dp) : -std::sqrt(-2.0 * dp);
}
// Flow to return from a chamber at gauge pressure p: sqrt(2 p), guarded against p < 0.
double toReturn(double p)
{
    return std::sqrt(2.0 * std::max(p, 0.0));
}

} // namespace

// The mode table. Guards: the mechanical event functions of the mode, then the two cavitation
// guards (common to every mode); their order is the order ties are taken in.
namespace {
using G = Guard;
constexpr std::array<ModeSpec, kMotionCount> kModes{{
    // motion, name, held, direction, friction, guards, count, snap, constraint, entered, left
    {Motion::SlipForward,
     "slipping forward",
     false,
     +1,
     FrictionBranch::Sliding,
     {G::Velocity, G::Stop, G::Cavitation1, G::Cavitation2},
     4,
     LeaveSnap::RestAndStops,
     0,
     EventKind::Reversal,
     EventKind::Reversal},
    {Motion::SlipBackward,
     "slipping backward",
     false,
     -1,
     FrictionBranch::Sliding,
     {G::Velocity, G::Stop, G::Cavitation1, G::Cavitation2},
     4,
     LeaveSnap::RestAndStops,
     0,
     EventKind::Reversal,
     EventKind::Reversal},
    {Motion::Stuck,
     "stuck",
     true,
     0,
     FrictionBranch::Sticking,
     {G::Breakaway, G::Cavitation1, G::Cavitation2},
     3,
     LeaveSnap::Rest,
     1,
     EventKind::Stick,
     EventKind::Breakaway},
    {Motion::StopHigh,
     "at the upper end stop",
     true,
     +1,
     FrictionBranch::None,
     {G::StopRelease, G::Cavitation1, G::Cavitation2},
     3,
     LeaveSnap::Rest,
     2,
     EventKind::StopHit,
     EventKind::StopRelease},
    {Motion::StopLow,
     "at the lower end stop",
     true,
     -1,
     FrictionBranch::None,
     {G::StopRelease, G::Cavitation1, G::Cavitation2},
     3,
     LeaveSnap::Rest,
     2,
     EventKind::StopHit,
     EventKind::StopRelease},
}};

constexpr bool tableInMotionOrder()
{
    for (int i = 0; i < kMotionCount; ++i)
        if (static_cast<int>(kModes[static_cast<std::size_t>(i)].motion) != i)
            return false;
    return true;
}
static_assert(tableInMotionOrder(), "the mode table is indexed by Motion");
} // namespace

std::span<const ModeSpec, kMotionCount> modeTable()
{
    return kModes;
}

const ModeSpec& modeSpec(Motion m)
{
    return kModes[static_cast<std::size_t>(m)];
}

EventKind transitionKind(Motion from, Motion to)
{
    const ModeSpec& a = modeSpec(from);
    const ModeSpec& b = modeSpec(to);
    return b.constraint >= a.constraint ? b.entered : a.left;
}

bool isHeld(Motion m)
{
    return modeSpec(m).held;
}

std::string_view motionName(Motion m)
{
    return modeSpec(m).name;
}

ServoModel::ServoModel(const Parameters& p, std::shared_ptr<const CommandTrace> command)
    : m_p(p), m_yStop(p.stroke * p.k2), m_command(std::move(command))
{
}

double CommandTrace::at(double time) const
{
    if (t.empty())
        return 0.0;
    const auto after = std::lower_bound(t.begin(), t.end(), time);
    if (after == t.begin())
        return u.front();
    if (after == t.end())
        return u.back();
    const auto i = static_cast<std::size_t>(after - t.begin());
    return u[i - 1] + (time - t[i - 1]) / (t[i] - t[i - 1]) * (u[i] - u[i - 1]);
}

double CommandTrace::stepBound() const
{
    std::vector<double> d;
    for (std::size_t i = 1; i < t.size(); ++i)
        d.push_back(t[i] - t[i - 1]);
    if (d.empty())
        return 1.0;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return std::clamp(2.0 * d[d.size() / 2], 1e-6, 1.0);
}

double ServoModel::saturate(double u)
{
    return std::clamp(u, -1.0, 1.0);
}

double ServoModel::spoolCommand(double t, double y) const
{
    const double dither = m_p.dither_amplitude != 0 ? m_p.dither_amplitude * std::sin(m_p.dither_omega * t) : 0.0;
    if (m_p.input == InputKind::Step)
        return m_p.feedback_gain * (m_p.step - y) + dither;
    if (m_p.input == InputKind::Measured)
        return (m_command ? m_command->at(t) : 0.0) + dither;
    return m_p.amplitude * std::sin(m_p.omega * t) + dither;
}

Evaluation ServoModel::evaluate(const Mode& mode, double t, const StateVector& x) const
{
    return evaluateWithCommand(mode, spoolCommand(t, x[Y]), x, false);
}

Evaluation ServoModel::evaluateAtSpool(const Mode& mode, double z, const StateVector& x) const
{
    return evaluateWithCommand(mode, z, x, true);
}

void carrySpoolState(const Parameters& to, double z, bool wasLagged, StateVector& x)
{
    if (to.valve_dynamics == ValveDynamics::Ideal) {
        x[XS] = x[WS] = 0.0;
        return;
    }
    if (!wasLagged)
        x[XS] = z;
    if (to.valve_dynamics == ValveDynamics::FirstOrder || !wasLagged)
        x[WS] = 0.0;
}

Evaluation ServoModel::evaluateWithCommand(const Mode& mode, double u, const StateVector& x, bool heldSpool) const
{
    Evaluation e;
    const double p1 = x[P1], p2 = x[P2], y = x[Y];
    const ModeSpec& spec = modeSpec(mode.motion);
    const bool held = spec.held;
    const double v = held ? 0.0 : x[V];

    // The spool: at its (saturated) command, or behind its lag (docs/model.md (13.13), (13.14)),
    // its travel ending at +-1. The ideal spool leaves x_s and w_s at rest (zero derivatives).
    e.u = u;
    if (heldSpool || m_p.valve_dynamics == ValveDynamics::Ideal) {
        e.spool = saturate(e.u);
    } else if (m_p.valve_dynamics == ValveDynamics::FirstOrder) {
        e.spool = saturate(x[XS]);
        e.dxdt[XS] = (saturate(e.u) - x[XS]) / m_p.valve_time_constant;
    } else {
        const double w = m_p.valve_frequency;
        e.spool = saturate(x[XS]);
        e.dxdt[XS] = x[WS];
        e.dxdt[WS] = w * w * (saturate(e.u) - x[XS]) - 2.0 * m_p.valve_damping * w * x[WS];
    }
    // Valve openings (equal laps on the four edges, paper eq. 4), each edge's flow times the valve's
    // flow gain k_Q (docs/model.md (13.17); k_Q = 1 multiplies by exactly 1).
    const double a = m_p.flow_gain * std::max(m_p.underlap + e.spool, 0.0);
    const double b = m_p.flow_gain * std::max(m_p.underlap - e.spool, 0.0);
    e.q1 = a * orifice(1.0 - p1);
    e.q2 = b * toReturn(p1);
    e.q3 = b * orifice(1.0 - p2);
    e.q4 = a * toReturn(p2);
    e.qa = e.q1 - e.q2;
    e.qb = e.q4 - e.q3;

    // Laminar leakage (eq. 5).
    e.qi = m_p.leak_internal * (p1 - p2);
    e.qo1 = m_p.leak_external * p1;
    e.qo2 = m_p.leak_external * p2;

    // Chambers: continuity with compressibility (eq. 6), on the bore side's scale: chamber 1 (bore,
    // area 1) holds K2 + y, chamber 2 (annulus, area alpha) r K2 - alpha y, r = V_B0 / V_A0
    // (docs/model.md (13.1), (13.2)).
    const double alpha = m_p.area_ratio;
    e.dp1Raw = m_p.k1 / (m_p.k2 + y) * (e.qa - e.qi - e.qo1 - v);
    e.dp2Raw = m_p.k1 / (m_p.volume_ratio * m_p.k2 - alpha * y) * (-e.qb + e.qi - e.qo2 + alpha * v);
    // Cavitation: a chamber held at zero pressure stays there until its refill rate turns positive
    // (an event of the Simulator).
    e.dxdt[P1] = mode.cavitating1 ? 0.0 : e.dp1Raw;
    e.dxdt[P2] = mode.cavitating2 ? 0.0 : e.dp2Raw;

    // Load (eq. 8) with the friction branch of the mode (the law: friction.hpp).
    e.drivingForce = drivingForce(x);
    e.friction = frictionForce(m_p, spec.friction, spec.direction, e.drivingForce, x);
    // LuGre's bristles (friction.hpp); frozen while held at a stop, 0 for the hybrid laws.
    e.dxdt[Z] = held ? 0.0 : bristleRate(m_p, x);
    if (held) {
        e.dxdt[Y] = 0.0;
        e.dxdt[V] = 0.0;
    } else {
        e.dxdt[Y] = v;
        e.dxdt[V] = (e.drivingForce - m_p.viscous * v - e.friction) / m_p.mass;
    }
    return e;
}

void ServoModel::derivatives(const Mode& mode, double t, const StateVector& x, StateVector& dxdt) const
{
    dxdt = evaluate(mode, t, x).dxdt;
}

Mode ServoModel::decideMode(double t, const StateVector& x) const
{
    Mode mode;
    const double y = x[Y], v = x[V];
    const double fd = drivingForce(x);
    const double atStopTolerance = 1e-12 * std::max(1.0, m_yStop);

    if (y >= m_yStop - atStopTolerance && (v > 0 || (v == 0 && fd > 0)))
        mode.motion = Motion::StopHigh;
    else if (y <= -m_yStop + atStopTolerance && (v < 0 || (v == 0 && fd < 0)))
        mode.motion = Motion::StopLow;
    else if (v > 0)
        mode.motion = Motion::SlipForward;
    else if (v < 0)
        mode.motion = Motion::SlipBackward;
    else
        mode.motion = motionFromRest(m_p, fd, x);

    // A drained chamber that its inflow cannot refill is held at zero (cavitates).
    mode.cavitating1 = x[P1] <= kDrainedPressure && refillRate(P1, mode, t, x) <= 0;
    mode.cavitating2 = x[P2] <= kDrainedPressure && refillRate(P2, mode, t, x) <= 0;
    return mode;
}

double ServoModel::refillRate(StateIndex chamber, const Mode& mode, double t, const StateVector& x) const
{
    StateVector drained = x;
    drained[chamber] = kDrainedPressure;
    const Evaluation e = evaluate(mode, t, drained);
    return chamber == P1 ? e.dp1Raw : e.dp2Raw;
}

double ServoModel::hydraulicNaturalFrequency(double y) const
{
    const double alpha = m_p.area_ratio;
    return std::sqrt(m_p.k1 / m_p.mass *
                     (1.0 / (m_p.k2 + y) + alpha * alpha / (m_p.volume_ratio * m_p.k2 - alpha * y)));
}

} // namespace hs
