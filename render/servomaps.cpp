// The animated servo's maps (see servomaps.hpp).
#include "servomaps.hpp"

#include "friction.hpp"
#include "roundoff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hsui::servo {

ServoState servoStateOf(const hs::Sample& sample, const hs::Parameters& p)
{
    ServoState s;
    s.t = sample.t;
    s.z = sample.spool;
    s.y = sample.y;
    s.v = sample.v;
    s.p1 = sample.p1;
    s.p2 = sample.p2;
    s.motion = sample.motion;
    s.cavitating1 = sample.cavitating1;
    s.cavitating2 = sample.cavitating2;

    // The valve flows and leakages at the sample's spool position and pressures (the equations
    // of the run, not a second simulation).
    const hs::StateVector x = sample.state();
    const hs::Mode mode{sample.motion, sample.cavitating1, sample.cavitating2};
    const hs::Evaluation e = hs::ServoModel(p).evaluateAtSpool(mode, sample.spool, x);
    s.q1 = e.q1;
    s.q2 = e.q2;
    s.q3 = e.q3;
    s.q4 = e.q4;
    s.qi = e.qi;
    s.qo1 = e.qo1;
    s.qo2 = e.qo2;

    // The forces on the load (docs/model.md (2.11), (13.3)): M dv/dt = p1 - alpha p2 - B v - K y - F_f.
    const bool held = hs::isHeld(sample.motion);
    const double v = held ? 0.0 : sample.v;
    s.friction = sample.friction;
    s.drivingForce = sample.drivingForce;
    s.pressureForce = sample.p1 - p.area_ratio * sample.p2;
    s.springForce = -p.spring * sample.y;
    s.damperForce = -p.viscous * v;
    s.stopForce = sample.atStop() ? -sample.drivingForce : 0.0;
    s.netForce = held ? 0.0 : s.pressureForce + s.springForce + s.damperForce - s.friction;
    // Terms that cancel (at a breakaway onto f_c = f_s, F_d = F_f): no force, drawn as 0.
    const double terms =
        std::abs(s.pressureForce) + std::abs(s.springForce) + std::abs(s.damperForce) + std::abs(s.friction);
    s.netForce = hs::withoutRoundoff(s.netForce, terms);
    s.stictionLimit = hs::stictionLimit(p, x);
    return s;
}

ServoGeometry servoGeometryOf(const hs::Parameters& p)
{
    ServoGeometry g;
    g.k2 = p.k2;
    g.yStop = p.stroke * p.k2;
    g.lap = p.underlap;
    g.spring = p.spring != 0;
    g.damper = p.viscous != 0;
    g.areaRatio = p.area_ratio;
    g.rulerRange = rulerRange(p);
    g.travelScale = travelMagnification(p);
    return g;
}

double travelMagnification(const hs::Parameters& p)
{
    const double room = 0.6 * p.stroke * p.k2 / rulerRange(p);
    if (!std::isfinite(room) || room < 2)
        return 1;
    const double magnitude = std::pow(10.0, std::floor(std::log10(room)));
    for (double step : {5.0, 2.0, 1.0})
        if (step * magnitude <= room * (1 + 1e-12))
            return step * magnitude;
    return 1;
}

double rulerRange(const hs::Parameters& p)
{
    const double travel = (p.input == hs::InputKind::Step ? 1.25 * std::abs(p.step) : 2.0 * p.amplitude / p.omega) +
                          std::abs(p.y_initial);
    const double wanted = std::clamp(travel, 1.0, p.stroke * p.k2);
    if (!std::isfinite(wanted))
        return p.stroke * p.k2;
    const double magnitude = std::pow(10.0, std::floor(std::log10(wanted)));
    for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (step * magnitude >= wanted * (1 - 1e-12))
            return std::min(step * magnitude, p.stroke * p.k2);
    return p.stroke * p.k2;
}

double rulerPosition(double y, double range, double left, double right)
{
    const double f = std::clamp(y / range, -1.0, 1.0);
    return (left + right) / 2 + f * (right - left) / 2;
}

