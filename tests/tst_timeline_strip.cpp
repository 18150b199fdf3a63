// What the timeline draws, read back from its pixels (issue 10, section 2, and issue 8's frame
// budget, which made the strip and the marks cheap): each column of the state strip stacks the
// states in the legend's order, each as its share of the column's slice of time, as the test
// computes it from the recorded samples;
// each column of the event row shows the latest event in it, in its kind's colour, or nothing; and
// the plots' marks, thinned to one per kind and pixel column, still mark every column and kind
// that has an event.
#include "gui_support.hpp"
#include "timing_support.hpp"
#include "mainwindow.hpp"
#include "sim/eventlog.hpp"
#include "sim/simcontroller.hpp"
#include "timeline/statestrip.hpp"
#include "timeline/timelinewidget.hpp"

#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

// The default preset (stick-slip) run at max speed until `t`, then paused.
void runUntil(hsui::MainWindow& w, double t)
{
    w.controller().setMaxSpeed(true);
    w.controller().setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!w.controller().history().empty() && w.controller().history().back().t >= t, 60000);
    w.controller().setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(w.controller())); // the model thread's last batch is in
}

} // namespace

class TestTimelineStrip : public QObject {
    Q_OBJECT
private slots:
    void initTestCase();
    void stripShowsTheShareOfEachStateInEachColumn();
    void eventRowShowsTheLatestEventOfEachColumn();
    void marksThinnedToOnePerColumnAndKind();
    void seekOnAFamilyPreset();
    void cleanupTestCase();

private:
    hsui::MainWindow* m_window = nullptr;
    QImage m_image;
};

void TestTimelineStrip::initTestCase()
{
    m_window = new hsui::MainWindow(hstest::testOptions(false));
    m_window->resize(1280, 720);
    m_window->show();
    QVERIFY(QTest::qWaitForWindowExposed(m_window));
    runUntil(*m_window, 200.0);
    // No plotted window drawn over the strip, no cursor (live), no marks: the strip and events alone.
    m_window->timeline().refresh(0.0, 0.0);
    m_image = m_window->timeline().grab().toImage();
    QVERIFY(!m_image.isNull());
}

