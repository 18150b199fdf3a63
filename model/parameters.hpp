// The one table of model parameters.
//
// Every parameter of the nondimensional model (docs/model.md sections 1-5) is declared once, in one
// row of the X-macro list HS_PARAMETERS (as MuJoCo's mjxmacro.h lists its fields): key, symbol,
// default, range, slider scale, group, description, the physical dimension used for the unit
// switch, and the member of Parameters it binds to. The struct's members and defaults and the
// table parameterTable() are both generated from it. The CLI (--set, --list-params), the scenario
// reader and writer, the CSV metadata, the GUI panel and the tests all loop over the table;
// nothing else spells a parameter name.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// The choices of a choice parameter, each declared once: X(enumerator, text).
#define HS_INPUT_KINDS(X) \
    X(Sine, "sine")       \
    X(Step, "step")       \
    X(Measured, "measured")

// The friction laws of docs/model.md sections 3 and 7 (the law itself: friction.hpp).
#define HS_FRICTION_MODELS(X) \
    X(Coulomb, "coulomb")     \
    X(Stribeck, "stribeck")   \
    X(LuGre, "lugre")

// The spool's dynamics between command and position (docs/model.md section 13.6).
#define HS_VALVE_DYNAMICS(X)     \
    X(Ideal, "ideal")            \
    X(FirstOrder, "first_order") \
    X(SecondOrder, "second_order")

#define HS_ENUM_VALUE(name, text) name,
enum class InputKind { HS_INPUT_KINDS(HS_ENUM_VALUE) };
enum class FrictionModel { HS_FRICTION_MODELS(HS_ENUM_VALUE) };
enum class ValveDynamics { HS_VALVE_DYNAMICS(HS_ENUM_VALUE) };

