// Guided lessons: JSON files of steps (set up, predict, run, look, explain) whose claims are
// checked against the simulation.
//
//   {"format": "hydroservo-lesson", "version": 1, "title": ..., "summary": ..., "author": ...,
//    "steps": [{"title": ..., "text": ...,
//               "preset": NAME, "set": {KEY: VALUE, ...}, "run": {"cycles": N} | {"duration": T},
//               "predict": {"question": ..., "choices": [...], "answer": INDEX},
//               "check": CHECK | [CHECK, ...],
//               "explain": ...,
//               "seek": {"event": KIND, "number": N} | {"time": T}}, ...]}
//   CHECK = {"measure": PATH | QUANTITY, "at": "KIND:N", "abs": BOOL, "from": T | {"cycles": N},
//            "compare": "greater" | "less" | "about",
//            "than": "previous" | NUMBER | PARAM | {"param": PARAM, "times": X} | {"at": "KIND:N"}
//                    | {"from": T | {"cycles": N}},
//            "tolerance": X, "claim": TEXT}
//
// A step's setup: its preset if it names one, else the setup of the step before (the first step
// starts from the preset "default"); then its "set" (keys and values as in a scenario's
// "parameters"); then its "run" (else the preset's duration or cycles). PATH is a measure of the
// run's analysis (analysisMeasures(): "stuck_fraction", "velocity.amplitude", "peak_p1", ...), the
// same paths as the "analysis" object of hydroservo-cli --summary. "previous" is the same measure
// in the step before. "greater": value > than + tolerance; "less": value < than - tolerance (the
// tolerance is a margin, default 0); "about": |value - than| <= tolerance (required, > 0).
//
// An event check: "at": "KIND:N" (KIND stick, breakaway, reversal, stop = stop_hit, cavitation =
// cavitation_start, or any event kind by its full name; N from 1, among the run's events of that
// kind) reads QUANTITY from the exact state the simulator recorded at that event (the state after
// the transition, evaluated as the GUI's seek-event evaluates it: sampleAt of signals.hpp).
// QUANTITY is a signal of signalTable() by its key (t, z, y, v, p1, p2, friction, driving_force,
// ...), "F_d" (= driving_force, p1 - p2 - K y, docs/model.md (2.10)), or "dwell": the time from
// the event to the next change of motion (at a stick: the dwell until its breakaway). Signals are
// signed (F_d > 0 pushes forward); "abs": true compares |value| (and |the previous step's value|).
// "than" may name a numeric parameter of the step's setup, "stiction", or a multiple of one,
// {"param": "stiction", "times": 0.9}; an event check may compare with the same quantity at another
// event of the same run, {"at": "stick:17"}, and a measure of the run with the same measure over
// another window of it, {"from": {"cycles": 9}}. An event the run does not have makes the lesson malformed
// (CheckOutcome::problem), not a claim that did not hold.
//
// "from" (a measure of the run, not with "at") takes the analysis over [from, end of the run]
// instead of the whole run: T in T_c, or {"cycles": N}, N periods of the step's input sine, to
// leave the start out (for a sine the window is then trimmed to whole periods from its end, as
// docs/model.md (9.1)). Against "previous", the step before is analysed over its own "from". A
// seek names an event kind (stick, breakaway, reversal, stop_hit, stop_release, cavitation_start,
// cavitation_end) and its 1-based number in the run, or a time; verifying a lesson also checks that
// the run has that event.
//
// Reading is strict, as for scenarios: unknown keys, a measure that does not exist, a choice index
// out of range, a "previous" in the first step are refused with the step, the key and the reason.
#pragma once

#include "analysis.hpp"
#include "parameters.hpp"
#include "scenario.hpp"
#include "servo_model.hpp"
#include "signals.hpp"
#include "simulator.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hs {

inline constexpr std::size_t kMaxLessonSteps = 64;
inline constexpr std::size_t kMaxLessonBytes = 1u << 20;

enum class LessonCompare { Greater, Less, About };
std::string_view lessonCompareName(LessonCompare c);

// The event an event check reads at: the number-th event of `kind` in the run (1-based).
struct LessonEventRef {
    EventKind kind = EventKind::Breakaway;
    int number = 1;
    bool operator==(const LessonEventRef&) const = default;
};

