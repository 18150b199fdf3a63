// Scenario files (JSON): a name, a description ("what to look for"), the parameters (every key of
// the parameter table, nondimensional), the duration (or a number of input cycles) and the output
// step. Reading is strict: unknown keys, wrong types, non-finite or out-of-range values and
// stiction < coulomb are refused with a message naming the key, the value and the allowed range;
// a syntax error gives line and column. Writing then reading gives back the same scenario exactly.
#pragma once

#include "parameters.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace hs {

struct Scenario {
    std::string name;
    std::string description;     // "what to look for"
    Parameters parameters;
    double duration = 0;         // nondimensional time; 0 with cycles > 0: cycles input periods
    double cycles = 0;           // input periods (sine); used when duration == 0
    double outputStep = 0;       // 0: defaultOutputStep(parameters)

    double effectiveDuration() const;    // duration, or cycles * 2 pi / omega
    double effectiveOutputStep() const;
    bool operator==(const Scenario&) const = default;
};

struct ScenarioResult {
    Scenario scenario;
    std::string error; // empty on success; one clear line
};

ScenarioResult parseScenario(std::string_view jsonText, std::string_view sourceName = "scenario");
std::string serializeScenario(const Scenario& s); // pretty JSON, round-trip exact numbers

} // namespace hs