// Every model parameter, nondimensional as in docs/model.md (section 5.1), declared once, in
// display order. The struct Parameters (with its defaults) and the table parameterTable() are both
// generated from this list, so a default cannot be written twice. Defaults: the stick-slip regime
// of docs/model.md section 6.7 (sine, A = 1, w = 0.2, M = 0.5, f_c = f_s = 0.18, K1 = 95.3, K2 = 200).
//
//   NUMBER(member, symbol, group, default, min, max, slider, dimension, physical key, description)
//   CHOICE(member, enum type, choices list, symbol, group, default enumerator, description)
//
// The key is the member's name; the unit text of every parameter is "-" (nondimensional). The
// dimension fixes the parameter's units in the physical view (the table of units.cpp: SI, display).
// The physical key is SiKey(SI symbol, description) when the scenario's "physical" section and
// --set-physical take the parameter in SI under its own key (units.hpp physicalKeys(), converted
// through the dimension), NoSiKey when not.
// A choice parameter is an enum class whose choices are an X(enumerator, text) list; adding one
// (a second CHOICE row and its list) needs no code in the readers, writers or the panel.
#define HS_PARAMETERS(NUMBER, CHOICE)                                                                                  \
    NUMBER(mass, "M", "Load", 0.5, 0.01, 100.0, Log, Mass, SiKey("M", "Mass of the load and piston"),                  \
           "Inertia of the load and piston, M_bar = M Z_max / (P_s A_p T_c^2)")                                        \
    NUMBER(viscous, "B", "Load", 0.0, 0.0, 50.0, Linear, Viscous, SiKey("B", "Viscous friction coefficient"),          \
           "Viscous friction coefficient, B_bar = B Z_max / (P_s A_p T_c)")                                            \
    NUMBER(spring, "K", "Load", 0.0, 0.0, 10.0, Linear, Spring, SiKey("K", "Spring stiffness of the load"),            \
           "Spring stiffness of the load, K_bar = K Z_max / (P_s A_p)")                                                \
    NUMBER(coulomb, "f_c", "Friction", 0.18, 0.0, 1.0, Linear, Force,                                                  \
           SiKey("F_c", "Coulomb (sliding) friction force"),                                                           \
           "Coulomb (sliding) friction force, f_c = F_c / (P_s A_p)")                                                  \
    NUMBER(stiction, "f_s", "Friction", 0.18, 0.0, 1.0, Linear, Force,                                                 \
           SiKey("F_s", "Static friction (stiction) force"),                                                           \
           "Static friction (stiction) force, f_s = F_s / (P_s A_p); must be >= f_c")                                  \
    CHOICE(                                                                                                            \
        friction_model, FrictionModel, HS_FRICTION_MODELS, "law", "Friction", Coulomb,                                 \
        "Friction law: coulomb (f_c), stribeck (falls from f_s to f_c past v_s), lugre (bristles, smooth: no stick)")  \
    NUMBER(stribeck_velocity, "v_s", "Friction", 0.1, 1e-3, 100.0, Log, Velocity, NoSiKey,                             \
           "Stribeck velocity v_s (> 0): the speed scale of the fall from f_s to f_c, in Z_max / T_c")                 \
    NUMBER(stribeck_exponent, "delta", "Friction", 2.0, 0.5, 4.0, Linear, None, NoSiKey,                               \
           "Stribeck exponent delta: F_f = f_c + (f_s - f_c) exp(-(|v| / v_s)^delta)")                                 \
    NUMBER(lugre_stiffness, "sigma0", "Friction", 1000.0, 1.0, 1e4, Log, Spring, NoSiKey,                              \
           "LuGre bristle stiffness sigma0 (lugre only): presliding displacement ~ F / sigma0 below f_s")              \
    NUMBER(lugre_damping, "sigma1", "Friction", 45.0, 0.0, 200.0, Linear, Viscous, NoSiKey,                            \
           "LuGre bristle damping sigma1 (lugre only): F_f = sigma0 z + sigma1 dz/dt; 2 sqrt(sigma0 M) is critical")   \
    NUMBER(seal_friction, "c", "Friction", 0.0, 0.0, 0.5, Linear, SealFriction, NoSiKey,                               \
           "Seal friction: f_c and f_s both grow by c (p1 + p2), c = C / A_p for C in force per pressure")             \
    NUMBER(underlap, "Y", "Valve", 0.0, -0.5, 0.5, Linear, SpoolLength,                                                \
           SiKey("Y", "Lap of the spool edges (> 0 underlap, < 0 overlap)"),                                           \
           "Lap of all four spool edges, Y_bar = Y / Z_max: > 0 underlap (open centre), 0 critical, < 0 overlap")      \
    NUMBER(flow_gain, "k_Q", "Valve", 1.0, 0.05, 20.0, Log, RatedFlow, NoSiKey,                                        \
           "Valve flow gain k_Q: the valve's orifice coefficient over the base's B_v (its rated flow over Q_N); "      \
           "scales every edge flow")                                                                                   \
    CHOICE(valve_dynamics, ValveDynamics, HS_VALVE_DYNAMICS, "spool", "Valve", Ideal,                                  \
           "Spool dynamics: ideal (the spool follows its command at once), first_order (lag tau_v), second_order "     \
           "(w_v, zeta_v)")                                                                                            \
    NUMBER(valve_time_constant, "tau_v", "Valve", 2.0, 1e-4, 1000.0, Log, Time, NoSiKey,                               \
           "Time constant of the first-order spool lag, tau_v_bar = tau_v / T_c (bandwidth 1 / (2 pi tau_v))")         \
    NUMBER(valve_frequency, "w_v", "Valve", 0.5, 1e-3, 1e4, Log, Frequency, NoSiKey,                                   \
           "Natural frequency of the second-order spool lag, w_v_bar = w_v T_c")                                       \
    NUMBER(valve_damping, "zeta_v", "Valve", 0.7, 0.01, 10.0, Log, None, NoSiKey,                                      \
           "Damping ratio of the second-order spool lag (< 1 the spool overshoots its command)")                       \
    NUMBER(k1, "K1", "Cylinder", 95.3, 1.0, 1000.0, Log, None, NoSiKey,                                                \
           "Oil stiffness group K1 = beta / P_s (95.3, 47.6, 31.8 at 70, 140, 210 bar)")                               \
    NUMBER(k2, "K2", "Cylinder", 200.0, 10.0, 10000.0, Log, None, NoSiKey,                                             \
           "Volume group K2 = V_t / (2 A_p Z_max): half the oil volume over the swept volume per Z_max")               \
    NUMBER(stroke, "y_stop/K2", "Cylinder", 0.9, 0.1, 0.99, Linear, None, NoSiKey,                                     \
           "End-stop position as a fraction of K2 (the chamber volume vanishes at |y| = K2)")                          \
    NUMBER(                                                                                                            \
        area_ratio, "alpha", "Cylinder", 1.0, 0.05, 1.0, Linear, None, NoSiKey,                                        \
        "Area ratio alpha = A_B / A_A: annulus over bore; 1 a double-rod cylinder, < 1 single-rod (rod in chamber 2)") \
    NUMBER(volume_ratio, "V_B0/V_A0", "Cylinder", 1.0, 0.1, 10.0, Log, None, NoSiKey,                                  \
           "Chamber 2's oil volume at mid-stroke over chamber 1's (1: V_t / 2 each); must exceed area_ratio * stroke") \
    NUMBER(leak_internal, "C_i", "Cylinder", 0.0, 0.0, 1.0, Linear, Leakage,                                           \
           SiKey("C_i", "Laminar leakage coefficient across the piston"),                                              \
           "Laminar leakage across the piston, C_i_bar = C_i P_s / Q_max")                                             \
    NUMBER(leak_external, "C_o", "Cylinder", 0.0, 0.0, 1.0, Linear, Leakage,                                           \
           SiKey("C_o", "Laminar leakage coefficient of each chamber to outside"),                                     \
           "Laminar leakage from each chamber to outside, C_o_bar = C_o P_s / Q_max")                                  \
    CHOICE(input, InputKind, HS_INPUT_KINDS, "input", "Input", Sine,                                                   \
           "Input: sine (open loop spool command), step (position feedback) or measured (a record's spool command "    \
           "replayed)")                                                                                                \
    NUMBER(amplitude, "A", "Input", 1.0, 0.0, 5.0, Linear, SpoolLength, NoSiKey,                                       \
           "Amplitude of the sine spool command, in Z_max (the spool saturates at 1)")                                 \
    NUMBER(omega, "w", "Input", 0.2, 1e-3, 100.0, Log, Frequency, SiKey("w", "Frequency of the sine input"),           \
           "Frequency of the sine input, w_bar = w T_c")                                                               \
    NUMBER(step, "r", "Input", 20.0, -1000.0, 1000.0, Linear, Displacement, NoSiKey,                                   \
           "Target position of the step input, in Z_max (applied at t = 0)")                                           \
    NUMBER(feedback_gain, "K_R", "Input", 1.0, 0.0, 20.0, Linear, FeedbackGain, NoSiKey,                               \
           "Position feedback gain of the step input: u = K_R (r - y)")                                                \
    NUMBER(dither_amplitude, "A_d", "Input", 0.0, 0.0, 1.0, Linear, SpoolLength, NoSiKey,                              \
           "Amplitude of the dither added to the spool command, in Z_max")                                             \
    NUMBER(dither_omega, "w_d", "Input", 5.0, 0.01, 1000.0, Log, Frequency, NoSiKey,                                   \
           "Frequency of the dither, w_d_bar = w_d T_c")                                                               \
    NUMBER(p1_initial, "p1(0)", "Initial state", 0.5, 0.0, 1.5, Linear, Pressure, NoSiKey,                             \
           "Initial pressure of chamber 1, in P_s")                                                                    \
    NUMBER(p2_initial, "p2(0)", "Initial state", 0.5, 0.0, 1.5, Linear, Pressure, NoSiKey,                             \
           "Initial pressure of chamber 2, in P_s")                                                                    \
    NUMBER(y_initial, "y(0)", "Initial state", 0.0, -9900.0, 9900.0, Linear, Displacement, NoSiKey,                    \
           "Initial piston position from mid-stroke, in Z_max (inside the end stops)")                                 \
    NUMBER(rtol, "rtol", "Solver", 1e-8, 1e-12, 1e-3, Log, None, NoSiKey,                                              \
           "Relative error tolerance of the integrator (Dormand-Prince; Rosenbrock 4 for lugre)")                      \
    NUMBER(atol, "atol", "Solver", 1e-10, 1e-14, 1e-3, Log, None, NoSiKey,                                             \
           "Absolute error tolerance of the integrator (Dormand-Prince; Rosenbrock 4 for lugre)")

