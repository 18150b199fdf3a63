// Analysis of a recorded run over a chosen window (docs/model.md section 9): the fundamental of
// v, y, p1, p2 against the input sine, a1 = (2/T) int x sin(w t) dt, b1 = (2/T) int x cos(w t) dt,
// amplitude sqrt(a1^2 + b1^2), phase atan2(b1, a1) (negative = lag); extreme pressures; the stuck
// time fraction, stick phases and breakaways; cavitation time; end-stop contacts; and the steady
// state (cycle-to-cycle change of the fundamental below a tolerance).
#pragma once

#include "signals.hpp"

#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace hs {

struct Fundamental {
    double a1 = 0, b1 = 0;
    double amplitude = 0;
    double phase = 0; // radians, atan2(b1, a1)
};

struct AnalysisWindow {
    double from = 0; // absolute times; to <= from means "to the end"
    double to = 0;
};

struct SteadyState {
    bool reached = false;
    int afterCycles = -1;  // first whole cycle whose change to the next is below the tolerance
    double lastChange = 0; // relative cycle-to-cycle change of the last two cycles
};

struct Analysis {
    double windowFrom = 0, windowTo = 0;
    double omega = 0; // the frequency the fundamental was taken at (0: not a sine run)
    int wholeCycles = 0;
    Fundamental velocity, displacement, pressure1, pressure2;
    double peakP1 = 0, peakP2 = 0, minP1 = 0, minP2 = 0;
    double peakVelocity = 0, minVelocity = 0, peakDisplacement = 0, minDisplacement = 0;
    double stuckFraction = 0;
    int stickPhases = 0;
    int breakaways = 0;
    double cavitationTime = 0;
    int endStopContacts = 0;
    SteadyState steady;
};

// Fundamental of one signal over whole periods starting at `from` (trapezoidal rule on the samples).
Fundamental fundamental(std::span<const Sample> samples, double omega, double from, int cycles,
                        double (*read)(const Sample&));

// The whole analysis. For a sine run the window is trimmed to whole input periods (from its end
// backwards); for a step run the fundamental fields stay zero.
Analysis analyse(std::span<const Sample> samples, const Parameters& p, AnalysisWindow window = {},
                 double steadyTolerance = 1e-3);

// The analysis as named measures, each with its dotted path ("velocity.amplitude", "stuck_fraction"):
// the one list behind the "analysis" object of the CLI's summary JSON and the measures a lesson's
// check may name.
enum class MeasureKind { Number, Count, Flag };
struct AnalysisMeasure {
    std::string_view path;
    MeasureKind kind;
    double (*read)(const Analysis&); // a Count as a whole number, a Flag as 0 or 1
    std::string_view meaning;
};
std::span<const AnalysisMeasure> analysisMeasures();
const AnalysisMeasure* findAnalysisMeasure(std::string_view path); // null when there is none

} // namespace hs
