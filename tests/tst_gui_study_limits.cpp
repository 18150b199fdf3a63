// The GUI's studies against the memory cap and the cost estimate, and without copies on the GUI
// thread (issue 27 items 4 and 6), offscreen:
// - the sweep dialog (on its own, no main window) refuses the issue's sweeps (32 values over
//   780,000 time units; over 1e6 at an output step of 0.2) at once: its message names the
//   estimate, the cap (HYDROSERVO_MAX_MEMORY here) and the ways out, and nothing starts;
// - a family preset over the cap is not computed, and the panel says why;
// - while a long sweep runs, the dialog's progress gives the expected time left;
// - a sweep's family is one copy, shared: the family the dialog hands over is the runner's, the
//   panel's and the overlay's, whose curves point into the runs' own samples (the same addresses,
//   not equal contents); the same for a family preset, of which the panel's runner keeps no share;
// - Export CSVs runs on a thread of its own: busy at once, then the same files as the synchronous
//   export; a cancelled export writes nothing;
// - the family's curves are no Qt Charts series but each plot's frozen curves, painted into an
//   image off the GUI thread (plot/frozencurves.hpp): every member in every plot, each member's
//   colour on screen and in a PNG export, none after Clear; and a member decimated to two points
//   a pixel column keeps each column's minimum and maximum, in its points (exactly) and in the
//   pixels painted (they cover the envelope of the full-resolution curve, column by column).
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "memory_budget.hpp"
#include "io/exporter.hpp"
#include "plot/familyoverlay.hpp"
#include "plot/plotpanel.hpp"
#include "plot/signalchart.hpp"
#include "units/displayunits.hpp"
#include "presets.hpp"
#include "sim/simcontroller.hpp"
#include "study/family.hpp"
#include "study/studypanel.hpp"
#include "study/studyrunner.hpp"
#include "study/sweepdialog.hpp"

#include "cli_support.hpp"

#include <QDir>
#include <QImage>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <limits>

using hsui::MainWindow;

namespace {

hs::Scenario preset(const char* name)
{
    const hs::ScenarioResult r = hs::loadPreset(HS_PRESET_DIR, name);
    return r.scenario;
}

// The files of a folder and their bytes.
QMap<QString, QByteArray> filesOf(const QString& folder)
{
    QMap<QString, QByteArray> files;
    for (const QString& name : QDir(folder).entryList(QDir::Files))
        files.insert(name, hstest::readAll(QDir(folder).filePath(name)));
    return files;
}

// A sweep of mass from the main window's dialog, drawn; the family the dialog handed over.
std::shared_ptr<const hsui::Family> sweepFromDialog(MainWindow& w, const QString& values, double duration)
{
    hsui::SweepDialog& dialog = w.sweepDialog();
    QSignalSpy ready(&dialog, &hsui::SweepDialog::familyReady);
    dialog.setParameter(QStringLiteral("mass"));
    dialog.setValuesText(values);
    dialog.setDuration(duration);
    if (!dialog.start().isEmpty() || !ready.wait(120000))
        return {};
    return ready.at(0).at(0).value<std::shared_ptr<const hsui::Family>>();
}

// Whether an image has a pixel of this colour (alpha ignored, within a small tolerance).
bool hasColor(const QImage& image, const QColor& color)
{
    const QImage rgb = image.convertToFormat(QImage::Format_ARGB32);
    for (int y = 0; y < rgb.height(); ++y) {
        const auto* line = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
        for (int x = 0; x < rgb.width(); ++x)
            if (qAlpha(line[x]) == 255 && std::abs(qRed(line[x]) - color.red()) <= 2 &&
                std::abs(qGreen(line[x]) - color.green()) <= 2 && std::abs(qBlue(line[x]) - color.blue()) <= 2)
                return true;
    }
    return false;
}

// Per pixel column of an image, the first and last row with a painted pixel (-1 when none).
std::vector<std::pair<int, int>> paintedRows(const QImage& image)
{
    std::vector<std::pair<int, int>> rows(static_cast<std::size_t>(image.width()), {-1, -1});
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (qAlpha(image.pixel(x, y)) > 0) {
                auto& r = rows[static_cast<std::size_t>(x)];
                if (r.first < 0)
                    r.first = y;
                r.second = y;
            }
    return rows;
}

} // namespace

