// libFuzzer target: the lesson reader (model/lesson.hpp).
//
// Any input: parseLesson must return a lesson or an error without crashing, hanging or leaking
// (ASan + UBSan are on). A refusal's message has no control byte and is at most 2,000 bytes (it
// quotes excerpts of the file, escaped). A lesson that reads has 1 to kMaxLessonSteps steps, a
// prediction's answer indexes its 2 to 8 choices, an "about" check has a tolerance > 0, no check
// of the first step compares with "previous", an event check reads an event quantity at an event
// numbered from 1 and takes no window, and a seek's number is at least 1. Parsing the same
// text twice gives the same lesson (operator==). Anything else is a finding: __builtin_trap()
// after printing what was wrong.
//
// Seeds: resources/lessons/*.json and tests/fuzz/corpus/lesson/ (tools/run-fuzzers.sh).
#include "lesson.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail)
{
    std::fprintf(stderr, "fuzz_lesson: %s\n%s\n", what, detail.c_str());
    __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const hs::LessonResult r = hs::parseLesson(text, "fuzz");
    if (!r.error.empty()) {
        if (r.error.size() > 2000)
            fail("a message longer than 2000 bytes", r.error.substr(0, 2500));
        for (const char c : r.error) {
            const auto u = static_cast<unsigned char>(c);
            if (u < 0x20 || u == 0x7f)
                fail("a control byte in a message", r.error);
        }
        return 0;
    }
    const hs::Lesson& lesson = r.lesson;
    if (lesson.steps.empty() || lesson.steps.size() > hs::kMaxLessonSteps)
        fail("a lesson with no steps or too many", std::to_string(lesson.steps.size()));
    for (std::size_t i = 0; i < lesson.steps.size(); ++i) {
        const hs::LessonStep& step = lesson.steps[i];
        if (step.predict) {
            const hs::LessonPredict& p = *step.predict;
            if (p.choices.size() < 2 || p.choices.size() > 8 || p.answer < 0 ||
                p.answer >= static_cast<int>(p.choices.size()))
                fail("a prediction whose answer is not one of its choices", step.title);
        }
        for (const hs::LessonCheck& c : step.checks) {
            if (c.compare == hs::LessonCompare::About && !(c.tolerance > 0))
                fail("an \"about\" check without a tolerance", c.measure);
            if (c.thanPrevious && i == 0)
                fail("a check of the first step against \"previous\"", c.measure);
            if ((c.at && c.at->number < 1) || (c.thanAt && c.thanAt->number < 1))
                fail("an event check at an event number below 1", c.measure);
            if ((c.thanAt && !c.at) || (c.at && (c.fromTime > 0 || c.fromCycles > 0 || c.thanWindow)))
                fail("an event check mixed with a window of the run", c.measure);
            if (c.at ? !hs::isEventQuantity(c.measure) : !hs::findAnalysisMeasure(c.measure))
                fail("a check of a quantity that does not exist", c.measure);
        }
        if (step.seek && step.seek->byEvent && step.seek->number < 1)
            fail("a seek to an event number below 1", std::to_string(step.seek->number));
    }
    const hs::LessonResult again = hs::parseLesson(text, "fuzz");
    if (!again.error.empty() || !(again.lesson == lesson))
        fail("the same text read twice gives another lesson", again.error);
    return 0;
}
