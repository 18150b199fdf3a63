// The scripted seeks of hydroservo: `--seek T` (a nondimensional time) and `--seek-event KIND:N`
// (the N-th event of a kind since the start), read into values or into a message that names the
// option, what was given and what is valid.
#pragma once

#include "simulator.hpp"

#include <QString>

#include <cstddef>
#include <optional>

namespace hsui {

struct SeekEvent {
    hs::EventKind kind;
    std::size_t n; // 1-based
};

struct SeekTimeParse {
    std::optional<double> time;
    QString error;
};
struct SeekEventParse {
    std::optional<SeekEvent> event;
    QString error;
};

inline constexpr double maxSeekTime = 1e7; // the CLI's longest run
inline constexpr std::size_t maxSeekCount = 1'000'000;

SeekTimeParse parseSeekTime(const QString& text);
SeekEventParse parseSeekEvent(const QString& text);
// "stick|breakaway|reversal|stop_hit|stop_release|cavitation_start|cavitation_end"
QString eventKindList();

} // namespace hsui
