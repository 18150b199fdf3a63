// One instant everywhere (issue 20, section 1): with the time cursor on an event, every view shows
// that event's exact state, against a run of the test's own Simulator:
//   - the friction views: the driving-force axis is relative to the cursor and never runs past the
//     newest sample, the operating point is the event's, the cursor and the marks are drawn;
//   - the stuck shading of the live plots runs from the exact stick to the exact breakaway;
//   - a slide (File > Export figure, and `hydroservo --seek-event KIND:N --export-slide FILE`)
//     shows the instant: its time, the state and |F_d|/f_s as text in an SVG, the servo's state.
#include "friction.hpp"
#include "friction/frictionviews.hpp"
#include "gui_support.hpp"
#include "io/slideexport.hpp"
#include "mainwindow.hpp"
#include "plot/plotpanel.hpp"
#include "plot/signalchart.hpp"
#include "sim/eventlog.hpp"
#include "sim/simcontroller.hpp"
#include "timeline/timecursor.hpp"
#include "timeline/timelinewidget.hpp"

#include <QDockWidget>
#include <QFile>
#include <QProcess>
#include <QSlider>
#include <QWheelEvent>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

Q_DECLARE_METATYPE(hs::Motion)
Q_DECLARE_METATYPE(hs::EventKind)
#include "timeline_support.hpp"

namespace {

// The n-th event of a kind in a run of the test's own (the default preset).
hs::Event nthEvent(hs::EventKind kind, int n, double tEnd)
{
    int seen = 0;
    for (const hs::Event& e : referenceEvents(tEnd))
        if (e.kind == kind && ++seen == n)
            return e;
    qFatal("no event %d of the kind before %g", n, tEnd);
}

// A main window paused with the cursor on the n-th event of a kind, the run gone on past it.
void seekTo(hsui::MainWindow& w, hs::EventKind kind, int n)
{
    hsui::TimeCursor& cursor = w.timeCursor();
    cursor.seekEventWhenReached(kind, static_cast<std::size_t>(n));
    w.controller().setMaxSpeed(true);
    w.controller().setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!cursor.seekPending(), 60000);
    QTRY_VERIFY(hstest::pausedAndDrained(w.controller()));
}

void showFrictionViews(hsui::MainWindow& w)
{
    auto* dock = w.findChild<QDockWidget*>(QStringLiteral("friction"));
    QVERIFY(dock);
    dock->show();
    dock->raise();
    QTRY_VERIFY(w.frictionViews().isVisible());
}

QString readAll(const QString& path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

} // namespace

class TestInstant : public QObject {
    Q_OBJECT
private slots:
    void frictionViewsFollowTheCursor();
    void marksOnEveryTimePlot();
    void liveShadingFromTheEvents();
    void slideAtTheInstant_data();
    void slideAtTheInstant();
    void scriptedSlide();
    void keysStepTheCursor();
    void timelineZooms();
};

void TestInstant::frictionViewsFollowTheCursor()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1400, 900);
    w.show();
    showFrictionViews(w);
    // Run well past breakaway 3, then put the cursor back on it.
    runUntil(w.controller(), 200.0);
    const hs::Event expected = nthEvent(hs::EventKind::Breakaway, 3, 200.0);
    const auto index = w.controller().events().nth(hs::EventKind::Breakaway, 3);
    QVERIFY(index);
    w.timeCursor().seekEvent(*index);
    QCOMPARE(w.timeCursor().time(), expected.t);
    const hsui::FrictionViews& views = w.frictionViews();
    const double newest = w.controller().history().back().t;
    // The axis is relative to the cursor: 0 is the breakaway, the window ends at or before the
    // newest sample and holds the instant.
    QTRY_COMPARE(views.axisOrigin(), expected.t);
    const auto [from, to] = views.drivingTimeRange();
    QVERIFY2(from < 0 && to >= 0, qPrintable(QStringLiteral("%1 %2").arg(from).arg(to)));
    QVERIFY(to <= newest - expected.t + 1e-9);
    // The live point is the event's exact state: v = 0 on the characteristic's stick segment.
    QCOMPARE(views.operatingPoint().x(), 0.0);
    QVERIFY(std::abs(views.operatingPoint().y()) > 0);
    // |F_d| = f_s at a breakaway: the margin reads zero stuck-to-slip, the state is slipping.
    const hs::Sample at = *w.timeCursor().sample();
    const double fs = hs::stictionLimit(w.controller().parameters(), at.state());
    QVERIFY(std::abs(std::abs(at.drivingForce) - fs) < 1e-9 * fs);
    // Live again: the axis is relative to the newest sample.
    w.timeCursor().goLive();
    w.controller().setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(w.controller()));
    QTRY_COMPARE(views.axisOrigin(), w.controller().history().back().t);
}

