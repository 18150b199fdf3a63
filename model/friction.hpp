// The friction law, in one place (docs/model.md sections 3 and 7): the force of each branch, the
// stiction threshold and the breakaway event function, the motion that a force starts from rest,
// the slope of the sliding force (for the linearised model) and the static characteristic F_f(v)
// that the friction views draw.
//
//   F_d = p1 - alpha p2 - K y                 the driving force (the force on the load at v = 0)
//   seal friction:  f_c(p) = f_c + c (p1 + alpha p2),  f_s(p) = f_s + c (p1 + alpha p2)   (c = seal_friction)
//   sliding (direction s = +-1; the branch keeps its sign at v = 0, where the velocity event ends it):
//       coulomb    F_f = s f_c(p)
//       stribeck   F_f = s [f_c(p) + (f_s - f_c) exp(-(|v| / v_s)^delta)]   (= s f_s(p) at v = 0)
//       lugre      F_f = sigma0 z + sigma1 dz/dt,  dz/dt = v - sigma0 |v| z / g(v),
//                  g(v) = f_c(p) + (f_s - f_c) exp(-(v / v_s)^2)   (z: the state's fifth entry;
//                  smooth, no stick mode: from rest it moves the way F_d - sigma0 z pushes)
//   sticking:                     F_f = F_d, held while |F_d| <= f_s(p)
//   breakaway: the root of |F_d| - f_s(p) (fires when it turns positive), in the direction of F_d
//   from rest (v = 0): F_d > f_s(p) slides forward, F_d < -f_s(p) backward, otherwise it sticks
//
// Stick and breakaway are the same for every law: the Stribeck force starts at breakaway
// continuous at f_s(p), and during a stick phase the seal-friction threshold moves with the
// pressures, which the breakaway event function follows (the Simulator locates its root on the
// dense output like any other).
//
// (decision) Everything the law needs comes in as the parameters and the state x = (p1, p2, y, v),
// so that a law whose threshold moves with the pressures or whose sliding force depends on |v|
// changes this file and its parameters only: the mode table of servo_model.hpp, the Simulator,
// the linearisation and the views call these functions and nothing else. With c = 0 and
// friction_model = coulomb every value is the one of docs/model.md section 3, bit for bit (the seal
// and Stribeck terms are skipped, not added as zeros).
#pragma once

#include "parameters.hpp"
#include "servo_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace hs {

// The friction force of a branch of the law (see ModeSpec::friction), at state x with driving
// force fd. `direction` is the sliding direction (+1 forward, -1 backward) of a sliding branch.
double frictionForce(const Parameters& p, FrictionBranch branch, int direction, double fd, const StateVector& x);

// LuGre's bristle rate dz/dt = v - sigma0 |v| z / g(v) at state x (0 for the hybrid laws).
double bristleRate(const Parameters& p, const StateVector& x);

// The stiction threshold f_s at state x: a stuck load is held while |F_d| <= f_s.
double stictionLimit(const Parameters& p, const StateVector& x);

// The breakaway event function of a stuck load: |F_d| - f_s (breaks away when it turns positive).
double breakawayMargin(const Parameters& p, double fd, const StateVector& x);

// The motion that the driving force fd starts from rest (v = 0, away from the stops).
Motion motionFromRest(const Parameters& p, double fd, const StateVector& x);

// The slope of the sliding force at state x, (dF_f/dp1, dF_f/dp2, dF_f/dy, dF_f/dv): the row that
// the linearised model subtracts (over M) from dv/dt. On the branch of s = sgn(v) the seal term
// gives dF_f/dp1 = dF_f/dp2 = s c, and Stribeck adds
//   dF_f/dv = -(f_s - f_c) (delta / v_s) (|v| / v_s)^(delta - 1) exp(-(|v| / v_s)^delta),
// negative (a negative damping) on the whole falling branch, the same on both branches (F_f is odd
// in v). At v = 0 the slope is the mean of the two branches: 0 in the pressures, and in v 0 for
// delta > 1, -(f_s - f_c) / v_s for delta = 1, -infinity for delta < 1.
StateVector slidingFrictionSlope(const Parameters& p, const StateVector& x);