#define HS_NUMBER_MEMBER(member, symbol, group, def, lo, hi, slider, dimension, physical, description) \
    double member = def;
#define HS_CHOICE_MEMBER(member, type, list, symbol, group, def, description) type member = type::def;
struct Parameters {
    HS_PARAMETERS(HS_NUMBER_MEMBER, HS_CHOICE_MEMBER)

    bool operator==(const Parameters&) const = default;
};
#undef HS_NUMBER_MEMBER
#undef HS_CHOICE_MEMBER

#define HS_COUNT_ROW(...) +1
// The number of rows of HS_PARAMETERS (of parameterTable()).
inline constexpr std::size_t kParameterCount = 0 HS_PARAMETERS(HS_COUNT_ROW, HS_COUNT_ROW);
#undef HS_COUNT_ROW

enum class SliderScale { Linear, Log };

// What a parameter measures physically, so that one conversion table (units.hpp) serves every
// parameter in the physical-unit view.
enum class PhysicalDim {
    None,         // stays nondimensional (K1, K2, stroke fraction, tolerances, input kind)
    Mass,         // kg
    Viscous,      // N s/m
    Spring,       // N/m
    Force,        // N
    SpoolLength,  // mm of spool travel (lap, amplitude, step target in spool units)
    Displacement, // mm of piston travel
    Frequency,    // rad/s
    Leakage,      // (l/min)/bar
    Pressure,     // bar
    FeedbackGain, // spool mm per piston mm (nondimensional, same value)
    SealFriction, // N/bar: friction force per bar of p1 + p2
    Velocity,     // mm/s (output signals)
    Flow,         // l/min (output signals)
    Time,         // s (output signals, the spool lag's time constant)
    RatedFlow     // l/min: the valve's rated flow k_Q Q_N at the base's dp_N (flow_gain)
};

