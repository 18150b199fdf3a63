// The fit dialog's trust tools (issue 24): on a record of the model with known friction and 1 %
// noise, with View > Physical units on, Profile intervals runs on the dialog's thread and shows
// each interval in N about the value (the force scale P_s A_p = 70 bar x 10 cm^2 = 7000 N of the
// default base), Cancel stops it and keeps the result without intervals; each matched signal has
// its overlay and its residual plot, zoomed together by a dragged rectangle and the wheel and
// reset by the button; the warnings are listed; the report is written as HTML (plots inline) and
// as PDF.
#include "gui_support.hpp"
#include "model_support.hpp"

#include "mainwindow.hpp"
#include "measured/measureddata.hpp"
#include "study/fitdialog.hpp"
#include "units/displayunits.hpp"

#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <cmath>
#include <memory>
#include <random>

using namespace hsui;

namespace {

// f_c = 0.1, f_s = 0.24 over two input periods, y, p1 and p2 with Gaussian noise of 1 % of each range.
std::shared_ptr<const hs::Measurement> noisyRecord()
{
    hs::Parameters p;
    p.coulomb = 0.1;
    p.stiction = 0.24;
    const std::vector<hs::Sample> run = hstest::runSamples(p, 2 * 31.4159, 0.25);
    const hs::Measured recorded[] = {hs::Measured::Y, hs::Measured::P1, hs::Measured::P2};
    auto m = std::make_shared<hs::Measurement>(hs::measurementFromSamples(run, recorded));
    std::mt19937 gen(11);
    for (hs::Measured signal : recorded) {
        std::vector<double>& values = m->values[static_cast<std::size_t>(signal)];
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        std::normal_distribution<double> noise(0, 0.01 * (*hi - *lo));
        for (double& v : values)
            v += noise(gen);
    }
    m->source = "noisy.csv";
    return m;
}

} // namespace

class TestGuiFitTrust : public QObject {
    Q_OBJECT
private slots:
    void profilesInSIReportAndZoom();
    void fitAgainFromTheProfiles();
};

