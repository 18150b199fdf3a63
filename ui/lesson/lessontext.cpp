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
    return tr("%1: %2: measured %3")
        .arg(outcome.held ? tr("held") : tr("did not hold"), what, qs(hs::formatReadable(outcome.value)));
}

QString predictionLine(const hs::LessonPredict& predict, std::optional<int> chosen)
{
    const QString answer = qs(predict.choices.at(static_cast<std::size_t>(predict.answer)).text);
    if (!chosen)
        return tr("No prediction given. The answer: %1.").arg(answer);
    const QString mine = qs(predict.choices.at(static_cast<std::size_t>(*chosen)).text);
    if (*chosen == predict.answer)
        return tr("You predicted: %1. Right!").arg(mine);
    return tr("You predicted: %1. The answer: %2.").arg(mine, answer);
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
    return tr("The cursor is on %1 %2 at t = %3 T_c.").arg(qs(hs::eventKindName(step.seek->kind))).arg(step.seek->number).arg(at);
}

} // namespace hsui