class TestGuiStudyLimits : public QObject {
    Q_OBJECT
private slots:
    void init() { qputenv(hs::kMaxMemoryVariable, "8G"); }
    void cleanup() { qunsetenv(hs::kMaxMemoryVariable); }
    void dialogRefusesTheIssuesSweeps_data();
    void dialogRefusesTheIssuesSweeps();
    void familyPresetOverTheCapIsNotComputed();
    void dialogShowsTheTimeLeft();
    void sweepFamilyIsSharedNotCopied();
    void presetFamilyIsSharedNotCopied();
    void csvExportRunsInTheBackground();
    void cancelledCsvExportWritesNothing();
    void familyCurvesAreEveryPlotsFrozenCurves();
    void decimatedMemberKeepsEachColumnsExtremes();
};

void TestGuiStudyLimits::dialogRefusesTheIssuesSweeps_data()
{
    QTest::addColumn<double>("duration");
    QTest::addColumn<double>("outputStep");
    QTest::addColumn<QString>("estimate");
    QTest::newRow("780000 at the default step")
        << 780000.0 << 0.0 << "would hold about 14.2 GiB in memory (32 runs x 4,965,635 samples x 96 bytes)";
    QTest::newRow("1e6 at 0.2") << 1e6 << 0.2
                                << "would hold about 14.3 GiB in memory (32 runs x 5,000,001 samples x 96 bytes)";
}

void TestGuiStudyLimits::dialogRefusesTheIssuesSweeps()
{
    QFETCH(double, duration);
    QFETCH(double, outputStep);
    QFETCH(QString, estimate);
    hsui::SweepDialog dialog;
    hs::Scenario base = preset("default");
    base.outputStep = outputStep;
    dialog.setBaseScenario(base);
    QVERIFY(dialog.setParameter(QStringLiteral("mass")));
    dialog.setRange(QStringLiteral("0.5"), QStringLiteral("8"), 32, true);
    dialog.setDuration(duration);
    QSignalSpy started(&dialog.runner(), &hsui::StudyRunner::finished);
    const QString message = dialog.start();
    QVERIFY(!message.isEmpty());
    for (const QString& part : {QStringLiteral("The 32 runs ") + estimate,
                                QStringLiteral("more than the memory cap of 8 GiB (HYDROSERVO_MAX_MEMORY=8G)"),
                                QStringLiteral("Nothing was started"), QStringLiteral("fewer values (at most "),
                                QStringLiteral("a shorter duration (at most"), QStringLiteral("a coarser output step"),
                                QStringLiteral("hydroservo-cli sweep --summary-only"),
                                QStringLiteral("raise the cap with HYDROSERVO_MAX_MEMORY=SIZE")})
        QVERIFY2(message.contains(part), qPrintable(message));
    QCOMPARE(dialog.message(), message);
    QVERIFY(!dialog.runner().busy());
    // Nothing was started, so no thread can post a result: what is queued is delivered now.
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
    QCOMPARE(started.count(), 0);
    QVERIFY(!dialog.runner().sweepFamily());
}

void TestGuiStudyLimits::familyPresetOverTheCapIsNotComputed()
{
    qputenv(hs::kMaxMemoryVariable, "100K");
    MainWindow w(hstest::testOptions(false));
    QVERIFY(w.loadPreset(QStringLiteral("fig07")));
    const QString note = w.studyPanel().noteText();
    QVERIFY2(note.contains(QStringLiteral("The family's 4 runs would hold about")), qPrintable(note));
    QVERIFY2(note.contains(QStringLiteral("(HYDROSERVO_MAX_MEMORY=100K)")), qPrintable(note));
    QVERIFY2(note.contains(QStringLiteral("Nothing was computed")), qPrintable(note));
    QVERIFY(!w.studyPanel().runner().busy());
    // Nothing was started, so no thread can post a result: what is queued is delivered now.
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
    QCOMPARE(w.familyOverlay().curveCount(), 0);
}

