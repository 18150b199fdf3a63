// Scenario files (JSON): a name, a description ("what to look for"), the parameters (every key of
// the parameter table, nondimensional), the duration (or a number of input cycles) and the output
// step, and optionally a physical section (the base that fixes the scales, and any of the load,
// valve and leakage in SI, see units.hpp physicalKeys()). Reading is strict: unknown keys, wrong types, non-finite or out-of-range values and
// stiction < coulomb are refused with a message naming the key, the value and the allowed range;
// a syntax error gives line and column. A text over kMaxScenarioBytes or nested deeper than
// kMaxScenarioNesting is refused before parsing; bytes of the file shown in a message are escaped. Writing then reading gives back the same scenario exactly.
#pragma once

#include "parameters.hpp"
#include "units.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// Limits of the run-level numbers (nondimensional time), shared by the reader and the CLI.
inline constexpr double kMaxDuration = 1e7;
inline constexpr double kMaxCycles = 1e6;
inline constexpr double kMaxOutputStep = 1e4;
// A cap on the output samples of one run held in memory (the CLI, sweeps, figures).
inline constexpr double kMaxSamples = 5e6;

// Limits of a scenario text, checked before it is parsed: a scenario is a few kilobytes and three
// levels deep, so anything beyond these is refused at once (in bounded time and memory).
inline constexpr std::size_t kMaxScenarioBytes = 1u << 20;
inline constexpr int kMaxScenarioNesting = 16;

// A family of runs: the same scenario for several values of one parameter (the paper's Figs 7, 9,
// 13, 14). For a choice parameter the values are choice indices (written as the choice names).
struct Family {
    std::string parameter; // empty: a single run
    std::vector<double> values;
    bool empty() const { return parameter.empty() || values.empty(); }
    bool operator==(const Family&) const = default;
};

struct Scenario {
    std::string name;
    std::string description; // "what to look for"
    Parameters parameters;
    double duration = 0;   // nondimensional time; 0 with cycles > 0: cycles input periods
    double cycles = 0;     // input periods (sine); used when duration == 0
    double outputStep = 0; // 0: defaultOutputStep(parameters)
    Family family;         // optional: run once per value of one parameter
    // The physical base the scenario was written with (its "physical" section), or none: then the
    // default base. Its bulkModulus is K1 P_s (the parameters stay the truth of the run).
    std::optional<PhysicalBase> physical;

    // The base of every physical view of this scenario (GUI units, measurement units, the fit).
    PhysicalBase base() const;

    // The scenario of member i of the family (the parameter set to values[i]).
    Scenario member(std::size_t i) const;

    double effectiveDuration() const; // duration, or cycles * 2 pi / omega
    double effectiveOutputStep() const;
    bool operator==(const Scenario&) const = default;
};

struct ScenarioResult {
    Scenario scenario;
    std::string error; // empty on success; one clear line
};

// The length of a run: the effective duration (cycles converted at the input frequency) must be
// at most kMaxDuration. Empty when it is, else the message.
std::string checkDuration(const Scenario& s);
// Everything a headless run needs: a length (checkDuration) and at most kMaxSamples samples.
std::string checkRunLength(const Scenario& s);

ScenarioResult parseScenario(std::string_view jsonText, std::string_view sourceName = "scenario");
std::string serializeScenario(const Scenario& s); // pretty JSON, round-trip exact numbers

} // namespace hs
