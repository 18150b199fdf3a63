// Physical units <-> the nondimensional groups of docs/model.md section 5.
//
//   B_v = C_d W sqrt(2/rho),  W = pi D;  or from a datasheet: B_v = Q_N / (Z_max sqrt(dp_N / 2))
//   T_c = sqrt(2) A_p / (B_v sqrt(P_s)),  Q_max = B_v Z_max sqrt(P_s/2)
//   M_bar = M Z_max / (P_s A_p T_c^2),  B_bar = B Z_max / (P_s A_p T_c),  K_bar = K Z_max / (P_s A_p)
//   f = F / (P_s A_p),  Y_bar = Y / Z_max,  C_bar = C P_s / Q_max,  w_bar = w T_c
//   K1 = beta / P_s,  K2 = V_t / (2 A_p Z_max)
//   A_p = A_A = pi D_bore^2 / 4 (the bore side),  alpha = A_B / A_A = 1 - (d_rod / D_bore)^2
//
// The physical section of a scenario (scenario.hpp) is the table physicalKeys(): the base
// constants that fix the scales and the load, valve and leakage in SI, each with the
// nondimensional parameter it sets. applyPhysical() is its one conversion. The units of every
// dimension (SI scale, SI unit, display unit and scale) are one table in units.cpp.
//
// Defaults: paper Table 1 (C_d = 0.61, D = 5 mm, rho = 870 kg/m^3, beta = 6.67e8 Pa, P_s = 70 bar)
// and, for what the paper leaves out, A_p = 10 cm^2 and Z_max = 0.5 mm, which give
// Q_max = 25.8 l/min and T_c = 1.16 ms.
#pragma once