void TestGuiFitTrust::profilesInSIReportAndZoom()
{
    MainWindow w(hstest::testOptions(false));
    w.units().setPhysical(true);
    w.measuredData().setMeasurement(noisyRecord());
    FitDialog& dialog = w.fitDialog();
    dialog.refresh();
    dialog.show();
    QVERIFY(!dialog.profileButton()->isEnabled()); // no result yet
    QSignalSpy finished(&dialog, &FitDialog::finished);
    dialog.run();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 300000);
    QVERIFY(dialog.result()->ok());
    QVERIFY(dialog.profileButton()->isEnabled() && dialog.reportButton()->isEnabled());

    // The signals' RMS in mm and bar.
    QVERIFY2(dialog.messageLabel()->text().contains(QStringLiteral(" mm, R^2")),
             qPrintable(dialog.messageLabel()->text()));
    QVERIFY(dialog.messageLabel()->text().contains(QStringLiteral(" bar, R^2")));
    // The warnings listed (or the line that there are none).
    QCOMPARE(dialog.warningList()->count(), std::max<int>(1, static_cast<int>(dialog.result()->warnings.size())));

    // Profiles: on the thread, the buttons off meanwhile, then the intervals in N in the table.
    QSignalSpy profiled(&dialog, &FitDialog::profilesFinished);
    dialog.runProfiles();
    QVERIFY(dialog.running() || profiled.count() == 1);
    QTRY_COMPARE_WITH_TIMEOUT(profiled.count(), 1, 300000);
    QVERIFY(profiled.first().first().toBool());
    const hs::FitResult& r = *dialog.result();
    for (std::size_t j = 0; j < r.parameters.size(); ++j) {
        const hs::FitParameter& p = r.parameters[j];
        QVERIFY2(p.profile.done && p.profile.lower < p.value && p.value < p.profile.upper, p.key.c_str());
        // The table in N: "[lower, upper]" = the nondimensional interval x 7000.
        const QString cell = dialog.resultTable()->item(static_cast<int>(j), 3)->text();
        const QStringList parts = cell.mid(1, cell.size() - 2).split(QStringLiteral(", "));
        QCOMPARE(parts.size(), 2);
        QVERIFY2(std::abs(parts[0].toDouble() / (7000 * p.profile.lower) - 1) < 1e-4, qPrintable(cell));
        QVERIFY2(std::abs(parts[1].toDouble() / (7000 * p.profile.upper) - 1) < 1e-4, qPrintable(cell));
    }

    // The plots: an overlay and a residual plot per recorded signal, none for v.
    for (hs::Measured s : {hs::Measured::Y, hs::Measured::P1, hs::Measured::P2}) {
        QVERIFY(dialog.plot(s)->isVisible() || !dialog.plot(s)->isHidden());
        QVERIFY(!dialog.residualPlot(s)->isHidden());
    }
    QVERIFY(dialog.residualPlot(hs::Measured::V)->isHidden());
    FitPlot* y = dialog.plot(hs::Measured::Y);
    FitPlot* yResidual = dialog.residualPlot(hs::Measured::Y);
    // Drawn into an image (the residual plot may lie below the scroll area's view).
    QImage image(800, 300, QImage::Format_RGB32);
    for (FitPlot* plot : {y, yResidual}) {
        QPainter painter(&image);
        plot->paintTo(painter, QRectF(image.rect()));
    }
    QVERIFY(y->pointsDrawn() > 50 && y->lineVertices() > 50);
    QVERIFY2(yResidual->pointsDrawn() > 50, qPrintable(QString::number(yResidual->pointsDrawn())));
    // A rectangle dragged over the middle third of the y plot: every plot shows that time window.
    const QRectF area = y->plotArea(QRectF(y->rect()));
    const QPoint from(static_cast<int>(area.left() + area.width() / 3), static_cast<int>(area.top() + 10));
    const QPoint to(static_cast<int>(area.left() + 2 * area.width() / 3), static_cast<int>(area.bottom() - 10));
    const double t0 = y->timeAt(from.x()), t1 = y->timeAt(to.x());
    QTest::mousePress(y, Qt::LeftButton, {}, from);
    QTest::mouseMove(y, to);
    QTest::mouseRelease(y, Qt::LeftButton, {}, to);
    QVERIFY(y->timeWindow());
    QVERIFY(std::abs(y->timeWindow()->first - t0) < 1e-9 && std::abs(y->timeWindow()->second - t1) < 1e-9);
    QVERIFY(y->valueWindow());
    QCOMPARE(yResidual->timeWindow(), y->timeWindow());
    QCOMPARE(dialog.plot(hs::Measured::P2)->timeWindow(), y->timeWindow());
    // The wheel zooms in about the mouse: a narrower window, still shared.
    const double before = y->timeWindow()->second - y->timeWindow()->first;
    QWheelEvent wheel(QPointF(area.center()), y->mapToGlobal(area.center()), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(y, &wheel);
    QVERIFY(y->timeWindow()->second - y->timeWindow()->first < 0.9 * before);
    QCOMPARE(dialog.plot(hs::Measured::P1)->timeWindow(), y->timeWindow());
    dialog.resetZoomButton()->click();
    QVERIFY(!y->zoomed() && !yResidual->zoomed() && !dialog.plot(hs::Measured::P1)->zoomed());

    // The report: HTML with the values in N, the intervals, the warnings and the plots inline; PDF.
    QTemporaryDir dir;
    const QString html = dir.filePath(QStringLiteral("report.html")), pdf = dir.filePath(QStringLiteral("report.pdf"));
    QCOMPARE(dialog.exportReport(html), QString());
    QFile h(html);
    QVERIFY(h.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(h.readAll());
    QVERIFY(text.contains(QStringLiteral("Fitted values")) && text.contains(QStringLiteral("profile lower")));
    QVERIFY(text.contains(QStringLiteral("Units: physical")));
    QVERIFY(text.contains(QString::number(7000 * r.parameters[0].profile.lower, 'g', 6)));
    QVERIFY(text.contains(QStringLiteral("<h2>Warnings</h2>")));
    // The signals' RMS in bar and mm: p1's row is "p1 [bar]" and its RMS is the nondimensional one
    // times P_s in bar (70 at the default base).
    QVERIFY(text.contains(QStringLiteral("p1 [bar]")) && text.contains(QStringLiteral("y [mm]")));
    const hs::SignalComparison& p1 = r.comparison.channels[static_cast<std::size_t>(hs::Measured::P1)];
    QVERIFY2(text.contains(QStringLiteral("<td>%1</td>").arg(QString::number(70 * p1.rms, 'g', 6))),
             qPrintable(QString::number(70 * p1.rms, 'g', 6)));
    for (const hs::FitWarning& warning : r.warnings)
        QVERIFY2(text.contains(QString::fromStdString(warning.kind)), warning.kind.c_str());
    QCOMPARE(text.count(QStringLiteral("data:image/png;base64,")), 6); // y, p1, p2: overlay and residuals
    QCOMPARE(dialog.exportReport(pdf), QString());
    QFile p(pdf);
    QVERIFY(p.open(QIODevice::ReadOnly));
    const QByteArray bytes = p.readAll();
    QVERIFY(bytes.startsWith("%PDF"));
    QVERIFY2(bytes.size() > 20000, qPrintable(QString::number(bytes.size()))); // the plots inside
    QVERIFY(!dialog.exportReport(dir.filePath(QStringLiteral("missing/dir/report.html"))).isEmpty());

    // Profiles cancelled: the result of a new fit stays, without intervals (Cancel pressed before
    // they came back counts even if they had just finished).
    dialog.setFitted("viscous", true);
    dialog.run();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, 300000);
    QVERIFY(!dialog.result()->parameters.front().profile.done);
    dialog.runProfiles();
    QVERIFY(!dialog.runButton()->isEnabled() && !dialog.profileButton()->isEnabled());
    dialog.cancel();
    QTRY_COMPARE_WITH_TIMEOUT(profiled.count(), 2, 120000);
    QVERIFY(!profiled.at(1).first().toBool());
    QVERIFY(!dialog.result()->parameters.front().profile.done);
    QVERIFY(dialog.runButton()->isEnabled() && dialog.profileButton()->isEnabled());
}

