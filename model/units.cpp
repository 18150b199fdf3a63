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

// A nondimensional 1 of a dimension in SI: numerator / denominator, kept apart so that a value
// converts as x Q_max / P_s and x / T_c (not through a rounded quotient).
struct SiScale {
    double numerator = 1.0;
    double denominator = 1.0;
};

// SI -> display unit
double same(double si)
{
    return si;
}
double millimetres(double si)
{
    return si * kMillimetresPerMetre;
}
double bar(double si)
{
    return si / kPascalPerBar;
}
double perBar(double si)
{
    return si * kPascalPerBar;
}
double litresPerMinute(double si)
{
    return si * kLitresPerMinutePerCubicMetrePerSecond;
}
double litresPerMinutePerBar(double si)
{
    return si * kLitresPerMinutePerCubicMetrePerSecond * kPascalPerBar;
}

// The units of each dimension, declared once, in the order of PhysicalDim: its SI scale at a base
// (docs/model.md section 5), its SI unit, and the unit it is shown in with the scale from SI.
struct DimensionUnits {
    PhysicalDim dim;
    std::string_view siUnit;
    std::string_view displayUnit;
    SiScale (*siScale)(const Scales&);
    double (*display)(double si);
};

using D = PhysicalDim;
constexpr DimensionUnits kDimensions[] = {
    {D::None, "-", "-", [](const Scales&) { return SiScale{}; }, same},
    // M = M_bar P_s A_p T_c^2 / Z_max
    {D::Mass, "kg", "kg", [](const Scales& s) { return SiScale{s.force * s.tc * s.tc / s.length}; }, same},
    // B = B_bar P_s A_p T_c / Z_max
    {D::Viscous, "N s/m", "N s/m", [](const Scales& s) { return SiScale{s.force * s.tc / s.length}; }, same},
    // K = K_bar P_s A_p / Z_max
    {D::Spring, "N/m", "N/m", [](const Scales& s) { return SiScale{s.force / s.length}; }, same},
    // F = f P_s A_p
    {D::Force, "N", "N", [](const Scales& s) { return SiScale{s.force}; }, same},
    // lengths in units of Z_max, shown in mm
    {D::SpoolLength, "m", "mm", [](const Scales& s) { return SiScale{s.length}; }, millimetres},
    {D::Displacement, "m", "mm", [](const Scales& s) { return SiScale{s.length}; }, millimetres},
    // w = w_bar / T_c
    {D::Frequency, "rad/s", "rad/s",
     [](const Scales& s) {
         return SiScale{1.0, s.tc};
     },
     same},
    // C = C_bar Q_max / P_s, shown in (l/min)/bar
    {D::Leakage, "m^3/(s Pa)", "(l/min)/bar",
     [](const Scales& s) {
         return SiScale{s.qmax, s.pressure};
     },
     litresPerMinutePerBar},
    // p = p_bar P_s, shown in bar
    {D::Pressure, "Pa", "bar", [](const Scales& s) { return SiScale{s.pressure}; }, bar},
    // spool per piston travel, both in Z_max: the same number
    {D::FeedbackGain, "-", "-", [](const Scales&) { return SiScale{}; }, same},
    // seal friction: f = c (p1 + p2) is F = c A_p (p_A + p_B), so C = c P_s A_p / P_s, shown in N/bar
    {D::SealFriction, "N/Pa", "N/bar",
     [](const Scales& s) {
         return SiScale{s.force, s.pressure};
     },
     perBar},
    // v = v_bar Z_max / T_c, shown in mm/s
    {D::Velocity, "m/s", "mm/s", [](const Scales& s) { return SiScale{s.velocity}; }, millimetres},
    // Q = Q_bar Q_max, shown in l/min
    {D::Flow, "m^3/s", "l/min", [](const Scales& s) { return SiScale{s.qmax}; }, litresPerMinute},
    // t = t_bar T_c
    {D::Time, "s", "s", [](const Scales& s) { return SiScale{s.tc}; }, same},
    // the valve's rated flow k_Q Q_N at the base's dp_N, shown in l/min
    {D::RatedFlow, "m^3/s", "l/min", [](const Scales& s) { return SiScale{s.ratedFlow}; }, litresPerMinute},
};

constexpr bool inEnumOrder()
{
    for (std::size_t i = 0; i < std::size(kDimensions); ++i)
        if (static_cast<std::size_t>(kDimensions[i].dim) != i)
            return false;
    return std::size(kDimensions) == static_cast<std::size_t>(D::RatedFlow) + 1;
}
static_assert(inEnumOrder(), "kDimensions: one row per PhysicalDim, in its order");

const DimensionUnits& unitsOf(PhysicalDim dim)
{
    return kDimensions[static_cast<std::size_t>(dim)];
}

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
    s.ratedFlow =
        base.ratedFlow > 0 ? base.ratedFlow : bv * base.maxSpoolTravel * std::sqrt(base.ratedPressureDrop / 2.0);
    return s;
}