// The static characteristic F_f(v) at the state x (its pressures, for a threshold that depends on
// them): the backward branch over [vMin, 0], the stick band at v = 0 from -f_s to +f_s, and the
// forward branch over [0, vMax] (LuGre: its steady state g(v) sgn(v), and no stick band). Each branch is sampled at `samples` velocities and thinned:
// an interior point whose force equals both neighbours' is dropped, so a constant branch
// (Coulomb) is its two end points.
struct FrictionCharacteristic {
    using Point = std::array<double, 2>; // (v, F_f)
    std::vector<Point> backward, stick, forward;
};
FrictionCharacteristic frictionCharacteristic(const Parameters& p, double vMin, double vMax, const StateVector& x,
                                              int samples = 64);

// The law itself (inline: header only).

namespace friction_detail {

// The seal friction c (p1 + alpha p2) that f_c and f_s both grow by: c times the sum of the two
// chambers' pressure forces (docs/model.md (7.1), (13.4)).
inline double sealFriction(const Parameters& p, const StateVector& x)
{
    return p.seal_friction * (x[P1] + p.area_ratio * x[P2]);
}

// The Stribeck term exp(-(|v| / v_s)^delta) (the square written out for the default delta = 2).
inline double stribeckDecay(const Parameters& p, double v)
{
    const double r = std::abs(v) / p.stribeck_velocity;
    return std::exp(-(p.stribeck_exponent == 2.0 ? r * r : std::pow(r, p.stribeck_exponent)));
}

// LuGre's steady-state friction g(v) = f_c(p) + (f_s - f_c) exp(-(v / v_s)^2) (> 0: f_c > 0).
inline double lugreSteady(const Parameters& p, const StateVector& x)
{
    const double r = x[V] / p.stribeck_velocity;
    double g = p.coulomb + (p.stiction - p.coulomb) * std::exp(-r * r);
    if (p.seal_friction != 0.0)
        g += sealFriction(p, x);
    return g;
}

inline double lugreRate(const Parameters& p, const StateVector& x)
{
    return x[V] - p.lugre_stiffness * std::abs(x[V]) * x[Z] / lugreSteady(p, x);
}

// The gradient of LuGre's bristle rate r = dz/dt = v - sigma0 |v| z / g over x (for the stiff
// integrator's Jacobian): dr/dz = -sigma0 |v| / g, dr/dv = 1 - sigma0 z (sgn(v) g - |v| g') / g^2
// with g' = -2 v / v_s^2 (f_s - f_c) exp(-(v / v_s)^2), dr/dp_i = sigma0 |v| z c / g^2, dr/dy = 0.
inline StateVector lugreRateGradient(const Parameters& p, const StateVector& x)
{
    const double v = x[V], r = v / p.stribeck_velocity;
    const double g = lugreSteady(p, x);
    const double gv =
        -2.0 * v / (p.stribeck_velocity * p.stribeck_velocity) * (p.stiction - p.coulomb) * std::exp(-r * r);
    const double s0 = p.lugre_stiffness, a = std::abs(v), sgn = v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0;
    StateVector d{};
    d[Z] = -s0 * a / g;
    d[V] = 1.0 - s0 * x[Z] * (sgn * g - a * gv) / (g * g);
    d[P1] = s0 * a * x[Z] * p.seal_friction / (g * g);
    d[P2] = p.area_ratio * d[P1];
    return d;
}

// The sliding friction of direction s at state x: s f_c(p) (coulomb), or with the Stribeck term;
// LuGre's bristle force sigma0 z + sigma1 dz/dt whatever the direction.
inline double slidingFriction(const Parameters& p, int direction, const StateVector& x)
{
    if (p.friction_model == FrictionModel::LuGre)
        return p.lugre_stiffness * x[Z] + p.lugre_damping * lugreRate(p, x);
    double f = p.coulomb;
    if (p.seal_friction != 0.0)
        f += sealFriction(p, x);
    if (p.friction_model == FrictionModel::Stribeck && p.stiction != p.coulomb)
        f += (p.stiction - p.coulomb) * stribeckDecay(p, x[V]);
    return direction > 0 ? f : -f;
}

// The points of one branch over [from, to], constant stretches reduced to their ends.
inline std::vector<FrictionCharacteristic::Point> branch(const Parameters& p, int direction, double from, double to,
                                                         const StateVector& x, int samples)
{
    std::vector<FrictionCharacteristic::Point> points;
    // The Stribeck dip sits within a few v_s of v = 0: four times the samples, spaced
    // quadratically from v = 0 (a step of |v_end| / (4 n - 1)^2 there).
    const bool dip = p.friction_model != FrictionModel::Coulomb && p.stiction != p.coulomb;
    const int n = std::max(dip ? 4 * samples : samples, 2);
    for (int i = 0; i < n; ++i) {
        const double q = static_cast<double>(i) / (n - 1);
        double v = i == n - 1 ? to : from + (to - from) * q;
        if (dip && i != 0 && i != n - 1)
            v = from == 0.0 ? to * q * q : from * (1.0 - q) * (1.0 - q);
        StateVector at = x;
        at[V] = v;
        // LuGre's steady state (dz/dt = 0): F_f = g(v) sgn(v).
        const double f = p.friction_model == FrictionModel::LuGre ? direction * lugreSteady(p, at)
                                                                  : slidingFriction(p, direction, at);
        // Drop the middle one of three points of equal force.
        if (points.size() >= 2 && points[points.size() - 1][1] == f && points[points.size() - 2][1] == f)
            points.back() = {v, f};
        else
            points.push_back({v, f});
    }
    return points;
}

} // namespace friction_detail