// A stiff LuGre set (about 11,000 steps per time unit) over 1e5 time units: more than an hour.
void TestGuiStudyLimits::dialogShowsTheTimeLeft()
{
    hsui::SweepDialog dialog;
    hs::Scenario base = preset("lugre");
    base.parameters.lugre_stiffness = 1e4;
    base.parameters.rtol = 1e-12;
    base.parameters.atol = 1e-14;
    dialog.setBaseScenario(base);
    QVERIFY(dialog.setParameter(QStringLiteral("mass")));
    dialog.setValuesText(QStringLiteral("0.5, 1"));
    dialog.setDuration(1e5);
    QSignalSpy finished(&dialog.runner(), &hsui::StudyRunner::finished);
    QCOMPARE(dialog.start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(dialog.message().contains(QStringLiteral(" left (")), 60000);
    const QString message = dialog.message();
    QVERIFY2(message.startsWith(QStringLiteral("0 of 2 runs done; about ")), qPrintable(message));
    QVERIFY2(message.contains(QStringLiteral(" steps per time unit)")), qPrintable(message));
    dialog.cancel();
    QVERIFY(finished.wait(60000));
}

void TestGuiStudyLimits::sweepFamilyIsSharedNotCopied()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const std::shared_ptr<const hsui::Family> family = sweepFromDialog(w, QStringLiteral("0.5, 2, 4"), 80);
    QVERIFY(family);
    QTRY_COMPARE(w.familyOverlay().curveCount(), 3);
    // One family: the dialog's, the runner's and the panel's are the same object.
    QCOMPARE(w.studyPanel().sharedFamily().get(), family.get());
    QCOMPARE(w.sweepDialog().runner().sweepFamily().get(), family.get());
    QCOMPARE(&w.sweepDialog().runner().sweepResult(), &family->sweep);
    // The overlay draws the runs' own samples: the same addresses.
    for (int k = 0; k < 3; ++k) {
        const std::vector<hs::Sample>& samples = family->sweep.runs[static_cast<std::size_t>(k)].samples;
        QVERIFY(!samples.empty());
        QCOMPARE(w.familyOverlay().samples(k).data(), samples.data());
        QCOMPARE(w.familyOverlay().samples(k).size(), samples.size());
        QVERIFY(w.familyOverlay().points(k, 0).size() > 10);
    }
}

void TestGuiStudyLimits::presetFamilyIsSharedNotCopied()
{
    MainWindow w(hstest::testOptions(false));
    QVERIFY(w.loadPreset(QStringLiteral("fig07")));
    QTRY_COMPARE_WITH_TIMEOUT(w.familyOverlay().curveCount(), 4, 60000);
    const std::shared_ptr<const hsui::Family> family = w.studyPanel().sharedFamily();
    QVERIFY(family);
    QCOMPARE(family->sweep.runs.size(), std::size_t(4));
    for (int k = 0; k < 4; ++k)
        QCOMPARE(w.familyOverlay().samples(k).data(), family->sweep.runs[static_cast<std::size_t>(k)].samples.data());
    // Taken over from the panel's runner, which keeps no share of it.
    QVERIFY(!w.studyPanel().runner().sweepFamily());
    QCOMPARE(QString::fromStdString(family->base.name), QString::fromStdString(preset("fig07").name));
}

void TestGuiStudyLimits::csvExportRunsInTheBackground()
{
    MainWindow w(hstest::testOptions(false));
    const std::shared_ptr<const hsui::Family> family = sweepFromDialog(w, QStringLiteral("0.5, 2"), 60);
    QVERIFY(family);
    QTRY_COMPARE(w.familyOverlay().curveCount(), 2);
    QTemporaryDir dir;
    const QString background = dir.filePath(QStringLiteral("background")), here = dir.filePath(QStringLiteral("here"));
    QVERIFY(QDir().mkpath(background) && QDir().mkpath(here));

    hsui::StudyPanel& panel = w.studyPanel();
    QSignalSpy exported(&panel, &hsui::StudyPanel::exported);
    QVERIFY(panel.exportCsvInBackground(background));
    // Returned at once, the writing still to come (it ends with a queued call to this thread).
    QVERIFY(panel.csvExportBusy());
    QVERIFY(!panel.exportCsvInBackground(background));
    QVERIFY(exported.wait(60000));
    QVERIFY(!panel.csvExportBusy());
    const auto result = exported.at(0).at(0).value<hsui::ExportResult>();
    QVERIFY2(result.ok, qPrintable(result.message));

    const hsui::ExportResult direct = hsui::exportFamilyCsv(here, *family);
    QVERIFY2(direct.ok, qPrintable(direct.message));
    const QMap<QString, QByteArray> written = filesOf(background);
    QCOMPARE(written.size(), 5); // two CSVs, their scenarios, summary.csv
    QVERIFY(written == filesOf(here));
}

