// Physical units <-> the nondimensional groups of docs/model.md section 5 (see units.hpp for the
// formulas). Scales are SI; factor() turns a nondimensional value into the display unit of its
// dimension (mm, bar, N, kg, rad/s, (l/min)/bar, mm/s, l/min, s).
#include "units.hpp"

#include "servo_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace hs {

namespace {

constexpr double kMillimetresPerMetre = 1e3;
constexpr double kPascalPerBar = 1e5;
constexpr double kLitresPerMinutePerCubicMetrePerSecond = 6e4;

} // namespace

Scales computeScales(const PhysicalBase& base)
{
    // B_v = C_d W sqrt(2 / rho), W = pi D; from the datasheet B_v = Q_N / (Z_max sqrt(dp_N / 2)):
    // Q_N through each land at its share dp_N / 2 of the rated drop (docs/model.md (13.11)).
    const double width = std::numbers::pi * base.spoolDiameter;
    const double bv = base.ratedFlow > 0
                          ? base.ratedFlow / (base.maxSpoolTravel * std::sqrt(base.ratedPressureDrop / 2.0))
                          : base.dischargeCoefficient * width * std::sqrt(2.0 / base.density);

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
    s.ratedFlow = base.ratedFlow > 0 ? base.ratedFlow : bv * base.maxSpoolTravel * std::sqrt(base.ratedPressureDrop / 2.0);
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
    // the valve's rated flow k_Q Q_N at the base's dp_N, in l/min
    case PhysicalDim::RatedFlow: return ratedFlow * kLitresPerMinutePerCubicMetrePerSecond;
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
    case PhysicalDim::Flow:
    case PhysicalDim::RatedFlow: return "l/min";
    case PhysicalDim::Time: return "s";
    case PhysicalDim::FeedbackGain:
    case PhysicalDim::None: return "-";
    }
    return "-";
}

// K2 = V_t / (2 A_p Z_max)
// K2 = V_t / ((1 + r) A_p Z_max): V_A0 = A_p Z_max K2, V_B0 = r V_A0 (1 + 1.0 = 2.0 exactly).
double totalVolumeFromK2(const PhysicalBase& base, double k2, double volumeRatio)
{
    return k2 * (1.0 + volumeRatio) * base.pistonArea * base.maxSpoolTravel;
}

double k2FromTotalVolume(const PhysicalBase& base, double totalVolume, double volumeRatio)
{
    return totalVolume / ((1.0 + volumeRatio) * base.pistonArea * base.maxSpoolTravel);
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
    into.k2 = k2FromTotalVolume(base, load.totalVolume, into.volume_ratio);
    // alpha = A_B / A_A = 1 - A_rod / A_A
    into.area_ratio = 1.0 - std::numbers::pi * load.rodDiameter * load.rodDiameter / (4.0 * base.pistonArea);
    into.leak_internal = load.leakInternal * s.pressure / s.qmax;
    into.leak_external = load.leakExternal * s.pressure / s.qmax;
    into.omega = load.omega * s.tc;
    // tau_v = 1 / (2 pi f_v) over T_c, w_v = 2 pi f_n T_c (a frequency not given keeps its parameter).
    if (load.valveBandwidth > 0)
        into.valve_time_constant = 1.0 / (2.0 * std::numbers::pi * load.valveBandwidth * s.tc);
    if (load.valveNaturalFrequency > 0)
        into.valve_frequency = 2.0 * std::numbers::pi * load.valveNaturalFrequency * s.tc;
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
    load.totalVolume = totalVolumeFromK2(base, p.k2, p.volume_ratio);
    // A_rod = A_A (1 - alpha) = pi d^2 / 4
    load.rodDiameter = std::sqrt(4.0 * base.pistonArea * (1.0 - p.area_ratio) / std::numbers::pi);
    load.leakInternal = p.leak_internal * s.qmax / s.pressure;
    load.leakExternal = p.leak_external * s.qmax / s.pressure;
    load.omega = p.omega / s.tc;
    load.valveBandwidth = 1.0 / (2.0 * std::numbers::pi * p.valve_time_constant * s.tc);
    load.valveNaturalFrequency = p.valve_frequency / (2.0 * std::numbers::pi * s.tc);
    return load;
}

