// The words of a lesson step's outcome, in one home for the lesson panel and the lesson report: a
// check with its measured value and whether it held, the student's prediction beside the answer,
// and where the cursor was put. Values are the model's (nondimensional), as hydroservo-cli lesson
// --verify prints them.
#pragma once

#include "lesson.hpp"
#include "simulator.hpp"

#include <QString>

#include <optional>

namespace hsui {

// "held: two stick phases per period (stick_phases about 20 +- 0.5): measured 20", or for a check
// that names an event the run does not have "cannot be evaluated: ...: <why>"
QString checkLine(const hs::CheckOutcome& outcome);
// "You predicted: Twice. Right! <because>", "You predicted: Once. Wrong: <because> The answer:
// Twice. <because>" (with `evidence`, the step puts the cursor on it: " The cursor is on the
// evidence: ...") or "No prediction given. The answer: Twice. <because>".
QString predictionLine(const hs::LessonPredict& predict, std::optional<int> chosen, bool evidence = false);
// What the lesson says of one choice after the run: "Right. <because>" or "Wrong. <because>".
QString choiceVerdict(const hs::LessonPredict& predict, std::size_t choice);
// "The cursor is on stick 3 at t = 47.0058 T_c." (empty for a step without a seek)
QString seekLine(const hs::LessonStep& step, const hs::StepVerification& verification);

} // namespace hsui
