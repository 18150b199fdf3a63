// The physical description and measured data in the GUI: with physical units the panel edits in
// SI units and the Physical base group shows the scenario's base; an SI edit sets the right
// nondimensional value (worked out here from docs/model.md section 5); a base edit changes T_c on show
// and keeps the servo's SI load; an imported measurement is drawn in the plots (its series and
// their point counts) and compared with the run in the table; a bad file says why and keeps the
// previous measurement; the residuals show on demand.
#include "gui_support.hpp"
#include "timing_support.hpp"

#include "controls/controlbar.hpp"
#include "measured/measureddata.hpp"
#include "params/parameterpanel.hpp"
#include "params/physicalbasepanel.hpp"
#include "params/valuespinbox.hpp"
#include "plot/measurementoverlay.hpp"
#include "plot/plotpanel.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QAction>
#include <QLabel>
#include <QMessageBox>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <string>

using hsui::MainWindow;

namespace {

int specIndex(const char* key)
{
    const auto table = hs::parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i)
        if (table[i].key == key)
            return static_cast<int>(i);
    return -1;
}

// Type a value into a spin box and commit it with Enter.
void typeInto(QDoubleSpinBox* spin, const QString& text)
{
    spin->setFocus();
    spin->selectAll();
    QTest::keyClicks(spin, text);
    QTest::keyClick(spin, Qt::Key_Return);
}

} // namespace

class TestGuiMeasured : public QObject {
    Q_OBJECT
private slots:
    void panelEditsInSi();
    void baseGroupChangesTc();
    void importOverlaysTheMeasurement();
    void badFileKeepsThePrevious();
    void bigImportStaysResponsive();
    void hugeBadFieldGivesAShortMessage();
    void comparisonFollowsTheRun();

private:
    QTemporaryDir m_dir;
};

void TestGuiMeasured::panelEditsInSi()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(!w.basePanel().isVisible());
    w.controlBar().physicalUnitsAction()->setChecked(true);
    QVERIFY(w.basePanel().isVisible());
    const int mass = specIndex("mass");
    const int coulomb = specIndex("coulomb");
    QCOMPARE(w.parameterPanel().unitLabel(mass)->text(), QStringLiteral("kg"));
    QCOMPARE(w.parameterPanel().unitLabel(coulomb)->text(), QStringLiteral("N"));

    // 50 kg at the default base: M_bar = M Z_max / (P_s A_p T_c^2), T_c by hand (1.16349 ms).
    typeInto(w.parameterPanel().spinBox(mass), QStringLiteral("50"));
    const double bv = 0.61 * M_PI * 5e-3 * std::sqrt(2.0 / 870.0);
    const double tc = std::sqrt(2.0) * 10e-4 / (bv * std::sqrt(70e5));
    QTRY_VERIFY(std::abs(w.controller().parameters().mass / (50 * 0.5e-3 / (70e5 * 10e-4 * tc * tc)) - 1) < 1e-9);
    // 1000 N of Coulomb friction is f_c = F_c / (P_s A_p) = 1000 / 7000.
    typeInto(w.parameterPanel().spinBox(coulomb), QStringLiteral("1000"));
    QTRY_VERIFY(std::abs(w.controller().parameters().coulomb - 1000.0 / 7000.0) < 1e-12);
}

void TestGuiMeasured::baseGroupChangesTc()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    w.controlBar().physicalUnitsAction()->setChecked(true);
    hsui::PhysicalBasePanel& base = w.basePanel();
    QCOMPARE(base.spinBox("supply_pressure")->value(), 70.0);
    const auto shownTc = [&base] { return base.tcLabel()->text().section(QLatin1Char(' '), 0, 0).toDouble(); };
    QVERIFY2(std::abs(shownTc() - 1.16349) < 1e-5, qPrintable(base.tcLabel()->text()));
    QVERIFY(base.tcLabel()->text().endsWith(QStringLiteral(" ms")));
    const int mass = specIndex("mass");
    const double kilograms = w.parameterPanel().spinBox(mass)->value();
    const double k1 = w.controller().parameters().k1;

    // 280 bar: T_c halves (T_c ~ 1/sqrt(P_s)); the mass in kg stays; K1 = beta / P_s quarters.
    typeInto(base.spinBox("supply_pressure"), QStringLiteral("280"));
    QTRY_COMPARE(w.controller().physicalBase().supplyPressure, 280e5);
    QVERIFY(std::abs(shownTc() - 1.16349 / 2) < 1e-5);
    QVERIFY(std::abs(w.units().scales().tc - 1.16349e-3 / 2) < 1e-8);
    QVERIFY(std::abs(w.parameterPanel().spinBox(mass)->value() / kilograms - 1) < 1e-5);
    QVERIFY(std::abs(w.controller().parameters().k1 / (k1 / 4) - 1) < 1e-12);
    // The scenario remembers the base (what an export, a sweep or a fit starts from).
    QVERIFY(w.controller().studyScenario().physical.has_value());
    QCOMPARE(w.controller().studyScenario().base().supplyPressure, 280e5);

    // A value outside the key's range is refused at the field and changes nothing.
    typeInto(base.spinBox("piston_area"), QStringLiteral("1e9"));
    QVERIFY(!base.spinBox("piston_area")->problem().isEmpty());
    QCOMPARE(w.controller().physicalBase().pistonArea, 10e-4);
}