void TestInstant::marksOnEveryTimePlot()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1400, 900);
    w.show();
    showFrictionViews(w);
    runUntil(w.controller(), 60.0);
    hsui::TimeCursor& cursor = w.timeCursor();
    cursor.seek(40.0);
    cursor.setMark(1);
    cursor.seek(50.0);
    cursor.setMark(2);
    const std::vector<double> marks = cursor.markTimes();
    QCOMPARE(marks.size(), std::size_t(2));
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        QTRY_VERIFY(w.plotPanel().chart(i)->markTimes() == marks);
    // The slide export takes them too, and the instant.
    QVERIFY(w.slideExporter().markedRange());
}

void TestInstant::liveShadingFromTheEvents()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1400, 900);
    w.show();
    w.plotPanel().setWindowLength(100.0);
    runUntil(w.controller(), 90.0);
    QTRY_VERIFY(w.plotPanel().shownWindow().t1 >= 90.0);
    const hsui::TimeWindow shown = w.plotPanel().shownWindow();
    const std::vector<hs::Event> events = referenceEvents(shown.t1 + 1.0);
    const double tf = 1.0; // nondimensional display
    const std::vector<hsui::Band>& bands = w.plotPanel().chart(0)->bands();
    const auto stuck = std::find_if(bands.begin(), bands.end(),
                                    [](const hsui::Band& b) { return b.place == hsui::Band::Place::Full; });
    QVERIFY(stuck != bands.end());
    QVERIFY(!stuck->intervals.empty());
    // Every band edge inside the window is an event's exact time: a stick at its start, a
    // breakaway at its end.
    int matched = 0;
    for (const hsui::Interval& iv : stuck->intervals) {
        auto isEdge = [&](double t, bool start) {
            return std::any_of(events.begin(), events.end(), [&](const hs::Event& e) {
                return e.t * tf == t && (start ? e.to == hs::Motion::Stuck : e.from == hs::Motion::Stuck);
            });
        };
        if (iv.from > shown.t0 * tf + 1e-9) {
            QVERIFY2(isEdge(iv.from, true), qPrintable(QString::number(iv.from, 'g', 17)));
            ++matched;
        }
        if (iv.to < shown.t1 * tf - 1.0) {
            QVERIFY2(isEdge(iv.to, false), qPrintable(QString::number(iv.to, 'g', 17)));
            ++matched;
        }
    }
    QVERIFY(matched >= 4);
}

void TestInstant::slideAtTheInstant_data()
{
    QTest::addColumn<hs::EventKind>("kind");
    QTest::addColumn<QString>("state");
    QTest::newRow("stick 3") << hs::EventKind::Stick << "stuck";
    QTest::newRow("breakaway 3") << hs::EventKind::Breakaway << "slipping";
}

