// The time cursor over the whole recorded history (issue 10, section 2): the state strip's
// classification and runs, the timeline's time <-> x mapping, the bounded event record, and in
// the main window (the seeks are in tst_timeline_seek.cpp): dragging the timeline
// pauses and moves the cursor, the plots follow it, event steps go in order and stop at the ends,
// replay runs both ways, and a reset clears the events and the marks. (The seek to a time and
// the replay need no window: they are tested on the time cursor alone, with a SimController.)
#include "controls/controlbar.hpp"
#include "friction/frictionviews.hpp"
#include "io/slideexport.hpp"
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "plot/plotpanel.hpp"
#include "presets.hpp"
#include "sim/eventlog.hpp"
#include "sim/simcontroller.hpp"
#include "simulator.hpp"
#include "timeline/seekoptions.hpp"
#include "timeline/statestrip.hpp"
#include "timeline/timecursor.hpp"
#include "timeline/timelinewidget.hpp"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QProcess>
#include <QStatusBar>
#include <QSignalSpy>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <vector>

Q_DECLARE_METATYPE(hs::Motion)
Q_DECLARE_METATYPE(hs::EventKind)
Q_DECLARE_METATYPE(hsui::StripState)

#include "timeline_support.hpp"

class TestTimeline : public QObject {
    Q_OBJECT
private slots:
    void stripState_data();
    void stripState();
    void stateRunsAndColumns();
    void stateRunsMeetAtTheEvents();
    void timeAxisMap();
    void eventLogBounded();
    void followWindowEnd();
    void dragPausesAndMoves();
    void plotsFollowCursor();
    void stepOrderAndEnds();
    void replayDirection();
    void marksAndReset();
    void keysStepAndMark();
    void scrubFullHistory();
};

void TestTimeline::stripState_data()
{
    QTest::addColumn<hs::Motion>("motion");
    QTest::addColumn<bool>("cav1");
    QTest::addColumn<bool>("cav2");
    QTest::addColumn<hsui::StripState>("expected");
    using M = hs::Motion;
    using S = hsui::StripState;
    QTest::newRow("forward") << M::SlipForward << false << false << S::SlipForward;
    QTest::newRow("backward") << M::SlipBackward << false << false << S::SlipBackward;
    QTest::newRow("stuck") << M::Stuck << false << false << S::Stuck;
    QTest::newRow("upper stop") << M::StopHigh << false << false << S::AtStop;
    QTest::newRow("lower stop") << M::StopLow << false << false << S::AtStop;
    // A cavitating chamber is named before the motion.
    QTest::newRow("stuck, chamber 1 cavitating") << M::Stuck << true << false << S::Cavitating;
    QTest::newRow("forward, chamber 2 cavitating") << M::SlipForward << false << true << S::Cavitating;
    QTest::newRow("at a stop, both cavitating") << M::StopLow << true << true << S::Cavitating;
}

void TestTimeline::stripState()
{
    QFETCH(hs::Motion, motion);
    QFETCH(bool, cav1);
    QFETCH(bool, cav2);
    QFETCH(hsui::StripState, expected);
    QCOMPARE(hsui::stripState(sampleAt(1.0, motion, cav1, cav2)), expected);
}

void TestTimeline::stateRunsMeetAtTheEvents()
{
    // Samples every 1.0: forward at 0..3, stuck at 4..6, forward again from 7; the stick happened
    // at 3.4 and the breakaway at 6.7, between samples.
    hsui::History history(100);
    std::vector<hs::Sample> samples;
    for (int i = 0; i < 10; ++i)
        samples.push_back(sampleAt(i, i >= 4 && i <= 6 ? hs::Motion::Stuck : hs::Motion::SlipForward));
    history.append(samples);
    hsui::EventLog events;
    hsui::RecordedEvent stick, breakaway;
    stick.event.t = 3.4;
    stick.event.kind = hs::EventKind::Stick;
    stick.event.from = hs::Motion::SlipForward;
    stick.event.to = hs::Motion::Stuck;
    breakaway.event.t = 6.7;
    breakaway.event.kind = hs::EventKind::Breakaway;
    breakaway.event.from = hs::Motion::Stuck;
    breakaway.event.to = hs::Motion::SlipForward;
    const hsui::RecordedEvent both[] = {stick, breakaway};
    events.append(both);
    hsui::StateRuns runs;
    runs.update(history, &events);
    QCOMPARE(runs.runs().size(), std::size_t(3));
    QCOMPARE(runs.runs()[0].to, 3.4);
    QCOMPARE(runs.runs()[1].state, hsui::StripState::Stuck);
    QCOMPARE(runs.runs()[1].from, 3.4);
    QCOMPARE(runs.runs()[1].to, 6.7);
    QCOMPARE(runs.runs()[2].from, 6.7);
    // Without the events: at the samples.
    hsui::StateRuns bySamples;
    bySamples.update(history);
    QCOMPARE(bySamples.runs()[1].from, 4.0);
    QCOMPARE(bySamples.runs()[1].to, 7.0);
}

