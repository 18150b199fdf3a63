// The one time cursor over the whole recorded history: where it stands (live, at a time, or on a
// recorded event), replay from it forwards or backwards at the speed of the control bar (0.001x
// slow motion to 1000x), stepping to the next or previous event, the two marks, and the scripted
// seeks of --seek and --seek-event. The state at the cursor is the event's own sample when it
// stands on an event (its exact time and state from the model's event record), else the history's
// nearest sample. Any move pauses the run; Live (or Run) takes the cursor off and runs again; a
// reset clears the cursor and the marks, as the history is cleared (a pending scripted seek waits on).
#pragma once

#include "sim/eventlog.hpp"

#include <QElapsedTimer>
#include <QList>
#include <QObject>
#include <QString>
#include <QTimer>

#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>
#include <utility>

class QAction;

namespace hsui {

class SimController;

class TimeCursor : public QObject {
    Q_OBJECT
public:
    explicit TimeCursor(SimController& controller, QObject* parent = nullptr);

    // Live: no cursor, the views show the newest sample.
    bool live() const { return !std::isfinite(m_time); }
    double time() const { return m_time; } // nondimensional; NaN when live
    // The event the cursor stands on (index into the controller's EventLog), if any.
    std::optional<std::size_t> eventIndex() const { return m_event; }
    // The state shown at the cursor: the event's sample on an event, else the nearest sample.
    std::optional<hs::Sample> sample() const;

    // Pause and put the cursor at t (clamped to the recorded history).
    void seek(double t);
    // Pause and put the cursor on event `index` of the record: its exact time and state.
    void seekEvent(std::size_t index);
    // Step to the next (+1) or previous (-1) event from the cursor (from the newest sample when
    // live); at either end of the record the cursor stays and the message says so. Returns the
    // status-bar message naming the event.
    QString stepEvent(int direction);
    // How the messages write a time (nondimensional t in): "33.09 T_c" by default; the main window
    // gives the display units' ("0.0385 s" in physical units).
    void setTimeFormat(std::function<QString(double)> format) { m_timeText = std::move(format); }
    QString timeText(double t) const;
    // Step to the next (+1) or previous (-1) output sample from the cursor (from the newest sample
    // when live; from an event, the sample after or before its instant). The message names the
    // time, or why the cursor stays (at either end of the record).
    QString stepSample(int direction);
    // Replay: +1 forwards, -1 backwards, 0 stop; it stops by itself at either end of the history.
    void replay(int direction);
    int replayDirection() const { return m_replay; }
    // Off the cursor, back to the newest sample, running.
    void goLive();

    // Marks 1 and 2 at the cursor (at the newest sample when live).
    void setMark(int which);
    void clearMarks();
    std::optional<double> mark(int which) const;
    // The marks that are set, mark 1 first (nondimensional).
    std::vector<double> markTimes() const;
    // The time range between the two marks, earlier first, when both are set.
    std::optional<std::pair<double, double>> markedRange() const;

    // Scripted use: once the run has reached time t (or recorded the n-th event of a kind), pause
    // and seek there. seekPending() until then; pendingText() says what is awaited.
    void seekWhenReached(double t);
    void seekEventWhenReached(hs::EventKind kind, std::size_t n);
    bool seekPending() const { return m_pending != Pending::None; }
    // Forget a scripted seek not yet arrived (a lesson step left before its run ended).
    void cancelPendingSeek() { m_pending = Pending::None; }
    // Give a scripted seek up because the run cannot get there (it paused at the end of a family
    // before the target): seekFailed() says why, and seekPending() is false.
    void abandonPendingSeek(const QString& why);
    QString seekFailed() const { return m_seekFailed; }
    QString pendingText() const;

    // The status text of an event: "breakaway 3 at t = 12.5 T_c (stuck -> slipping forward)".
    QString describe(std::size_t index) const;

    // The toolbar's buttons (event steps, replay, Live), and the menu's entries (those and the marks).
    QList<QAction*> toolbarActions() const { return {m_previous, m_next, m_back, m_forward, m_live}; }
    QList<QAction*> menuActions() const
    {
        return toolbarActions() << m_sampleBack << m_sampleForward << m_mark1 << m_mark2 << m_clearMarks;
    }
    QAction* previousAction() const { return m_previous; }
    // \u2190 / \u2192: one sample back / forward. Their shortcut is Qt::WidgetWithChildrenShortcut: the
    // main window adds them to the views whose keys they are (the plots and the timeline, the
    // servo, the friction views), so that a focused slider or text field keeps its arrow keys.
    QAction* sampleBackAction() const { return m_sampleBack; }
    QAction* sampleForwardAction() const { return m_sampleForward; }
    QAction* nextAction() const { return m_next; }
    QAction* replayBackAction() const { return m_back; }
    QAction* replayForwardAction() const { return m_forward; }
    QAction* liveAction() const { return m_live; }
    QAction* mark1Action() const { return m_mark1; }
    QAction* mark2Action() const { return m_mark2; }
    QAction* clearMarksAction() const { return m_clearMarks; }

signals:
    void changed();                    // cursor, marks or replay changed
    void message(const QString& text); // for the status bar
    void seekDone();                   // a scripted seek arrived

private:
    void moveTo(double t, std::optional<std::size_t> event);
    void onFrame();
    void onCleared();
    void tick();
    double anchorTime() const; // the cursor, or the newest sample when live
    void showActions();

    SimController& m_controller;
    double m_time = std::nan("");
    std::optional<std::size_t> m_event;
    // An event index is valid for the record as it was: events dropped at its front shift it.
    std::uint64_t m_eventDropped = 0;
    std::optional<double> m_marks[2];
    int m_replay = 0;
    QTimer m_timer;
    QElapsedTimer m_wall;
    enum class Pending { None, Time, Event };
    Pending m_pending = Pending::None;
    QString m_seekFailed;
    double m_pendingTime = 0;
    hs::EventKind m_pendingKind = hs::EventKind::Stick;
    std::size_t m_pendingN = 0;
    QAction* m_previous = nullptr;
    std::function<QString(double)> m_timeText;
    QAction* m_sampleBack = nullptr;
    QAction* m_sampleForward = nullptr;
    QAction* m_next = nullptr;
    QAction* m_back = nullptr;
    QAction* m_forward = nullptr;
    QAction* m_live = nullptr;
    QAction* m_mark1 = nullptr;
    QAction* m_mark2 = nullptr;
    QAction* m_clearMarks = nullptr;
};

} // namespace hsui