void TestTimelineStrip::stripShowsTheShareOfEachStateInEachColumn()
{
    const hsui::TimelineWidget& timeline = m_window->timeline();
    const hsui::History& history = m_window->controller().history();
    const QRect strip = timeline.stripRect();
    const hsui::TimeAxisMap map = timeline.map();
    QVERIFY(history.size() > 1000);
    // The time of each state in each column, from the samples: sample i holds until sample i + 1.
    const int columns = strip.width();
    std::vector<std::array<double, hsui::kStripStates>> share(static_cast<std::size_t>(columns),
                                                              std::array<double, hsui::kStripStates>{});
    const double width = (map.t1 - map.t0) / columns;
    for (std::size_t i = 0; i + 1 < history.size(); ++i) {
        const auto state = static_cast<std::size_t>(hsui::stripState(history.at(i)));
        const double from = history.at(i).t, to = history.at(i + 1).t;
        for (int k = std::max(0, static_cast<int>((from - map.t0) / width)); k < columns; ++k) {
            const double c0 = map.t0 + k * width, c1 = c0 + width;
            if (c0 >= to)
                break;
            share[static_cast<std::size_t>(k)][state] += std::max(0.0, std::min(to, c1) - std::max(from, c0)) / width;
        }
    }
    std::array<QColor, hsui::kStripStates> colors;
    for (std::size_t st = 0; st < hsui::kStripStates; ++st)
        colors[st] = hsui::TimelineWidget::stateColor(static_cast<hsui::StripState>(st));
    int worst = 0, mixed = 0;
    std::array<double, hsui::kStripStates> drawn{}, expected{};
    for (int k = 1; k + 1 < columns; ++k) {
        const int x = strip.left() + k;
        std::array<int, hsui::kStripStates> pixels{};
        std::size_t below = 0; // the states stack from the bottom in the legend's order
        for (int y = strip.bottom() - 1; y > strip.top(); --y) { // inside the frame
            const auto it = std::find(colors.begin(), colors.end(), m_image.pixelColor(x, y));
            if (it == colors.end())
                QFAIL(qPrintable(QStringLiteral("column %1, row %2: %3 is no state's colour")
                                     .arg(k)
                                     .arg(y)
                                     .arg(m_image.pixelColor(x, y).name())));
            const auto st = static_cast<std::size_t>(it - colors.begin());
            if (st < below)
                QFAIL(qPrintable(QStringLiteral("column %1: %2 drawn above %3")
                                     .arg(k)
                                     .arg(colors[st].name(), colors[below].name())));
            below = st;
            ++pixels[st];
        }
        int present = 0;
        for (std::size_t st = 0; st < hsui::kStripStates; ++st) {
            const double h = std::clamp(share[static_cast<std::size_t>(k)][st], 0.0, 1.0) * strip.height();
            // The frame takes a row at the top and one at the bottom, and the rounding one more.
            worst = std::max(worst, static_cast<int>(std::lround(std::abs(pixels[st] - h))));
            drawn[st] += pixels[st];
            expected[st] += h;
            present += h > 1.5 ? 1 : 0;
        }
        mixed += present > 1 ? 1 : 0;
    }
    for (std::size_t st = 0; st < hsui::kStripStates; ++st)
        qInfo("%-16s %6.0f px drawn, %6.0f px from the samples",
              std::string(hsui::stripStateName(static_cast<hsui::StripState>(st))).c_str(), drawn[st], expected[st]);
    qInfo("%d columns, %d of them of more than one state; the worst state of a column off by %d px of %d", columns,
          mixed, worst, strip.height());
    QVERIFY2(mixed > 10, "the default preset's stick-slip should leave columns of more than one state");
    QVERIFY2(
        worst <= 2,
        qPrintable(QStringLiteral("a state's share of a column is off by %1 px of %2").arg(worst).arg(strip.height())));
}

void TestTimelineStrip::eventRowShowsTheLatestEventOfEachColumn()
{
    const hsui::TimelineWidget& timeline = m_window->timeline();
    const hsui::EventLog& events = m_window->controller().events();
    const QRect strip = timeline.stripRect();
    const hsui::TimeAxisMap map = timeline.map();
    QVERIFY(events.size() > 60);
    std::vector<std::optional<hs::EventKind>> latest(static_cast<std::size_t>(m_image.width()));
    for (std::size_t i = 0; i < events.size(); ++i) {
        const hs::Event& e = events.at(i).event;
        const int x = std::clamp(static_cast<int>(std::floor(map.x(e.t))), strip.left(), strip.right());
        latest[static_cast<std::size_t>(x)] = e.kind; // events are in time order: the last wins
    }
    const int y = hsui::TimelineWidget::eventTop + hsui::TimelineWidget::eventHeight / 2;
    const QColor background(250, 250, 252);
    int ticks = 0;
    for (int x = strip.left(); x <= strip.right(); ++x) {
        const auto& kind = latest[static_cast<std::size_t>(x)];
        const QColor want = kind ? hsui::TimelineWidget::eventColor(*kind) : background;
        const QColor got = m_image.pixelColor(x, y);
        if (got != want)
            QFAIL(qPrintable(QStringLiteral("column %1: %2, expected %3").arg(x).arg(got.name(), want.name())));
        ticks += kind ? 1 : 0;
    }
    qInfo("%zu events in %d ticks", events.size(), ticks);
    QVERIFY(ticks > 10);
}