void TestGuiMeasured::importOverlaysTheMeasurement()
{
    MainWindow w(hstest::testOptions());
    w.show();
    // The run paused past t = 12 T_c (14 ms), all of it in the plots' window of 100 T_c.
    QTRY_VERIFY(!w.controller().history().empty() && w.controller().history().back().t > 12);
    w.controller().setRunning(false);
    QTRY_VERIFY(!w.controller().modelStatus().running);
    // A rig record in ms, mm and bar, 400 rows over 20 ms: those up to 14 ms are in the window.
    const QString file = m_dir.filePath("rig.csv");
    {
        std::ofstream out(file.toStdString());
        out << "t[ms],y[mm],p1[bar]\n";
        for (int i = 0; i < 400; ++i)
            out << i * 0.05 << ',' << 0.001 * i << ',' << 35 + 0.01 * i << '\n';
    }
    QSignalSpy changed(&w, &MainWindow::measurementChanged);
    w.importMeasurementFrom(file);
    QTRY_COMPARE(changed.count(), 1);
    QVERIFY(w.measurement() != nullptr);
    QCOMPARE(w.measurement()->size(), std::size_t(400));
    QVERIFY(w.measurement()->has(hs::Measured::Y) && !w.measurement()->has(hs::Measured::V));
    QVERIFY2(w.plotPanel().legendText().contains(QStringLiteral("measured (rig.csv)")),
             qPrintable(w.plotPanel().legendText()));

    // Its points in the y and p1 plots (about one per row: a column per 0.14 ms or less), none in
    // v and p2.
    const hsui::MeasurementOverlay& overlay = w.measuredData().overlay();
    QTRY_VERIFY(overlay.measuredPoints(1).size() > 100);
    QCOMPARE(overlay.measuredPoints(0).size(), 0);
    QCOMPARE(overlay.measuredPoints(3).size(), 0);
    QVERIFY(overlay.measuredPoints(2).size() > 100);

    // The table: points, RMS and R^2 of y and p1; "-" for v and p2.
    w.measuredData().compareNow();
    const QTableWidget* table = w.measuredData().tableWidget()->table();
    QVERIFY(table->item(0, 0)->text().toInt() > 100);
    const double rms = w.measuredData().comparison().channels[0].rms;
    QVERIFY(rms > 0);
    QVERIFY2(std::abs(table->item(0, 1)->text().section(QLatin1Char(' '), 0, 0).toDouble() / rms - 1) < 1e-3,
             qPrintable(table->item(0, 1)->text()));
    // In physical units the RMS is in mm.
    w.controlBar().physicalUnitsAction()->setChecked(true);
    QVERIFY2(table->item(0, 1)->text().endsWith(QStringLiteral(" mm")), qPrintable(table->item(0, 1)->text()));
    QCOMPARE(table->item(1, 0)->text(), QStringLiteral("-"));
    QCOMPARE(w.measuredData().comparison().channels[0].points,
             static_cast<std::size_t>(table->item(0, 0)->text().toInt()));

    // Residuals on demand (decimated: about 3 rows per pixel column here).
    QCOMPARE(overlay.residualPoints(1).size(), 0);
    w.measuredData().residualsAction()->setChecked(true);
    const auto& residual = w.measuredData().comparison().residual[0];
    const auto finite = std::count_if(residual.begin(), residual.end(), [](double r) { return std::isfinite(r); });
    QVERIFY2(finite > 100, qPrintable(QString::number(finite)));
    QTRY_VERIFY2(overlay.residualPoints(1).size() > 40, qPrintable(QString::number(overlay.residualPoints(1).size())));
    QVERIFY(w.plotPanel().legendText().contains(QStringLiteral("residual")));
}

void TestGuiMeasured::badFileKeepsThePrevious()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    const QString good = m_dir.filePath("good.csv");
    std::ofstream(good.toStdString()) << "t,y\n0,0\n1,0.5\n";
    QSignalSpy changed(&w, &MainWindow::measurementChanged);
    w.importMeasurementFrom(good);
    QTRY_COMPARE(changed.count(), 1);
    const hs::Measurement* before = w.measurement();

    const QString bad = m_dir.filePath("bad.csv");
    std::ofstream(bad.toStdString()) << "t,y\n0,0\n1,0.5\n0.5,1\n";
    QSignalSpy failed(&w.measuredData(), &hsui::MeasuredData::importFailed);
    w.importMeasurementFrom(bad);
    QTRY_COMPARE(failed.count(), 1);
    const QString message = failed.front().front().toString();
    QVERIFY2(message.contains(QStringLiteral("line 4")), qPrintable(message));
    QCOMPARE(w.measurement(), before);
    QCOMPARE(changed.count(), 1);
    // A message box (not modal-blocking) says so.
    bool shown = false;
    for (const QMessageBox* box : w.findChildren<QMessageBox*>())
        shown = shown || box->text().contains(QStringLiteral("line 4"));
    QVERIFY(shown);
}

