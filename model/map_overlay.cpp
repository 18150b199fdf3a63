// The analytic overlay of a regime map (map_overlay.hpp).
#include "map_overlay.hpp"

#include "friction.hpp"

#include <cmath>
#include <functional>
#include <optional>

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
    if (p.area_ratio != 1 || p.volume_ratio != 1) {
        s.why = "the overlay assumes a double-rod cylinder with equal chambers (area_ratio = volume_ratio = 1, "
                "docs/model.md section 13)";
        return s;
    }
    if (p.flow_gain != 1) {
        s.why = "the overlay assumes the base's valve (flow_gain = 1)";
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

FrictionlessStability frictionlessStability(const Parameters& p)
{
    FrictionlessStability s;
    if (p.input != InputKind::Step || !(p.feedback_gain > 0)) {
        s.why = "the frictionless line needs a step input with feedback_gain > 0 (the loop K_R (r - y))";
        return s;
    }
    if (p.dither_amplitude != 0) {
        s.why = "the frictionless line assumes no dither (the loop must have an equilibrium)";
        return s;
    }
    if (p.underlap < 0) {
        s.why = "an overlapped valve has a dead band at the target: no linear loop there";
        return s;
    }
    if (p.area_ratio != 1 || p.volume_ratio != 1) {
        s.why = "the frictionless line assumes a double-rod cylinder with equal chambers (area_ratio = volume_ratio = "
                "1, docs/model.md section 13)";
        return s;
    }
    if (p.flow_gain != 1) {
        s.why = "the frictionless line assumes the base's valve (flow_gain = 1)";
        return s;
    }
    if (p.underlap == 0 && p.leak_external != 0) {
        s.why = "a critical valve with external leakage has no equilibrium at the target (the chambers drain)";
        return s;
    }
    if (p.spring != 0 && p.step != 0) {
        s.why = "with a spring the target r != 0 is no equilibrium with equal pressures at z = 0";
        return s;
    }
    if (!(std::abs(p.step) < p.stroke * p.k2)) {
        s.why = "the target is not inside the end stops";
        return s;
    }
    // The pressures of the equilibrium and the valve's coefficients there (z = 0, p1 = p2 = p*).
    const double Y = p.underlap, ci = p.leak_internal, co = p.leak_external;
    double ps = 0.5;
    if (Y > 0 && co > 0) {
        // Q_A(0, p) - C_o p = Y (sqrt(2 (1 - p)) - sqrt(2 p)) - C_o p: Y sqrt(2) at 0, -C_o / 2 at 1/2.
        double lo = 0, hi = 0.5;
        for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
            const double mid = 0.5 * (lo + hi);
            (Y * (std::sqrt(2 * (1 - mid)) - std::sqrt(2 * mid)) - co * mid > 0 ? lo : hi) = mid;
        }
        ps = 0.5 * (lo + hi);
    }
    s.pressure = ps;
    s.flowGain = Y > 0 ? std::sqrt(2 * (1 - ps)) + std::sqrt(2 * ps) : 1.0;
    s.pressureCoefficient = Y > 0 ? Y * (1 / std::sqrt(2 * (1 - ps)) + 1 / std::sqrt(2 * ps)) : 0.0;
    const double a1 = p.k1 / (p.k2 + p.step), a2 = p.k1 / (p.k2 - p.step);
    const double c1 = s.pressureCoefficient + co;
    const double d1 = (a1 + a2) * (c1 + ci), d0 = a1 * a2 * c1 * (c1 + 2 * ci);
    const double n1 = a1 + a2, n0 = 2 * a1 * a2 * c1;
    const double M = p.mass, B = p.viscous, K = p.spring;
    // (12.4) for a loop gain g = K_q K_R, and its last Hurwitz determinant.
    const auto hurwitzAt = [&](double g, std::vector<double>* poly) {
        const double q4 = M, q3 = M * d1 + B, q2 = M * d0 + B * d1 + K + n1, q1 = B * d0 + K * d1 + n0 + g * n1,
                     q0 = K * d0 + g * n0;
        if (c1 == 0) { // q0 = 0: P(s) = s (q4 s^3 + q3 s^2 + q2 s + q1)
            if (poly)
                *poly = {q1, q2, q3, q4};
            return q3 * q2 - q4 * q1;
        }
        if (poly)
            *poly = {q0, q1, q2, q3, q4};
        return q3 * q2 * q1 - q4 * q1 * q1 - q3 * q3 * q0;
    };
    const double g = s.flowGain * p.feedback_gain;
    s.hurwitz = hurwitzAt(g, &s.polynomial);
    // The critical gain: hurwitz falls with g (linearly for the cubic, as -q4 n1^2 g^2 for the
    // quartic), so bisect between 0 and a g where it is negative.
    if (hurwitzAt(0, nullptr) > 0) {
        double lo = 0, hi = 1;
        while (hurwitzAt(hi, nullptr) > 0 && hi < 1e12)
            hi *= 2;
        for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
            const double mid = 0.5 * (lo + hi);
            (hurwitzAt(mid, nullptr) > 0 ? lo : hi) = mid;
        }
        s.criticalGain = 0.5 * (lo + hi) / s.flowGain;
    }
    s.exists = true;
    return s;
}