// No search at all (both stages none): the result is the start (0.18 / 0.18 for the record's
// 0.1 / 0.24), so each profile, fitting the other parameter again, finds a lower cost; Fit again
// from the profiles' best then finds the record's values within 1 %, within the bounds searched.
void TestGuiFitTrust::fitAgainFromTheProfiles()
{
    MainWindow w(hstest::testOptions(false));
    w.measuredData().setMeasurement(noisyRecord());
    FitDialog& dialog = w.fitDialog();
    dialog.refresh();
    auto* global = dialog.findChild<QComboBox*>();
    QVERIFY(global);
    for (QComboBox* box : dialog.findChildren<QComboBox*>())
        box->setCurrentText(QStringLiteral("none")); // the global and the local stage
    QSignalSpy finished(&dialog, &FitDialog::finished);
    dialog.run();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 300000);
    QCOMPARE(dialog.result()->parameters[0].value, 0.18);
    QVERIFY(!dialog.fitAgainButton()->isEnabled());
    QSignalSpy profiled(&dialog, &FitDialog::profilesFinished);
    dialog.runProfiles();
    QTRY_COMPARE_WITH_TIMEOUT(profiled.count(), 1, 300000);
    bool lowerCost = false;
    for (const hs::FitWarning& warning : dialog.result()->warnings)
        lowerCost = lowerCost || warning.kind == "profile_lower_cost";
    QVERIFY(lowerCost);
    QVERIFY(dialog.fitAgainButton()->isEnabled());
    const hs::FitBounds searched = dialog.result()->parameters[0].bounds;
    dialog.fitAgainButton()->click();
    QVERIFY(!dialog.fitAgainButton()->isEnabled());
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 2, 300000);
    const hs::FitResult& r = *dialog.result();
    QVERIFY2(std::abs(r.parameters[0].value / 0.1 - 1) < 0.01, qPrintable(QString::number(r.parameters[0].value)));
    QVERIFY2(std::abs(r.parameters[1].value / 0.24 - 1) < 0.01, qPrintable(QString::number(r.parameters[1].value)));
    QCOMPARE(r.parameters[0].bounds.lo, searched.lo);
    QCOMPARE(r.parameters[0].bounds.hi, searched.hi);
    QVERIFY(!dialog.fitAgainButton()->isEnabled());
}

QTEST_MAIN(TestGuiFitTrust)
#include "tst_gui_fit_trust.moc"
