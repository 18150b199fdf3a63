// Guided lessons: the chain of step setups, and the verification of every check and seek on the
// step's run (lesson.hpp). The reader is lesson.cpp.
#include "lesson.hpp"

#include "presets.hpp"
#include "simulator.hpp"
#include "study.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <sstream>

namespace hs {

namespace {

double measureOf(const Analysis& a, const std::string& path)
{
    const AnalysisMeasure* m = findAnalysisMeasure(path);
    return m ? m->read(a) : std::nan("");
}

// The quantity of an event check on a step's run: the event's exact state evaluated in the step's
// parameters (as the GUI's seek-event does), or the dwell to the next change of motion. NaN with
// *problem set when the run has no such event (or the dwell does not end within the run).
double eventValueOf(const StepVerification& v, const LessonCheck& check, std::string* problem)
{
    const LessonEventRef& at = *check.at;
    int seen = 0;
    std::size_t index = v.events.size();
    for (std::size_t k = 0; k < v.events.size(); ++k)
        if (v.events[k].kind == at.kind && ++seen == at.number) {
            index = k;
            break;
        }
    if (index == v.events.size()) {
        *problem = "at " + eventRefText(at) + ": the run has " + std::to_string(seen) + " " +
                   std::string(eventKindName(at.kind)) + " event(s), not " + std::to_string(at.number);
        return std::nan("");
    }
    const Event& e = v.events[index];
    if (check.measure == kDwellQuantity) {
        for (std::size_t k = index + 1; k < v.events.size(); ++k)
            if (v.events[k].from != v.events[k].to)
                return v.events[k].t - e.t;
        *problem =
            "at " + eventRefText(at) + ": the run ends before the motion entered there changes (no dwell to measure)";
        return std::nan("");
    }
    const SignalSpec* signal = eventQuantitySignal(check.measure);
    if (!signal) {
        *problem = "no quantity '" + check.measure + "' at an event";
        return std::nan("");
    }
    const ServoModel model(v.parameters);
    return signal->read(sampleAt(model, e.t, e.state, e.modeAfter()));
}

// Where a check's analysis starts in a step of these parameters (0: the whole run).
double windowStart(const LessonCheck& check, const Parameters& p)
{
    if (check.fromCycles > 0)
        return check.fromCycles * 2 * std::acos(-1.0) / p.omega;
    return check.fromTime;
}

// The analysis a check reads in a step: the whole run's, or the one from its "from".
const Analysis* analysisFor(const StepVerification& v, const LessonCheck& check, std::string* problem)
{
    const double from = windowStart(check, v.parameters);
    if (!(from > 0))
        return &v.analysis;
    for (const auto& [start, analysis] : v.windows)
        if (start == from)
            return &analysis;
    *problem = from >= v.analysis.windowTo
                   ? "from t = " + formatReadable(from) + " is not before the end of the run (" +
                         formatReadable(v.analysis.windowTo) + ")"
                   : "from t = " + formatReadable(from) + ": not analysed in this step";
    return nullptr;
}

// The value a check reads on a step's verification (|value| with "abs").
double checkValueOf(const StepVerification& v, const LessonCheck& check, std::string* problem)
{
    double value = std::nan("");
    if (check.at) {
        value = eventValueOf(v, check, problem);
    } else if (const Analysis* a = analysisFor(v, check, problem)) {
        value = measureOf(*a, check.measure);
    }
    return check.absolute ? std::abs(value) : value;
}

} // namespace

ScenarioResult lessonStepScenario(const Lesson& lesson, std::size_t step, const std::filesystem::path& presetDir)
{
    ScenarioResult result;
    if (step >= lesson.steps.size()) {
        result.error =
            "no step " + std::to_string(step + 1) + " (the lesson has " + std::to_string(lesson.steps.size()) + ")";
        return result;
    }
    // The last step at or before `step` that names a preset starts the chain.
    std::size_t first = step;
    while (first > 0 && lesson.steps[first].preset.empty())
        --first;
    const std::string& presetName =
        lesson.steps[first].preset.empty() ? std::string(kLessonDefaultPreset) : lesson.steps[first].preset;
    result = loadPreset(presetDir, presetName);
    if (!result.error.empty()) {
        result.error =
            "step " + std::to_string(first + 1) + ": preset " + excerptText(presetName) + ": " + result.error;
        return result;
    }
    Scenario& s = result.scenario;
    for (std::size_t i = first; i <= step; ++i) {
        const LessonStep& st = lesson.steps[i];
        for (const LessonSetting& setting : st.set)
            if (const ParamSpec* spec = findParameter(setting.key))
                setValue(s.parameters, *spec, setting.value);
        if (st.duration > 0 || st.cycles > 0) {
            s.duration = st.duration;
            s.cycles = st.cycles;
        }
        const std::vector<std::string> problems = validate(s.parameters);
        if (!problems.empty()) {
            result.error = "step " + std::to_string(i + 1) + ": the settings give an invalid set: " + problems.front();
            return result;
        }
    }
    // A family in the preset is not a lesson step's run: the step runs the scenario itself.
    s.family = {};
    if (std::string error = checkRunLength(s); !error.empty())
        result.error = "step " + std::to_string(step + 1) + ": " + error;
    return result;
}

std::string checkLessonSetups(const Lesson& lesson, const std::filesystem::path& presetDir)
{
    for (std::size_t i = 0; i < lesson.steps.size(); ++i)
        if (const ScenarioResult r = lessonStepScenario(lesson, i, presetDir); !r.error.empty())
            return printableText(r.error);
    return {};
}

bool checkHolds(const LessonCheck& check, double value, double than)
{
    if (!std::isfinite(value) || !std::isfinite(than))
        return false;
    switch (check.compare) {
    case LessonCompare::Greater: return value > than + check.tolerance;
    case LessonCompare::Less: return value < than - check.tolerance;
    case LessonCompare::About: return std::abs(value - than) <= check.tolerance;
    }
    return false;
}

std::string describeCheck(const LessonCheck& check, double than)
{
    const std::string quantity = checkQuantityText(check);
    std::string text = quantity + " " + std::string(lessonCompareName(check.compare)) + " than ";
    if (check.compare == LessonCompare::About)
        text = quantity + " about ";
    if (check.thanPrevious)
        text += "the previous step's (" + formatReadable(than) + ")";
    else if (check.thanWindow)
        text += "the same " +
                (check.thanFromCycles > 0 ? "after " + formatReadable(check.thanFromCycles) + " cycle(s)"
                                          : "from t = " + formatReadable(check.thanFromTime)) +
                " (" + formatReadable(than) + ")";
    else if (check.thanAt)
        text += "the value at " + eventRefText(*check.thanAt) + " (" + formatReadable(than) + ")";
    else if (!check.thanParam.empty())
        text += (check.thanTimes == 1 ? "" : formatReadable(check.thanTimes) + " ") + check.thanParam + " (" +
                formatReadable(than) + ")";
    else
        text += formatReadable(than);
    if (check.tolerance > 0)
        text += (check.compare == LessonCompare::About ? " +- " : " by more than ") + formatReadable(check.tolerance);
    return text;
}

bool StepVerification::ok() const
{
    return error.empty() && seekProblem.empty() &&
           std::all_of(checks.begin(), checks.end(), [](const CheckOutcome& c) { return c.held; });
}

bool StepVerification::malformed() const
{
    return std::any_of(checks.begin(), checks.end(), [](const CheckOutcome& c) { return !c.problem.empty(); });
}

bool LessonVerification::ok() const
{
    return std::all_of(steps.begin(), steps.end(), [](const StepVerification& s) { return s.ok(); });
}

bool LessonVerification::malformed() const
{
    return std::any_of(steps.begin(), steps.end(), [](const StepVerification& s) { return s.malformed(); });
}

StepVerification verifyLessonStep(const Lesson& lesson, std::size_t i, const std::filesystem::path& presetDir,
                                  const StepVerification* previous, const std::atomic<bool>* cancel,
                                  std::vector<Sample>* samples)
{
    StepVerification v;
    if (i >= lesson.steps.size()) {
        v.error = "no step " + std::to_string(i + 1);
        return v;
    }
    const LessonStep& step = lesson.steps[i];
    const ScenarioResult setup = lessonStepScenario(lesson, i, presetDir);
    if (!setup.error.empty()) {
        v.error = setup.error;
    } else {
        RunOptions options;
        options.cancel = cancel;
        RunOutcome run = runScenario(setup.scenario, options);
        if (run.status == AdvanceStatus::Cancelled) {
            v.error = "cancelled";
            v.cancelled = true;
        } else if (!run.ok()) {
            v.error = "step " + std::to_string(i + 1) + ": the run failed: " + run.message;
        } else {
            v.analysis = analyse(run.samples, setup.scenario.parameters);
            v.parameters = setup.scenario.parameters;
            v.events = std::move(run.events);
            // The windows of this step's checks and of the next step's (their "previous").
            std::vector<double> starts;
            for (std::size_t k = i; k < std::min(i + 2, lesson.steps.size()); ++k)
                for (const LessonCheck& c : lesson.steps[k].checks)
                    if (!c.at && (k == i || c.thanPrevious)) {
                        starts.push_back(windowStart(c, v.parameters));
                        if (k == i && c.thanWindow) {
                            LessonCheck other = c;
                            other.fromTime = c.thanFromTime;
                            other.fromCycles = c.thanFromCycles;
                            starts.push_back(windowStart(other, v.parameters));
                        }
                    }
            for (const double from : starts) {
                if (!(from > 0))
                    continue;
                if (from >= run.time ||
                    std::any_of(v.windows.begin(), v.windows.end(), [from](const auto& w) { return w.first == from; }))
                    continue;
                v.windows.emplace_back(from, analyse(run.samples, setup.scenario.parameters, {from, 0}));
            }
            if (step.seek) {
                if (!step.seek->byEvent) {
                    if (step.seek->time > run.time)
                        v.seekProblem = "seek: time " + formatReadable(step.seek->time) +
                                        " is after the end of the run (" + formatReadable(run.time) + ")";
                    else
                        v.seekTime = step.seek->time;
                } else {
                    int seen = 0;
                    for (const Event& e : v.events)
                        if (e.kind == step.seek->kind && ++seen == step.seek->number) {
                            v.seekTime = e.t;
                            break;
                        }
                    if (!v.seekTime)
                        v.seekProblem = "seek: the run has " + std::to_string(seen) + " " +
                                        std::string(eventKindName(step.seek->kind)) + " event(s), not " +
                                        std::to_string(step.seek->number);
                }
            }
            if (samples)
                *samples = std::move(run.samples);
        }
    }
    for (const LessonCheck& check : step.checks) {
        std::string problemOther;
        CheckOutcome c;
        c.check = &check;
        c.value = v.error.empty() ? checkValueOf(v, check, &c.problem) : std::nan("");
        if (check.thanPrevious) {
            std::string problemBefore;
            c.than =
                previous && previous->error.empty() ? checkValueOf(*previous, check, &problemBefore) : std::nan("");
            if (!problemBefore.empty() && c.problem.empty())
                c.problem = "in the step before: " + problemBefore;
        } else if (check.thanWindow) {
            LessonCheck other = check;
            other.fromTime = check.thanFromTime;
            other.fromCycles = check.thanFromCycles;
            c.than =
                v.error.empty() ? checkValueOf(v, other, c.problem.empty() ? &c.problem : &problemOther) : std::nan("");
        } else if (check.thanAt) {
            LessonCheck other = check;
            other.at = check.thanAt;
            c.than =
                v.error.empty() ? checkValueOf(v, other, c.problem.empty() ? &c.problem : &problemOther) : std::nan("");
        } else if (!check.thanParam.empty()) {
            const ParamSpec* spec = findParameter(check.thanParam);
            c.than = v.error.empty() && spec ? check.thanTimes * getValue(v.parameters, *spec) : std::nan("");
        } else {
            c.than = check.than;
        }
        c.held = v.error.empty() && c.problem.empty() && checkHolds(check, c.value, c.than);
        v.checks.push_back(c);
    }
    return v;
}

LessonVerification verifyLesson(const Lesson& lesson, const std::filesystem::path& presetDir,
                                const std::function<bool(std::size_t step)>& progress, const std::atomic<bool>* cancel)
{
    LessonVerification out;
    for (std::size_t i = 0; i < lesson.steps.size(); ++i) {
        if ((progress && !progress(i)) || (cancel && cancel->load()))
            break;
        StepVerification v =
            verifyLessonStep(lesson, i, presetDir, out.steps.empty() ? nullptr : &out.steps.back(), cancel);
        if (v.cancelled)
            break;
        out.steps.push_back(std::move(v));
    }
    return out;
}

} // namespace hs
