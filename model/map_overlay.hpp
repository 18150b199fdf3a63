// The analytic overlays of a regime map: the frictionless limit of the step loop (docs/model.md
// 12.5, below) and (12.4) the linearised stability of steady sliding at a held spool opening
// z0 > 0, for a critical valve (Y = 0) without leakage or spring (K = 0), at mid-stroke (chamber
// volumes K2), for a hybrid friction law (coulomb or stribeck, seal friction set aside).
//
// Steady sliding: v0 = z0 sqrt(1 - F(v0)) with F(v) = B v + F_f(v) (the pressure difference that
// carries the load: p2 = 1 - p1 = v0^2 / (2 z0^2)). Linearised about it, the pressure difference d
// and v obey dd/dt = a (-k d - 2 v), M dv/dt = d - (B + F_f'(v0)) v with a = K1 / K2 and the valve's
// flow-pressure coefficient k = z0^2 / v0; the pair is stable while the damping
//
//     margin = B + F_f'(v0) + M a z0^2 / v0                                  (12.3)
//
// is positive (and 2 + k (B + F_f') > 0, which holds wherever margin is near 0 for the
// parameters of the table's range). margin = 0 is the boundary: on the falling Stribeck branch
// (F_f' < 0) steady sliding turns unstable and the motion turns to stick-slip.
#pragma once

#include "parameters.hpp"
#include "regime_map.hpp"

#include <array>
#include <string>
#include <vector>

namespace hs {

struct SlidingStability {
    bool exists = false; // a steady sliding velocity in (0, z0] was found
    double velocity = 0; // v0
    double slope = 0;    // F_f'(v0)
    double margin = 0;   // (12.3): > 0 stable
    std::string why;     // when it does not exist, or the assumptions do not hold
};

// The steady sliding of p at spool z0 (> 0) and its margin (12.3).
SlidingStability slidingStability(const Parameters& p, double z0);

// The spool opening a map's scenario holds: a step input with feedback, K_R (r - y0) at the
// position y (the opening changes by K_R per unit of travel: use a small K_R and a far r).
double heldSpool(const Parameters& p, double y);

// The boundary margin = 0 over a map's axes: for each of `samples` x values along the x axis, the
// y values where the margin of mapCase(base, x, y) at the opening heldSpool(p, position) changes
// sign along the y axis (found on a scan of `scan` points, then bisected to a relative 1e-10 of
// the axis). Points (x, y) in order of x.
std::vector<std::array<double, 2>> slidingBoundary(const Scenario& base, const MapOptions& options, double position,
                                                   int samples = 64, int scan = 256);

// The frictionless limit (docs/model.md 12.5): the step input's closed loop z = K_R (r - y) with
// the friction set aside (F_f = 0, any law), linearised at its target (y = r, v = 0, z = 0, both
// pressures p* of that equilibrium: 1/2 for a critical valve, Y (sqrt(2 (1 - p)) - sqrt(2 p)) = C_o p
// for an underlapped one). With the chamber gains a_1 = K1 / (K2 + r), a_2 = K1 / (K2 - r), the
// flow gain K_q and flow-pressure coefficient c of each chamber at (0, p*) and c1 = c + C_o, the
// characteristic polynomial is
//
//     P(s) = (M s^2 + B s + K) (s^2 + (a_1 + a_2)(c1 + C_i) s + a_1 a_2 c1 (c1 + 2 C_i))
//            + (s + K_q K_R) ((a_1 + a_2) s + 2 a_1 a_2 c1)                   (12.4)
//
// (a factor s, the neutral sum of the pressures, taken out when c1 = 0). `hurwitz` (12.5) is its last
// Hurwitz determinant (a2 a1 - a3 a0 of the cubic, a3 a2 a1 - a4 a1^2 - a3^2 a0 of the quartic), the
// other coefficients being positive: > 0 stable, < 0 a growing oscillation. Refused (why) for an
// overlapped valve (a dead band at the target), external leakage with a critical valve (no
// equilibrium), a spring with r != 0 (the target is no equilibrium at z = 0 with equal pressures),
// dither, a target outside the stops, and any input but a step with K_R > 0.
struct FrictionlessStability {
    bool exists = false;
    double pressure = 0;            // p* of both chambers
    double flowGain = 0;            // K_q: 1 critical, 2 underlapped (at p* = 1/2)
    double pressureCoefficient = 0; // c of one chamber: 0 critical, 2 Y underlapped (at p* = 1/2)
    std::vector<double> polynomial; // coefficients a0, a1, ... of P(s) (the cubic when c1 = 0)
    double hurwitz = 0;             // > 0 stable
    double criticalGain = 0;        // the K_R where hurwitz = 0 (the other parameters as they are)
    std::string why;
};
FrictionlessStability frictionlessStability(const Parameters& p);

// The boundary hurwitz = 0 over a map's axes, as slidingBoundary: for each of `samples` x values,
// the y values where the hurwitz determinant of mapCase(base, x, y) changes sign along the y axis.
std::vector<std::array<double, 2>> frictionlessBoundary(const Scenario& base, const MapOptions& options,
                                                        int samples = 64, int scan = 256);

// The analytic lines a map can be drawn with (the GUI, the PNG, --overlay), each as polylines in
// the axes' values.
struct OverlayLine {
    std::string name;  // "sliding" (12.4) or "frictionless" (12.5): the overlay CSV's `line` column
    std::string label; // the legend's text
    std::vector<std::vector<std::array<double, 2>>> segments; // each a polyline in order of x
    std::string why; // not empty: the line does not apply to this map's scenario, and why
};

// Every line for the map's scenario and axes, in a fixed order (sliding, frictionless); a line that
// does not apply has no segments and says why. `samples` x values along the x axis (0: four per
// finest cell, 4 (N - 1) + 1).
std::vector<OverlayLine> mapOverlays(const Scenario& base, const MapOptions& options, int samples = 0);

} // namespace hs
