// The animated servo's data and drawing maps, Qt-free (plain C++20 on the model's types), so that
// they are tested as functions and so that a replay or a time cursor can feed the view any
// recorded instant: the view draws a ServoState, never the live simulator.
//
//   ServoState     one instant: t, z, y, v, p1, p2, the flows Q1..Q4, the leakages Qi, Qo1, Qo2,
//                  the forces on the load and the mode (stuck, at a stop, cavitating), nondimensional
//   servoStateOf   a recorded hs::Sample with the parameters of its run -> ServoState; the flows
//                  come from the valve equations at the sample's z and pressures (docs/model.md
//                  (2.4)-(2.7))
//   piston         the bore is drawn so that chamber 1's length is proportional to its volume
//                  K2 + y and chamber 2's to K2 - y (both vanish at |y| = K2); the end stops at
//                  y = +-y_stop are drawn where the piston face meets them
//   spool          sleeve ports (supply at both ends, A = chamber 1 left, return in the centre,
//                  B = chamber 2 right): a land of width w_port - 2 Y covers each port, so that the
//                  four drawn gaps are the openings a = max(Y + z, 0) (P -> A, B -> T) and
//                  b = max(Y - z, 0) (A -> T, P -> B); a negative gap is drawn as land over port
//   pressure       a fixed colour scale 0 .. P_s (blue .. yellow .. red), one colour above supply
//                  (p > 1) and one marking for a cavitating chamber (p held at 0)
//   flow           an arrow along its line, direction = sign of q, length proportional to |q| on
//                  one scale (flowReference = the flow of a full opening at half the supply
//                  pressure), none for |q| below flowThreshold
//   forces         the forces on the load, each an arrow to one scale with its value:
//                  pressure p1 - alpha p2, spring -K y, damper -B v, friction -F_f, at a stop the stop's
//                  reaction, and the net force (= M dv/dt, 0 while the load is held)
#pragma once

#include "parameters.hpp"
#include "servo_model.hpp"
#include "signals.hpp"

#include <array>
#include <string_view>

namespace hsui::servo {

// One instant of the machine, nondimensional (docs/model.md section 1).
struct ServoState {
    double t = 0;
    double z = 0, y = 0, v = 0, p1 = 0.5, p2 = 0.5;
    double q1 = 0, q2 = 0, q3 = 0, q4 = 0; // valve flows (docs/model.md (2.5)): P->1, 1->T, P->2, 2->T
    double qi = 0, qo1 = 0, qo2 = 0;       // leakage: across the piston 1->2, chambers to outside
    double friction = 0;                   // F_f (the force friction takes, opposing motion)
    double drivingForce = 0;               // F_d = p1 - alpha p2 - K y
    double pressureForce = 0;              // p1 - alpha p2 (alpha = area_ratio)
    double springForce = 0;                // -K y
    double damperForce = 0;                // -B v
    double stopForce = 0;                  // the end stop's reaction while held there: -F_d
    double netForce = 0;                   // p1 - alpha p2 - B v - K y - F_f + stop (0 while held)
    double stictionLimit = 0;              // f_s at this state (friction.hpp)
    hs::Motion motion = hs::Motion::Stuck;
    bool cavitating1 = false, cavitating2 = false;