PistonPlace placePiston(double y, const ServoGeometry& g, const PistonLayout& layout)
{
    // Chamber 1 spans (K2 + y) / (2 K2) of the free length, chamber 2 the rest.
    const double free = std::max(layout.boreRight - layout.boreLeft - layout.pistonWidth, 0.0);
    const LinearMap face{-g.k2, g.k2, layout.boreLeft, layout.boreLeft + free};
    PistonPlace place;
    const double drawn = y * g.travelScale;
    const double shown = std::clamp(drawn, -g.yStop, g.yStop);
    place.clamped = shown != drawn;
    place.left = face(shown);
    place.right = place.left + layout.pistonWidth;
    place.stopLow = face(-g.yStop);
    place.stopHigh = face(g.yStop) + layout.pistonWidth;
    place.chamber1 = place.left - layout.boreLeft;
    place.chamber2 = layout.boreRight - place.right;
    return place;
}

SpoolPlace placeSpool(double z, double lap, double scale, double centre)
{
    // In Z_max units first: ports A at -spacing/2 and B at +spacing/2, lands of width
    // portWidth - 2 Y centred on them at z = 0 and moved by z.
    const double landWidth = portWidth - 2.0 * lap;
    const double a = -portSpacing / 2, b = portSpacing / 2;
    const auto px = [&](double u) { return centre + u * scale; };
    SpoolPlace s;
    s.portALeft = px(a - portWidth / 2);
    s.portARight = px(a + portWidth / 2);
    s.portBLeft = px(b - portWidth / 2);
    s.portBRight = px(b + portWidth / 2);
    s.landALeft = px(a - landWidth / 2 + z);
    s.landARight = px(a + landWidth / 2 + z);
    s.landBLeft = px(b - landWidth / 2 + z);
    s.landBRight = px(b + landWidth / 2 + z);
    // Supply at the ends, return in the centre.
    s.gapSupplyA = s.landALeft - s.portALeft;
    s.gapAReturn = s.portARight - s.landARight;
    s.gapBReturn = s.landBLeft - s.portBLeft;
    s.gapSupplyB = s.portBRight - s.landBRight;
    return s;
}

PressureColour pressureColour(double p, bool cavitating)
{
    if (cavitating || p <= hs::kDrainedPressure)
        return {cavitationColour, PressureBand::Cavitation};
    if (!std::isfinite(p) || p > 1.0)
        return {aboveSupplyColour, PressureBand::AboveSupply};
    // Linear between the stops at 0, 0.25, ..., 1.
    const double at = p * (pressureStops.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(at), pressureStops.size() - 2);
    const double f = at - static_cast<double>(i);
    const Rgb& lo = pressureStops[i];
    const Rgb& hi = pressureStops[i + 1];
    const auto mix = [f](int x0, int x1) { return static_cast<int>(std::lround(x0 + f * (x1 - x0))); };
    return {{mix(lo.r, hi.r), mix(lo.g, hi.g), mix(lo.b, hi.b)}, PressureBand::Normal};
}

namespace {
Arrow arrowOf(double value, double threshold, double fullScale, double minLength, double maxLength)
{
    Arrow arrow;
    if (!std::isfinite(value) || std::abs(value) < threshold)
        return arrow;
    arrow.shown = true;
    arrow.direction = value > 0 ? 1 : -1;
    const double fraction = std::abs(value) / fullScale;
    arrow.clipped = fraction > 1.0;
    arrow.length = minLength + (maxLength - minLength) * std::min(fraction, 1.0);
    return arrow;
}
} // namespace

Arrow flowArrow(double q, double minLength, double maxLength)
{
    return arrowOf(q, flowThreshold, flowReference, minLength, maxLength);
}

double forceFullScale(const hs::Parameters& p)
{
    // The stiction threshold at a third of the longest arrow, so that |F_d| against f_s reads;
    // at least half of P_s A_p.
    return std::max(3.0 * std::max(p.stiction, p.coulomb), 0.5);
}

Arrow forceArrow(double f, double fullScale, double maxLength)
{
    return arrowOf(f, forceThreshold, fullScale, 0.0, maxLength);
}

std::array<ForceItem, forceCount> forcesOn(const ServoState& s, const ServoGeometry& g)
{
    return {{
        {Force::Pressure, g.areaRatio == 1.0 ? "p1 - p2" : "p1 - alpha p2", s.pressureForce, true},
        {Force::Spring, "-K y", s.springForce, g.spring},
        {Force::Damper, "-B v", s.damperForce, g.damper},
        {Force::Friction, "-F_f", -s.friction, true},
        {Force::Stop, "stop", s.stopForce, s.atStopHigh() || s.atStopLow()},
        {Force::Net, "net", s.netForce, true},
    }};
}

double stictionUse(const ServoState& s)
{
    return s.stictionLimit > 0 ? std::abs(s.drivingForce) / s.stictionLimit : 0.0;
}

} // namespace hsui::servo