void TestInstant::slideAtTheInstant()
{
    QFETCH(hs::EventKind, kind);
    QFETCH(QString, state);
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1400, 900);
    w.show();
    seekTo(w, kind, 3);
    const hs::Event expected = nthEvent(kind, 3, w.timeCursor().time() + 1.0);
    QCOMPARE(w.timeCursor().time(), expected.t);
    QTemporaryDir dir;
    hsui::SlideChoice choice;
    choice.title = QStringLiteral("instant");
    std::string why;
    choice.views = *hsui::parseViews(QStringLiteral("servo,v,friction,fv"), why);
    choice.format = hsui::FigureFormat::Svg;
    const QString path = dir.filePath(QStringLiteral("slide.svg"));
    const hsui::ExportResult r = w.slideExporter().writeFigure(choice, path);
    QVERIFY2(r.ok, qPrintable(r.message));
    const QString svg = readAll(path);
    // The instant's time (to the two decimals shown), the state and |F_d|/f_s of the event.
    const double fs = hs::stictionLimit(w.controller().parameters(), expected.state);
    const hs::Sample at = *w.timeCursor().sample();
    const double ratio = std::min(std::abs(at.drivingForce) / fs, kind == hs::EventKind::Stick ? 1.0 : 10.0);
    const QString line = QStringLiteral("t = %1 T_c \u00b7 %2 \u00b7 |F_d|/f_s = %3")
                             .arg(QString::number(expected.t, 'f', 2), state, QString::number(ratio, 'f', 2));
    QVERIFY2(svg.contains(line.toHtmlEscaped()) || svg.contains(line), qPrintable(line));
    if (kind == hs::EventKind::Breakaway)
        QVERIFY(line.endsWith(QStringLiteral("= 1.00")));
    else
        QVERIFY(ratio <= 1.0);
}

void TestInstant::scriptedSlide()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("breakaway.svg"));
    QProcess gui;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    env.insert(QStringLiteral("HOME"), dir.path());
    gui.setProcessEnvironment(env);
    gui.start(QStringLiteral(HS_GUI_PATH),
              {QStringLiteral("--preset"), QStringLiteral("default"), QStringLiteral("--seek-event"),
               QStringLiteral("breakaway:3"), QStringLiteral("--export-slide"), path, QStringLiteral("--quit-after"),
               QStringLiteral("0.5")});
    QVERIFY(gui.waitForFinished(120000));
    QCOMPARE(gui.exitCode(), 0);
    const hs::Event expected = nthEvent(hs::EventKind::Breakaway, 3, 200.0);
    const QString svg = readAll(path);
    QVERIFY(svg.contains(QStringLiteral("t = %1 T_c").arg(QString::number(expected.t, 'f', 2))));
    QVERIFY(svg.contains(QStringLiteral("|F_d|/f_s = 1.00")));
    // A bad suffix is refused before anything runs, naming what would be right.
    QProcess bad;
    bad.setProcessEnvironment(env);
    bad.start(QStringLiteral(HS_GUI_PATH), {QStringLiteral("--export-slide"), dir.filePath(QStringLiteral("x.jpg"))});
    QVERIFY(bad.waitForFinished(30000));
    QCOMPARE(bad.exitCode(), 2);
    QVERIFY(QString::fromUtf8(bad.readAllStandardError()).contains(QStringLiteral(".png, .svg or .pdf")));
}

// A key as the user types it: to the focused widget, through the shortcut map.
void press(hsui::MainWindow& w, int key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
    QWidget* focus = QApplication::focusWidget() ? QApplication::focusWidget() : &w;
    QTest::keyClick(focus, static_cast<Qt::Key>(key), modifiers);
}