void TestTimeline::stateRunsAndColumns()
{
    // 0..9 stuck, 10..19 forward, 20..29 stuck (one sample per time unit), in a ring of 25 samples:
    // the first 5 samples are dropped.
    hsui::History history(25);
    std::vector<hs::Sample> samples;
    for (int i = 0; i < 30; ++i)
        samples.push_back(sampleAt(i, i >= 10 && i < 20 ? hs::Motion::SlipForward : hs::Motion::Stuck));
    history.append(std::span<const hs::Sample>(samples).first(12));
    hsui::StateRuns runs;
    runs.update(history);
    QCOMPARE(runs.runs().size(), std::size_t(2));
    history.append(std::span<const hs::Sample>(samples).subspan(12));
    runs.update(history);
    QCOMPARE(history.at(0).t, 5.0);
    QCOMPARE(runs.runs().size(), std::size_t(3));
    QCOMPARE(runs.runs()[0].state, hsui::StripState::Stuck);
    QCOMPARE(runs.runs()[0].from, 5.0); // cut at the oldest sample kept
    QCOMPARE(runs.runs()[0].to, 10.0);
    QCOMPARE(runs.runs()[1].state, hsui::StripState::SlipForward);
    QCOMPARE(runs.runs()[1].from, 10.0);
    QCOMPARE(runs.runs()[1].to, 20.0);
    QCOMPARE(runs.runs()[2].to, 29.0);
    // Over [5, 29] in 24 columns of 1: column 4 is [9, 10] stuck, column 5 [10, 11] forward.
    const hsui::TimeAxisMap map = hsui::timelineSpan(history, 0, 24);
    QCOMPARE(map.t0, 5.0);
    QCOMPARE(map.t1, 29.0);
    std::vector<std::array<float, hsui::kStripStates>> columns;
    runs.columns(map, 24, columns);
    QCOMPARE(columns.size(), std::size_t(24));
    const auto stuck = static_cast<std::size_t>(hsui::StripState::Stuck);
    const auto forward = static_cast<std::size_t>(hsui::StripState::SlipForward);
    QCOMPARE(columns[4][stuck], 1.0f);
    QCOMPARE(columns[4][forward], 0.0f);
    QCOMPARE(columns[5][forward], 1.0f);
    QCOMPARE(columns[15][stuck], 1.0f);
    // Half columns: 2 columns over [5, 29] are 12 units each; the first holds 5 stuck, 7 forward.
    runs.columns(map, 2, columns);
    QCOMPARE(columns[0][stuck], 5.0f / 12.0f);
    QCOMPARE(columns[0][forward], 7.0f / 12.0f);
    // A clear starts afresh.
    history.clear();
    runs.update(history);
    QVERIFY(runs.runs().empty());
}

void TestTimeline::timeAxisMap()
{
    // The span is the whole history, not the plotted window.
    hsui::History history(100);
    std::vector<hs::Sample> samples;
    for (int i = 0; i <= 50; ++i)
        samples.push_back(sampleAt(10.0 + 2.0 * i, hs::Motion::Stuck));
    history.append(samples);
    const hsui::TimeAxisMap map = hsui::timelineSpan(history, 84, 1084);
    QCOMPARE(map.t0, 10.0);
    QCOMPARE(map.t1, 110.0);
    QCOMPARE(map.x(10.0), 84.0);
    QCOMPARE(map.x(110.0), 1084.0);
    QCOMPARE(map.x(60.0), 584.0);
    QCOMPARE(map.t(584.0), 60.0);
    QCOMPARE(map.t(0.0), 10.0);     // clamped
    QCOMPARE(map.t(5000.0), 110.0); // clamped
    for (double t : {10.0, 33.3, 77.7, 110.0})
        QVERIFY(std::abs(map.t(map.x(t)) - t) < 1e-12);
    // An empty history: a span of the minimum length from 0.
    const hsui::TimeAxisMap empty = hsui::timelineSpan(hsui::History(4), 0, 100, 1.0);
    QCOMPARE(empty.t0, 0.0);
    QCOMPARE(empty.t1, 1.0);
}

