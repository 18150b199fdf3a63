// --seek and --seek-event (see seekoptions.hpp).
#include "timeline/seekoptions.hpp"

#include "lesson.hpp"
#include "qtext.hpp"

#include <cmath>

namespace hsui {

QString eventKindList()
{
    return qs(hs::eventKindNames("|"));
}

SeekTimeParse parseSeekTime(const QString& text)
{
    bool ok = false;
    const double t = text.trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(t) || t < 0 || t > maxSeekTime)
        return {
            std::nullopt,
            QStringLiteral("--seek %1: expected a time from 0 to %2 (nondimensional, T_c)").arg(text).arg(maxSeekTime)};
    return {t, {}};
}

SeekEventParse parseSeekEvent(const QString& text)
{
    const QString usage =
        QStringLiteral("expected KIND:N with KIND one of %1 and N a whole number from 1 to %2 (the N-th event "
                       "of that kind), e.g. stick:3")
            .arg(eventKindList())
            .arg(maxSeekCount);
    const qsizetype colon = text.lastIndexOf(QLatin1Char(':'));
    if (colon < 0)
        return {std::nullopt, QStringLiteral("--seek-event %1: no ':N'; %2").arg(text, usage)};
    const QString kindText = text.left(colon).trimmed().toLower();
    const QString countText = text.mid(colon + 1).trimmed();
    const std::optional<hs::EventKind> kind = hs::findEventKind(kindText.toStdString());
    if (!kind)
        return {std::nullopt,
                QStringLiteral("--seek-event %1: unknown event kind '%2'; %3").arg(text, kindText, usage)};
    bool ok = false;
    const qulonglong n = countText.toULongLong(&ok);
    if (!ok || n < 1 || n > maxSeekCount)
        return {std::nullopt, QStringLiteral("--seek-event %1: bad count '%2'; %3").arg(text, countText, usage)};
    return {SeekEvent{*kind, static_cast<std::size_t>(n)}, {}};
}

} // namespace hsui
