// The seeks of the time cursor (issue 10, section 2): --seek / --seek-event parsing and the
// command line's refusals, a seek to an event landing on the exact time and state of the event
// as an independent Simulator run records it, and a seek to a time pausing there.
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

class TestTimelineSeek : public QObject {
    Q_OBJECT
private slots:
    void seekParsing_data();
    void seekParsing();
    void commandLineRefusesBadSeek_data();
    void commandLineRefusesBadSeek();
    void seekEventIsExact_data();
    void seekEventIsExact();
    void seekTimePauses();
};

void TestTimelineSeek::seekParsing_data()
{
    QTest::addColumn<QString>("option");
    QTest::addColumn<QString>("value");
    QTest::addColumn<bool>("ok");
    QTest::addColumn<QString>("needle"); // in the message, or the parsed kind:n / time
    QTest::newRow("time") << "seek"
                          << "250.5" << true << "250.5";
    QTest::newRow("time zero") << "seek"
                               << "0" << true << "0";
    QTest::newRow("time negative") << "seek"
                                   << "-1" << false << "--seek -1: expected a time from 0 to 1e+07";
    QTest::newRow("time text") << "seek"
                               << "soon" << false << "--seek soon: expected a time from 0";
    QTest::newRow("time nan") << "seek"
                              << "nan" << false << "expected a time";
    QTest::newRow("time too large") << "seek"
                                    << "2e7" << false << "expected a time from 0 to 1e+07";
    QTest::newRow("event") << "seek-event"
                           << "stick:3" << true << "stick:3";
    QTest::newRow("event upper case") << "seek-event"
                                      << "Breakaway:1" << true << "breakaway:1";
    QTest::newRow("event cavitation") << "seek-event"
                                      << "cavitation_start:2" << true << "cavitation_start:2";
    QTest::newRow("event unknown kind")
        << "seek-event"
        << "slip:2" << false
        << "unknown event kind 'slip'; expected KIND:N with KIND one of "
           "stick|breakaway|reversal|stop_hit|stop_release|cavitation_start|cavitation_end";
    QTest::newRow("event no count") << "seek-event"
                                    << "stick" << false << "--seek-event stick: no ':N'";
    QTest::newRow("event zero") << "seek-event"
                                << "stick:0" << false << "bad count '0'";
    QTest::newRow("event fraction") << "seek-event"
                                    << "stick:1.5" << false << "bad count '1.5'";
    QTest::newRow("event negative") << "seek-event"
                                    << "stick:-2" << false << "N a whole number from 1 to 1000000";
}

void TestTimelineSeek::seekParsing()
{
    QFETCH(QString, option);
    QFETCH(QString, value);
    QFETCH(bool, ok);
    QFETCH(QString, needle);
    if (option == QLatin1String("seek")) {
        const hsui::SeekTimeParse r = hsui::parseSeekTime(value);
        QCOMPARE(r.time.has_value(), ok);
        if (ok)
            QCOMPARE(*r.time, needle.toDouble());
        else
            QVERIFY2(r.error.contains(needle), qPrintable(r.error));
    } else {
        const hsui::SeekEventParse r = hsui::parseSeekEvent(value);
        QCOMPARE(r.event.has_value(), ok);
        if (ok)
            QCOMPARE(
                QStringLiteral("%1:%2").arg(QString::fromUtf8(hs::eventKindName(r.event->kind).data())).arg(r.event->n),
                needle);
        else
            QVERIFY2(r.error.contains(needle), qPrintable(r.error));
    }
}

void TestTimelineSeek::commandLineRefusesBadSeek_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("message");
    QTest::newRow("negative time") << QStringList{"--seek", "-5"}
                                   << "hydroservo: --seek -5: expected a time from 0 to 1e+07";
    QTest::newRow("unknown kind")
        << QStringList{"--seek-event", "slip:2"}
        << "hydroservo: --seek-event slip:2: unknown event kind 'slip'; expected KIND:N with KIND one of stick|";
    QTest::newRow("no count") << QStringList{"--seek-event", "breakaway"} << "--seek-event breakaway: no ':N'";
    QTest::newRow("both") << QStringList{"--seek", "10", "--seek-event", "stick:1"}
                          << "--seek and --seek-event: give one of them";
}

