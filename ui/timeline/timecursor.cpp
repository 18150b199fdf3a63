// The time cursor over the recorded history (see timecursor.hpp).
#include "timeline/timecursor.hpp"

#include "qtext.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QAction>

#include <algorithm>

namespace hsui {

namespace {
// The replay's frame: it moves the cursor at 60 Hz, by wall time elapsed times the speed.
constexpr int replayIntervalMs = 16;
} // namespace

TimeCursor::TimeCursor(SimController& controller, QObject* parent) : QObject(parent), m_controller(controller)
{
    const auto action = [this](const QString& text, const QKeySequence& key, const QString& tip, auto slot) {
        auto* a = new QAction(text, this);
        a->setShortcut(key);
        a->setToolTip(QStringLiteral("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    m_sampleBack =
        action(tr("\u25C2 Sample"), QKeySequence(Qt::Key_Left), tr("Step the time cursor back by one output sample"),
               [this] { emit message(stepSample(-1)); });
    m_sampleForward =
        action(tr("Sample \u25B8"), QKeySequence(Qt::Key_Right), tr("Step the time cursor on by one output sample"),
               [this] { emit message(stepSample(+1)); });
    m_sampleBack->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    m_sampleForward->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    m_previous = action(tr("\u25C2 Event"), QKeySequence(Qt::SHIFT | Qt::Key_E),
                        tr("Step back to the previous event (stick, breakaway, reversal, end stop, cavitation)"),
                        [this] { emit message(stepEvent(-1)); });
    m_next = action(tr("Event \u25B8"), QKeySequence(Qt::Key_E),
                    tr("Step to the next event (stick, breakaway, reversal, end stop, cavitation)"),
                    [this] { emit message(stepEvent(+1)); });
    m_back = action(tr("\u25C2\u25C2"), QKeySequence(Qt::SHIFT | Qt::Key_R),
                    tr("Replay backwards from the cursor at the speed of the speed slider"),
                    [this] { replay(m_replay < 0 ? 0 : -1); });
    m_forward = action(tr("\u25B8\u25B8"), QKeySequence(Qt::Key_R),
                       tr("Replay forwards from the cursor at the speed of the speed slider"),
                       [this] { replay(m_replay > 0 ? 0 : +1); });
    m_live = action(tr("Live"), QKeySequence(Qt::Key_L),
                    tr("Take the time cursor off: back to the newest sample, running"), [this] { goLive(); });
    m_mark1 = action(tr("Set mark 1"), QKeySequence(Qt::CTRL | Qt::Key_1), tr("Set mark 1 at the time cursor"),
                     [this] { setMark(1); });
    m_mark2 = action(tr("Set mark 2"), QKeySequence(Qt::CTRL | Qt::Key_2), tr("Set mark 2 at the time cursor"),
                     [this] { setMark(2); });
    m_clearMarks = action(tr("Clear marks"), QKeySequence(), tr("Remove both marks"), [this] { clearMarks(); });
    m_back->setCheckable(true);
    m_forward->setCheckable(true);
    // Shift+arrows step by an event as E / Shift+E do.
    m_previous->setShortcuts({QKeySequence(Qt::SHIFT | Qt::Key_E), QKeySequence(Qt::SHIFT | Qt::Key_Left)});
    m_next->setShortcuts({QKeySequence(Qt::Key_E), QKeySequence(Qt::SHIFT | Qt::Key_Right)});

    m_timer.setTimerType(Qt::PreciseTimer);
    m_timer.setInterval(replayIntervalMs);
    connect(&m_timer, &QTimer::timeout, this, &TimeCursor::tick);
    connect(&m_controller, &SimController::frameReady, this, &TimeCursor::onFrame);
    connect(&m_controller, &SimController::historyCleared, this, &TimeCursor::onCleared);
    // Run takes the cursor off: the views follow the newest sample again.
    connect(&m_controller, &SimController::runningChanged, this, [this](bool running) {
        if (running && !live()) {
            replay(0);
            m_time = std::nan("");
            m_event.reset();
            showActions();
            emit changed();
        }
    });
    showActions();
}

std::optional<hs::Sample> TimeCursor::sample() const
{
    const History& history = m_controller.history();
    if (live() || history.empty())
        return std::nullopt;
    if (m_event && *m_event < m_controller.events().size())
        return m_controller.events().at(*m_event).sample;
    return history.at(history.nearest(m_time));
}

double TimeCursor::anchorTime() const
{
    const History& history = m_controller.history();
    if (!live())
        return m_time;
    return history.empty() ? 0.0 : history.back().t;
}

void TimeCursor::moveTo(double t, std::optional<std::size_t> event)
{
    const History& history = m_controller.history();
    if (history.empty())
        return;
    m_controller.setRunning(false);
    // An event's own time (the record is cut with the history, so it lies within it).
    m_time = event ? t : std::clamp(t, history.at(0).t, history.back().t);
    m_event = event;
    m_eventDropped = m_controller.events().dropped();
    showActions();
    emit changed();
}

QString TimeCursor::timeText(double t) const
{
    return m_timeText ? m_timeText(t) : QStringLiteral("%1 T_c").arg(formatDisplay(t));
}

QString TimeCursor::stepSample(int direction)
{
    const History& history = m_controller.history();
    if (history.empty())
        return tr("No history yet: nothing to step to.");
    std::size_t target;
    if (live()) {
        if (direction > 0)
            return tr("No sample after the newest one yet.");
        target = history.size() >= 2 ? history.size() - 2 : 0;
    } else {
        const std::size_t at = history.lowerBound(m_time); // the first sample at or after the cursor
        const bool onSample = at < history.size() && history.at(at).t == m_time;
        if (direction > 0) {
            target = onSample ? at + 1 : at;
            if (target >= history.size())
                return tr("No later sample: the cursor is on the newest one (Live goes back to running).");
        } else {
            if (at == 0)
                return tr("No earlier sample: the cursor is on the oldest one kept.");
            target = at - 1;
        }
    }
    replay(0);
    moveTo(history.at(target).t, std::nullopt);
    return tr("Sample at t = %1").arg(timeText(history.at(target).t));
}

void TimeCursor::seek(double t)
{
    if (!std::isfinite(t))
        return;
    moveTo(t, std::nullopt);
}

void TimeCursor::seekEvent(std::size_t index)
{
    const EventLog& events = m_controller.events();
    if (index >= events.size())
        return;
    moveTo(events.at(index).event.t, index);
}

QString TimeCursor::describe(std::size_t index) const
{
    const EventLog& events = m_controller.events();
    if (index >= events.size())
        return {};
    const hs::Event& e = events.at(index).event;
    // Its number among the events of its kind since the reset: those of the kind, less the later ones.
    std::size_t later = 0;
    for (std::size_t i = index + 1; i < events.size(); ++i)
        later += events.at(i).event.kind == e.kind;
    return tr("%1 %2 at t = %3 (%4 -> %5)")
        .arg(qs(hs::eventKindName(e.kind)))
        .arg(events.count(e.kind) - later)
        .arg(timeText(e.t), qs(hs::motionName(e.from)), qs(hs::motionName(e.to)));
}

QString TimeCursor::stepEvent(int direction)
{
    const EventLog& events = m_controller.events();
    const History& history = m_controller.history();
    if (history.empty())
        return tr("No history yet: nothing to step to.");
    // Only events whose samples have arrived (the record can run a frame ahead of them).
    const std::size_t usable = events.firstAfter(history.back().t);
    if (usable == 0)
        return tr("No events recorded yet (the record goes back to t = %1).").arg(timeText(history.at(0).t));
    const double from = anchorTime();
    std::optional<std::size_t> target;
    if (direction > 0) {
        // From an event, the next one in the record, even at the same time (a stick and a
        // cavitation start can share an instant).
        const std::size_t i = m_event ? *m_event + 1 : events.firstAfter(from);
        if (i < usable)
            target = i;
    } else {
        const std::size_t i = m_event ? *m_event : std::min(events.firstAtOrAfter(from), usable);
        if (i > 0)
            target = i - 1;
    }
    if (!target) {
        if (live() && direction > 0)
            return tr("No event after the newest sample yet.");
        return direction > 0 ? tr("No later event: the cursor is at or after the last one recorded (Live goes back to "
                                  "the newest sample).")
                             : tr("No earlier event: the cursor is at or before the first one kept (t = %1).")
                                   .arg(timeText(events.at(0).event.t));
    }
    replay(0);
    seekEvent(*target);
    return describe(*target);
}

void TimeCursor::replay(int direction)
{
    direction = direction > 0 ? 1 : direction < 0 ? -1 : 0;
    if (direction != 0 && m_controller.history().empty())
        direction = 0;
    if (direction != 0 && live())
        // From the newest sample only backwards makes sense; forwards waits at the end.
        moveTo(anchorTime(), std::nullopt);
    m_replay = direction;
    if (direction != 0) {
        m_controller.setRunning(false);
        m_wall.start();
        m_timer.start();
    } else {
        m_timer.stop();
    }
    showActions();
    emit changed();
}

void TimeCursor::tick()
{
    const History& history = m_controller.history();
    if (m_replay == 0 || history.empty() || live()) {
        replay(0);
        return;
    }
    const double wall = static_cast<double>(m_wall.nsecsElapsed()) * 1e-9;
    m_wall.start();
    // Speeds are in real time: speed x T_c-units per second of T_c.
    const double rate = m_controller.speed() / m_controller.timeScale();
    const double t = m_time + m_replay * rate * wall;
    const double first = history.at(0).t, last = history.back().t;
    m_time = std::clamp(t, first, last);
    m_event.reset();
    if (t <= first || t >= last) {
        emit message(t >= last ? tr("Replay reached the newest sample (Live runs on from there).")
                               : tr("Replay reached the oldest sample kept (t = %1).").arg(timeText(first)));
        replay(0);
        return;
    }
    emit changed();
}

void TimeCursor::goLive()
{
    replay(0);
    m_time = std::nan("");
    m_event.reset();
    showActions();
    emit changed();
    m_controller.setRunning(true);
}

void TimeCursor::setMark(int which)
{
    if (which < 1 || which > 2 || m_controller.history().empty())
        return;
    m_marks[which - 1] = anchorTime();
    emit message(tr("Mark %1 at t = %2").arg(which).arg(timeText(anchorTime())));
    showActions();
    emit changed();
}

void TimeCursor::clearMarks()
{
    m_marks[0].reset();
    m_marks[1].reset();
    showActions();
    emit changed();
}

std::vector<double> TimeCursor::markTimes() const
{
    std::vector<double> out;
    for (const std::optional<double>& m : m_marks)
        if (m)
            out.push_back(*m);
    return out;
}

std::optional<double> TimeCursor::mark(int which) const
{
    return which >= 1 && which <= 2 ? m_marks[which - 1] : std::nullopt;
}

std::optional<std::pair<double, double>> TimeCursor::markedRange() const
{
    if (!m_marks[0] || !m_marks[1])
        return std::nullopt;
    return std::pair{std::min(*m_marks[0], *m_marks[1]), std::max(*m_marks[0], *m_marks[1])};
}

void TimeCursor::abandonPendingSeek(const QString& why)
{
    if (m_pending == Pending::None)
        return;
    m_seekFailed = tr("seek to %1 not possible: %2").arg(pendingText(), why);
    m_pending = Pending::None;
    emit message(m_seekFailed);
}

void TimeCursor::seekWhenReached(double t)
{
    m_seekFailed.clear();
    m_pending = Pending::Time;
    m_pendingTime = t;
    onFrame();
}

void TimeCursor::seekEventWhenReached(hs::EventKind kind, std::size_t n)
{
    m_seekFailed.clear();
    m_pending = Pending::Event;
    m_pendingKind = kind;
    m_pendingN = n;
    onFrame();
}

QString TimeCursor::pendingText() const
{
    switch (m_pending) {
    case Pending::None: return {};
    case Pending::Time: return tr("t = %1").arg(formatDisplay(m_pendingTime));
    case Pending::Event:
        return tr("%1 event %2 (%3 so far)")
            .arg(qs(hs::eventKindName(m_pendingKind)))
            .arg(m_pendingN)
            .arg(m_controller.events().count(m_pendingKind));
    }
    return {};
}

void TimeCursor::onFrame()
{
    const History& history = m_controller.history();
    const EventLog& events = m_controller.events();
    // The record lost events at its front: the index moves with them (or the event is gone).
    if (m_event && events.dropped() != m_eventDropped) {
        const std::uint64_t lost = events.dropped() - m_eventDropped;
        m_event = *m_event >= lost ? std::optional<std::size_t>(*m_event - lost) : std::nullopt;
        m_eventDropped = events.dropped();
    }
    if (!live() && !history.empty() && m_time < history.at(0).t)
        m_time = history.at(0).t;
    if (m_pending == Pending::None || history.empty())
        return;
    if (m_pending == Pending::Time && history.back().t >= m_pendingTime) {
        m_pending = Pending::None;
        seek(m_pendingTime);
        emit seekDone();
    } else if (m_pending == Pending::Event) {
        const std::optional<std::size_t> i = events.nth(m_pendingKind, m_pendingN);
        if (i && events.at(*i).event.t <= history.back().t) {
            m_pending = Pending::None;
            seekEvent(*i);
            emit message(describe(*i));
            emit seekDone();
        }
    }
}

void TimeCursor::onCleared()
{
    m_timer.stop();
    m_replay = 0;
    m_time = std::nan("");
    m_event.reset();
    m_marks[0].reset();
    m_marks[1].reset();
    showActions();
    emit changed();
}

void TimeCursor::showActions()
{
    const QSignalBlocker b(m_back), f(m_forward);
    m_back->setChecked(m_replay < 0);
    m_forward->setChecked(m_replay > 0);
    m_clearMarks->setEnabled(m_marks[0] || m_marks[1]);
}

} // namespace hsui
