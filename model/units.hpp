// Physical units <-> the nondimensional groups of MODEL.md section 5.
//
//   B_v = C_d W sqrt(2/rho),  W = pi D
//   T_c = sqrt(2) A_p / (B_v sqrt(P_s)),  Q_max = B_v Z_max sqrt(P_s/2)
//   M_bar = M Z_max / (P_s A_p T_c^2),  B_bar = B Z_max / (P_s A_p T_c),  K_bar = K Z_max / (P_s A_p)
//   f = F / (P_s A_p),  Y_bar = Y / Z_max,  C_bar = C P_s / Q_max,  w_bar = w T_c
//   K1 = beta / P_s,  K2 = V_t / (2 A_p Z_max)
//
// Defaults: paper Table 1 (C_d = 0.61, D = 5 mm, rho = 870 kg/m^3, beta = 6.67e8 Pa, P_s = 70 bar)
// and, for what the paper leaves out, A_p = 10 cm^2 and Z_max = 0.5 mm, which give
// Q_max = 25.8 l/min and T_c = 1.16 ms.
#pragma once

#include "parameters.hpp"

namespace hs {

// The physical constants that fix the scales (SI units).
struct PhysicalBase {
    double dischargeCoefficient = 0.61;     // C_d
    double spoolDiameter = 5e-3;            // D [m], W = pi D
    double density = 870.0;                 // rho [kg/m^3]
    double supplyPressure = 70e5;           // P_s [Pa]
    double pistonArea = 10e-4;              // A_p [m^2]
    double maxSpoolTravel = 0.5e-3;         // Z_max [m]
    double bulkModulus = 6.67e8;            // beta [Pa]; K1 in Parameters takes precedence in a run
};

// Derived scales (SI).
struct Scales {
    double bv;        // B_v [m^2 / (s sqrt(Pa))] per metre of port width times sqrt(2/rho)
    double tc;        // T_c [s]
    double qmax;      // Q_max [m^3/s]
    double force;     // P_s A_p [N]
    double pressure;  // P_s [Pa]
    double length;    // Z_max [m]
    double velocity;  // Z_max / T_c [m/s]
    double k1;        // beta / P_s

    // Multiply a nondimensional value of this dimension by factor(dim) to get the display
    // physical value in physicalUnit(dim) (mm, bar, N, kg, rad/s, l/min/bar, ...).
    double factor(PhysicalDim dim) const;
};

Scales computeScales(const PhysicalBase& base);
std::string_view physicalUnit(PhysicalDim dim);

// The volume V_t [m^3] that a K2 means for this base, and back.
double totalVolumeFromK2(const PhysicalBase& base, double k2);
double k2FromTotalVolume(const PhysicalBase& base, double totalVolume);

// A load and valve given in physical units (SI), converted to the nondimensional Parameters.
struct PhysicalLoad {
    double mass = 0;             // M [kg]
    double viscous = 0;          // B [N s/m]
    double spring = 0;           // K [N/m]
    double coulombForce = 0;     // F_c [N]
    double stictionForce = 0;    // F_s [N]
    double underlap = 0;         // Y [m]
    double totalVolume = 0;      // V_t [m^3]
    double leakInternal = 0;     // C_i [m^3/(s Pa)]
    double leakExternal = 0;     // C_o [m^3/(s Pa)]
    double omega = 0;            // w [rad/s]
};

Parameters toNondimensional(const PhysicalBase& base, const PhysicalLoad& load, Parameters into = {});
PhysicalLoad toPhysical(const PhysicalBase& base, const Parameters& p);

} // namespace hs
