// Study > Fit to measurement...: a record made by the model with known friction (f_c = 0.1,
// f_s = 0.24, not the current scenario's 0.18 / 0.18) is imported, the dialog fits coulomb and
// stiction on its thread and finds the known values; the fitted run is drawn over the measured
// points; Apply sets them as one undo step and restarts the run; Cancel ends a long fit with the
// best point so far; without a measurement the dialog says what to do (these two on the dialog
// alone, with a SimController: only Apply needs the main window's undo stack and run).
#include "gui_support.hpp"
#include "model_support.hpp"

#include "mainwindow.hpp"
#include "measured/measureddata.hpp"
#include "sim/simcontroller.hpp"
#include "study/fitdialog.hpp"
#include "units/displayunits.hpp"

#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>

#include <cmath>
#include <memory>

using namespace hsui;

namespace {

std::shared_ptr<const hs::Measurement> knownRecord()
{
    hs::Parameters p;
    p.coulomb = 0.1;
    p.stiction = 0.24;
    const std::vector<hs::Sample> run = hstest::runSamples(p, 2 * 31.4159, 0.25); // two input periods
    const hs::Measured recorded[] = {hs::Measured::Y, hs::Measured::P1, hs::Measured::P2};
    auto m = std::make_shared<hs::Measurement>(hs::measurementFromSamples(run, recorded));
    m->source = "known.csv";
    return m;
}

} // namespace

class TestGuiFit : public QObject {
    Q_OBJECT
private slots:
    void fitsKnownFrictionAndApplies();
    void cancelKeepsTheBestPoint();
    void withoutAMeasurement();
    void physicalUnitsShowSI();
};

void TestGuiFit::fitsKnownFrictionAndApplies()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    w.measuredData().setMeasurement(knownRecord());
    FitDialog& dialog = w.fitDialog();
    dialog.refresh();
    dialog.show();
    QVERIFY(dialog.runButton()->isEnabled());
    QSignalSpy finished(&dialog, &FitDialog::finished);
    dialog.run();
    QVERIFY(dialog.running() || finished.count() == 1);
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 300000);
    QVERIFY(finished.first().first().toBool());
    const hs::FitResult& r = *dialog.result();
    QVERIFY2(r.ok(), r.error.c_str());
    QCOMPARE(r.parameters.size(), std::size_t(2));
    QCOMPARE(r.parameters[0].key, std::string("coulomb"));
    // The known values, from the current scenario's 0.18 / 0.18.
    QVERIFY2(std::abs(r.parameters[0].value / 0.1 - 1) < 0.01, qPrintable(QString::number(r.parameters[0].value)));
    QVERIFY2(std::abs(r.parameters[1].value / 0.24 - 1) < 0.01, qPrintable(QString::number(r.parameters[1].value)));
    QCOMPARE(dialog.resultTable()->rowCount(), 2);
    QVERIFY(dialog.messageLabel()->text().contains(QStringLiteral("Cost")));
    // The fitted run over the measured points, in the plots of the signals the record has.
    QTRY_VERIFY(dialog.plot(hs::Measured::Y)->pointsDrawn() > 50);
    QVERIFY(dialog.plot(hs::Measured::Y)->lineVertices() > 50);
    QVERIFY(!dialog.plot(hs::Measured::V)->isVisible());
    // HS_DIALOG_SHOTS=DIR: the dialog as a picture for the documentation (docs/fit/fit-dialog.png).
    if (const QString shot = qEnvironmentVariable("HS_DIALOG_SHOTS"); !shot.isEmpty())
        dialog.grab().save(shot + QStringLiteral("/fit-dialog.png"));

    // Apply: one undo step, the run again from t = 0 with the fitted values.
    const int steps = w.undoStack().count();
    QVERIFY(dialog.applyButton()->isEnabled());
    QVERIFY(dialog.applyResult());
    QCOMPARE(w.undoStack().count(), steps + 1);
    QCOMPARE(w.controller().parameters().coulomb, r.parameters[0].value);
    QCOMPARE(w.controller().parameters().stiction, r.parameters[1].value);
    QVERIFY(w.undoStack().text(steps).contains(QStringLiteral("fit: coulomb, stiction")));
    w.undoStack().undo();
    QCOMPARE(w.controller().parameters().coulomb, 0.18);
}