void TestTimelineStrip::marksThinnedToOnePerColumnAndKind()
{
    const hsui::TimelineWidget& timeline = m_window->timeline();
    const hsui::EventLog& events = m_window->controller().events();
    const hsui::History& history = m_window->controller().history();
    const double t0 = history.at(0).t, t1 = history.back().t;
    for (const int columns : {7, 40, 300}) {
        const std::vector<hsui::Marker> marks = timeline.markersIn(t0, t1, columns);
        std::set<std::pair<long long, QRgb>> want, got;
        for (std::size_t i = 0; i < events.size(); ++i) {
            const hs::Event& e = events.at(i).event;
            want.insert({static_cast<long long>((e.t - t0) * columns / (t1 - t0)),
                         hsui::TimelineWidget::eventColor(e.kind).rgba()});
        }
        for (const hsui::Marker& m : marks) {
            QVERIFY(m.t >= t0 && m.t <= t1);
            const auto cell = std::pair(static_cast<long long>((m.t - t0) * columns / (t1 - t0)), m.color.rgba());
            QVERIFY2(got.insert(cell).second, "two marks of one kind in one column");
        }
        QCOMPARE(got, want);
        // Seven columns hold at most seven marks of each kind (the run has hundreds of events).
        if (columns == 7)
            QVERIFY(marks.size() <= 7 * static_cast<std::size_t>(hs::EventKind::Count) && marks.size() < events.size());
    }
    // Without columns, every event is a mark.
    QCOMPARE(timeline.markersIn(t0, t1).size(), events.size());
}

// A scripted seek on a family preset (fig13: four members over 150 T_c): within the family it
// arrives and the live run stops at the family's end (the model thread stops there, so the
// timeline spans the family); past it, it is refused at once, saying where the family ends.
void TestTimelineStrip::seekOnAFamilyPreset()
{
    QTemporaryDir dir;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("HOME"), dir.path()); // no saved settings
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    const auto runGui = [&](const QString& seek, const QString& shot, QString& err) {
        QProcess gui;
        gui.setProcessEnvironment(env);
        gui.start(QStringLiteral(HS_GUI_PATH), {QStringLiteral("--preset"), QStringLiteral("fig13"),
                                                QStringLiteral("--seek"), seek, QStringLiteral("--screenshot"), shot});
        if (!gui.waitForFinished(90000))
            return -1;
        err = QString::fromUtf8(gui.readAllStandardError());
        return gui.exitStatus() == QProcess::NormalExit ? gui.exitCode() : -2;
    };
    QString err;
    const QString inside = dir.filePath(QStringLiteral("inside.png"));
    QCOMPARE(runGui(QStringLiteral("40"), inside, err), 0);
    QVERIFY2(!QImage(inside).isNull(), qPrintable(err));

    QElapsedTimer clock;
    clock.start();
    const QString past = dir.filePath(QStringLiteral("past.png"));
    QCOMPARE(runGui(QStringLiteral("5000"), past, err), 3);
    QVERIFY2(err.contains(QStringLiteral("the live run stops where the family ends, at t = 150")), qPrintable(err));
    QVERIFY(!QFile::exists(past));
    // Refused when the run reaches the family's end, not after the minute a seek may wait: the
    // message above is the one of that refusal (the wait's own ends "not reached within"). The
    // wall time is printed, and bounded only in the perf mode (HS_PERF_FULL=1).
    QVERIFY2(!err.contains(QStringLiteral("not reached within")), qPrintable(err));
    qInfo(
        "a seek past the family's end refused after %.1f s (the GUI's start, the family and the run included); load %s",
        static_cast<double>(clock.elapsed()) / 1e3, hstest::loadAverage().constData());
    if (hstest::perfMode())
        QVERIFY2(clock.elapsed() < 40000, qPrintable(QStringLiteral("%1 ms").arg(clock.elapsed())));
}

void TestTimelineStrip::cleanupTestCase()
{
    delete m_window;
}

QTEST_MAIN(TestTimelineStrip)
#include "tst_timeline_strip.moc"