namespace {

using B = PhysicalBase;
using L = PhysicalLoad;
using P = Parameters;
constexpr double kPi = std::numbers::pi;

// The bore diameter of the piston area: A_A = pi D^2 / 4.
double boreFromArea(double area) { return std::sqrt(4.0 * area / kPi); }
double areaFromBore(double bore) { return kPi * bore * bore / 4.0; }

// The physical section's keys: base constants (SI range), then the load, valve and leakage (their
// range is their parameter's, converted with the base). A load key has its parameter's name.
const std::vector<PhysicalKey>& keyTable()
{
    static const std::vector<PhysicalKey> keys = {
        {"discharge_coefficient", "C_d", "-", "Discharge coefficient of the valve ports", 0.1, 1.0,
         &B::dischargeCoefficient, 1.0, nullptr, nullptr},
        {"spool_diameter", "D", "m", "Spool diameter; the port width is W = pi D (give D or W, not both)", 1e-4, 0.1,
         &B::spoolDiameter, 1.0, nullptr, nullptr},
        {"port_width", "W", "m", "Port width W = pi D (full annulus), instead of spool_diameter", kPi * 1e-4,
         kPi * 0.1, &B::spoolDiameter, kPi, nullptr, nullptr},
        {"density", "rho", "kg/m^3", "Oil density", 500.0, 2000.0, &B::density, 1.0, nullptr, nullptr},
        {"bulk_modulus", "beta", "Pa", "Oil bulk modulus; sets K1 = beta / P_s", 1e7, 1e10, &B::bulkModulus, 1.0,
         nullptr, &P::k1},
        {"supply_pressure", "P_s", "Pa", "Supply pressure (gauge, against the return line)", 1e5, 1e8,
         &B::supplyPressure, 1.0, nullptr, nullptr},
        {"piston_area", "A_p", "m^2", "Piston area of the bore side A_A (both sides of a double-rod cylinder)", 1e-6,
         1.0, &B::pistonArea, 1.0, nullptr, nullptr},
        {"bore_diameter", "D_bore", "m", "Bore diameter, instead of piston_area: A_A = pi D_bore^2 / 4",
         boreFromArea(1e-6), boreFromArea(1.0), &B::pistonArea, 1.0, nullptr, nullptr, &boreFromArea, &areaFromBore},
        {"rod_diameter", "d_rod", "m", "Rod diameter of a single-rod cylinder (chamber 2): alpha = 1 - (d_rod / D_bore)^2",
         0, 0, nullptr, 1.0, &L::rodDiameter, &P::area_ratio},
        {"max_spool_travel", "Z_max", "m", "Spool travel at full command (the length scale; a datasheet's rated travel)",
         1e-5, 1e-2, &B::maxSpoolTravel, 1.0, nullptr, nullptr},
        {"rated_flow", "Q_N", "m^3/s",
         "Valve datasheet: rated flow at rated_pressure_drop and full travel; > 0 replaces C_d, D, rho in B_v "
         "(0: not given)", 0, 1.0, &B::ratedFlow, 1.0, nullptr, nullptr},
        {"rated_pressure_drop", "dp_N", "Pa", "Valve datasheet: rated total pressure drop of Q_N, both lands (dp_N / 2 each)",
         1e5, 1e8, &B::ratedPressureDrop, 1.0, nullptr, nullptr},
        {"total_volume", "V_t", "m^3",
         "Total oil volume of both chambers at mid-stroke; sets K2 = V_t / ((1 + volume_ratio) A_p Z_max)",
         0, 0, nullptr, 1.0, &L::totalVolume, &P::k2},
        {"mass", "M", "kg", "Mass of the load and piston", 0, 0, nullptr, 1.0, &L::mass, &P::mass},
        {"viscous", "B", "N s/m", "Viscous friction coefficient", 0, 0, nullptr, 1.0, &L::viscous, &P::viscous},
        {"spring", "K", "N/m", "Spring stiffness of the load", 0, 0, nullptr, 1.0, &L::spring, &P::spring},
        {"coulomb", "F_c", "N", "Coulomb (sliding) friction force", 0, 0, nullptr, 1.0, &L::coulombForce,
         &P::coulomb},
        {"stiction", "F_s", "N", "Static friction (stiction) force", 0, 0, nullptr, 1.0, &L::stictionForce,
         &P::stiction},
        {"underlap", "Y", "m", "Lap of the spool edges (> 0 underlap, < 0 overlap)", 0, 0, nullptr, 1.0,
         &L::underlap, &P::underlap},
        {"leak_internal", "C_i", "m^3/(s Pa)", "Laminar leakage coefficient across the piston", 0, 0, nullptr, 1.0,
         &L::leakInternal, &P::leak_internal},
        {"leak_external", "C_o", "m^3/(s Pa)", "Laminar leakage coefficient of each chamber to outside", 0, 0,
         nullptr, 1.0, &L::leakExternal, &P::leak_external},
        {"omega", "w", "rad/s", "Frequency of the sine input", 0, 0, nullptr, 1.0, &L::omega, &P::omega},
        {"valve_bandwidth", "f_v", "Hz",
         "Valve datasheet: bandwidth of the first-order spool lag (-3 dB), f_v = 1 / (2 pi tau_v)",
         0, 0, nullptr, 1.0, &L::valveBandwidth, &P::valve_time_constant},
        {"valve_natural_frequency", "f_n", "Hz",
         "Valve datasheet: natural frequency of the second-order spool lag, f_n = w_v / (2 pi)",
         0, 0, nullptr, 1.0, &L::valveNaturalFrequency, &P::valve_frequency},
    };
    return keys;
}

std::string siText(double value, std::string_view unit)
{
    return formatReadable(value) + (unit == "-" ? std::string() : " " + std::string(unit));
}

} // namespace