struct ParamSpec {
    std::string_view key;
    std::string_view symbol;
    std::string_view unit;  // nondimensional unit text ("-" for pure numbers)
    std::string_view group; // "Load", "Friction", "Valve", "Cylinder", "Input", "Initial state", "Solver"
    std::string_view description;
    double defaultValue;
    double minimum;
    double maximum;
    SliderScale scale;
    PhysicalDim dim;
    double Parameters::*member;            // the number bound; null for a choice parameter
    std::vector<std::string_view> choices; // non-empty for a choice parameter (input)
    // The binding of a choice parameter: the index of its choice (null for a number).
    int (*getChoice)(const Parameters&);
    void (*setChoice)(Parameters&, int);
    // The row's physical key (SiKey): its symbol and description in SI; empty for NoSiKey.
    std::string_view siSymbol = {};
    std::string_view siDescription = {};

    bool isChoice() const { return !choices.empty(); }
    bool hasPhysicalKey() const { return !siSymbol.empty(); }
};

// The table, in display order.
std::span<const ParamSpec> parameterTable();
// By key (text from outside: null when unknown) and by member (checked: every member has its
// row, since both come from HS_PARAMETERS).
const ParamSpec* findParameter(std::string_view key);
const ParamSpec& specOf(double Parameters::*member);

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

// The valid range as the messages show it: "[min, max] (unit)" for a number, "one of a|b" for a
// choice; in the Listing form (--list-params) "[min, max]" and "a|b".
enum class RangeForm { Message, Listing };
std::string rangeText(const ParamSpec& spec, RangeForm form = RangeForm::Message);
// The same for a number outside the table (scenario fields such as cycles).
std::string rangeText(double minimum, double maximum, std::string_view unit);

// Range check of one value: empty string when valid, otherwise a message naming the key, the bad
// value and the allowed range with its unit.
std::string checkRange(const ParamSpec& spec, double value);

// The same check and wording for a value as a view shows it: value and range in display units
// (the table's range times factor, in unit; range ends to 6 significant digits when factor != 1).
// parseShown reads such a value from text, with parseValue's message for text that is no number.
struct ShownUnits {
    double factor = 1.0;
    std::string_view unit = "-";
};
std::string checkRange(const ParamSpec& spec, double shownValue, const ShownUnits& shown);
ParseResult parseShown(const ParamSpec& spec, std::string_view text, const ShownUnits& shown);

// Whole-set validation: every range, finiteness, stiction >= coulomb, |y_initial| inside the
// stroke, p_initial >= 0. Returns all problems, one message each (empty when valid). The rules'
// messages give the values through format (a view's units: "1260 N"); by default as numbers.
using ValueFormat = std::function<std::string(const ParamSpec& spec, double value)>;
std::vector<std::string> validate(const Parameters& p, const ValueFormat& format = {});

// The friction order, docs/model.md (3.5): the static friction is never below the sliding one,
// f_s >= f_c. The one rule that validate(), the GUI's editor, the physical setters and the fit's
// bounds follow (as bounds: coulomb's ceiling is stiction, stiction's floor is coulomb).
inline bool frictionOrdered(double coulomb, double stiction)
{
    return stiction >= coulomb;
}
inline bool frictionOrdered(const Parameters& p)
{
    return frictionOrdered(p.coulomb, p.stiction);
}
// The order restored after an edit of `edited`: the other of coulomb and stiction follows it.
void keepFrictionOrder(Parameters& p, double Parameters::*edited);

// Set key=value from text (the CLI's --set): error message or empty.
std::string setFromText(Parameters& p, std::string_view key, std::string_view text);

// Shortest text that reads back to exactly the same double (std::to_chars), locale-independent.
std::string formatNumber(double value);
// Six significant digits, for messages a person reads ("t = 2904.29"), never for files.
std::string formatReadable(double value);

} // namespace hs
