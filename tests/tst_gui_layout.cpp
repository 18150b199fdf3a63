// The main window as a new user meets it, at the two screen sizes the project supports
// (1280x720 and 1600x1000): the window fits, nothing is off the window, every axis of every plot
// has readable (never elided) tick labels in both unit systems, the stiction threshold lines sit
// at their values (mapped through the axis and found in the painted pixels) after a reset and
// after a unit switch, and the small read-outs (speed, warnings, cursor) read as numbers.
#include "controls/controlbar.hpp"
#include "controls/statusview.hpp"
#include "gui_support.hpp"
#include "friction/frictionviews.hpp"
#include "mainwindow.hpp"
#include "io/slidedialog.hpp"
#include "lesson/lessonpanel.hpp"
#include "lesson/lessonsession.hpp"
#include "lesson/lessonui.hpp"
#include "plot/axisticks.hpp"
#include "study/frequencywindow.hpp"
#include "plot/plotpanel.hpp"
#include "plot/signalchart.hpp"
#include "figurestyle.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QAbstractButton>
#include <QAction>
#include <QScrollArea>
#include <QScrollBar>
#include <QApplication>
#include <QMouseEvent>
#include <QChart>
#include <QChartView>
#include <QDockWidget>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTabBar>
#include <QValueAxis>
#include <QTest>

#include <algorithm>
#include <cmath>

using hsui::MainWindow;