void TestInstant::keysStepTheCursor()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1400, 900);
    w.show();
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    runUntil(w.controller(), 60.0);
    const auto index = w.controller().events().nth(hs::EventKind::Breakaway, 2);
    QVERIFY(index);
    hsui::TimeCursor& cursor = w.timeCursor();
    cursor.seekEvent(*index);
    const double event = cursor.time();
    w.plotPanel().setFocus();
    const hsui::History& history = w.controller().history();
    // Right: the first sample after the event's instant; Left twice: the sample before it.
    press(w, Qt::Key_Right);
    const std::size_t after = history.lowerBound(event);
    QCOMPARE(cursor.time(), history.at(after).t);
    QVERIFY(cursor.time() > event);
    press(w, Qt::Key_Left);
    press(w, Qt::Key_Left);
    QCOMPARE(cursor.time(), history.at(after - 2).t);
    // "." steps the cursor (not the run) while it is set.
    const std::uint64_t received = w.controller().samplesReceived();
    press(w, Qt::Key_Period);
    QCOMPARE(cursor.time(), history.at(after - 1).t);
    QCOMPARE(w.controller().samplesReceived(), received);
    // Shift+Right: the next event, exactly (from just before breakaway 2: itself, then the one
    // after); Shift+Left: back to breakaway 2.
    press(w, Qt::Key_Right, Qt::ShiftModifier);
    QVERIFY(cursor.eventIndex());
    QCOMPARE(*cursor.eventIndex(), *index);
    press(w, Qt::Key_Right, Qt::ShiftModifier);
    QCOMPARE(*cursor.eventIndex(), *index + 1);
    QCOMPARE(cursor.time(), w.controller().events().at(*index + 1).event.t);
    press(w, Qt::Key_Left, Qt::ShiftModifier);
    QCOMPARE(*cursor.eventIndex(), *index);
    // A focused slider keeps its arrow keys.
    auto* slider = w.findChild<QSlider*>();
    QVERIFY(slider);
    slider->setFocus();
    const double before = cursor.time();
    const int value = slider->value();
    QTest::keyClick(slider, Qt::Key_Right);
    QCOMPARE(cursor.time(), before);
    QVERIFY(slider->value() != value);
}

void TestInstant::timelineZooms()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.resize(1400, 900);
    w.show();
    runUntil(w.controller(), 300.0);
    hsui::TimelineWidget* timeline = w.findChild<hsui::TimelineWidget*>();
    QVERIFY(timeline);
    const hsui::TimeAxisMap whole = timeline->map();
    // Three notches in about the middle: the span shrinks by 1.25^3 and keeps the time under the mouse.
    const QPointF at((whole.x0 + whole.x1) / 2, timeline->stripRect().center().y());
    const double tAt = whole.t(at.x());
    for (int i = 0; i < 3; ++i) {
        QWheelEvent wheel(at, timeline->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(timeline, &wheel);
    }
    const hsui::TimeAxisMap zoomed = timeline->map();
    QCOMPARE((zoomed.t1 - zoomed.t0) * std::pow(1.25, 3), whole.t1 - whole.t0);
    QVERIFY(std::abs(zoomed.t(at.x()) - tAt) < 1e-9 * tAt);
    // A press now seeks at the zoomed scale.
    QTest::mouseClick(timeline, Qt::LeftButton, {}, QPoint(qRound(zoomed.x(tAt + 1.0)), qRound(at.y())));
    // (Within a pixel, or on an event within the snap reach of it.)
    const double pixel = (zoomed.t1 - zoomed.t0) / (zoomed.x1 - zoomed.x0);
    QVERIFY2(std::abs(w.timeCursor().time() - (tAt + 1.0)) <= (hsui::TimelineWidget::snapPixels + 1) * pixel,
             qPrintable(QStringLiteral("%1 %2 %3").arg(w.timeCursor().time()).arg(tAt + 1.0).arg(pixel)));
    // Zoomed out past the whole history: the whole history again.
    for (int i = 0; i < 6; ++i) {
        QWheelEvent wheel(at, timeline->mapToGlobal(at), QPoint(), QPoint(0, -120), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(timeline, &wheel);
    }
    QVERIFY(!timeline->zoom());
}

QTEST_MAIN(TestInstant)
#include "tst_instant.moc"
