// The analytic overlay of a regime map (map_overlay.hpp).
#include "map_overlay.hpp"

#include "friction.hpp"

#include <cmath>

namespace hs {

namespace {

// The load force of steady sliding forward at v (the pressure difference it needs).
double loadForce(const Parameters& p, double v)
{
    const StateVector x{0.5, 0.5, 0.0, v, 0.0};
    return p.viscous * v + friction_detail::slidingFriction(p, +1, x);
}

} // namespace

double heldSpool(const Parameters& p, double y)
{
    return p.feedback_gain * (p.step - y);
}

SlidingStability slidingStability(const Parameters& p, double z0)
{
    SlidingStability s;
    if (!(z0 > 0) || z0 >= 1) {
        s.why = "the held spool opening must be in (0, 1)";
        return s;
    }
    if (p.friction_model == FrictionModel::LuGre) {
        s.why = "LuGre has no stick mode: the overlay is for the hybrid laws";
        return s;
    }
    if (p.underlap != 0 || p.leak_internal != 0 || p.leak_external != 0 || p.spring != 0 || p.seal_friction != 0) {
        s.why = "the overlay assumes a critical valve, no leakage, no spring and no seal friction";
        return s;
    }
    // g(v) = v - z0 sqrt(1 - F(v)): negative at 0 (F(0) = f_s < 1), bisected on (0, z0].
    const auto g = [&](double v) {
        const double f = loadForce(p, v);
        return f >= 1 ? v : v - z0 * std::sqrt(1 - f);
    };
    double lo = 0, hi = z0;
    if (!(g(lo) < 0) || !(g(hi) >= 0)) {
        s.why = "no steady sliding: the load force reaches the supply pressure";
        return s;
    }
    for (int k = 0; k < 200 && hi - lo > 1e-15 * z0; ++k) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) < 0 ? lo : hi) = mid;
    }
    s.exists = true;
    s.velocity = 0.5 * (lo + hi);
    const StateVector x{0.5, 0.5, 0.0, s.velocity, 0.0};
    s.slope = slidingFrictionSlope(p, x)[V];
    const double a = p.k1 / p.k2;
    s.margin = p.viscous + s.slope + p.mass * a * z0 * z0 / s.velocity;
    return s;
}

std::vector<std::array<double, 2>> slidingBoundary(const Scenario& base, const MapOptions& o, double position,
                                                   int samples, int scan)
{
    std::vector<std::array<double, 2>> out;
    const auto margin = [&](double x, double y, bool& ok) {
        const BatchCase c = mapCase(base, o, x, y);
        ok = c.error.empty();
        if (!ok)
            return 0.0;
        const SlidingStability s = slidingStability(c.scenario.parameters, heldSpool(c.scenario.parameters, position));
        ok = s.exists;
        return s.margin;
    };
    for (int a = 0; a < samples; ++a) {
        const double x = axisValue(o.x, samples > 1 ? double(a) / (samples - 1) : 0.0);
        bool okPrev = false;
        double fPrev = 0, prev = 0;
        for (int b = 0; b < scan; ++b) {
            const double fb = scan > 1 ? double(b) / (scan - 1) : 0.0;
            bool ok = false;
            const double m = margin(x, axisValue(o.y, fb), ok);
            if (ok && okPrev && (m > 0) != (prev > 0)) {
                double lo = fPrev, hi = fb;
                const bool loPositive = prev > 0;
                for (int k = 0; k < 100 && hi - lo > 1e-10; ++k) {
                    const double mid = 0.5 * (lo + hi);
                    bool okMid = false;
                    const double mm = margin(x, axisValue(o.y, mid), okMid);
                    ((mm > 0) == loPositive ? lo : hi) = mid;
                }
                out.push_back({x, axisValue(o.y, 0.5 * (lo + hi))});
            }
            okPrev = ok;
            prev = m;
            fPrev = fb;
        }
    }
    return out;
}

} // namespace hs