// The dialog alone, as the main window makes it (fitDialog()): the imported record, the
// controller's scenario (the default preset), and an Apply that this test never reaches.
struct StandaloneFit {
    SimController controller;
    std::shared_ptr<const hs::Measurement> record;
    FitDialog dialog{[this] { return record; }, [this] { return controller.studyScenario(); },
                     [](const hs::Parameters&, const QString&) { return false; }};
    StandaloneFit() { controller.loadScenario(hstest::defaultPreset()); }
};

void TestGuiFit::cancelKeepsTheBestPoint()
{
    StandaloneFit fit;
    fit.record = knownRecord();
    FitDialog& dialog = fit.dialog;
    dialog.refresh();
    dialog.setFitted("mass", true);
    dialog.setFitted("viscous", true);
    dialog.evaluationsBox()->setValue(50000);
    QSignalSpy finished(&dialog, &FitDialog::finished);
    dialog.run();
    // Cancelled once the search has a best point: evaluations counted in the progress bar (the
    // dialog polls the fit's count every 100 ms).
    const auto* progress = dialog.findChild<QProgressBar*>();
    QVERIFY(progress);
    QTRY_VERIFY_WITH_TIMEOUT(progress->value() > 0, 60000);
    dialog.cancel();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
    QVERIFY(dialog.result()->cancelled);
    QVERIFY(!finished.first().first().toBool());
    QCOMPARE(dialog.result()->parameters.size(), std::size_t(4));
    QVERIFY(dialog.runButton()->isEnabled());
}

void TestGuiFit::withoutAMeasurement()
{
    StandaloneFit fit;
    FitDialog& dialog = fit.dialog;
    dialog.refresh();
    QVERIFY(!dialog.runButton()->isEnabled());
    dialog.run();
    QVERIFY(!dialog.running());
    QVERIFY(dialog.messageLabel()->text().contains(QStringLiteral("import one first")));
    // A bound that is no number is named.
    fit.record = knownRecord();
    dialog.refresh();
    QString error;
    QVERIFY(dialog.problem(error));
}

// With View > Physical units on, the dialog reads and shows SI: the start and default bounds of
// coulomb in N (0.18 x P_s A_p = 1260 N at the default base, 7000 N per unit), a bound typed in N,
// the fitted values in N.
void TestGuiFit::physicalUnitsShowSI()
{
    MainWindow w(hstest::testOptions(false));
    w.units().setPhysical(true);
    w.measuredData().setMeasurement(knownRecord());
    FitDialog& dialog = w.fitDialog();
    dialog.refresh();
    QVERIFY(dialog.fitUnits().physical);
    QTableWidget* table = dialog.parameterTable();
    int row = -1;
    for (int i = 0; i < table->rowCount(); ++i)
        if (table->item(i, 0)->data(Qt::UserRole).toString() == QStringLiteral("coulomb"))
            row = i;
    QVERIFY(row >= 0);
    QCOMPARE(table->item(row, 1)->text(), QStringLiteral("1260"));
    QCOMPARE(table->item(row, 2)->text(), QStringLiteral("126")); // start / 10
    QCOMPARE(table->item(row, 4)->text(), QStringLiteral("N"));
    table->item(row, 3)->setText(QStringLiteral("1500"));
    QString error;
    const std::optional<hs::FitProblem> p = dialog.problem(error);
    QVERIFY2(p, qPrintable(error));
    QCOMPARE(p->bounds.size(), std::size_t(1));
    QVERIFY(std::abs(p->bounds[0].second.hi - 1500.0 / 7000) < 1e-12);
    table->item(row, 3)->setText(QStringLiteral("8000"));
    QVERIFY(!dialog.problem(error));
    QVERIFY2(error.contains(QStringLiteral("inside the table's range [0, 7000] N")), qPrintable(error));
    table->item(row, 3)->setText(QStringLiteral("1500"));
    QSignalSpy finished(&dialog, &FitDialog::finished);
    dialog.run();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 300000);
    QVERIFY(dialog.result()->ok());
    QVERIFY2(dialog.resultTable()->item(0, 0)->text().contains(QStringLiteral("[N]")),
             qPrintable(dialog.resultTable()->item(0, 0)->text()));
    const double shown = dialog.resultTable()->item(0, 1)->text().toDouble();
    QVERIFY2(std::abs(shown / 700 - 1) < 0.01, qPrintable(dialog.resultTable()->item(0, 1)->text())); // 0.1 x 7000 N
}

QTEST_MAIN(TestGuiFit)
#include "tst_gui_fit.moc"