namespace {

// The text items Qt Charts draws for a chart: tick labels and axis titles.
struct ChartTexts {
    QStringList valueLabels; // left of the plot area, upright
    QList<double> valueRows; // the centre of each, in scene coordinates
    QStringList timeLabels;  // under the plot area
    QStringList all;
};

ChartTexts textsOf(const QChartView& view)
{
    ChartTexts out;
    const QRectF area = view.chart()->plotArea();
    for (QGraphicsItem* item : view.chart()->scene()->items()) {
        auto* text = dynamic_cast<QGraphicsTextItem*>(item);
        // Unseen: the still time axis of a live plot keeps its room with transparent labels.
        if (!text || !text->isVisible() || text->toPlainText().isEmpty() || text->defaultTextColor().alpha() == 0)
            continue;
        const QRectF box = text->sceneBoundingRect();
        out.all << text->toPlainText();
        const bool upright = std::abs(text->rotation()) < 1.0;
        if (upright && box.right() <= area.left() + 1 && box.center().y() >= area.top() - 2 &&
            box.center().y() <= area.bottom() + 2) {
            out.valueLabels << text->toPlainText();
            out.valueRows << box.center().y();
        } else if (upright && box.top() >= area.bottom() - 1 && box.bottom() <= area.bottom() + 24)
            out.timeLabels << text->toPlainText();
    }
    return out;
}

QString describe(const ChartTexts& t)
{
    return QStringLiteral("value labels [%1], time labels [%2], all [%3]")
        .arg(t.valueLabels.join(QLatin1Char('|')), t.timeLabels.join(QLatin1Char('|')), t.all.join(QLatin1Char('|')));
}

// Readable: no label cut to "..." by Qt Charts, at least two value labels, and each label a number.
// What is wrong, or an empty string (a QTRY_VERIFY2 can wait for it to be empty).
QString axesProblem(const QChartView& view, bool timeAxis, const QString& what)
{
    const ChartTexts t = textsOf(view);
    for (const QString& s : t.all)
        if (s.contains(QStringLiteral("...")) || s.contains(QChar(0x2026)))
            return QStringLiteral("%1: elided text '%2'; %3").arg(what, s, describe(t));
    if (t.valueLabels.size() < 2)
        return QStringLiteral("%1: fewer than two value ticks; %2").arg(what, describe(t));
    for (const QString& s : t.valueLabels + t.timeLabels) {
        bool ok = false;
        s.toDouble(&ok);
        if (!ok)
            return QStringLiteral("%1: tick label '%2' is not a number; %3").arg(what, s, describe(t));
    }
    // Each value label sits at the row of its value, as the curves are mapped (the plot area and
    // the axis range): Qt Charts 6.4 kept an old layout of the axis after a resize.
    if (const auto* axis = qobject_cast<const QValueAxis*>(view.chart()->axes(Qt::Vertical).value(0))) {
        const QRectF area = view.chart()->plotArea();
        for (qsizetype k = 0; k < t.valueLabels.size(); ++k) {
            const double expected =
                area.top() + (axis->max() - t.valueLabels[k].toDouble()) / (axis->max() - axis->min()) * area.height();
            if (std::abs(t.valueRows[k] - expected) > 3.0)
                return QStringLiteral(
                           "%1: label '%2' at row %3, its value maps to row %4 (plot area %5..%6, axis %7..%8)")
                    .arg(what, t.valueLabels[k])
                    .arg(t.valueRows[k])
                    .arg(expected)
                    .arg(area.top())
                    .arg(area.bottom())
                    .arg(axis->min())
                    .arg(axis->max());
        }
    }
    // A live plot paints its own time labels: numbers at least 6 px apart, inside the view.
    if (const auto* chart = qobject_cast<const hsui::SignalChart*>(&view); chart && chart->timeLabelsShown()) {
        const std::vector<QRectF> rects = chart->timeLabelRects();
        if (rects.size() != chart->timeTicks().size() + (chart->timeTitle().isEmpty() ? 0 : 1))
            return QStringLiteral("%1: %2 time label boxes for %3 ticks")
                .arg(what)
                .arg(rects.size())
                .arg(chart->timeTicks().size());
        for (std::size_t k = 0; k < chart->timeTicks().size(); ++k) {
            bool ok = false;
            chart->timeTicks()[k].label.toDouble(&ok);
            if (!ok)
                return QStringLiteral("%1: time label '%2'").arg(what, chart->timeTicks()[k].label);
            if (rects[k].left() < 0 || rects[k].right() > chart->width())
                return QStringLiteral("%1: time label '%2' leaves the view").arg(what, chart->timeTicks()[k].label);
            if (k > 0 && rects[k].left() < rects[k - 1].right() + 6)
                return QStringLiteral("%1: time labels '%2' and '%3' touch")
                    .arg(what, chart->timeTicks()[k - 1].label, chart->timeTicks()[k].label);
        }
        if (timeAxis && chart->timeTicks().size() < 3)
            return QStringLiteral("%1: fewer than three time ticks").arg(what);
        if (!chart->timeTitle().isEmpty() && !(rects.back().left() >= 0 && rects.back().right() <= chart->width() &&
                                               rects.back().bottom() <= chart->height()))
            return QStringLiteral("%1: the time title is cut").arg(what);
    } else if (timeAxis && t.timeLabels.size() < 3) {
        return QStringLiteral("%1: fewer than three time ticks; %2").arg(what, describe(t));
    }
    return {};
}

} // namespace

class TestGuiLayout : public QObject {
    Q_OBJECT
private slots:
    void ticksAreRoundAndAtLeastTwo_data();
    void ticksAreRoundAndAtLeastTwo();
    void horizontalLabelsNeverOverlap_data();
    void horizontalLabelsNeverOverlap();
    void fitsTheScreen_data();
    void fitsTheScreen();
    void speedReadsAsANumber();
    void cursorFollowsTheTimeUnderAStillMouse();
    void frequencyWindowFitsAndCloses();
    void dialogsAndLessonFit_data();
    void dialogsAndLessonFit();
};

void TestGuiLayout::ticksAreRoundAndAtLeastTwo_data()
{
    QTest::addColumn<double>("min");
    QTest::addColumn<double>("max");
    QTest::addColumn<int>("ticks");
    // The reported case: v in mm/s from -480 to 480 in a low plot (two intervals wanted).
    QTest::newRow("v mm/s, low plot") << -480.0 << 480.0 << 2;
    QTest::newRow("nondimensional v") << -1.1 << 1.1 << 2;
    QTest::newRow("pressure bar") << 18.0 << 52.0 << 4;
    QTest::newRow("small positive") << 0.0012 << 0.0019 << 3;
    QTest::newRow("time window s") << 0.0 << 0.116349 << 7;
    QTest::newRow("force N, wide") << -2700.0 << 2700.0 << 2;
}

