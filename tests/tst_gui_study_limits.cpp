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
//   export; a cancelled export writes nothing.
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "memory_budget.hpp"
#include "plot/familyoverlay.hpp"
#include "presets.hpp"
#include "sim/simcontroller.hpp"
#include "study/family.hpp"
#include "study/studypanel.hpp"
#include "study/studyrunner.hpp"
#include "study/sweepdialog.hpp"

#include "cli_support.hpp"

#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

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
};

void TestGuiStudyLimits::dialogRefusesTheIssuesSweeps_data()
{
    QTest::addColumn<double>("duration");
    QTest::addColumn<double>("outputStep");
    QTest::addColumn<QString>("estimate");
    QTest::newRow("780000 at the default step") << 780000.0 << 0.0
                                                << "would hold about 14.2 GiB in memory (32 runs x 4,965,635 samples x 96 bytes)";
    QTest::newRow("1e6 at 0.2") << 1e6 << 0.2 << "would hold about 14.3 GiB in memory (32 runs x 5,000,001 samples x 96 bytes)";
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

QTEST_MAIN(TestGuiStudyLimits)
#include "tst_gui_study_limits.moc"