namespace {

// A scalar of a point's parameters whose sign change is a line; nullopt where it does not exist.
using PointFunction = std::function<std::optional<double>(const Parameters&)>;

// The y values where f changes sign along the y axis at one x: a scan of `scan` points, then
// bisection to a relative 1e-10 of the axis between neighbours of opposite sign.
std::vector<double> rootsAlongY(const Scenario& base, const MapOptions& o, double x, int scan, const PointFunction& f)
{
    std::vector<double> roots;
    const auto value = [&](double y) -> std::optional<double> {
        const BatchCase c = mapCase(base, o, x, y);
        if (!c.error.empty())
            return std::nullopt;
        return f(c.scenario.parameters);
    };
    std::optional<double> prev;
    double fPrev = 0;
    for (int b = 0; b < scan; ++b) {
        const double fb = scan > 1 ? double(b) / (scan - 1) : 0.0;
        const std::optional<double> m = value(axisValue(o.y, fb));
        if (m && prev && (*m > 0) != (*prev > 0)) {
            double lo = fPrev, hi = fb;
            const bool loPositive = *prev > 0;
            for (int k = 0; k < 100 && hi - lo > 1e-10; ++k) {
                const double mid = 0.5 * (lo + hi);
                const std::optional<double> mm = value(axisValue(o.y, mid));
                ((mm && (*mm > 0) == loPositive) ? lo : hi) = mid;
            }
            roots.push_back(axisValue(o.y, 0.5 * (lo + hi)));
        }
        prev = m;
        fPrev = fb;
    }
    return roots;
}

double sampleX(const MapOptions& o, int a, int samples)
{
    return axisValue(o.x, samples > 1 ? double(a) / (samples - 1) : 0.0);
}

std::vector<std::array<double, 2>> boundary(const Scenario& base, const MapOptions& o, int samples, int scan,
                                            const PointFunction& f)
{
    std::vector<std::array<double, 2>> out;
    for (int a = 0; a < samples; ++a) {
        const double x = sampleX(o, a, samples);
        for (double y : rootsAlongY(base, o, x, scan, f))
            out.push_back({x, y});
    }
    return out;
}

// The line's polylines: one while each x sample has one root; a sample without a root (or with
// more than one, a fold of the line) ends it, and a lone point stays a segment of one point.
void traceLine(OverlayLine& line, const Scenario& base, const MapOptions& o, int samples, const PointFunction& f)
{
    std::vector<std::array<double, 2>> run;
    for (int a = 0; a < samples; ++a) {
        const double x = sampleX(o, a, samples);
        const std::vector<double> roots = rootsAlongY(base, o, x, 512, f);
        if (roots.size() != 1 && !run.empty())
            line.segments.push_back(std::move(run)), run.clear();
        if (roots.size() == 1)
            run.push_back({x, roots.front()});
        else
            for (double y : roots)
                line.segments.push_back({{x, y}});
    }
    if (!run.empty())
        line.segments.push_back(std::move(run));
}

PointFunction slidingMargin(double position)
{
    return [position](const Parameters& p) -> std::optional<double> {
        const SlidingStability s = slidingStability(p, heldSpool(p, position));
        return s.exists ? std::optional<double>(s.margin) : std::nullopt;
    };
}

std::optional<double> frictionlessHurwitz(const Parameters& p)
{
    const FrictionlessStability s = frictionlessStability(p);
    return s.exists ? std::optional<double>(s.hurwitz) : std::nullopt;
}

} // namespace

std::vector<std::array<double, 2>> slidingBoundary(const Scenario& base, const MapOptions& o, double position,
                                                   int samples, int scan)
{
    return boundary(base, o, samples, scan, slidingMargin(position));
}

std::vector<std::array<double, 2>> frictionlessBoundary(const Scenario& base, const MapOptions& o, int samples,
                                                        int scan)
{
    return boundary(base, o, samples, scan, frictionlessHurwitz);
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
        traceLine(sliding, base, o, samples, slidingMargin(base.parameters.y_initial));
        if (sliding.segments.empty())
            sliding.why = "margin (12.3) does not change sign inside this map";
    }
    lines.push_back(std::move(sliding));
    OverlayLine frictionless{"frictionless", "frictionless limit: Hurwitz (12.5) = 0", {}, {}};
    if (base.parameters.input != InputKind::Step) {
        frictionless.why = "the frictionless line needs a step input (the loop K_R (r - y) at its target)";
    } else {
        traceLine(frictionless, base, o, samples, frictionlessHurwitz);
        if (frictionless.segments.empty()) {
            // Why not: the reason of the map's middle when the line does not exist there.
            const BatchCase c = mapCase(base, o, axisValue(o.x, 0.5), axisValue(o.y, 0.5));
            const FrictionlessStability s =
                c.error.empty() ? frictionlessStability(c.scenario.parameters) : FrictionlessStability{};
            frictionless.why = !c.error.empty() ? "the map's middle point is refused: " + c.error
                               : s.exists       ? "the Hurwitz determinant (12.5) does not change sign inside this map"
                                                : s.why;
        }
    }
    lines.push_back(std::move(frictionless));
    return lines;
}

} // namespace hs