#include "parameters.hpp"

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace hs {

// The physical constants that fix the scales (SI units).
struct PhysicalBase {
    double dischargeCoefficient = 0.61; // C_d
    double spoolDiameter = 5e-3;        // D [m], W = pi D
    double density = 870.0;             // rho [kg/m^3]
    double supplyPressure = 70e5;       // P_s [Pa]
    double pistonArea = 10e-4;          // A_p [m^2]
    double maxSpoolTravel = 0.5e-3;     // Z_max [m]
    double bulkModulus = 6.67e8;        // beta [Pa]; K1 in Parameters takes precedence in a run
    // The valve by its datasheet (docs/model.md section 13.5): rated flow Q_N [m^3/s] at the rated
    // total pressure drop dp_N [Pa] (both lands, dp_N / 2 each) with the spool at its rated travel
    // Z_max. Q_N = 0: not given, the orifice coefficient is C_d pi D sqrt(2 / rho).
    double ratedFlow = 0.0;          // Q_N [m^3/s]
    double ratedPressureDrop = 70e5; // dp_N [Pa], used only with Q_N > 0

    bool operator==(const PhysicalBase&) const = default;
};

// Derived scales (SI).
struct Scales {
    double bv;        // B_v [m^2 / (s sqrt(Pa))]: the orifice coefficient per metre of opening,
                      // Q = B_v x sqrt(dp) through one land (C_d W sqrt(2/rho), or from Q_N)
    double tc;        // T_c [s]
    double qmax;      // Q_max [m^3/s]
    double force;     // P_s A_p [N]
    double pressure;  // P_s [Pa]
    double length;    // Z_max [m]
    double velocity;  // Z_max / T_c [m/s]
    double k1;        // beta / P_s
    double ratedFlow; // the base's rated flow [m^3/s]: Q_N, or B_v Z_max sqrt(dp_N / 2) when Q_N
                      // is not given (flow_gain k_Q in physical units is k_Q times this)

    // Multiply a nondimensional value of this dimension by factor(dim) to get the display
    // physical value in physicalUnit(dim) (mm, bar, N, kg, rad/s, l/min/bar, ...).
    double factor(PhysicalDim dim) const;
    // A nondimensional value of this dimension in SI (siUnit(dim)) and back.
    double toSi(PhysicalDim dim, double value) const;
    double fromSi(PhysicalDim dim, double si) const;
};

Scales computeScales(const PhysicalBase& base);
// The display unit of a dimension (factor()'s) and its SI unit (toSi()'s): "mm" and "m".
std::string_view physicalUnit(PhysicalDim dim);
std::string_view siUnit(PhysicalDim dim);

// The volume V_t [m^3] that a K2 means for this base, and back.
// V_t = V_A0 + V_B0 = (1 + r) A_p Z_max K2 with r = volume_ratio (2 A_p Z_max K2 for equal chambers).
double totalVolumeFromK2(const PhysicalBase& base, double k2, double volumeRatio = 1.0);
double k2FromTotalVolume(const PhysicalBase& base, double totalVolume, double volumeRatio = 1.0);

// A load and valve given in physical units (SI), converted to the nondimensional Parameters: the
// value of each load key of physicalKeys() (those that set a parameter), under the parameter it
// sets: load[&Parameters::mass] in kg, load[&Parameters::area_ratio] the rod diameter in m (0: a
// double-rod cylinder), load[&Parameters::valve_time_constant] the bandwidth f_v in Hz (0: not
// given, the parameter stays).
class PhysicalLoad {
public:
    double& operator[](double Parameters::*parameter) { return m_values[indexOf(parameter)]; }
    double operator[](double Parameters::*parameter) const { return m_values[indexOf(parameter)]; }

private:
    static std::size_t indexOf(double Parameters::*parameter);
    std::array<double, kParameterCount> m_values{};
};

Parameters toNondimensional(const PhysicalBase& base, const PhysicalLoad& load, Parameters into = {});
PhysicalLoad toPhysical(const PhysicalBase& base, const Parameters& p);

// The keys of a scenario's physical section, in SI units: a base constant (it fixes the scales) or
// a load, valve or leakage quantity (it sets one nondimensional parameter). The base constants and
// the load quantities of their own conversion are declared in units.cpp; every parameter row with
// an SiKey (parameters.hpp) is a load key under the parameter's name, converted through its
// dimension. The port width W = pi D is a second way to give the spool diameter; the bulk modulus
// sets K1.
struct PhysicalKey {
    std::string_view key;    // "supply_pressure"
    std::string_view symbol; // "P_s"
    std::string_view unit;   // SI: "Pa"
    std::string_view description;
    double minimum = 0;                      // SI range of a base constant (a load quantity: the range of its
    double maximum = 0;                      // parameter, converted with the base)
    double PhysicalBase::*base = nullptr;    // a base constant's member (null for a load quantity)
    double perMember = 1.0;                  // value = perMember * member (W = pi D)
    double Parameters::*parameter = nullptr; // the parameter the key sets (null: the scales only)
    // A base constant given through a nonlinear function of its member (the bore diameter of the
    // piston area): value = fromMember(member), member = toMember(value); null: perMember.
    double (*fromMember)(double) = nullptr;
    double (*toMember)(double) = nullptr;
    // A load quantity that is not its parameter times its dimension's scale (the rod diameter, the
    // volume, a frequency in Hz): the SI value of p, and the parameter of an SI value (into: the
    // parameters it joins). Null: Scales::toSi and fromSi of the parameter's dimension.
    double (*siOf)(const PhysicalBase& base, const Scales& scales, const Parameters& p) = nullptr;
    double (*parameterOf)(double si, const PhysicalBase& base, const Scales& scales, const Parameters& into) = nullptr;

    bool isBase() const { return base != nullptr; }
    double valueOf(double member) const { return fromMember ? fromMember(member) : perMember * member; }
    double memberOf(double value) const { return toMember ? toMember(value) : value / perMember; }
};
std::span<const PhysicalKey> physicalKeys();
const PhysicalKey* findPhysicalKey(std::string_view key);

// A key's value (SI) as the base and the parameters give it (a load quantity through toPhysical,
// beta as K1 P_s).
double physicalValue(const PhysicalKey& key, const PhysicalBase& base, const Parameters& p);

// The SI range of a key: a base constant's own, a load quantity's parameter range at this base.
struct PhysicalRange {
    double minimum = 0;
    double maximum = 0;
};
PhysicalRange physicalRange(const PhysicalKey& key, const PhysicalBase& base);

// Values of physical keys applied at once: the base constants set first (they fix the scales),
// then each load quantity converted through toNondimensional into its parameter and beta into
// K1 = beta / P_s; the other parameters stay. Empty on success, else the message naming the key,
// the value in SI and the range (a load quantity's range in SI for this base). The base's
// bulkModulus ends as K1 P_s.
struct PhysicalValue {
    const PhysicalKey* key = nullptr;
    double value = 0;
};
std::string applyPhysical(std::span<const PhysicalValue> values, PhysicalBase& base, Parameters& p);

// The same servo on another base: the load, valve and leakage in SI, beta and V_t stay, their
// nondimensional groups follow the new scales (a base edit in the GUI, --set-physical of a base key).
Parameters rebase(const PhysicalBase& from, const PhysicalBase& to, const Parameters& p);

// One physical value set as an edit (the GUI's base group, --set-physical): a base constant moves
// the servo to the new base (rebase), beta sets K1, a load quantity its parameter. Empty on
// success, else applyPhysical's message; nothing changes then.
std::string setPhysical(const PhysicalKey& key, double value, PhysicalBase& base, Parameters& p);

// Several physical values set as edits in their order (--set-physical ...), each as setPhysical
// but the rules across parameters (stiction >= coulomb, ...) checked once, after all of them, so
// that the order of the keys does not matter; the messages give the values in SI. `failedKey`:
// the key whose own range refused it (null when the whole set was refused). Nothing changes on
// an error.
std::string setPhysicalAll(std::span<const PhysicalValue> values, PhysicalBase& base, Parameters& p,
                           const PhysicalKey** failedKey = nullptr);

// The hydraulic natural frequency [rad/s] at y_initial: w_h / T_c with
// w_h = sqrt((K1 / M)(1/(K2 + y) + 1/(K2 - y))) (servo_model.hpp), i.e. sqrt(4 beta A_p^2 / (V_t M))
// at mid-stroke.
double hydraulicNaturalFrequency(const PhysicalBase& base, const Parameters& p);

} // namespace hs