    bool stuck() const { return motion == hs::Motion::Stuck; }
    bool atStopHigh() const { return motion == hs::Motion::StopHigh; }
    bool atStopLow() const { return motion == hs::Motion::StopLow; }
};

// The state of a recorded sample under the parameters of its run.
ServoState servoStateOf(const hs::Sample& sample, const hs::Parameters& p);

// What the drawing needs of the parameters.
struct ServoGeometry {
    double k2 = 200;    // chamber volume group: a chamber vanishes at |y| = K2
    double yStop = 180; // end stops at y = +-yStop
    double lap = 0;     // Y: > 0 underlap, < 0 overlap
    bool spring = false, damper = false;
    double areaRatio = 1;   // alpha = A_B / A_A: 1 double-rod, < 1 single-rod (the rod on chamber 2's side)
    double rulerRange = 10; // the zoomed position ruler spans y = -range .. +range (rulerRange())
    double travelScale = 1; // the piston is drawn at y * travelScale (travelMagnification())
};
ServoGeometry servoGeometryOf(const hs::Parameters& p);

// The zoomed position ruler under the load: to scale with the stroke the piston of the default
// regime moves +-5 of +-180, so a second scale shows y over the travel the input asks for. Its
// half range is the smallest 1, 2, 2.5 or 5 times a power of ten at or above the expected travel:
// sine 2 A / w (the no-load travel of the spool command, v = z integrated over a half period),
// step 1.25 |r|, plus |y(0)|; never beyond the stop y_stop, never below 1.
double rulerRange(const hs::Parameters& p);
// The piston's drawn travel: to scale the default regime's +-5 of +-180 would move it a few
// pixels, so the drawing magnifies y by the largest 1, 2 or 5 times a power of ten that keeps the
// ruler's range inside 60 % of the stroke (never below 1: a run that asks for the stops is drawn
// to scale). The drawing says so ("piston travel x5"); the ruler stays to scale.
double travelMagnification(const hs::Parameters& p);
// The position of y on a ruler from `left` to `right` (pixels) spanning -range .. +range,
// clamped to its ends.
double rulerPosition(double y, double range, double left, double right);

// A linear map of a 1-D interval onto another.
struct LinearMap {
    double from0 = 0, from1 = 1, to0 = 0, to1 = 1;
    double operator()(double x) const { return to0 + (x - from0) / (from1 - from0) * (to1 - to0); }
};

// --- piston ---
// The bore's inside from boreLeft to boreRight (pixels); the piston is pistonWidth wide.
struct PistonLayout {
    double boreLeft = 0, boreRight = 100, pistonWidth = 10;
};
struct PistonPlace {
    double left = 0, right = 0;        // the piston's faces
    double stopLow = 0, stopHigh = 0;  // where the left face is at y = -yStop, the right face at +yStop
    double chamber1 = 0, chamber2 = 0; // chamber lengths (pixels)
    bool clamped = false;              // y (times the travel scale) was outside the stroke: drawn at the stop
};
PistonPlace placePiston(double y, const ServoGeometry& g, const PistonLayout& layout);

// --- spool ---
// Positions along the sleeve in Z_max units, the sleeve's centre at 0; `scale` pixels per Z_max
// and `centre` the pixel of 0 make pixels.
inline constexpr double portWidth = 1.5;   // >= max opening 1 + max lap 0.5
inline constexpr double portSpacing = 4.0; // centre of port A at -spacing/2, B at +spacing/2
struct SpoolPlace {
    // Land over port A (chamber 1) and over port B (chamber 2): left and right edges.
    double landALeft = 0, landARight = 0, landBLeft = 0, landBRight = 0;
    double portALeft = 0, portARight = 0, portBLeft = 0, portBRight = 0;
    // The four metering gaps, port edge to land edge (negative: the land overlaps the port edge).
    double gapSupplyA = 0; // P -> A, left of land A: Y + z
    double gapAReturn = 0; // A -> T, right of land A: Y - z
    double gapBReturn = 0; // B -> T, left of land B: Y + z
    double gapSupplyB = 0; // P -> B, right of land B: Y - z
};
SpoolPlace placeSpool(double z, double lap, double scale = 1.0, double centre = 0.0);

// --- pressure colour ---
struct Rgb {
    int r = 0, g = 0, b = 0;
    bool operator==(const Rgb&) const = default;
};
enum class PressureBand { Cavitation, Normal, AboveSupply };
struct PressureColour {
    Rgb rgb;
    PressureBand band = PressureBand::Normal;
};
// The colour scale's stops at p = 0, 0.25, 0.5, 0.75, 1 (of P_s).
inline constexpr std::array<Rgb, 5> pressureStops{
    {{49, 54, 149}, {116, 173, 209}, {255, 255, 191}, {244, 109, 67}, {165, 0, 38}}};
inline constexpr Rgb aboveSupplyColour{120, 0, 150};
inline constexpr Rgb cavitationColour{255, 255, 255};
PressureColour pressureColour(double p, bool cavitating);

// --- flow arrows ---
inline constexpr double flowReference = 1.0;  // a = 1 at dp = 0.5: Q = 1 (docs/model.md (2.5))
inline constexpr double flowThreshold = 1e-6; // below this no arrow
struct Arrow {
    bool shown = false;
    int direction = 0;    // +1 along the line's positive sense, -1 against it
    double length = 0;    // pixels
    bool clipped = false; // |value| beyond the scale: drawn at maxLength
};
// An arrow for flow q: minLength .. maxLength proportional to |q| / flowReference.
Arrow flowArrow(double q, double minLength, double maxLength);

// --- force arrows ---
// One scale for every force of the free-body diagram: fullScale maps to maxLength.
double forceFullScale(const hs::Parameters& p);
inline constexpr double forceThreshold = 1e-9;
Arrow forceArrow(double f, double fullScale, double maxLength);

// The forces of the free-body diagram, in drawing order.
enum class Force { Pressure, Spring, Damper, Friction, Stop, Net };
inline constexpr int forceCount = 6;
struct ForceItem {
    Force which;
    std::string_view name;
    double value; // on the load, + = towards +y
    bool present; // drawn (spring and damper only when K, B != 0, the stop's reaction at a stop)
};
std::array<ForceItem, forceCount> forcesOn(const ServoState& s, const ServoGeometry& g);

// The stiction margin while stuck: |F_d| / f_s (1 = breakaway); 0 when f_s = 0.
double stictionUse(const ServoState& s);

} // namespace hsui::servo