void TestGuiLayout::ticksAreRoundAndAtLeastTwo()
{
    QFETCH(double, min);
    QFETCH(double, max);
    QFETCH(int, ticks);
    const double interval = hsui::style::tickInterval(min, max, ticks);
    const int inside = hsui::style::ticksInside(min, max, interval);
    QVERIFY2(inside >= 2, qPrintable(QStringLiteral("interval %1 leaves %2 ticks").arg(interval).arg(inside)));
    // Few enough to be read in a low plot: at most the intervals asked for, plus the ends and one.
    QVERIFY2(inside <= ticks + 3, qPrintable(QStringLiteral("interval %1 gives %2 ticks").arg(interval).arg(inside)));
    // A round number: 1, 2, 2.5 or 5 times a power of ten, written exactly with tickDecimals.
    const double magnitude = std::pow(10.0, std::floor(std::log10(interval) + 1e-9));
    const double mantissa = interval / magnitude;
    QVERIFY2(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 2.5) < 1e-9 ||
                 std::abs(mantissa - 5) < 1e-9,
             qPrintable(QString::number(interval)));
    const int decimals = hsui::style::tickDecimals(interval);
    QCOMPARE(QString::number(interval, 'f', decimals).toDouble(), interval);
}

void TestGuiLayout::horizontalLabelsNeverOverlap_data()
{
    QTest::addColumn<double>("min");
    QTest::addColumn<double>("max");
    QTest::addColumn<double>("pixels");
    // The reported case: F_f against v in mm/s on the friction view at 1280x720 (about 110 px
    // wide), -250, 0, 250 drawn as "-2500 250"; and wider or nondimensional ones.
    QTest::newRow("v mm/s, narrow") << -446.0 << 446.0 << 108.0;
    QTest::newRow("v mm/s, very narrow") << -446.0 << 446.0 << 60.0;
    QTest::newRow("v mm/s, wide") << -446.0 << 446.0 << 400.0;
    QTest::newRow("y mm, one side") << -0.3 << 4.7 << 110.0;
    QTest::newRow("nondimensional v") << -1.1 << 1.1 << 108.0;
    QTest::newRow("force N") << -2700.0 << 2700.0 << 120.0;
}

void TestGuiLayout::horizontalLabelsNeverOverlap()
{
    QFETCH(double, min);
    QFETCH(double, max);
    QFETCH(double, pixels);
    QFont font;
    font.setPixelSize(12);
    const QFontMetricsF fm(font);
    double lo = min, hi = max;
    const double interval = hsui::fitHorizontalLabels(lo, hi, hsui::ticksForLength(pixels, 60, 5), pixels, fm);
    // Never narrower than the data; at least two labelled ticks inside; every pair of neighbouring
    // labels (centred on their ticks) apart by more than their half widths.
    QVERIFY(lo <= min && hi >= max);
    QVERIFY(hsui::style::ticksInside(lo, hi, interval) >= 2);
    const int decimals = hsui::style::tickDecimals(interval);
    const double first = std::ceil(lo / interval - 1e-9), last = std::floor(hi / interval + 1e-9);
    for (double k = first; k < last; k += 1) {
        const double gap = pixels * interval / (hi - lo);
        const double a = fm.horizontalAdvance(QString::number(k * interval, 'f', decimals));
        const double b = fm.horizontalAdvance(QString::number((k + 1) * interval, 'f', decimals));
        QVERIFY2(
            gap > (a + b) / 2,
            qPrintable(QStringLiteral("%1 px between %2 and %3").arg(gap).arg(k * interval).arg((k + 1) * interval)));
    }
    // Not wider than it must be: the range grows by less than two intervals on each side.
    QVERIFY(min - lo < 2 * interval && hi - max < 2 * interval);
}