void TestGuiStudyLimits::cancelledCsvExportWritesNothing()
{
    MainWindow w(hstest::testOptions(false));
    // Each member over hs::csvProgressRows rows (where the export looks at Cancel): 127,324 rows.
    const std::shared_ptr<const hsui::Family> family = sweepFromDialog(w, QStringLiteral("0.5, 1, 2"), 20000);
    QVERIFY(family);
    QTRY_COMPARE(w.familyOverlay().curveCount(), 3);
    QTemporaryDir dir;
    hsui::StudyPanel& panel = w.studyPanel();
    QSignalSpy exported(&panel, &hsui::StudyPanel::exported);
    QVERIFY(panel.exportCsvInBackground(dir.path()));
    panel.cancelCsvExport();
    QVERIFY(exported.wait(60000));
    const auto result = exported.at(0).at(0).value<hsui::ExportResult>();
    QVERIFY(!result.ok);
    QVERIFY2(result.cancelled, qPrintable(result.message));
    QVERIFY2(result.message.startsWith(QStringLiteral("Export cancelled")), qPrintable(result.message));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), QStringList());
}

void TestGuiStudyLimits::familyCurvesAreEveryPlotsFrozenCurves()
{
    MainWindow w(hstest::testOptions(false));
    w.resize(1280, 720);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const hsui::PlotPanel& plots = w.plotPanel();
    std::vector<qsizetype> seriesBefore; // (a measured record's, empty)
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        seriesBefore.push_back(plots.chart(i)->chart()->series().size());
    const std::shared_ptr<const hsui::Family> family = sweepFromDialog(w, QStringLiteral("0.5, 2, 4"), 80);
    QVERIFY(family);
    QTRY_COMPARE(w.familyOverlay().curveCount(), 3);
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i) {
        hsui::SignalChart* chart = plots.chart(i);
        // No Qt Charts series more: the plot's own frozen curves, one a member, its points the
        // overlay's.
        QCOMPARE(chart->chart()->series().size(), seriesBefore[static_cast<std::size_t>(i)]);
        const std::vector<hsui::FrozenCurve> curves = chart->frozenCurves();
        QCOMPARE(curves.size(), std::size_t(3));
        for (int k = 0; k < 3; ++k) {
            QCOMPARE(curves[static_cast<std::size_t>(k)].points, w.familyOverlay().points(k, i));
            QCOMPARE(curves[static_cast<std::size_t>(k)].pen.color(), w.familyOverlay().color(k));
        }
        // On screen: the image of the window on show, painted off the GUI thread.
        QTRY_VERIFY(chart->frozenUpToDate());
    }
    // Each member's colour on screen (in the image of some plot) and in a PNG of the plots, which
    // paints the curves as vectors, without the image.
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("plots.png"));
    QVERIFY(hsui::exportPng(png, w.plotPanel()).ok);
    const QImage exported(png);
    QVERIFY(!exported.isNull());
    for (int k = 0; k < 3; ++k) {
        const QColor color = w.familyOverlay().color(k);
        bool onScreen = false;
        for (int i = 0; i < hsui::PlotPanel::plotCount && !onScreen; ++i)
            onScreen = hasColor(plots.chart(i)->frozenImage(), color);
        QVERIFY2(onScreen, qPrintable(color.name()));
        QVERIFY2(hasColor(exported, color), qPrintable(color.name()));
    }
    // Clear: no frozen curve left in any plot.
    w.clearFamilyAction()->trigger();
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        QCOMPARE(plots.chart(i)->frozenCurveCount(), 0);
}

