// Test support for the batch suites (tst_batch, tst_cli_batch): a table of twelve overrides over
// a short base scenario, and its cases.
#pragma once

#include "batch.hpp"

#include <QtGlobal>

#include <utility>
#include <vector>

namespace hstest {

using namespace hs;

// Twelve runs of different cost and regime: Coulomb, Stribeck and LuGre friction, a step input,
// one run in cycles; 1.5 input periods each, so the suite stays quick.
inline OverrideTable mixedTable()
{
    OverrideTable t;
    t.keys = {"coulomb", "stiction", "friction_model", "input", "cycles"};
    const char* rows[][5] = {
        {"0.1", "0.2", "coulomb", "sine", "1.5"},    {"0.2", "0.3", "coulomb", "sine", "1.5"},
        {"0", "0", "coulomb", "sine", "1"},          {"0.3", "0.5", "stribeck", "sine", "1.5"},
        {"0.1", "0.15", "lugre", "sine", "0.5"},     {"0.2", "0.2", "coulomb", "step", "1"},
        {"0.05", "0.4", "stribeck", "sine", "2"},    {"0.4", "0.6", "coulomb", "sine", "1.5"},
        {"0.15", "0.25", "coulomb", "sine", "0.75"}, {"0.25", "0.25", "stribeck", "sine", "1"},
        {"0.12", "0.3", "coulomb", "sine", "1.25"},  {"0.3", "0.3", "coulomb", "sine", "1.5"},
    };
    for (const auto& r : rows)
        t.rows.push_back({r[0], r[1], r[2], r[3], r[4]});
    return t;
}

inline Scenario baseScenario()
{
    Scenario s;
    s.name = "batch base";
    s.cycles = 1.5;
    return s;
}

inline std::vector<BatchCase> mixedCases()
{
    OverrideCases c = applyOverrides(baseScenario(), mixedTable());
    if (!c.error.empty())
        qFatal("%s", c.error.c_str());
    return std::move(c.cases);
}

} // namespace hstest
