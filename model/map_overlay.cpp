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

namespace {

// The y values where the margin changes sign along the y axis at one x (a scan, then bisection).
std::vector<double> slidingRoots(const Scenario& base, const MapOptions& o, double position, double x, int scan)
{
    std::vector<double> roots;
    const auto margin = [&](double y, bool& ok) {
        const BatchCase c = mapCase(base, o, x, y);
        ok = c.error.empty();
        if (!ok)
            return 0.0;
        const SlidingStability s = slidingStability(c.scenario.parameters, heldSpool(c.scenario.parameters, position));
        ok = s.exists;
        return s.margin;
    };
    bool okPrev = false;
    double fPrev = 0, prev = 0;
    for (int b = 0; b < scan; ++b) {
        const double fb = scan > 1 ? double(b) / (scan - 1) : 0.0;
        bool ok = false;
        const double m = margin(axisValue(o.y, fb), ok);
        if (ok && okPrev && (m > 0) != (prev > 0)) {
            double lo = fPrev, hi = fb;
            const bool loPositive = prev > 0;
            for (int k = 0; k < 100 && hi - lo > 1e-10; ++k) {
                const double mid = 0.5 * (lo + hi);
                bool okMid = false;
                const double mm = margin(axisValue(o.y, mid), okMid);
                ((mm > 0) == loPositive ? lo : hi) = mid;
            }
            roots.push_back(axisValue(o.y, 0.5 * (lo + hi)));
        }
        okPrev = ok;
        prev = m;
        fPrev = fb;
    }
    return roots;
}

double sampleX(const MapOptions& o, int a, int samples)
{
    return axisValue(o.x, samples > 1 ? double(a) / (samples - 1) : 0.0);
}

} // namespace

std::vector<std::array<double, 2>> slidingBoundary(const Scenario& base, const MapOptions& o, double position,
                                                   int samples, int scan)
{
    std::vector<std::array<double, 2>> out;
    for (int a = 0; a < samples; ++a) {
        const double x = sampleX(o, a, samples);
        for (double y : slidingRoots(base, o, position, x, scan))
            out.push_back({x, y});
    }
    return out;
}

std::vector<OverlayLine> mapOverlays(const Scenario& base, const MapOptions& o, int samples)
{
    if (samples <= 0)
        samples = 4 * finestPoints(o) - 3;
    std::vector<OverlayLine> lines;
    OverlayLine sliding{"sliding", "steady sliding: margin (12.3) = 0", {}, {}};
    if (base.parameters.input != InputKind::Step || !(base.parameters.feedback_gain > 0)) {
        sliding.why = "the steady-sliding line needs a step input with feedback_gain > 0 (the held spool opening "
                      "K_R (r - y))";
    } else {
        // One polyline while each x sample has one root; a sample without a root (or with more
        // than one, a fold of the line) ends it, and a lone point stays a segment of one point.
        std::vector<std::array<double, 2>> run;
        for (int a = 0; a < samples; ++a) {
            const double x = sampleX(o, a, samples);
            const std::vector<double> roots = slidingRoots(base, o, base.parameters.y_initial, x, 512);
            if (roots.size() != 1 && !run.empty())
                sliding.segments.push_back(std::move(run)), run.clear();
            if (roots.size() == 1)
                run.push_back({x, roots.front()});
            else
                for (double y : roots)
                    sliding.segments.push_back({{x, y}});
        }
        if (!run.empty())
            sliding.segments.push_back(std::move(run));
        if (sliding.segments.empty())
            sliding.why = "margin (12.3) does not change sign inside this map";
    }
    lines.push_back(std::move(sliding));
    OverlayLine frictionless{"frictionless", "frictionless limit (12.5)", {}, "not computed yet"};
    lines.push_back(std::move(frictionless));
    return lines;
}

} // namespace hs