void TestGuiLayout::fitsTheScreen_data()
{
    QTest::addColumn<QSize>("size");
    QTest::addColumn<bool>("physical");
    QTest::newRow("1280x720 nondimensional") << QSize(1280, 720) << false;
    QTest::newRow("1280x720 physical") << QSize(1280, 720) << true;
    QTest::newRow("1600x1000 nondimensional") << QSize(1600, 1000) << false;
    QTest::newRow("1600x1000 physical") << QSize(1600, 1000) << true;
}

void TestGuiLayout::fitsTheScreen()
{
    QFETCH(QSize, size);
    QFETCH(bool, physical);
    MainWindow w(hstest::testOptions());
    w.resize(size);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // The window takes the size of the screen: no dock, plot or tool bar asks for more.
    QVERIFY2(
        w.minimumSizeHint().width() <= size.width() && w.minimumSizeHint().height() <= size.height(),
        qPrintable(
            QStringLiteral("minimum size %1x%2").arg(w.minimumSizeHint().width()).arg(w.minimumSizeHint().height())));
    QTRY_COMPARE(w.size(), size);
    const QRect inside(QPoint(0, 0), w.size());
    for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
        // A dock behind another's tab is parked off the window by Qt and shows nowhere; the tab
        // in front of it is checked.
        const bool behindATab = !w.tabifiedDockWidgets(dock).isEmpty() && dock->visibleRegion().isEmpty();
        if (dock->isVisible() && !behindATab)
            QVERIFY2(inside.contains(dock->geometry()), qPrintable(dock->windowTitle()));
    }
    QVERIFY(inside.contains(w.statusBar()->geometry()));
    // Every dock tab shows its whole title: none is cut to "Cu..." nor scrolled out of the bar.
    QTRY_VERIFY2(
        [&] {
            for (QTabBar* bar : w.findChildren<QTabBar*>())
                if (bar->isVisible())
                    for (int i = 0; i < bar->count(); ++i) {
                        const QRect tab = bar->tabRect(i);
                        if (!bar->rect().contains(tab) ||
                            tab.width() < bar->fontMetrics().horizontalAdvance(bar->tabText(i)))
                            return false;
                    }
            return true;
        }(),
        "a dock tab's title is cut");

    w.controlBar().physicalUnitsAction()->setChecked(physical);
    QTRY_VERIFY_WITH_TIMEOUT(w.controller().samplesReceived() > 600, 20000);
    const QString where =
        QStringLiteral("%1x%2 %3").arg(size.width()).arg(size.height()).arg(physical ? "physical" : "nondimensional");
    const double fs = w.controller().parameters().stiction * w.units().factor(hs::PhysicalDim::Force);
    // Every axis of every plot readable, and the threshold lines at their values: the first
    // problem found, or an empty string.
    auto problems = [&](const QString& when) {
        hsui::PlotPanel& plots = w.plotPanel();
        for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
            if (plots.chart(i)->isVisible()) {
                if (plots.chart(i)->plotAreaRect().height() < 40)
                    return QStringLiteral("%1 %2: plot %3 is %4 px high")
                        .arg(where, when)
                        .arg(i)
                        .arg(plots.chart(i)->plotAreaRect().height());
                if (QString p = axesProblem(*plots.chart(i), i == hsui::PlotPanel::plotCount - 1,
                                            QStringLiteral("%1 %2: plot %3").arg(where, when).arg(i));
                    !p.isEmpty())
                    return p;
            }
        for (QChartView* view : w.frictionViews().findChildren<QChartView*>())
            if (QString p = axesProblem(
                    *view, false,
                    QStringLiteral("%1 %2: friction view %3")
                        .arg(where, when,
                             view->chart()->axes().value(0) ? view->chart()->axes().value(0)->titleText() : QString()));
                !p.isEmpty())
                return p;
        return hstest::thresholdRowsProblem(w.frictionViews(), fs, where + QLatin1Char(' ') + when);
    };
    QString problem = problems(QStringLiteral("running"));
    QVERIFY2(problem.isEmpty(), qPrintable(problem));

    // After a reset, and after switching the units back and forth, the lines sit at their values.
    // Each time the window has settled when the new run (or the new units) is in frames painted
    // since: the value axes rescale, and Qt Charts lays out their labels in a later pass of the
    // event loop; then the checks hold.
    const auto framesSince = [&w](quint64 frames) { return w.plotPanel().framesPainted() >= frames + 3; };
    w.controller().reset();
    QTRY_VERIFY_WITH_TIMEOUT(w.controller().history().size() > 20, 20000);
    quint64 frames = w.plotPanel().framesPainted();
    QTRY_VERIFY_WITH_TIMEOUT(framesSince(frames), 20000);
    QTRY_VERIFY2_WITH_TIMEOUT((problem = problems(QStringLiteral("after a reset"))).isEmpty(), qPrintable(problem),
                              10000);
    w.controlBar().physicalUnitsAction()->setChecked(!physical);
    w.controlBar().physicalUnitsAction()->setChecked(physical);
    frames = w.plotPanel().framesPainted();
    QTRY_VERIFY_WITH_TIMEOUT(framesSince(frames), 20000);
    QTRY_VERIFY2_WITH_TIMEOUT((problem = problems(QStringLiteral("after a unit switch"))).isEmpty(),
                              qPrintable(problem), 10000);
}

