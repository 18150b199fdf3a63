// libFuzzer target: the scenario reader's round trip (model/scenario.hpp).
//
// Any input: parseScenario must return (a scenario or an error) without crashing, hanging or
// leaking (ASan + UBSan are on). An input that parses must survive a round trip: serialise it, parse the text again,
// and the second scenario must equal the first (Scenario::operator==) and serialise to the same
// text. Anything else is a finding: __builtin_trap() after printing what differed.
//
// Seeds: resources/presets/*.json and tests/fuzz/corpus/scenario/ (tools/run-fuzzers.sh).
#include "scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void fail(const char* what, const std::string& first, const std::string& second)
{
    std::fprintf(stderr, "fuzz_scenario: %s\n--- first serialisation ---\n%s\n--- second ---\n%s\n", what,
                 first.c_str(), second.c_str());
    __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const hs::ScenarioResult first = hs::parseScenario(text, "fuzz");
    if (!first.error.empty())
        return 0; // refused: fine, as long as it did not crash, hang or leak

    const std::string written = hs::serializeScenario(first.scenario);
    const hs::ScenarioResult second = hs::parseScenario(written, "round trip");
    if (!second.error.empty())
        fail(("the serialised scenario does not parse: " + second.error).c_str(), written, "");
    const std::string rewritten = hs::serializeScenario(second.scenario);
    if (!(second.scenario == first.scenario))
        fail("the scenario read back differs from the one written", written, rewritten);
    if (rewritten != written)
        fail("the scenario read back serialises to another text", written, rewritten);
    return 0;
}
