// Physical units <-> the nondimensional groups of MODEL.md section 5 (see units.hpp for the
// formulas). Scales are SI; factor() turns a nondimensional value into the display unit of its
// dimension (mm, bar, N, kg, rad/s, (l/min)/bar, mm/s, l/min, s).
#include "units.hpp"

#include <cmath>
#include <numbers>

namespace hs {

namespace {

constexpr double kMillimetresPerMetre = 1e3;
constexpr double kPascalPerBar = 1e5;
constexpr double kLitresPerMinutePerCubicMetrePerSecond = 6e4;

} // namespace

Scales computeScales(const PhysicalBase& base)
{
    // B_v = C_d W sqrt(2 / rho), W = pi D
    const double width = std::numbers::pi * base.spoolDiameter;
    const double bv = base.dischargeCoefficient * width * std::sqrt(2.0 / base.density);

    Scales s{};
    s.bv = bv;
    // Q_max = B_v Z_max sqrt(P_s / 2); T_c = sqrt(2) A_p / (B_v sqrt(P_s)) = A_p Z_max / Q_max
    s.qmax = bv * base.maxSpoolTravel * std::sqrt(base.supplyPressure / 2.0);
    s.tc = std::sqrt(2.0) * base.pistonArea / (bv * std::sqrt(base.supplyPressure));
    s.force = base.supplyPressure * base.pistonArea;
    s.pressure = base.supplyPressure;
    s.length = base.maxSpoolTravel;
    s.velocity = base.maxSpoolTravel / s.tc;
    s.k1 = base.bulkModulus / base.supplyPressure;
    return s;
}

double Scales::factor(PhysicalDim dim) const
{
    switch (dim) {
    // M = M_bar P_s A_p T_c^2 / Z_max
    case PhysicalDim::Mass: return force * tc * tc / length;
    // B = B_bar P_s A_p T_c / Z_max
    case PhysicalDim::Viscous: return force * tc / length;
    // K = K_bar P_s A_p / Z_max
    case PhysicalDim::Spring: return force / length;
    // F = f P_s A_p
    case PhysicalDim::Force: return force;
    // lengths in units of Z_max, shown in mm
    case PhysicalDim::SpoolLength:
    case PhysicalDim::Displacement: return length * kMillimetresPerMetre;
    // w = w_bar / T_c
    case PhysicalDim::Frequency: return 1.0 / tc;
    // C = C_bar Q_max / P_s, shown in (l/min)/bar
    case PhysicalDim::Leakage:
        return qmax / pressure * kLitresPerMinutePerCubicMetrePerSecond * kPascalPerBar;
    // p = p_bar P_s, shown in bar
    case PhysicalDim::Pressure: return pressure / kPascalPerBar;
    // seal friction: f = c (p1 + p2) is F = c A_p (p_A + p_B), so C = c P_s A_p / P_s, in N/bar
    case PhysicalDim::SealFriction: return force / pressure * kPascalPerBar;
    // v = v_bar Z_max / T_c, shown in mm/s
    case PhysicalDim::Velocity: return velocity * kMillimetresPerMetre;
    // Q = Q_bar Q_max, shown in l/min
    case PhysicalDim::Flow: return qmax * kLitresPerMinutePerCubicMetrePerSecond;
    // t = t_bar T_c, in s
    case PhysicalDim::Time: return tc;
    case PhysicalDim::FeedbackGain:
    case PhysicalDim::None: return 1.0;
    }
    return 1.0;
}

std::string_view physicalUnit(PhysicalDim dim)
{
    switch (dim) {
    case PhysicalDim::Mass: return "kg";
    case PhysicalDim::Viscous: return "N s/m";
    case PhysicalDim::Spring: return "N/m";
    case PhysicalDim::Force: return "N";
    case PhysicalDim::SpoolLength:
    case PhysicalDim::Displacement: return "mm";
    case PhysicalDim::Frequency: return "rad/s";
    case PhysicalDim::Leakage: return "(l/min)/bar";
    case PhysicalDim::SealFriction: return "N/bar";
    case PhysicalDim::Pressure: return "bar";
    case PhysicalDim::Velocity: return "mm/s";
    case PhysicalDim::Flow: return "l/min";
    case PhysicalDim::Time: return "s";
    case PhysicalDim::FeedbackGain:
    case PhysicalDim::None: return "-";
    }
    return "-";
}

// K2 = V_t / (2 A_p Z_max)
double totalVolumeFromK2(const PhysicalBase& base, double k2)
{
    return k2 * 2.0 * base.pistonArea * base.maxSpoolTravel;
}

double k2FromTotalVolume(const PhysicalBase& base, double totalVolume)
{
    return totalVolume / (2.0 * base.pistonArea * base.maxSpoolTravel);
}

// Physical load -> nondimensional groups. K1 is left as it is in `into`: the run's K1 is a
// parameter of its own (set it from computeScales(base).k1 to follow the base's bulk modulus).
Parameters toNondimensional(const PhysicalBase& base, const PhysicalLoad& load, Parameters into)
{
    const Scales s = computeScales(base);
    into.mass = load.mass / s.factor(PhysicalDim::Mass);
    into.viscous = load.viscous / s.factor(PhysicalDim::Viscous);
    into.spring = load.spring / s.factor(PhysicalDim::Spring);
    into.coulomb = load.coulombForce / s.force;
    into.stiction = load.stictionForce / s.force;
    into.underlap = load.underlap / s.length;
    into.k2 = k2FromTotalVolume(base, load.totalVolume);
    into.leak_internal = load.leakInternal * s.pressure / s.qmax;
    into.leak_external = load.leakExternal * s.pressure / s.qmax;
    into.omega = load.omega * s.tc;
    return into;
}

// Nondimensional groups -> physical load (SI), the inverse of toNondimensional.
PhysicalLoad toPhysical(const PhysicalBase& base, const Parameters& p)
{
    const Scales s = computeScales(base);
    PhysicalLoad load;
    load.mass = p.mass * s.factor(PhysicalDim::Mass);
    load.viscous = p.viscous * s.factor(PhysicalDim::Viscous);
    load.spring = p.spring * s.factor(PhysicalDim::Spring);
    load.coulombForce = p.coulomb * s.force;
    load.stictionForce = p.stiction * s.force;
    load.underlap = p.underlap * s.length;
    load.totalVolume = totalVolumeFromK2(base, p.k2);
    load.leakInternal = p.leak_internal * s.qmax / s.pressure;
    load.leakExternal = p.leak_external * s.qmax / s.pressure;
    load.omega = p.omega / s.tc;
    return load;
}

} // namespace hs