void TestGuiLayout::speedReadsAsANumber()
{
    QCOMPARE(hsui::formatSpeed(1000.0), QStringLiteral("1000x"));
    QCOMPARE(hsui::formatSpeed(0.02), QStringLiteral("0.02x"));
    QCOMPARE(hsui::formatSpeed(24.31), QStringLiteral("24.3x"));
    QCOMPARE(hsui::formatSpeed(123.4), QStringLiteral("123x"));
    MainWindow w(hstest::testOptions());
    w.show();
    w.controlBar().setSpeed(1000.0);
    const auto labels = w.controlBar().findChildren<QLabel*>();
    QVERIFY(std::any_of(labels.begin(), labels.end(),
                        [](const QLabel* l) { return l->text() == QStringLiteral("1000x"); }));
}

void TestGuiLayout::cursorFollowsTheTimeUnderAStillMouse()
{
    MainWindow w(hstest::testOptions());
    w.resize(1280, 720);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.controlBar().setSpeed(1.0); // the window scrolls visibly within a second
    QTRY_VERIFY_WITH_TIMEOUT(w.controller().samplesReceived() > 300, 20000);
    hsui::PlotPanel& plots = w.plotPanel();
    const QRect area = plots.plotArea(0);
    QSignalSpy spy(&plots, &hsui::PlotPanel::cursorMoved);
    QWidget* viewport = plots.plotViewport(0);
    QMouseEvent move(QEvent::MouseMove, QPointF(area.center()), viewport->mapToGlobal(QPointF(area.center())),
                     Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &move);
    // The mouse does not move; the plot scrolls under it: the cursor time must advance.
    QTRY_VERIFY_WITH_TIMEOUT(spy.size() >= 2, 5000);
    const double first = spy.first().at(0).toDouble();
    QTRY_VERIFY_WITH_TIMEOUT(spy.last().at(0).toDouble() > first, 5000);
}

void TestGuiLayout::frequencyWindowFitsAndCloses()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    hsui::FrequencyWindow& window = w.frequencyWindow();
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Inside the screen's available area, its frame included (the offscreen screen is smaller
    // than 1280x720, the harder case).
    const QRect area = window.screen()->availableGeometry();
    QVERIFY2(window.frameGeometry().width() <= area.width() && window.frameGeometry().height() <= area.height(),
             qPrintable(QStringLiteral("%1x%2 in %3x%4")
                            .arg(window.frameGeometry().width())
                            .arg(window.frameGeometry().height())
                            .arg(area.width())
                            .arg(area.height())));
    // A Close button, and Escape closes it.
    QPushButton* close = nullptr;
    for (QPushButton* b : window.findChildren<QPushButton*>())
        if (b->text() == QLatin1String("Close"))
            close = b;
    QVERIFY(close);
    close->click();
    QTRY_VERIFY(!window.isVisible());
    window.show();
    window.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    QTest::keyClick(&window, Qt::Key_Escape);
    QTRY_VERIFY(!window.isVisible());
}