double Scales::factor(PhysicalDim dim) const
{
    const DimensionUnits& u = unitsOf(dim);
    const SiScale k = u.siScale(*this);
    return u.display(k.numerator / k.denominator);
}

double Scales::toSi(PhysicalDim dim, double value) const
{
    const SiScale k = unitsOf(dim).siScale(*this);
    return value * k.numerator / k.denominator;
}

double Scales::fromSi(PhysicalDim dim, double si) const
{
    const SiScale k = unitsOf(dim).siScale(*this);
    return si * k.denominator / k.numerator;
}

std::string_view physicalUnit(PhysicalDim dim)
{
    return unitsOf(dim).displayUnit;
}
std::string_view siUnit(PhysicalDim dim)
{
    return unitsOf(dim).siUnit;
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

std::size_t PhysicalLoad::indexOf(double Parameters::*parameter)
{
    return static_cast<std::size_t>(&specOf(parameter) - parameterTable().data());
}

namespace {

// The SI value of a load key for the parameters p, and the parameter of an SI value.
double siOfKey(const PhysicalKey& key, const PhysicalBase& base, const Scales& s, const Parameters& p)
{
    return key.siOf ? key.siOf(base, s, p) : s.toSi(specOf(key.parameter).dim, p.*key.parameter);
}

double parameterOfKey(const PhysicalKey& key, double si, const PhysicalBase& base, const Scales& s,
                      const Parameters& into)
{
    return key.parameterOf ? key.parameterOf(si, base, s, into) : s.fromSi(specOf(key.parameter).dim, si);
}

bool isLoadKey(const PhysicalKey& key)
{
    return !key.isBase() && key.parameter;
}

} // namespace

// Physical load -> nondimensional groups. K1 is left as it is in `into`: the run's K1 is a
// parameter of its own (set it from computeScales(base).k1 to follow the base's bulk modulus).
Parameters toNondimensional(const PhysicalBase& base, const PhysicalLoad& load, Parameters into)
{
    const Scales s = computeScales(base);
    for (const PhysicalKey& key : physicalKeys())
        if (isLoadKey(key))
            into.*key.parameter = parameterOfKey(key, load[key.parameter], base, s, into);
    return into;
}

// Nondimensional groups -> physical load (SI), the inverse of toNondimensional.
PhysicalLoad toPhysical(const PhysicalBase& base, const Parameters& p)
{
    const Scales s = computeScales(base);
    PhysicalLoad load;
    for (const PhysicalKey& key : physicalKeys())
        if (isLoadKey(key))
            load[key.parameter] = siOfKey(key, base, s, p);
    return load;
}

namespace {

using B = PhysicalBase;
using P = Parameters;
constexpr double kPi = std::numbers::pi;

// The bore diameter of the piston area: A_A = pi D^2 / 4.
double boreFromArea(double area)
{
    return std::sqrt(4.0 * area / kPi);
}
double areaFromBore(double bore)
{
    return kPi * bore * bore / 4.0;
}

// The load quantities of their own conversion. A_rod = A_A (1 - alpha) = pi d^2 / 4.
double rodDiameterOf(const B& base, const Scales&, const P& p)
{
    return std::sqrt(4.0 * base.pistonArea * (1.0 - p.area_ratio) / kPi);
}
double areaRatioOf(double rod, const B& base, const Scales&, const P&)
{
    return 1.0 - kPi * rod * rod / (4.0 * base.pistonArea);
}
double totalVolumeOf(const B& base, const Scales&, const P& p)
{
    return totalVolumeFromK2(base, p.k2, p.volume_ratio);
}
double k2Of(double volume, const B& base, const Scales&, const P& into)
{
    return k2FromTotalVolume(base, volume, into.volume_ratio);
}
// tau_v = 1 / (2 pi f_v) over T_c, w_v = 2 pi f_n T_c (a frequency not given keeps its parameter).
double bandwidthOf(const B&, const Scales& s, const P& p)
{
    return 1.0 / (2.0 * kPi * p.valve_time_constant * s.tc);
}
double timeConstantOf(double bandwidth, const B&, const Scales& s, const P& into)
{
    return bandwidth > 0 ? 1.0 / (2.0 * kPi * bandwidth * s.tc) : into.valve_time_constant;
}
double naturalFrequencyOf(const B&, const Scales& s, const P& p)
{
    return p.valve_frequency / (2.0 * kPi * s.tc);
}
double valveFrequencyOf(double natural, const B&, const Scales& s, const P& into)
{
    return natural > 0 ? 2.0 * kPi * natural * s.tc : into.valve_frequency;
}

// A base constant: its SI range and member (value = perMember * member).
PhysicalKey baseKey(std::string_view key, std::string_view symbol, std::string_view unit, std::string_view description,
                    double minimum, double maximum, double B::*member, double perMember = 1.0,
                    double P::*parameter = nullptr)
{
    return {key, symbol, unit, description, minimum, maximum, member, perMember, parameter};
}

// A load quantity of its own conversion (its range is its parameter's, converted with the base).
PhysicalKey ownKey(std::string_view key, std::string_view symbol, std::string_view unit, std::string_view description,
                   double P::*parameter, decltype(PhysicalKey::siOf) siOf,
                   decltype(PhysicalKey::parameterOf) parameterOf)
{
    PhysicalKey k{key, symbol, unit, description};
    k.parameter = parameter;
    k.siOf = siOf;
    k.parameterOf = parameterOf;
    return k;
}

// The physical section's keys: base constants (SI range), then the load, valve and leakage (their
// range is their parameter's, converted with the base): the volume, each parameter row with an
// SiKey under its own name (in table order), the valve's frequencies.
std::vector<PhysicalKey> makeKeys()
{
    std::vector<PhysicalKey> keys = {
        baseKey("discharge_coefficient", "C_d", "-", "Discharge coefficient of the valve ports", 0.1, 1.0,
                &B::dischargeCoefficient),
        baseKey("spool_diameter", "D", "m", "Spool diameter; the port width is W = pi D (give D or W, not both)", 1e-4,
                0.1, &B::spoolDiameter),
        baseKey("port_width", "W", "m", "Port width W = pi D (full annulus), instead of spool_diameter", kPi * 1e-4,
                kPi * 0.1, &B::spoolDiameter, kPi),
        baseKey("density", "rho", "kg/m^3", "Oil density", 500.0, 2000.0, &B::density),
        baseKey("bulk_modulus", "beta", "Pa", "Oil bulk modulus; sets K1 = beta / P_s", 1e7, 1e10, &B::bulkModulus, 1.0,
                &P::k1),
        baseKey("supply_pressure", "P_s", "Pa", "Supply pressure (gauge, against the return line)", 1e5, 1e8,
                &B::supplyPressure),
        baseKey("piston_area", "A_p", "m^2", "Piston area of the bore side A_A (both sides of a double-rod cylinder)",
                1e-6, 1.0, &B::pistonArea),
        {"bore_diameter", "D_bore", "m", "Bore diameter, instead of piston_area: A_A = pi D_bore^2 / 4",
         boreFromArea(1e-6), boreFromArea(1.0), &B::pistonArea, 1.0, nullptr, &boreFromArea, &areaFromBore},
        ownKey("rod_diameter", "d_rod", "m",
               "Rod diameter of a single-rod cylinder (chamber 2): alpha = 1 - (d_rod / D_bore)^2", &P::area_ratio,
               &rodDiameterOf, &areaRatioOf),
        baseKey("max_spool_travel", "Z_max", "m",
                "Spool travel at full command (the length scale; a datasheet's rated travel)", 1e-5, 1e-2,
                &B::maxSpoolTravel),
        baseKey("rated_flow", "Q_N", "m^3/s",
                "Valve datasheet: rated flow at rated_pressure_drop and full travel; > 0 replaces C_d, D, rho in B_v "
                "(0: not given)",
                0, 1.0, &B::ratedFlow),
        baseKey("rated_pressure_drop", "dp_N", "Pa",
                "Valve datasheet: rated total pressure drop of Q_N, both lands (dp_N / 2 each)", 1e5, 1e8,
                &B::ratedPressureDrop),
        ownKey("total_volume", "V_t", "m^3",
               "Total oil volume of both chambers at mid-stroke; sets K2 = V_t / ((1 + volume_ratio) A_p Z_max)",
               &P::k2, &totalVolumeOf, &k2Of),
    };
    for (const ParamSpec& spec : parameterTable())
        if (spec.hasPhysicalKey()) {
            PhysicalKey k{spec.key, spec.siSymbol, siUnit(spec.dim), spec.siDescription};
            k.parameter = spec.member;
            keys.push_back(k);
        }
    keys.push_back(ownKey("valve_bandwidth", "f_v", "Hz",
                          "Valve datasheet: bandwidth of the first-order spool lag (-3 dB), f_v = 1 / (2 pi tau_v)",
                          &P::valve_time_constant, &bandwidthOf, &timeConstantOf));
    keys.push_back(ownKey("valve_natural_frequency", "f_n", "Hz",
                          "Valve datasheet: natural frequency of the second-order spool lag, f_n = w_v / (2 pi)",
                          &P::valve_frequency, &naturalFrequencyOf, &valveFrequencyOf));
    return keys;
}

const std::vector<PhysicalKey>& keyTable()
{
    static const std::vector<PhysicalKey> keys = makeKeys();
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
    const Scales s = computeScales(base);
    const double a = siOfKey(key, base, s, lo), b = siOfKey(key, base, s, hi);
    return {std::min(a, b), std::max(a, b)};
}

std::span<const PhysicalKey> physicalKeys()
{
    return keyTable();
}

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
    return siOfKey(key, base, computeScales(base), p);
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
            load[v.key->parameter] = v.value;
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
    if (!frictionOrdered(q)) {
        const PhysicalLoad load = toPhysical(to, q);
        return "stiction = " + siText(load[&Parameters::stiction], "N") +
               " is below coulomb = " + siText(load[&Parameters::coulomb], "N") +
               " once every key is set: the static friction force cannot be below the sliding one (raise stiction or "
               "lower coulomb)";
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