void TestTimeline::eventLogBounded()
{
    hsui::EventLog log(4);
    std::vector<hsui::RecordedEvent> events;
    const hs::EventKind kinds[] = {hs::EventKind::Stick, hs::EventKind::Breakaway};
    for (int i = 0; i < 6; ++i) {
        hsui::RecordedEvent e{};
        e.event.t = i;
        e.event.kind = kinds[i % 2];
        events.push_back(e);
    }
    log.append(events);
    // The cap keeps the newest 4 (t = 2..5); counts and numbers stay those since the reset.
    QCOMPARE(log.size(), std::size_t(4));
    QCOMPARE(log.at(0).event.t, 2.0);
    QCOMPARE(log.dropped(), std::uint64_t(2));
    QCOMPARE(log.count(hs::EventKind::Stick), std::size_t(3));
    QVERIFY(!log.nth(hs::EventKind::Stick, 1));                      // t = 0, dropped
    QCOMPARE(*log.nth(hs::EventKind::Stick, 2), std::size_t(0));     // t = 2
    QCOMPARE(*log.nth(hs::EventKind::Breakaway, 3), std::size_t(3)); // t = 5
    QVERIFY(!log.nth(hs::EventKind::Breakaway, 4));
    QCOMPARE(log.firstAfter(3.0), std::size_t(2));
    QCOMPARE(log.firstAtOrAfter(3.0), std::size_t(1));
    // Events older than the oldest sample kept go.
    log.dropBefore(4.0);
    QCOMPARE(log.size(), std::size_t(2));
    QCOMPARE(log.at(0).event.t, 4.0);
    QCOMPARE(log.count(hs::EventKind::Stick), std::size_t(3));
    log.clear();
    QCOMPARE(log.count(hs::EventKind::Stick), std::size_t(0));
    QCOMPARE(log.dropped(), std::uint64_t(0));
}

void TestTimeline::followWindowEnd()
{
    // Inside the window: it holds still.
    QCOMPARE(hsui::followWindowEnd(100, 200, 150, 500), 200.0);
    // Before it or after it: centred on the cursor.
    QCOMPARE(hsui::followWindowEnd(100, 200, 20, 500), 70.0);
    QCOMPARE(hsui::followWindowEnd(100, 200, 300, 500), 350.0);
    // Never past the newest window end.
    QCOMPARE(hsui::followWindowEnd(100, 200, 480, 500), 500.0);
}

void TestTimeline::dragPausesAndMoves()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1280, 720);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    runUntil(w, 2000.0);
    w.controller().setRunning(true);
    QVERIFY(w.controller().isRunning());
    hsui::TimelineWidget& timeline = w.timeline();
    const QRect strip = timeline.stripRect();
    const int x0 = strip.left() + strip.width() / 4, x1 = strip.left() + strip.width() / 2;
    QTest::mousePress(&timeline, Qt::LeftButton, {}, QPoint(x0, strip.center().y()));
    QVERIFY(!w.controller().isRunning());
    QVERIFY(!w.timeCursor().live());
    const hsui::TimeAxisMap map = timeline.map();
    const double pixel = (map.t1 - map.t0) / (map.x1 - map.x0);
    QVERIFY2(std::abs(w.timeCursor().time() - map.t(x0)) <= (hsui::TimelineWidget::snapPixels + 1) * pixel,
             qPrintable(QStringLiteral("cursor %1, pressed at %2").arg(w.timeCursor().time()).arg(map.t(x0))));
    // Dragging moves it (QTest::mouseMove carries no button: send the move event itself).
    QMouseEvent move(QEvent::MouseMove, QPointF(x1, strip.center().y()),
                     timeline.mapToGlobal(QPointF(x1, strip.center().y())), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(&timeline, &move);
    QTest::mouseRelease(&timeline, Qt::LeftButton, {}, QPoint(x1, strip.center().y()));
    const hsui::TimeAxisMap after = timeline.map();
    QVERIFY(std::abs(w.timeCursor().time() - after.t(x1)) <= (hsui::TimelineWidget::snapPixels + 1) * pixel);
    // The span is the whole history: the first quarter of the strip lies before the plotted window.
    QVERIFY(after.t0 <= w.controller().history().at(0).t && after.t1 >= w.controller().history().back().t);
    // Run takes the cursor off.
    w.controlBar().runAction()->setChecked(true);
    QVERIFY(w.timeCursor().live());
}