void TestGuiLayout::dialogsAndLessonFit_data()
{
    QTest::addColumn<QSize>("size");
    QTest::addColumn<bool>("physical");
    QTest::newRow("1280x720 physical") << QSize(1280, 720) << true;
    QTest::newRow("1600x1000 nondimensional") << QSize(1600, 1000) << false;
}

// Every visible text of `widget` shown whole: a label or button on one line at least as wide as its
// text, a wrapped label tall enough for its lines. The first that is not, or an empty string.
QString cutText(QWidget& widget)
{
    for (QLabel* label : widget.findChildren<QLabel*>()) {
        if (!label->isVisible() || label->text().isEmpty() || !label->pixmap().isNull())
            continue;
        const bool fits = label->wordWrap() ? label->heightForWidth(label->width()) <= label->height() + 1
                                            : label->minimumSizeHint().width() <= label->width() + 1;
        if (!fits)
            return QStringLiteral("label '%1' (%2x%3)").arg(label->text()).arg(label->width()).arg(label->height());
    }
    for (QAbstractButton* button : widget.findChildren<QAbstractButton*>())
        if (button->isVisible() && !button->text().isEmpty() && button->sizeHint().width() > button->width() + 1)
            return QStringLiteral("button '%1' %2 px for %3")
                .arg(button->text())
                .arg(button->width())
                .arg(button->sizeHint().width());
    return {};
}

void TestGuiLayout::dialogsAndLessonFit()
{
    QFETCH(QSize, size);
    QFETCH(bool, physical);
    MainWindow w(hstest::testOptions(false));
    w.resize(size);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.controlBar().physicalUnitsAction()->setChecked(physical);
    const QRect area = w.screen()->availableGeometry();
    // Both export dialogs: inside the screen's available area, frame included, every text whole.
    for (hsui::SlideDialog::Kind kind : {hsui::SlideDialog::Kind::Figure, hsui::SlideDialog::Kind::Animation}) {
        hsui::SlideDialog dialog(kind, w.units(), &w);
        dialog.setDefaults(QStringLiteral("Stick-slip under a slow sine"),
                           QStringLiteral("Parameters of preset default"));
        dialog.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dialog));
        QVERIFY2(dialog.frameGeometry().width() <= area.width() && dialog.frameGeometry().height() <= area.height(),
                 qPrintable(QStringLiteral("%1: %2x%3 in %4x%5")
                                .arg(dialog.windowTitle())
                                .arg(dialog.frameGeometry().width())
                                .arg(dialog.frameGeometry().height())
                                .arg(area.width())
                                .arg(area.height())));
        QString cut;
        QTRY_VERIFY2((cut = cutText(dialog)).isEmpty(), qPrintable(dialog.windowTitle() + QStringLiteral(": ") + cut));
    }
    // The lesson panel on the longest step of the lessons (04-inertia, step 2): its text wraps,
    // nothing scrolls sideways.
    QCOMPARE(w.lessons().open(QStringLiteral("04-inertia")), QString());
    w.lessons().session().goTo(1);
    auto* panel = w.findChild<hsui::LessonPanel*>();
    QVERIFY(panel);
    QTRY_VERIFY(panel->isVisible());
    for (QScrollArea* scroll : panel->findChildren<QScrollArea*>()) {
        QTRY_VERIFY2(
            scroll->horizontalScrollBar()->maximum() == 0,
            qPrintable(QStringLiteral("scrolls sideways by %1 px").arg(scroll->horizontalScrollBar()->maximum())));
        if (QWidget* inside = scroll->widget())
            QVERIFY(inside->width() <= scroll->viewport()->width());
    }
    QString cut;
    QTRY_VERIFY2((cut = cutText(*panel)).isEmpty(), qPrintable(cut));
}

QTEST_MAIN(TestGuiLayout)
#include "tst_gui_layout.moc"
