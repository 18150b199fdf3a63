// The one table of model parameters.
//
// Every parameter of the nondimensional model (MODEL.md sections 1-5) is declared once, in
// parameterTable(): key, symbol, unit, default, range, slider scale, group, description, the
// physical dimension used for the unit switch, and the member of Parameters it binds to. The CLI
// (--set, --list-params), the scenario reader and writer, the CSV metadata, the GUI panel and the
// tests all loop over this table; nothing else spells a parameter name.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

enum class InputKind { Sine = 0, Step = 1 };

// Every model parameter, nondimensional as in MODEL.md. Defaults: the stick-slip regime at the
// end of MODEL.md (sine, A = 1, w = 0.2, M = 0.5, f_c = f_s = 0.18, K1 = 95.3, K2 = 200).
struct Parameters {
    // load
    double mass = 0.5;          // M
    double viscous = 0.0;       // B
    double spring = 0.0;        // K
    double coulomb = 0.18;      // f_c
    double stiction = 0.18;     // f_s
    // valve and cylinder
    double underlap = 0.0;      // Y (> 0 underlap, < 0 overlap)
    double k1 = 95.3;           // K1 = beta / P_s
    double k2 = 200.0;          // K2 = V_t / (2 A_p Z_max)
    double stroke = 0.9;        // end stop y_stop as a fraction of K2
    double leak_internal = 0.0; // C_i
    double leak_external = 0.0; // C_o
    // input
    InputKind input = InputKind::Sine;
    double amplitude = 1.0;     // A
    double omega = 0.2;         // w
    double step = 20.0;         // r
    double feedback_gain = 1.0; // K_R
    double dither_amplitude = 0.0; // A_d
    double dither_omega = 5.0;     // w_d
    // initial state
    double p1_initial = 0.5;
    double p2_initial = 0.5;
    double y_initial = 0.0;     // y(0), nondimensional (Z_max)
    // integrator tolerances
    double rtol = 1e-8;
    double atol = 1e-10;

    bool operator==(const Parameters&) const = default;
};

enum class SliderScale { Linear, Log };

// What a parameter measures physically, so that one conversion table (units.hpp) serves every
// parameter in the physical-unit view.
enum class PhysicalDim {
    None,        // stays nondimensional (K1, K2, stroke fraction, tolerances, input kind)
    Mass,        // kg
    Viscous,     // N s/m
    Spring,      // N/m
    Force,       // N
    SpoolLength, // mm of spool travel (lap, amplitude, step target in spool units)
    Displacement,// mm of piston travel
    Frequency,   // rad/s
    Leakage,     // (l/min)/bar
    Pressure,    // bar
    FeedbackGain,// spool mm per piston mm (nondimensional, same value)
    Velocity,    // mm/s (output signals)
    Flow,        // l/min (output signals)
    Time         // s (output signals)
};

struct ParamSpec {
    std::string_view key;
    std::string_view symbol;
    std::string_view unit;        // nondimensional unit text ("-" for pure numbers)
    std::string_view group;       // "Load", "Friction", "Valve", "Cylinder", "Input", "Initial state", "Solver"
    std::string_view description;
    double defaultValue;
    double minimum;
    double maximum;
    SliderScale scale;
    PhysicalDim dim;
    double Parameters::*member;   // null for the input kind
    std::vector<std::string_view> choices; // non-empty for a choice parameter (input)

    bool isChoice() const { return !choices.empty(); }
};

// The table, in display order.
std::span<const ParamSpec> parameterTable();
const ParamSpec* findParameter(std::string_view key);

// Read and write a parameter through the table. A choice parameter reads as its index.
double getValue(const Parameters& p, const ParamSpec& spec);
void setValue(Parameters& p, const ParamSpec& spec, double value);

// Text form of a value ("sine", "0.18") and back. parseValue accepts a number, or for a choice
// parameter one of its choices; it returns an error message naming key, value and range.
std::string formatValue(const Parameters& p, const ParamSpec& spec);
struct ParseResult {
    double value = 0.0;
    std::string error; // empty on success
};
ParseResult parseValue(const ParamSpec& spec, std::string_view text);

// Range check of one value: empty string when valid, otherwise a message naming the key, the bad
// value and the allowed range with its unit.
std::string checkRange(const ParamSpec& spec, double value);

// Whole-set validation: every range, finiteness, stiction >= coulomb, |y_initial| inside the
// stroke, p_initial >= 0. Returns all problems, one message each (empty when valid).
std::vector<std::string> validate(const Parameters& p);

// Set key=value from text (the CLI's --set): error message or empty.
std::string setFromText(Parameters& p, std::string_view key, std::string_view text);

// Shortest text that reads back to exactly the same double (std::to_chars), locale-independent.
std::string formatNumber(double value);

} // namespace hs