void TestTimelineSeek::commandLineRefusesBadSeek()
{
    // Refused before the GUI starts (no display needed), with exit status 2 and what is valid.
    QFETCH(QStringList, arguments);
    QFETCH(QString, message);
    QProcess gui;
    gui.start(QStringLiteral(HS_GUI_PATH), arguments);
    QVERIFY(gui.waitForFinished(20000));
    QCOMPARE(gui.exitStatus(), QProcess::NormalExit);
    QCOMPARE(gui.exitCode(), 2);
    const QString err = QString::fromUtf8(gui.readAllStandardError());
    QVERIFY2(err.contains(message), qPrintable(err));
}

void TestTimelineSeek::seekEventIsExact_data()
{
    QTest::addColumn<hs::EventKind>("kind");
    QTest::addColumn<int>("n");
    QTest::newRow("stick 1") << hs::EventKind::Stick << 1;
    QTest::newRow("stick 4") << hs::EventKind::Stick << 4;
    QTest::newRow("breakaway 3") << hs::EventKind::Breakaway << 3;
}

void TestTimelineSeek::seekEventIsExact()
{
    QFETCH(hs::EventKind, kind);
    QFETCH(int, n);
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    hsui::TimeCursor& cursor = w.timeCursor();
    QSignalSpy done(&cursor, &hsui::TimeCursor::seekDone);
    cursor.seekEventWhenReached(kind, static_cast<std::size_t>(n));
    w.controller().setMaxSpeed(true);
    w.controller().setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!cursor.seekPending(), 60000);
    QCOMPARE(done.count(), 1);
    QVERIFY(!w.controller().isRunning());

    // The n-th event of the kind in a run of the test's own.
    const std::vector<hs::Event> reference = referenceEvents(cursor.time() + 1.0);
    const hs::Event* expected = nullptr;
    int seen = 0;
    for (const hs::Event& e : reference)
        if (e.kind == kind && ++seen == n) {
            expected = &e;
            break;
        }
    QVERIFY(expected);
    QCOMPARE(cursor.time(), expected->t);
    QVERIFY(cursor.eventIndex());
    const hs::Event& shown = w.controller().events().at(*cursor.eventIndex()).event;
    QVERIFY(shown.state == expected->state);
    QCOMPARE(shown.to, expected->to);
    // The state on show is the event's, not the nearest output sample's: the event is off the grid.
    const hsui::History& history = w.controller().history();
    QVERIFY(history.at(history.nearest(expected->t)).t != expected->t);
    const std::optional<hs::Sample> sample = cursor.sample();
    QVERIFY(sample);
    QCOMPARE(sample->t, expected->t);
    QCOMPARE(sample->y, expected->state[hs::Y]);
    QCOMPARE(sample->p1, std::max(expected->state[hs::P1], 0.0));
    QCOMPARE(sample->p2, std::max(expected->state[hs::P2], 0.0));
    QCOMPARE(sample->motion, expected->to);
    // At a stick the velocity is exactly 0 and the piston is held; at a breakaway |F_d| = f_s.
    if (kind == hs::EventKind::Stick)
        QCOMPARE(sample->v, 0.0);
    // The friction views' operating point is that instant's (v, F_f).
    const QPointF point = w.frictionViews().operatingPoint();
    QCOMPARE(point.x(), sample->v);
    QCOMPARE(point.y(), sample->friction);
    // And the plots' window shows it.
    QVERIFY(w.plotPanel().shownWindow().t0 <= expected->t && expected->t <= w.plotPanel().shownWindow().t1);
}

void TestTimelineSeek::seekTimePauses()
{
    StandaloneCursor standalone;
    hsui::SimController& controller = standalone.controller;
    hsui::TimeCursor& cursor = standalone.cursor;
    cursor.seekWhenReached(300.0);
    controller.setMaxSpeed(true);
    controller.setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!cursor.seekPending(), 60000);
    QVERIFY(!controller.isRunning());
    QCOMPARE(cursor.time(), 300.0);
    // Not on an event: the nearest sample.
    const hsui::History& history = controller.history();
    QVERIFY(!cursor.eventIndex());
    QCOMPARE(cursor.sample()->t, history.at(history.nearest(300.0)).t);
    QVERIFY(std::abs(cursor.sample()->t - 300.0) <= 0.5 * controller.modelStatus().outputStep + 1e-12);
}

QTEST_MAIN(TestTimelineSeek)
#include "tst_timeline_seek.moc"