PhysicalRange physicalRange(const PhysicalKey& key, const PhysicalBase& base)
{
    if (key.isBase())
        return {key.minimum, key.maximum};
    // The SI values of the parameter's range ends (in order: the rod diameter falls as alpha grows).
    const ParamSpec& spec = specOf(key.parameter);
    Parameters lo, hi;
    lo.*key.parameter = spec.minimum;
    hi.*key.parameter = spec.maximum;
    const double a = toPhysical(base, lo).*key.load, b = toPhysical(base, hi).*key.load;
    return {std::min(a, b), std::max(a, b)};
}

std::span<const PhysicalKey> physicalKeys() { return keyTable(); }

const PhysicalKey* findPhysicalKey(std::string_view key)
{
    for (const PhysicalKey& k : keyTable())
        if (k.key == key)
            return &k;
    return nullptr;
}

double physicalValue(const PhysicalKey& key, const PhysicalBase& base, const Parameters& p)
{
    // beta = K1 P_s: the run's K1 is the truth
    if (key.parameter == &Parameters::k1)
        return p.k1 * base.supplyPressure;
    if (key.isBase())
        return key.valueOf(base.*key.base);
    return toPhysical(base, p).*key.load;
}

std::string applyPhysical(std::span<const PhysicalValue> values, PhysicalBase& base, Parameters& p)
{
    // The base constants first: they fix the scales every load quantity converts with.
    PhysicalBase next = base;
    bool bulkModulusGiven = false;
    for (const PhysicalValue& v : values) {
        const PhysicalKey& key = *v.key;
        if (!key.isBase())
            continue;
        if (!std::isfinite(v.value) || v.value < key.minimum || v.value > key.maximum)
            return std::string(key.key) + " must be in [" + formatReadable(key.minimum) + ", " +
                   formatReadable(key.maximum) + "] (" + std::string(key.unit) + "), got " + formatNumber(v.value);
        next.*key.base = key.memberOf(v.value);
        bulkModulusGiven = bulkModulusGiven || key.parameter == &Parameters::k1;
    }
    Parameters q = p;
    if (bulkModulusGiven)
        q.k1 = computeScales(next).k1;

    // The load, valve and leakage: one conversion, each into its own parameter.
    PhysicalLoad load;
    for (const PhysicalValue& v : values)
        if (!v.key->isBase())
            load.*v.key->load = v.value;
    const Parameters converted = toNondimensional(next, load, q);
    for (const PhysicalValue& v : values) {
        const PhysicalKey& key = *v.key;
        if (key.isBase())
            continue;
        const ParamSpec& spec = specOf(key.parameter);
        const double x = converted.*key.parameter;
        if (!std::isfinite(v.value) || !std::isfinite(x) || x < spec.minimum || x > spec.maximum) {
            const PhysicalRange range = physicalRange(key, next);
            return std::string(key.key) + " = " + siText(v.value, key.unit) + " is " + std::string(spec.symbol) +
                   " = " + formatReadable(x) + " nondimensional; with this base it must be in [" +
                   formatReadable(range.minimum) + ", " + formatReadable(range.maximum) + "] (" +
                   std::string(key.unit) + ")";
        }
        q.*key.parameter = x;
    }
    if (const ParamSpec& k1 = specOf(&Parameters::k1); q.k1 < k1.minimum || q.k1 > k1.maximum)
        return "bulk_modulus / supply_pressure = K1 = " + formatReadable(q.k1) + " must be in [" +
               formatNumber(k1.minimum) + ", " + formatNumber(k1.maximum) + "]";
    next.bulkModulus = q.k1 * next.supplyPressure;
    base = next;
    p = q;
    return {};
}

