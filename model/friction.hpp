// The friction law, in one place (MODEL.md section 3): the force of each branch, the stiction
// threshold and the breakaway event function, the motion that a force starts from rest, and the
// static characteristic F_f(v) that the friction views draw.
//
//   F_d = p1 - p2 - K y                       the driving force (the force on the load at v = 0)
//   sliding (direction s = +-1):  F_f = s f_c  (f_c sgn(v) while v != 0; the branch keeps its
//                                               sign at v = 0, where the velocity event ends it)
//   sticking:                     F_f = F_d, held while |F_d| <= f_s
//   breakaway: the root of |F_d| - f_s (fires when it turns positive), in the direction of F_d
//   from rest (v = 0): F_d > f_s slides forward, F_d < -f_s backward, otherwise it sticks
//
// (decision) Everything the law needs comes in as the parameters and the state x = (p1, p2, y, v),
// so that a law whose threshold moves with the pressures (seal friction, MODEL.md section 7) or
// whose sliding force depends on |v| (Stribeck) changes this file and its parameters only: the
// mode table of servo_model.hpp, the Simulator and the views call these functions and nothing else.
#pragma once

#include "parameters.hpp"
#include "servo_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace hs {

// The friction force of a branch of the law (see ModeSpec::friction), at state x with driving
// force fd. `direction` is the sliding direction (+1 forward, -1 backward) of a sliding branch.
double frictionForce(const Parameters& p, FrictionBranch branch, int direction, double fd, const StateVector& x);

// The stiction threshold f_s at state x: a stuck load is held while |F_d| <= f_s.
double stictionLimit(const Parameters& p, const StateVector& x);

// The breakaway event function of a stuck load: |F_d| - f_s (breaks away when it turns positive).
double breakawayMargin(const Parameters& p, double fd, const StateVector& x);

// The motion that the driving force fd starts from rest (v = 0, away from the stops).
Motion motionFromRest(const Parameters& p, double fd, const StateVector& x);

// The static characteristic F_f(v) at the state x (its pressures, for a threshold that depends on
// them): the backward branch over [vMin, 0], the stick band at v = 0 from -f_s to +f_s, and the
// forward branch over [0, vMax]. Each branch is sampled at `samples` velocities and thinned:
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

// The sliding friction of direction s at state x: s f_c.
inline double slidingFriction(const Parameters& p, int direction, const StateVector&)
{
    return direction > 0 ? p.coulomb : -p.coulomb;
}

// The points of one branch over [from, to], constant stretches reduced to their ends.
inline std::vector<FrictionCharacteristic::Point> branch(const Parameters& p, int direction, double from, double to,
                                                         const StateVector& x, int samples)
{
    std::vector<FrictionCharacteristic::Point> points;
    const int n = std::max(samples, 2);
    for (int i = 0; i < n; ++i) {
        const double v = i == n - 1 ? to : from + (to - from) * static_cast<double>(i) / (n - 1);
        StateVector at = x;
        at[V] = v;
        const double f = slidingFriction(p, direction, at);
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

inline double stictionLimit(const Parameters& p, const StateVector&) { return p.stiction; }

inline double breakawayMargin(const Parameters& p, double fd, const StateVector& x) { return std::abs(fd) - stictionLimit(p, x); }

inline Motion motionFromRest(const Parameters& p, double fd, const StateVector& x)
{
    const double limit = stictionLimit(p, x);
    if (fd > limit)
        return Motion::SlipForward;
    if (fd < -limit)
        return Motion::SlipBackward;
    return Motion::Stuck;
}

inline FrictionCharacteristic frictionCharacteristic(const Parameters& p, double vMin, double vMax, const StateVector& x,
                                                     int samples)
{
    FrictionCharacteristic c;
    c.backward = friction_detail::branch(p, -1, std::min(vMin, 0.0), 0.0, x, samples);
    const double limit = stictionLimit(p, x);
    c.stick = {{0.0, -limit}, {0.0, limit}};
    c.forward = friction_detail::branch(p, +1, 0.0, std::max(vMax, 0.0), x, samples);
    return c;
}

} // namespace hs
