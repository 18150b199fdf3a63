// The analytic overlay of a regime map (docs/model.md 12.4): the linearised stability of steady
// sliding at a held spool opening z0 > 0, for a critical valve (Y = 0) without leakage or spring
// (K = 0), at mid-stroke (chamber volumes K2), for a hybrid friction law (coulomb or stribeck,
// seal friction set aside).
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
    bool exists = false;      // a steady sliding velocity in (0, z0] was found
    double velocity = 0;      // v0
    double slope = 0;         // F_f'(v0)
    double margin = 0;        // (12.3): > 0 stable
    std::string why;          // when it does not exist, or the assumptions do not hold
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

// The analytic lines a map can be drawn with (the GUI, the PNG, --overlay), each as polylines in
// the axes' values.
struct OverlayLine {
    std::string name;     // "sliding" (12.4) or "frictionless" (12.5): the overlay CSV's `line` column
    std::string label;    // the legend's text
    std::vector<std::vector<std::array<double, 2>>> segments;  // each a polyline in order of x
    std::string why;      // not empty: the line does not apply to this map's scenario, and why
};

// Every line for the map's scenario and axes, in a fixed order (sliding, frictionless); a line that
// does not apply has no segments and says why. `samples` x values along the x axis (0: four per
// finest cell, 4 (N - 1) + 1).
std::vector<OverlayLine> mapOverlays(const Scenario& base, const MapOptions& options, int samples = 0);

} // namespace hs