// A million rows are read on the reading thread: the GUI thread keeps turning meanwhile (a 10 ms
// timer on it fires again and again), and a comparison with the full record costs the GUI thread
// at most a few frames of its own CPU time. The wall times are printed; the bound on the
// comparison's wall time is asserted only in the perf mode (HS_PERF_FULL=1, timing_support.hpp).
void TestGuiMeasured::bigImportStaysResponsive()
{
    const QString file = m_dir.filePath("big.csv");
    {
        std::ofstream out(file.toStdString());
        out << "t,y,v,p1,p2\n";
        for (int i = 0; i < 1'000'000; ++i)
            out << i * 0.001 << ",0.5,0.1,0.6,0.4\n";
    }
    MainWindow w(hstest::testOptions());
    w.show();
    QSignalSpy changed(&w, &MainWindow::measurementChanged);
    // Turns of the event loop while the file is read: ticks of a 10 ms timer on the GUI thread.
    int turns = 0;
    QTimer ticks;
    ticks.setInterval(10);
    connect(&ticks, &QTimer::timeout, [&turns] { ++turns; });
    w.importMeasurementFrom(file);
    QVERIFY(w.measuredData().importing());
    ticks.start();
    QTRY_VERIFY_WITH_TIMEOUT(!changed.isEmpty(), 60000);
    ticks.stop();
    QCOMPARE(changed.count(), 1);
    QCOMPARE(w.measurement()->size(), std::size_t(1'000'000));
    const double seconds = w.measuredData().lastReadSeconds();
    QVERIFY2(turns > 5, qPrintable(QStringLiteral("%1 event loop turns in %2 s").arg(turns).arg(seconds)));
    const qint64 cpu0 = hstest::threadCpuNs();
    const auto compareStart = std::chrono::steady_clock::now();
    w.measuredData().compareNow();
    const double compareSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - compareStart).count();
    const double compareCpuSeconds = static_cast<double>(hstest::threadCpuNs() - cpu0) * 1e-9;
    qInfo("1,000,000 rows read in %.2f s (%d event loop turns meanwhile); one comparison %.1f ms (GUI thread CPU %.1f "
          "ms); load %s",
          seconds, turns, compareSeconds * 1e3, compareCpuSeconds * 1e3, hstest::loadAverage().constData());
    // docs/performance.md: 34-35 ms of CPU for a million rows against a full history; here the
    // history is short. 2 s of the GUI thread's own time leaves room for a sanitizer build.
    QVERIFY2(compareCpuSeconds < 2.0, qPrintable(QString::number(compareCpuSeconds)));
    if (hstest::perfMode())
        QVERIFY2(compareSeconds < 2.0, qPrintable(QString::number(compareSeconds)));
}

// A bad field of 20 MB (once a message box of 20 MB, laid out for more than 5 minutes): the
// message quotes at most an excerpt, so the box is short and shows at once.
void TestGuiMeasured::hugeBadFieldGivesAShortMessage()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    for (const std::size_t size : {std::size_t(20'000'000), std::size_t(60'000)}) {
        const QString bad = m_dir.filePath("huge-field.csv");
        std::ofstream(bad.toStdString()) << "t,y\n0,0\n1," << std::string(size, 'x') << "\n";
        QSignalSpy failed(&w.measuredData(), &hsui::MeasuredData::importFailed);
        w.importMeasurementFrom(bad);
        QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, 30000);
        const QString message = failed.front().front().toString();
        QVERIFY2(message.size() < 300, qPrintable(message.left(400)));
        QVERIFY2(message.contains(QStringLiteral("line 3")), qPrintable(message));
        bool shown = false;
        for (const QMessageBox* box : w.findChildren<QMessageBox*>())
            if (box->text().contains(message)) {
                shown = true;
                QVERIFY2(box->text().size() < 500, qPrintable(QString::number(box->text().size())));
            }
        QVERIFY(shown);
    }
}

// While the run goes on, the comparison is made again (about once a second) and the frames go on.
void TestGuiMeasured::comparisonFollowsTheRun()
{
    MainWindow w(hstest::testOptions());
    w.show();
    const QString file = m_dir.filePath("run.csv");
    std::ofstream(file.toStdString()) << "t,y\n0,0\n50,1\n100,2\n";
    QSignalSpy compared(&w.measuredData(), &hsui::MeasuredData::compared);
    w.importMeasurementFrom(file);
    QTRY_VERIFY_WITH_TIMEOUT(compared.count() >= 3, 10000);
    const auto received = w.controller().samplesReceived();
    QTRY_VERIFY(w.controller().samplesReceived() > received);
}

QTEST_MAIN(TestGuiMeasured)
#include "tst_gui_measured.moc"