void TestTimeline::plotsFollowCursor()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    runUntil(w, 3000.0);
    const double length = w.plotPanel().windowLength();
    QVERIFY(length < 1000);
    // A time far before the window: the plots move to show it.
    w.timeCursor().seek(500.0);
    hsui::TimeWindow shown = w.plotPanel().shownWindow();
    QVERIFY2(shown.t0 <= 500.0 && 500.0 <= shown.t1,
             qPrintable(QStringLiteral("[%1, %2]").arg(shown.t0).arg(shown.t1)));
    QVERIFY(std::abs(shown.t1 - shown.t0 - length) < 1e-9 * length);
    // A move inside the window keeps it still.
    w.timeCursor().seek(500.0 + 0.2 * length);
    QCOMPARE(w.plotPanel().shownWindow().t1, shown.t1);
    // Live: the window ends at the newest sample again.
    w.timeCursor().goLive();
    w.controller().setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(w.controller()));
    QTRY_VERIFY(w.plotPanel().shownWindow().t1 >= w.controller().history().back().t - length / 100);
}

void TestTimeline::stepOrderAndEnds()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    runUntil(w, 400.0);
    hsui::TimeCursor& cursor = w.timeCursor();
    const hsui::EventLog& events = w.controller().events();
    const double newest = w.controller().history().back().t;
    const std::size_t usable = events.firstAfter(newest);
    QVERIFY(usable >= 4);
    // Live: nothing after the newest sample; back steps to the last event recorded.
    QVERIFY(cursor.stepEvent(+1).contains(QStringLiteral("No event after")));
    QVERIFY(cursor.live());
    QString text = cursor.stepEvent(-1);
    QCOMPARE(*cursor.eventIndex(), usable - 1);
    QVERIFY2(text.startsWith(QString::fromUtf8(hs::eventKindName(events.at(usable - 1).event.kind).data())),
             qPrintable(text));
    QVERIFY(text.contains(QStringLiteral("->")));
    // Then every earlier event in order, each at its own time.
    for (std::size_t i = usable - 1; i-- > 0;) {
        cursor.stepEvent(-1);
        QCOMPARE(*cursor.eventIndex(), i);
        QCOMPARE(cursor.time(), events.at(i).event.t);
    }
    // The first: no earlier one, the cursor stays.
    QVERIFY(cursor.stepEvent(-1).startsWith(QStringLiteral("No earlier event")));
    QCOMPARE(*cursor.eventIndex(), std::size_t(0));
    // Forward again in order to the last, then no later one.
    for (std::size_t i = 1; i < usable; ++i) {
        cursor.stepEvent(+1);
        QCOMPARE(*cursor.eventIndex(), i);
    }
    QVERIFY(cursor.stepEvent(+1).startsWith(QStringLiteral("No later event")));
    QCOMPARE(*cursor.eventIndex(), usable - 1);
    // From a time between two events, next is the first after it and previous the last before it.
    std::size_t k = 1;
    while (k + 1 < usable && !(events.at(k).event.t < events.at(k + 1).event.t))
        ++k;
    const double between = 0.5 * (events.at(k).event.t + events.at(k + 1).event.t);
    cursor.seek(between);
    QVERIFY(!cursor.eventIndex());
    cursor.stepEvent(+1);
    QCOMPARE(*cursor.eventIndex(), k + 1);
    cursor.seek(between);
    cursor.stepEvent(-1);
    QCOMPARE(*cursor.eventIndex(), k);
    // The key and the toolbar action do the same, and name the event in the status bar.
    cursor.seek(between);
    cursor.nextAction()->trigger();
    QVERIFY(events.at(*cursor.eventIndex()).event.t > between);
    QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral(" at t = ")));
}

void TestTimeline::replayDirection()
{
    StandaloneCursor standalone;
    hsui::SimController& controller = standalone.controller;
    hsui::TimeCursor& cursor = standalone.cursor;
    runUntil(controller, 2000.0);
    // 0.1x real time: 86 T_c per wall second (1x is one second of T_c = 1.16 ms units).
    controller.setSpeed(0.1);
    cursor.seek(1000.0);
    cursor.replay(+1);
    QTRY_VERIFY_WITH_TIMEOUT(cursor.time() > 1010.0, 5000);
    QVERIFY(!controller.isRunning());
    cursor.replay(-1);
    const double turned = cursor.time();
    QTRY_VERIFY_WITH_TIMEOUT(cursor.time() < turned - 10.0, 5000);
    cursor.replay(0);
    const double stopped = cursor.time();
    QCOMPARE(cursor.replayDirection(), 0);
    QVERIFY(!cursor.replayBackAction()->isChecked() && !cursor.replayForwardAction()->isChecked());
    // About elapsed time: the cursor stays where it stopped. Counted in turns of the event loop,
    // not in wall time: six ticks of a timer with the replay's own 16 ms interval, in which a
    // replay that went on would have moved the cursor six times.
    QVERIFY(hstest::waitTimerTicks(16, 6));
    QCOMPARE(cursor.time(), stopped);
    // Backwards it stops by itself at the oldest sample.
    controller.setSpeed(10.0);
    cursor.replay(-1);
    QTRY_COMPARE_WITH_TIMEOUT(cursor.replayDirection(), 0, 10000);
    QCOMPARE(cursor.time(), controller.history().at(0).t);
}