inline double frictionForce(const Parameters& p, FrictionBranch branch, int direction, double fd, const StateVector& x)
{
    switch (branch) {
    case FrictionBranch::Sliding: return friction_detail::slidingFriction(p, direction, x);
    case FrictionBranch::Sticking: return fd;
    case FrictionBranch::None: return 0.0; // the end stop takes the force
    }
    return 0.0;
}

inline double bristleRate(const Parameters& p, const StateVector& x)
{
    return p.friction_model == FrictionModel::LuGre ? friction_detail::lugreRate(p, x) : 0.0;
}

inline double stictionLimit(const Parameters& p, const StateVector& x)
{
    return p.seal_friction != 0.0 ? p.stiction + friction_detail::sealFriction(p, x) : p.stiction;
}

inline double breakawayMargin(const Parameters& p, double fd, const StateVector& x)
{
    return std::abs(fd) - stictionLimit(p, x);
}

inline Motion motionFromRest(const Parameters& p, double fd, const StateVector& x)
{
    // LuGre has no stick mode: at v = 0, F_f = sigma0 z, and the load moves the way the rest pushes.
    if (p.friction_model == FrictionModel::LuGre)
        return fd - p.lugre_stiffness * x[Z] >= 0.0 ? Motion::SlipForward : Motion::SlipBackward;
    const double limit = stictionLimit(p, x);
    if (fd > limit)
        return Motion::SlipForward;
    if (fd < -limit)
        return Motion::SlipBackward;
    return Motion::Stuck;
}

inline StateVector slidingFrictionSlope(const Parameters& p, const StateVector& x)
{
    const double s = x[V] < 0 ? -1.0 : x[V] > 0 ? 1.0 : 0.0;
    StateVector slope{s * p.seal_friction, s * p.seal_friction * p.area_ratio, 0.0, 0.0};
    if (p.friction_model != FrictionModel::Coulomb && p.stiction != p.coulomb) {
        const double r = std::abs(x[V]) / p.stribeck_velocity;
        // LuGre: the slope of its steady-state curve g(v) sgn(v) (delta = 2).
        const double delta = p.friction_model == FrictionModel::LuGre ? 2.0 : p.stribeck_exponent;
        // (|v| / v_s)^(delta - 1) at v = 0: 0, 1 or infinity as delta > 1, = 1 or < 1.
        const double power = r == 0.0 ? (delta > 1.0    ? 0.0
                                         : delta == 1.0 ? 1.0
                                                        : std::numeric_limits<double>::infinity())
                                      : std::pow(r, delta - 1.0);
        const double decay = delta == 2.0 ? std::exp(-r * r) : std::exp(-std::pow(r, delta));
        slope[V] = -(p.stiction - p.coulomb) * delta / p.stribeck_velocity * power * decay;
    }
    return slope;
}

inline FrictionCharacteristic frictionCharacteristic(const Parameters& p, double vMin, double vMax,
                                                     const StateVector& x, int samples)
{
    FrictionCharacteristic c;
    c.backward = friction_detail::branch(p, -1, std::min(vMin, 0.0), 0.0, x, samples);
    const double limit = stictionLimit(p, x);
    // LuGre has no stick band: the bristles cross between -g(0) and +g(0) in presliding motion.
    if (p.friction_model != FrictionModel::LuGre)
        c.stick = {{0.0, -limit}, {0.0, limit}};
    c.forward = friction_detail::branch(p, +1, 0.0, std::max(vMax, 0.0), x, samples);
    return c;
}

} // namespace hs