// The quantities a check with "at" can read: the signal keys of signalTable(), "F_d" and "dwell".
std::vector<std::string> eventQuantities();
bool isEventQuantity(std::string_view name);
// "dwell": the time from the event to the next change of motion (not a signal).
inline constexpr std::string_view kDwellQuantity = "dwell";
// The signal an event quantity reads ("F_d" is driving_force); null for "dwell" and unknown names.
const SignalSpec* eventQuantitySignal(std::string_view name);
// The preset of a lesson's first step when it names none.
inline constexpr std::string_view kLessonDefaultPreset = "default";
// An event kind by its full name (eventKindName: "stick", ..., "cavitation_end"); null when none.
// The lessons' events and the GUI's --seek-event KIND:N take these names.
std::optional<EventKind> findEventKind(std::string_view name);
// Every full event kind name, in the kinds' order, between `separator`s.
std::string eventKindNames(std::string_view separator);
// "stick", "breakaway", "reversal", "stop", "cavitation" and the full event kind names; null when
// `name` is none of them.
std::optional<EventKind> findEventKindAlias(std::string_view name);
// "breakaway 3" style text of an event reference ("breakaway:3").
std::string eventRefText(const LessonEventRef& at);

struct LessonCheck {
    std::string measure;              // a path of analysisMeasures(); with `at`, one of eventQuantities()
    std::optional<LessonEventRef> at; // "at": read `measure` at this event of the run
    bool absolute = false;            // "abs": compare |value| (and |previous|)
    double fromTime = 0;              // "from": T: the analysis over [T, end]
    double fromCycles = 0;            // "from": {"cycles": N}: over [N 2 pi / w, end]
    LessonCompare compare = LessonCompare::Greater;
    bool thanPrevious = false;            // against the same measure in the step before
    std::string thanParam;                // against a parameter of the step's setup (times thanTimes)
    std::optional<LessonEventRef> thanAt; // against the same quantity at another event of the run
    bool thanWindow = false;              // against the same measure over another window of the run:
    double thanFromTime = 0;              //   "than": {"from": T | {"cycles": N}}
    double thanFromCycles = 0;
    double thanTimes = 1;
    double than = 0; // the number, when !thanPrevious and thanParam is empty
    double tolerance = 0;
    std::string claim; // what the check says, in words (optional)
    bool operator==(const LessonCheck&) const = default;
};

// A choice of a prediction: its text and why it is right or wrong (shown after the run; may be
// empty). In the file a choice is a string, or {"text": ..., "because": ...}.
struct LessonChoice {
    std::string text;
    std::string because;
    bool operator==(const LessonChoice&) const = default;
};

struct LessonPredict {
    std::string question;
    std::vector<LessonChoice> choices;
    int answer = 0; // index into choices
    bool operator==(const LessonPredict&) const = default;
};

struct LessonSeek {
    bool byEvent = true;
    EventKind kind = EventKind::Breakaway;
    int number = 1;  // 1-based, among the events of that kind
    double time = 0; // when !byEvent
    bool operator==(const LessonSeek&) const = default;
};

struct LessonSetting {
    std::string key;
    double value = 0; // a choice parameter: the index of the choice
    bool operator==(const LessonSetting&) const = default;
};

struct LessonStep {
    std::string title;
    std::string text;
    std::string preset; // empty: the setup of the step before
    std::vector<LessonSetting> set;
    double duration = 0; // run: 0 and cycles 0: the preset's
    double cycles = 0;
    std::optional<LessonPredict> predict;
    std::vector<LessonCheck> checks;
    std::string explain;
    std::optional<LessonSeek> seek;
    bool operator==(const LessonStep&) const = default;
};

struct Lesson {
    std::string title;
    std::string summary;
    std::string author;
    std::vector<LessonStep> steps;
    std::uint64_t seed = 0; // FNV-1a of the file's bytes: the choices' shown order (choiceOrder)
    bool operator==(const Lesson&) const = default;
};

struct LessonResult {
    Lesson lesson;
    std::string error; // empty on success: "SOURCE: step N: key: reason"
};

LessonResult parseLesson(std::string_view jsonText, std::string_view sourceName = "lesson");