void TestTimeline::marksAndReset()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    runUntil(w, 300.0);
    hsui::TimeCursor& cursor = w.timeCursor();
    QVERIFY(!w.markedRange());
    cursor.seek(200.0);
    cursor.mark1Action()->trigger();
    QVERIFY(!w.markedRange()); // one mark is no range
    cursor.seek(120.0);
    cursor.mark2Action()->trigger();
    QVERIFY(w.markedRange());
    QCOMPARE(w.markedRange()->first, 120.0); // earlier first
    QCOMPARE(w.markedRange()->second, 200.0);
    // The slide and animation exports take the marked range as their "from t0 to t1".
    QVERIFY(w.slideExporter().markedRange() == w.markedRange());
    QVERIFY(!w.controller().events().empty());
    // A reset clears the history, the events, the marks and the cursor.
    w.controlBar().resetAction()->trigger();
    QVERIFY(!w.markedRange());
    QVERIFY(!w.slideExporter().markedRange());
    QVERIFY(!cursor.mark(1));
    QVERIFY(cursor.live());
    QVERIFY(w.controller().events().empty());
}

void TestTimeline::keysStepAndMark()
{
    // The keys, typed at the plots (where the keyboard is after an edit): E, Shift+E, Ctrl+1, Ctrl+2, L.
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    runUntil(w, 300.0);
    w.plotPanel().setFocus();
    QWidget* at = QApplication::focusWidget() ? QApplication::focusWidget() : &w;
    hsui::TimeCursor& cursor = w.timeCursor();
    const hsui::EventLog& events = w.controller().events();
    cursor.seek(100.0);
    QTest::keyClick(at, Qt::Key_E);
    QVERIFY(cursor.eventIndex());
    const std::size_t next = *cursor.eventIndex();
    QCOMPARE(next, events.firstAfter(100.0));
    QTest::keyClick(at, Qt::Key_1, Qt::ControlModifier);
    QTest::keyClick(at, Qt::Key_E, Qt::ShiftModifier);
    QCOMPARE(*cursor.eventIndex(), next - 1);
    QTest::keyClick(at, Qt::Key_2, Qt::ControlModifier);
    QVERIFY(w.markedRange());
    QCOMPARE(w.markedRange()->first, events.at(next - 1).event.t);
    QCOMPARE(w.markedRange()->second, events.at(next).event.t);
    QTest::keyClick(at, Qt::Key_L);
    QVERIFY(cursor.live());
    QVERIFY(w.controller().isRunning());
}

void TestTimeline::scrubFullHistory()
{
    // A full history of 1,000,000 samples; each scrub move updates every view (plots, timeline,
    // read-out, animated servo, friction views) and repaints the window. The figures go to
    // docs/performance.md; the test asserts what they show, not a time.
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    if (auto* friction = w.findChild<QDockWidget*>(QStringLiteral("friction")))
        friction->show();
    const hsui::History& history = w.controller().history();
    w.controller().setMaxSpeed(true);
    w.controller().setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(history.size() == history.capacity() && history.dropped() > 0, 180000);
    w.controller().setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(w.controller()));
    const hsui::TimelineWidget& timeline = w.timeline();
    const QRect strip = timeline.stripRect();
    std::vector<double> ms;
    QElapsedTimer clock;
    for (int i = 0; i < 60; ++i) {
        const double x = strip.left() + (i * 37 % strip.width());
        const double t = timeline.map().t(x);
        clock.start();
        w.timeCursor().seek(t);
        w.repaint();
        ms.push_back(static_cast<double>(clock.nsecsElapsed()) * 1e-6);
        const hsui::TimeWindow shown = w.plotPanel().shownWindow();
        QVERIFY(shown.t0 <= w.timeCursor().time() && w.timeCursor().time() <= shown.t1);
    }
    std::sort(ms.begin(), ms.end());
    qInfo("scrub over %zu samples, %zu events: median %.1f ms, p90 %.1f ms, max %.1f ms", history.size(),
          w.controller().events().size(), ms[ms.size() / 2], ms[ms.size() * 9 / 10], ms.back());
}

QTEST_MAIN(TestTimeline)
#include "tst_timeline.moc"
