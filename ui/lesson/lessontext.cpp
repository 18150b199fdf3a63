// The words of a step's outcome (see lessontext.hpp).
#include "lesson/lessontext.hpp"

#include "parameters.hpp"
#include "qtext.hpp"

#include <QCoreApplication>

namespace hsui {

namespace {
QString tr(const char* text)
{
    return QCoreApplication::translate("LessonText", text);
}
} // namespace

QString checkLine(const hs::CheckOutcome& outcome)
{
    const hs::LessonCheck& check = *outcome.check;
    const QString test = qs(hs::describeCheck(check, outcome.than));
    const QString what = check.claim.empty() ? test : tr("%1 (%2)").arg(qs(check.claim), test);
    if (!outcome.problem.empty())
        return tr("cannot be evaluated: %1: %2").arg(what, qs(outcome.problem));
    return tr("%1: %2: measured %3")
        .arg(outcome.held ? tr("held") : tr("did not hold"), what, qs(hs::formatReadable(outcome.value)));
}

namespace {
// " Because ..." of a choice, or nothing.
QString because(const hs::LessonChoice& c)
{
    return c.because.empty() ? QString() : QLatin1Char(' ') + qs(c.because);
}
} // namespace

QString predictionLine(const hs::LessonPredict& predict, std::optional<int> chosen, bool evidence)
{
    const hs::LessonChoice& right = predict.choices.at(static_cast<std::size_t>(predict.answer));
    const QString answer = qs(right.text);
    if (!chosen)
        return tr("No prediction given. The answer: %1.%2").arg(answer, because(right));
    const hs::LessonChoice& mine = predict.choices.at(static_cast<std::size_t>(*chosen));
    if (*chosen == predict.answer)
        return tr("You predicted: %1. Right!%2").arg(qs(mine.text), because(mine));
    return tr("You predicted: %1. Wrong:%2 The answer: %3.%4%5")
        .arg(qs(mine.text), because(mine), answer, because(right),
             evidence ? tr(" The cursor is on the evidence: look at the plots there.") : QString());
}

QString choiceVerdict(const hs::LessonPredict& predict, std::size_t choice)
{
    const hs::LessonChoice& c = predict.choices.at(choice);
    const bool right = static_cast<int>(choice) == predict.answer;
    return (right ? tr("Right.") : tr("Wrong.")) + because(c);
}

QString seekLine(const hs::LessonStep& step, const hs::StepVerification& verification)
{
    if (!step.seek)
        return {};
    if (!verification.seekProblem.empty())
        return qs(verification.seekProblem);
    if (!verification.seekTime)
        return {};
    const QString at = qs(hs::formatReadable(*verification.seekTime));
    if (!step.seek->byEvent)
        return tr("The cursor is at t = %1 T_c.").arg(at);
    return tr("The cursor is on %1 %2 at t = %3 T_c.")
        .arg(qs(hs::eventKindName(step.seek->kind)))
        .arg(step.seek->number)
        .arg(at);
}

} // namespace hsui