void TestGuiStudyLimits::decimatedMemberKeepsEachColumnsExtremes()
{
    // One member of 200,000 samples over 1,000 time units, about 180 a pixel column, its velocity
    // a beat of fast sines, so that every column has its own minimum and maximum.
    constexpr int n = 200'000;
    auto samples = std::make_shared<std::vector<hs::Sample>>(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        hs::Sample& s = (*samples)[static_cast<std::size_t>(i)];
        s.t = 0.005 * i;
        s.v = std::sin(37.3 * s.t) * (1 + 0.5 * std::sin(0.05 * s.t)) + 0.3 * std::sin(3.1 * s.t);
        s.y = 0.1 * std::cos(0.2 * s.t);
        s.p1 = 0.5 + 0.1 * std::sin(s.t);
        s.p2 = 0.5 - 0.1 * std::sin(s.t);
        s.motion = hs::Motion::SlipForward;
    }
    hsui::DisplayUnits units;
    hsui::PlotPanel panel(units);
    panel.resize(1280, 720);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    hsui::FamilyOverlay overlay(panel, units);
    overlay.setFamily({{QStringLiteral("M = 1"), std::span<const hs::Sample>(*samples)}}, samples);
    panel.setWindowLength(1000);
    const hsui::History live(16);
    panel.refresh(live);

    hsui::SignalChart* chart = panel.chart(0); // v
    const int columns = chart->plotWidth();
    const auto [t0, t1] = panel.shownWindow();
    const double columnTime = (t1 - t0) / columns;
    const auto columnOf = [&](double t) {
        return std::clamp(static_cast<int>(std::floor((t - t0) / columnTime)), 0, columns - 1);
    };
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, double>> full(static_cast<std::size_t>(columns), {inf, -inf});
    for (const hs::Sample& s : *samples)
        if (s.t >= t0 && s.t <= t1) {
            auto& c = full[static_cast<std::size_t>(columnOf(s.t))];
            c = {std::min(c.first, s.v), std::max(c.second, s.v)};
        }
    // The points: at most two a column, and each column's extremes exactly.
    const QList<QPointF> points = overlay.points(0, 0);
    QVERIFY(points.size() <= 2 * columns + 2);
    QVERIFY(points.size() > columns);
    std::vector<std::pair<double, double>> decimated(static_cast<std::size_t>(columns), {inf, -inf});
    for (const QPointF& p : points)
        if (p.x() >= t0 && p.x() <= t1) {
            auto& c = decimated[static_cast<std::size_t>(columnOf(p.x()))];
            c = {std::min(c.first, p.y()), std::max(c.second, p.y())};
        }
    for (int c = 1; c + 1 < columns; ++c) // (the edge columns also hold a sample outside, clamped in)
        QVERIFY2(decimated[static_cast<std::size_t>(c)] == full[static_cast<std::size_t>(c)],
                 qPrintable(QStringLiteral("column %1").arg(c)));

    // The pixels: the image painted off the GUI thread covers, in every pixel column, the rows of
    // the full curve's extremes there, and paints nothing beyond the extremes of that column and
    // its neighbours (the line from one column's last point to the next column's first) by more
    // than the pen's width.
    QTRY_VERIFY(chart->frozenUpToDate());
    const QImage image = chart->frozenImage();
    QVERIFY(!image.isNull());
    const double dpr = image.devicePixelRatio();
    const double v0 = chart->valueMin(), v1 = chart->valueMax();
    const double rowsPerUnit = chart->plotAreaRect().height() * dpr / (v1 - v0);
    const auto row = [&](double v) { return (v1 - v) * rowsPerUnit; };
    const std::vector<std::pair<int, int>> painted = paintedRows(image);
    const double slack = 2 * dpr + 1; // the 2-pixel pen, and rounding
    int checked = 0;
    for (int x = 0; x < image.width(); ++x) {
        const int c = static_cast<int>((x + 0.5) / dpr);
        // Columns at the window's edges hold the samples just outside it, clamped in.
        if (c < 1 || c >= columns - 1)
            continue;
        const auto [lo, hi] = full[static_cast<std::size_t>(c)];
        const auto [top, bottom] = painted[static_cast<std::size_t>(x)];
        QVERIFY2(top >= 0, qPrintable(QStringLiteral("pixel column %1 is empty").arg(x)));
        QVERIFY2(top <= row(hi) + slack && bottom >= row(lo) - slack,
                 qPrintable(QStringLiteral("pixel column %1: rows %2-%3 painted, the full curve's %4-%5")
                                .arg(x)
                                .arg(top)
                                .arg(bottom)
                                .arg(row(hi))
                                .arg(row(lo))));
        double nearLo = lo, nearHi = hi;
        for (int d : {-1, 1}) {
            nearLo = std::min(nearLo, full[static_cast<std::size_t>(c + d)].first);
            nearHi = std::max(nearHi, full[static_cast<std::size_t>(c + d)].second);
        }
        QVERIFY2(top >= row(nearHi) - slack && bottom <= row(nearLo) + slack,
                 qPrintable(QStringLiteral("pixel column %1: rows %2-%3 painted, beyond %4-%5")
                                .arg(x)
                                .arg(top)
                                .arg(bottom)
                                .arg(row(nearHi))
                                .arg(row(nearLo))));
        ++checked;
    }
    QVERIFY(checked > columns / 2);
}

QTEST_MAIN(TestGuiStudyLimits)
#include "tst_gui_study_limits.moc"