// The order in which step i's choices are shown: a permutation of 0 .. n - 1, fixed by the lesson's
// seed and the step (a Fisher-Yates shuffle on splitmix64, the same on every platform), so that
// the panel, the report and a re-run agree. Empty for a step without a prediction.
std::vector<std::size_t> choiceOrder(const Lesson& lesson, std::size_t step);
LessonResult loadLessonFile(const std::filesystem::path& file);

// Where lessons are found, in search order: HYDROSERVO_LESSON_DIR if set, the user folder
// ($XDG_DATA_HOME/hydroservo/lessons, else ~/.local/share/hydroservo/lessons), and the installed
// ones beside the executable (<exe dir>/../share/hydroservo/lessons).
std::vector<std::filesystem::path> lessonDirectories(const std::filesystem::path& exeDir);
struct LessonInfo {
    std::string name; // file stem
    std::filesystem::path file;
    std::string title; // empty when the file does not read
    std::string error;
};
// Every lesson of those folders (a name found twice: the first folder wins), sorted by name.
std::vector<LessonInfo> listLessons(const std::vector<std::filesystem::path>& dirs);

// The scenario of step i: the chain of presets and settings described above. Error text when a
// preset is missing or the settings make an invalid set.
ScenarioResult lessonStepScenario(const Lesson& lesson, std::size_t step, const std::filesystem::path& presetDir);

// Every step's setup (lessonStepScenario), before anything runs: the first error (an unknown
// preset, settings that make an invalid set, a run too long or with too many samples), escaped;
// empty when every step can be set up. A lesson with such an error is malformed, not a claim that
// did not hold.
std::string checkLessonSetups(const Lesson& lesson, const std::filesystem::path& presetDir);

// The outcome of one check on the runs of its step (and the step before).
struct CheckOutcome {
    const LessonCheck* check = nullptr;
    double value = 0; // the measure in this step's run (|value| with "abs")
    double than = 0;  // the number compared with (resolved "previous" or parameter)
    bool held = false;
    // Not empty: the check cannot be evaluated on this run (it names an event the run does not
    // have): the lesson is malformed. `held` is then false.
    std::string problem;
};
bool checkHolds(const LessonCheck& check, double value, double than);
std::string describeCheck(const LessonCheck& check, double than); // "stuck_fraction greater than 0.2"
// What a check measures: "stuck_fraction", "|F_d| at breakaway 3".
std::string checkQuantityText(const LessonCheck& check);

struct StepVerification {
    std::string error; // setup or run failure; the step's checks are then not held
    bool cancelled = false;
    Analysis analysis;
    std::vector<CheckOutcome> checks;
    std::string seekProblem;        // the seek names an event the run does not have
    std::optional<double> seekTime; // where the seek lands (the event's exact time, or the time)
    Parameters parameters;          // the step's setup (event checks evaluate the event states in it)
    // The analyses from a later start, for the checks with "from" of this step and of the next
    // (its "previous"): (start time, analysis over [start, end]).
    std::vector<std::pair<double, Analysis>> windows;
    std::vector<Event> events; // the run's event record
    bool ok() const;
    bool malformed() const; // a check has a problem
};
struct LessonVerification {
    std::vector<StepVerification> steps;
    bool ok() const;
    bool malformed() const;
};
// Run step i and evaluate its checks and seek; `previous` is the verification of step i - 1 (for
// checks against "previous"; null: they do not hold). The run's samples go to *samples when given
// (the GUI's report draws them). A set `cancel` ends the run: the result then has error "cancelled".
StepVerification verifyLessonStep(const Lesson& lesson, std::size_t step, const std::filesystem::path& presetDir,
                                  const StepVerification* previous, const std::atomic<bool>* cancel = nullptr,
                                  std::vector<Sample>* samples = nullptr);

// Run every step and evaluate its checks and seek (CheckOutcome::check points into `lesson`).
// `progress` is told each step before it runs; returning false, or a set `cancel` (also seen
// inside a run), stops: the remaining steps are left out.
LessonVerification verifyLesson(const Lesson& lesson, const std::filesystem::path& presetDir,
                                const std::function<bool(std::size_t step)>& progress = {},
                                const std::atomic<bool>* cancel = nullptr);

} // namespace hs