Parameters rebase(const PhysicalBase& from, const PhysicalBase& to, const Parameters& p)
{
    // beta = K1 P_s and the SI load stay; K1 = beta / P_s on the new base
    Parameters q = toNondimensional(to, toPhysical(from, p), p);
    q.k1 = p.k1 * from.supplyPressure / to.supplyPressure;
    // The rod in SI stays: alpha changes only with the bore (kept exactly on the same bore).
    if (to.pistonArea == from.pistonArea)
        q.area_ratio = p.area_ratio;
    return q;
}

std::string setPhysical(const PhysicalKey& key, double value, PhysicalBase& base, Parameters& p)
{
    const PhysicalValue given[] = {{&key, value}};
    PhysicalBase to = base;
    Parameters q = p;
    if (std::string error = applyPhysical(given, to, q); !error.empty())
        return error;
    // A scale constant: the same servo (SI load, beta, V_t) on the new base.
    if (key.isBase() && !key.parameter)
        q = rebase(base, to, p);
    if (const std::vector<std::string> problems = validate(q); !problems.empty())
        return std::string(key.key) + " = " + siText(value, key.unit) + ": " + problems.front();
    to.bulkModulus = q.k1 * to.supplyPressure;
    base = to;
    p = q;
    return {};
}

std::string setPhysicalAll(std::span<const PhysicalValue> values, PhysicalBase& base, Parameters& p,
                           const PhysicalKey** failedKey)
{
    PhysicalBase to = base;
    Parameters q = p;
    for (const PhysicalValue& v : values) {
        const PhysicalValue one[] = {v};
        PhysicalBase next = to;
        Parameters r = q;
        if (std::string error = applyPhysical(one, next, r); !error.empty()) {
            if (failedKey)
                *failedKey = v.key;
            return error;
        }
        if (v.key->isBase() && !v.key->parameter)
            r = rebase(to, next, q);
        next.bulkModulus = r.k1 * next.supplyPressure;
        to = next;
        q = r;
    }
    if (failedKey)
        *failedKey = nullptr;
    if (q.stiction < q.coulomb) {
        const PhysicalLoad load = toPhysical(to, q);
        return "stiction = " + siText(load.stictionForce, "N") + " is below coulomb = " +
               siText(load.coulombForce, "N") + " once every key is set: the static friction force cannot be below the "
               "sliding one (raise stiction or lower coulomb)";
    }
    if (const std::vector<std::string> problems = validate(q); !problems.empty())
        return "once every key is set: " + problems.front();
    base = to;
    p = q;
    return {};
}

double hydraulicNaturalFrequency(const PhysicalBase& base, const Parameters& p)
{
    return ServoModel(p).hydraulicNaturalFrequency(p.y_initial) / computeScales(base).tc;
}

} // namespace hs
