// The study parts of the main window, offscreen: a sweep from the dialog draws one family curve
// per value, each run equal to a single Simulator run with that value; cancelling a sweep stops it
// and leaves the family on show as it was; a bad value is refused with a message naming the key;
// a family preset draws one curve per member with "key = value" legend labels and shows what to
// look for; the frequency window's first point equals hs::frequencyPoint for the same parameters.
// The family view reads like `hydroservo-cli figures`: the same window (the last periods), a stuck
// lane per member, members in colours the live run never takes, the panel's symbols in the legends,
// which follow the unit switch; Export figure draws that window; a custom sweep replaces the
// preset's text with its own, and the buttons stay in sight at 1280 x 720. The sweep dialog's
// refusals and the frequency window are tested on their own, with a SimController.
#include "plot/familyoverlay.hpp"
#include "plot/frequencychart.hpp"
#include "study/frequencywindow.hpp"
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "presets.hpp"
#include "plot/plotpanel.hpp"
#include "plot/signalchart.hpp"
#include "sim/simcontroller.hpp"
#include "simulator.hpp"
#include "study/studypanel.hpp"
#include "study/studyrunner.hpp"
#include "study/sweepdialog.hpp"
#include "controls/controlbar.hpp"
#include "figurerenderer.hpp"
#include "figurestyle.hpp"
#include "figurewindow.hpp"
#include "units/displayunits.hpp"

#include "cli_support.hpp"
#include "study_io.hpp"

#include <QAction>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QTemporaryDir>
#include <QSignalSpy>
#include <QTest>

#include <cmath>
#include <numbers>

using hsui::MainWindow;

namespace {

// The same samples, bit for bit, in the plotted signals and the mode.
bool sameSamples(std::span<const hs::Sample> a, std::span<const hs::Sample> b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].t != b[i].t || a[i].v != b[i].v || a[i].y != b[i].y || a[i].p1 != b[i].p1 || a[i].p2 != b[i].p2 ||
            a[i].motion != b[i].motion)
            return false;
    return true;
}

bool near(double a, double b)
{
    return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// fig07 loaded, its family computed and drawn, the plots on the window it asks for, and the live
// run rewound under it (its first sample in).
bool showFig07(MainWindow& w)
{
    if (!w.loadPreset(QStringLiteral("fig07")))
        return false;
    return QTest::qWaitFor(
        [&w] {
            const hsui::TimeWindow shown = w.plotPanel().shownWindow();
            return w.familyOverlay().curveCount() == 4 && near(shown.t1, w.familyOverlay().duration()) &&
                   near(shown.length(), w.studyPanel().familyWindowLength()) && !w.controller().history().empty();
        },
        60000);
}

// The sweep dialog alone, on a controller with the default preset (as the main window's
// sweepDialog() makes it): for what concerns the dialog only.
struct StandaloneSweep {
    hsui::SimController controller;
    hsui::SweepDialog dialog;
    StandaloneSweep()
    {
        controller.loadScenario(hstest::defaultPreset());
        dialog.setBaseScenario(controller.studyScenario());
    }
};

} // namespace

class TestGuiStudy : public QObject {
    Q_OBJECT
private slots:
    void sweepFromDialogEqualsSingleRuns();
    void cancelStopsAndKeepsTheFamily();
    void badValueIsRefused_data();
    void badValueIsRefused();
    void familyPresetDrawsItsMembers();
    void clearFamilyRemovesTheCurves();
    void frequencyWindowFirstPointEqualsFrequencyPoint();
    void familyExportEqualsCliSweep();
    void familyViewIsTheCliFigures();
    void exportedFigureShowsTheWindow();
    void customSweepDescribesItself();
    void unitSwitchChangesTheLegendNumbers();
};

void TestGuiStudy::sweepFromDialogEqualsSingleRuns()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // The study windows start from the controller's scenario and parameters.
    QVERIFY(w.frequencyWindow().baseParameters() == w.controller().parameters());
    hsui::SweepDialog& dialog = w.sweepDialog();
    QSignalSpy ready(&dialog, &hsui::SweepDialog::familyReady);
    QVERIFY(dialog.setParameter(QStringLiteral("mass")));
    dialog.setValuesText(QStringLiteral("0.5, 2, 4"));
    dialog.setDuration(80);
    QCOMPARE(dialog.start(), QString());
    QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 1, 60000);
    QTRY_COMPARE(w.familyOverlay().curveCount(), 3);
    QCOMPARE(w.familyOverlay().labels(), QStringList({"M = 0.5", "M = 2", "M = 4"}));

    // Each member equals a single run with that mass, and is drawn decimated in all four plots.
    const hs::Scenario base = w.controller().recordedScenario();
    const double values[] = {0.5, 2, 4};
    for (int k = 0; k < 3; ++k) {
        hs::Parameters p = base.parameters;
        p.mass = values[k];
        hs::SimulatorOptions so;
        so.outputStep = hs::defaultOutputStep(p);
        hs::Simulator sim(p, so);
        std::vector<hs::Sample> single;
        QVERIFY(sim.runTo(80, single).status == hs::AdvanceStatus::Ok);
        QVERIFY2(sameSamples(w.familyOverlay().samples(k), single), qPrintable(QString::number(values[k])));
        for (int plot = 0; plot < hsui::PlotPanel::plotCount; ++plot) {
            const int points = static_cast<int>(w.familyOverlay().points(k, plot).size());
            QVERIFY(points > 10);
            QVERIFY(points <= 2 * w.plotPanel().chart(plot)->plotWidth() + 4);
        }
    }
    // The live run was rewound and waits over the family.
    QVERIFY(!w.controller().isRunning());
}

void TestGuiStudy::cancelStopsAndKeepsTheFamily()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    hsui::SweepDialog& dialog = w.sweepDialog();
    QSignalSpy finished(&dialog.runner(), &hsui::StudyRunner::finished);
    dialog.setParameter(QStringLiteral("mass"));
    dialog.setRange(QStringLiteral("0.5"), QStringLiteral("8"), 16, true);
    dialog.setDuration(20000);
    QCOMPARE(dialog.start(), QString());
    QVERIFY(dialog.runner().busy());
    dialog.cancel();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);

    // Stopped: not busy, marked cancelled, fewer runs than values, nothing drawn, a message.
    QVERIFY(!dialog.runner().busy());
    QVERIFY(dialog.runner().sweepResult().cancelled);
    QVERIFY(dialog.runner().sweepResult().runs.size() < 16);
    QCOMPARE(w.familyOverlay().curveCount(), 0);
    QVERIFY2(dialog.message().contains(QStringLiteral("Cancelled")), qPrintable(dialog.message()));

    // The dialog works again after a cancel.
    dialog.setValuesText(QStringLiteral("1, 2"));
    dialog.setDuration(30);
    QCOMPARE(dialog.start(), QString());
    QTRY_COMPARE_WITH_TIMEOUT(w.familyOverlay().curveCount(), 2, 60000);
}

void TestGuiStudy::badValueIsRefused_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QString>("values");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("out of range") << "mass"
                                  << "0.5, -1"
                                  << "-1";
    QTest::newRow("not a number") << "viscous"
                                  << "0.1, abc"
                                  << "abc";
    QTest::newRow("empty item") << "omega"
                                << "0.1,,0.3"
                                << "empty";
    QTest::newRow("unknown choice") << "input"
                                    << "sine, ramp"
                                    << "ramp";
}

void TestGuiStudy::badValueIsRefused()
{
    QFETCH(QString, key);
    QFETCH(QString, values);
    QFETCH(QString, mentions);
    StandaloneSweep sweep;
    hsui::SweepDialog& dialog = sweep.dialog;
    QVERIFY(dialog.setParameter(key));
    dialog.setValuesText(values);
    const QString error = dialog.start();
    QVERIFY(!error.isEmpty());
    QVERIFY2(error.contains(key), qPrintable(error));
    QVERIFY2(error.contains(mentions), qPrintable(error));
    QCOMPARE(dialog.message(), error);
    QVERIFY(!dialog.runner().busy());
}

void TestGuiStudy::familyPresetDrawsItsMembers()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadPreset(QStringLiteral("fig07")));

    // What to look for, visible beside the plots.
    const hs::ScenarioResult preset = hs::loadPreset(HS_PRESET_DIR, "fig07");
    QVERIFY(preset.error.empty());
    QCOMPARE(w.studyPanel().description(), QString::fromStdString(preset.scenario.description));
    QVERIFY(w.studyPanel().descriptionLabel()->isVisible());
    QVERIFY(w.studyPanel().descriptionLabel()->wordWrap());

    // One curve per member, legend labels "mass = value", in the plots and the panel's legend.
    QSignalSpy shown(&w.studyPanel(), &hsui::StudyPanel::familyShown);
    QTRY_COMPARE_WITH_TIMEOUT(w.familyOverlay().curveCount(), 4, 60000);
    const QStringList labels{"M = 0.5", "M = 2", "M = 4", "M = 6"};
    QCOMPARE(w.familyOverlay().labels(), labels);
    for (const QString& label : labels)
        QVERIFY2(w.studyPanel().legendText().contains(label), qPrintable(w.studyPanel().legendText()));
    QVERIFY(w.familyOverlay().color(0) != w.familyOverlay().color(3));
    QVERIFY(!w.familyOverlay().points(3, 0).isEmpty());

    // A preset without a family clears it.
    QVERIFY(w.loadPreset(QStringLiteral("default")));
    QCOMPARE(w.familyOverlay().curveCount(), 0);
}

void TestGuiStudy::clearFamilyRemovesTheCurves()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    hsui::SweepDialog& dialog = w.sweepDialog();
    dialog.setParameter(QStringLiteral("coulomb"));
    dialog.setValuesText(QStringLiteral("0.05, 0.1"));
    dialog.setDuration(30);
    QCOMPARE(dialog.start(), QString());
    QTRY_COMPARE_WITH_TIMEOUT(w.familyOverlay().curveCount(), 2, 60000);
    QCOMPARE(w.plotPanel().chart(0)->frozenCurveCount(), 2);
    w.clearFamilyAction()->trigger();
    QCOMPARE(w.familyOverlay().curveCount(), 0);
    QCOMPARE(w.plotPanel().chart(0)->frozenCurveCount(), 0);
    QVERIFY(!w.clearFamilyAction()->isEnabled());
}

void TestGuiStudy::frequencyWindowFirstPointEqualsFrequencyPoint()
{
    // The window alone, with the parameters of a controller on the default preset (the main
    // window hands it its controller's: checked in sweepFromDialogEqualsSingleRuns).
    hsui::SimController controller;
    controller.loadScenario(hstest::defaultPreset());
    hsui::FrequencyWindow fw;
    fw.setBaseParameters(controller.parameters());
    const hs::Parameters base = controller.parameters();
    QVERIFY(fw.baseParameters() == base);
    fw.setSweep(0.3, 1.2, 3, true);
    QSignalSpy done(&fw, &hsui::FrequencyWindow::done);
    QCOMPARE(fw.start(), QString());
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QCOMPARE(fw.result().points.size(), std::size_t(3));

    hs::FrequencyResponseOptions fr;
    QCOMPARE(fw.readOptions(fr), QString());
    const hs::FrequencyPoint single = hs::frequencyPoint(base, 0.3, fr);
    const hs::FrequencyPoint& first = fw.result().points[0];
    QCOMPARE(first.omega, single.omega);
    QCOMPARE(first.cycles, single.cycles);
    QCOMPARE(first.response.velocity.amplitude, single.response.velocity.amplitude);
    QCOMPARE(first.response.velocity.phase, single.response.velocity.phase);
    QCOMPARE(first.response.pressure1.amplitude, single.response.pressure1.amplitude);

    // Plotted: measured v, p1, p2 and their linear counterparts, phases in degrees.
    QCOMPARE(fw.amplitudeChart().curveCount(), 6);
    const QList<QPointF> v = fw.amplitudeChart().curvePoints(0);
    QCOMPARE(v.size(), 3);
    QCOMPARE(v[0], QPointF(0.3, single.response.velocity.amplitude));
    QCOMPARE(fw.phaseChart().curvePoints(0)[0].y(), single.response.velocity.phase * 180 / std::numbers::pi);
    QVERIFY(fw.amplitudeChart().curveName(1).contains(QStringLiteral("linear")));
    // The numbers: natural frequency and damping of the linear model, the measured peak.
    const hs::Linearisation lin = hs::linearise(base);
    QVERIFY(fw.numbersText().contains(QString::number(lin.naturalFrequency, 'g', 5)));
    QVERIFY(fw.numbersText().contains(QStringLiteral("resonance peak")));
    // With stiction at v = 0 the linear model's friction note (why it holds only while slipping).
    QVERIFY(!lin.frictionNote.empty());
    QVERIFY(fw.numbersText().contains(QString::fromStdString(fw.result().linear.frictionNote).toHtmlEscaped()));
    QVERIFY(fw.csvText().find("omega,cycles") == 0);

    // Physical display units: w in rad/s (w / T_c), |v_1| / A in (mm/s) per mm of spool amplitude
    // (Z_max / T_c over Z_max: 1 / T_c), |p_1| / A in bar per mm (P_s / Z_max), the form's w in
    // rad/s reading back the same sweep; and back. The scales from the paper's base (Table 1).
    hsui::DisplayUnits units;
    fw.setUnits(&units);
    units.setPhysical(true);
    const hs::PhysicalBase& pb = units.base();
    const double tc = hs::computeScales(pb).tc;
    const QList<QPointF> vPhysical = fw.amplitudeChart().curvePoints(0);
    QCOMPARE(vPhysical.size(), 3);
    QVERIFY(qFuzzyCompare(vPhysical[0].x(), 0.3 / tc));
    QVERIFY(qFuzzyCompare(vPhysical[0].y(), single.response.velocity.amplitude / tc));
    const double barPerMm = pb.supplyPressure / 1e5 / (pb.maxSpoolTravel * 1e3);
    QVERIFY(qFuzzyCompare(fw.amplitudeChart().curvePoints(2)[0].y(), single.response.pressure1.amplitude * barPerMm));
    QCOMPARE(fw.phaseChart().curvePoints(0)[0].y(), single.response.velocity.phase * 180 / std::numbers::pi);
    hs::FrequencyResponseOptions physicalForm;
    QCOMPARE(fw.readOptions(physicalForm), QString());
    QVERIFY(std::abs(physicalForm.omegaFrom - 0.3) < 1e-5 && std::abs(physicalForm.omegaTo - 1.2) < 1e-5);
    QVERIFY2(fw.numbersText().contains(QString::number(lin.naturalFrequency / tc, 'g', 5) + QStringLiteral(" rad/s")),
             qPrintable(fw.numbersText()));
    QVERIFY(fw.numbersText().contains(QStringLiteral(" bar")));
    units.setPhysical(false);
    QCOMPARE(fw.amplitudeChart().curvePoints(0)[0], QPointF(0.3, single.response.velocity.amplitude));
    // A first-order spool lag tau_v = 0.5 adds its pole -1 / tau_v = -2 to the numbers.
    QVERIFY(!fw.numbersText().contains(QStringLiteral("valve lag")));
    hs::Parameters lagged = base;
    lagged.valve_dynamics = hs::ValveDynamics::FirstOrder;
    lagged.valve_time_constant = 0.5;
    hsui::FrequencyWindow withLag;
    withLag.setBaseParameters(lagged);
    QVERIFY2(withLag.numbersText().contains(QStringLiteral("valve lag poles:<br>&nbsp;&nbsp;-2 + 0j")),
             qPrintable(withLag.numbersText()));
    hs::FrequencyResponseOptions back;
    QCOMPARE(fw.readOptions(back), QString());
    QVERIFY(std::abs(back.omegaFrom - 0.3) < 1e-5 && std::abs(back.omegaTo - 1.2) < 1e-5);
}

// The GUI's family export and `hydroservo-cli sweep` of the same scenario and values write the
// same summary.csv (hs::sweepSummaryCsv) and the same member CSVs, byte for byte.
void TestGuiStudy::familyExportEqualsCliSweep()
{
    MainWindow w(hstest::testOptions(false));
    hsui::SweepDialog& dialog = w.sweepDialog();
    QSignalSpy ready(&dialog, &hsui::SweepDialog::familyReady);
    QVERIFY(dialog.setParameter(QStringLiteral("mass")));
    dialog.setValuesText(QStringLiteral("0.5, 2, 4"));
    dialog.setDuration(40);
    QCOMPARE(dialog.start(), QString());
    QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 1, 60000);
    hs::Scenario base = w.controller().recordedScenario();
    base.family = {};
    const hsui::Family family{QStringLiteral("sweep"), base, dialog.runner().sweepResult(), {}};
    QCOMPARE(family.sweep.runs.size(), std::size_t{3});

    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString gui = dir.filePath(QStringLiteral("gui")), cli = dir.filePath(QStringLiteral("cli"));
    QVERIFY(QDir().mkpath(gui));
    const hsui::ExportResult exported = hsui::exportFamilyCsv(gui, family);
    QVERIFY2(exported.ok, qPrintable(exported.message));

    hs::Scenario file = base;
    file.duration = 40;
    file.cycles = 0;
    const QString scenarioPath = dir.filePath(QStringLiteral("base.json"));
    QVERIFY(hstest::writeAll(scenarioPath, QByteArray::fromStdString(hs::serializeScenario(file))));
    const hstest::CliRun r = hstest::runCli(
        {QStringLiteral("sweep"), QStringLiteral("--scenario"), scenarioPath, QStringLiteral("--param"),
         QStringLiteral("mass"), QStringLiteral("--values"), QStringLiteral("0.5,2,4"), QStringLiteral("--out"), cli});
    QVERIFY2(r.exitCode == 0, r.err.constData());

    const QByteArray summary = hstest::readAll(QDir(gui).filePath(QStringLiteral("summary.csv")));
    QCOMPARE(summary.count('\n'), 4); // the header and one row per value
    QVERIFY(summary.startsWith("mass,stuck_fraction,"));
    QCOMPARE(summary, hstest::readAll(QDir(cli).filePath(QStringLiteral("summary.csv"))));
    for (const char* member : {"mass=0.5.csv", "mass=2.csv", "mass=4.csv"}) {
        const QByteArray csv = hstest::readAll(QDir(gui).filePath(QLatin1String(member)));
        QVERIFY2(csv.count('\n') > 100, member);
        QVERIFY2(csv == hstest::readAll(QDir(cli).filePath(QLatin1String(member))), member);
    }
}

// The family view shows what `hydroservo-cli figures` draws: its window (the last 3 periods, at
// the family's end), a stuck lane per member and the live run's under them, member colours that
// are not the live run's, and the panel's symbols in both legends. "Whole run" shows it all.
void TestGuiStudy::familyViewIsTheCliFigures()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(showFig07(w));
    const hs::ScenarioResult preset = hs::loadPreset(HS_PRESET_DIR, "fig07");
    const double end = w.familyOverlay().duration();
    QVERIFY(near(end, 30 * 2 * std::numbers::pi / 0.2));

    // The window: the CLI figure's (figureWindow with its default periods), 3 periods of w = 0.2.
    const hsui::TimeWindow cli = hsui::figureWindow(preset.scenario.parameters, 0.0, end);
    QVERIFY(near(cli.length(), 3 * 2 * std::numbers::pi / 0.2));
    QTRY_VERIFY(near(w.plotPanel().shownWindow().t1, end));
    QVERIFY(near(w.plotPanel().shownWindow().t0, cli.t0));
    QVERIFY(near(w.controlBar().windowLength(), cli.length()));
    QVERIFY(near(w.familyOverlay().shownWindow().t0, cli.t0));

    // Member colours are never the live run's, in any plot, and far from it.
    for (int plot = 0; plot < hsui::PlotPanel::plotCount; ++plot) {
        const QColor live = w.plotPanel().liveColor(plot);
        QCOMPARE(live, hsui::style::liveOverFamilyColor);
        for (int m = 0; m < 4; ++m) {
            const QColor c = w.familyOverlay().color(m);
            const int distance =
                std::abs(c.red() - live.red()) + std::abs(c.green() - live.green()) + std::abs(c.blue() - live.blue());
            QVERIFY2(distance > 120, qPrintable(c.name()));
        }
    }

    // A stuck lane per member and one for the live run, in every plot; the light member sticks.
    QCOMPARE(w.plotPanel().plotCount, 4);
    for (int plot = 0; plot < hsui::PlotPanel::plotCount; ++plot) {
        int lanes = 0;
        bool lightSticks = false;
        for (const hsui::Band& band : w.plotPanel().chart(plot)->bands()) {
            QVERIFY(band.place != hsui::Band::Place::Full);
            if (band.place == hsui::Band::Place::Lane) {
                ++lanes;
                QCOMPARE(band.lanes, 5);
                lightSticks |= band.lane == 0 && !band.intervals.empty();
            }
        }
        QCOMPARE(lanes, 5);
        QVERIFY(lightSticks);
    }

    // The panel's symbols, not the keys, in the panel's legend and above the plots.
    for (const QString& text : {w.studyPanel().legendText(), w.plotPanel().legendText()}) {
        for (const char* label : {"M = 0.5", "M = 2", "M = 4", "M = 6"})
            QVERIFY2(text.contains(QLatin1String(label)), qPrintable(text));
        QVERIFY2(!text.contains(QStringLiteral("mass =")), qPrintable(text));
        QVERIFY(text.contains(QStringLiteral("live run")));
    }

    // Whole run: from t = 0; unticked again, the CLI figure's window.
    w.studyPanel().wholeRunBox()->setChecked(true);
    QTRY_VERIFY(near(w.plotPanel().shownWindow().t0, 0.0));
    QVERIFY(near(w.plotPanel().shownWindow().t1, end));
    w.studyPanel().wholeRunBox()->setChecked(false);
    QTRY_VERIFY(near(w.plotPanel().shownWindow().t0, cli.t0));

    // Run: the live run enters the window, in its own colour, and pauses at the family's end with
    // the window held there.
    w.controlBar().maxSpeedAction()->setChecked(true);
    w.controlBar().runAction()->setChecked(true);
    QTRY_VERIFY_WITH_TIMEOUT(!w.controller().isRunning(), 60000);
    QVERIFY(w.controller().history().back().t >= end);
    QVERIFY(near(w.plotPanel().shownWindow().t1, end));
    QTRY_VERIFY(w.plotPanel().chart(0)->frozenCurveCount() > 0);
    std::vector<hs::Sample> live;
    const hsui::Figure figure = w.studyPanel().figureOnShow(live);
    QVERIFY(figure.hasLive());
    QVERIFY(live.front().t >= cli.t0 - 1 && live.back().t <= end + 1e-9);

    // Without a family the live run shades the full height in its signal colours again.
    w.clearFamilyAction()->trigger();
    QTRY_VERIFY(w.plotPanel().liveColor(0) == hsui::style::signalColors[0]);
}

// Export figure draws the window the plots show, the members under the panel's labels.
void TestGuiStudy::exportedFigureShowsTheWindow()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(showFig07(w));
    for (bool whole : {false, true}) {
        w.studyPanel().wholeRunBox()->setChecked(whole);
        // The plots on the window the family now asks for (the whole run, or the CLI figure's).
        QTRY_VERIFY(near(w.plotPanel().shownWindow().length(), w.studyPanel().familyWindowLength()));
        const hsui::TimeWindow shown = w.plotPanel().shownWindow();
        std::vector<hs::Sample> live;
        const hsui::Figure figure = w.studyPanel().figureOnShow(live);
        const hsui::FigureLayout layout = hsui::layoutFigure(figure, QSize(1600, 1000));
        QVERIFY(near(layout.t0, shown.t0));
        QVERIFY(near(layout.t1, shown.t1));
        QCOMPARE(figure.curves.size(), std::size_t{4});
        QCOMPARE(figure.curves[1].label, QStringLiteral("M = 2"));
    }
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("family.png"));
    std::vector<hs::Sample> live;
    const hsui::ExportResult r = hsui::exportFamilyFigure(path, w.studyPanel().figureOnShow(live));
    QVERIFY2(r.ok, qPrintable(r.message));
    QCOMPARE(QImage(path).size(), QSize(1600, 1000));
}

// After a custom sweep the panel describes the sweep (its parameter, values and base scenario),
// not the preset loaded before it, and its buttons lie inside the visible dock at 1280 x 720.
void TestGuiStudy::customSweepDescribesItself()
{
    MainWindow w(hstest::testOptions(false));
    w.resize(1280, 720);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(showFig07(w));
    const QString presetText = w.studyPanel().description();
    hsui::SweepDialog& dialog = w.sweepDialog();
    QSignalSpy ready(&dialog, &hsui::SweepDialog::familyReady);
    QVERIFY(dialog.setParameter(QStringLiteral("coulomb")));
    dialog.setValuesText(QStringLiteral("0.05, 0.1"));
    dialog.setDuration(30);
    QCOMPARE(dialog.start(), QString());
    QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 1, 60000);
    QTRY_COMPARE(w.familyOverlay().curveCount(), 2);
    dialog.hide();

    const QString text = w.studyPanel().description();
    QVERIFY(text != presetText);
    QVERIFY2(text.contains(QStringLiteral("f_c")) && text.contains(QStringLiteral("coulomb")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("0.05, 0.1")), qPrintable(text));
    const QString baseName = QString::fromStdString(w.studyPanel().family().base.name);
    QVERIFY(!baseName.isEmpty());
    QVERIFY2(text.contains(baseName), qPrintable(text));
    QVERIFY(w.studyPanel().descriptionLabel()->text() == text);

    // The buttons: visible, inside the dock and inside the window, once the layouts have taken
    // the new text (a layout request is handled in a later pass of the event loop).
    const auto* dock = qobject_cast<QDockWidget*>(w.studyPanel().parentWidget());
    QVERIFY(dock);
    const auto outside = [&w, dock]() -> QString {
        const QRect dockArea(dock->mapTo(&w, QPoint(0, 0)), dock->size());
        if (!w.rect().contains(dockArea))
            return QStringLiteral("the dock leaves the window");
        for (QPushButton* button : w.studyPanel().buttonBar()->findChildren<QPushButton*>()) {
            if (!button->isVisible())
                continue;
            const QRect r(button->mapTo(&w, QPoint(0, 0)), button->size());
            if (!dockArea.contains(r))
                return button->text();
        }
        return {};
    };
    QString problem;
    QTRY_VERIFY2((problem = outside()).isEmpty(), qPrintable(problem));
    // A preset again: its own text.
    QVERIFY(w.loadPreset(QStringLiteral("fig09")));
    QVERIFY(w.studyPanel().description().startsWith(QStringLiteral("Slow sine input")));
}

// The family legend and the values line give parameter values in the display units.
void TestGuiStudy::unitSwitchChangesTheLegendNumbers()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(showFig07(w));
    QVERIFY(w.studyPanel().legendText().contains(QStringLiteral("M = 2<")));
    const QString values = w.studyPanel().valuesText();
    w.controlBar().physicalUnitsAction()->setChecked(true);
    const hs::ParamSpec& mass = *hs::findParameter("mass");
    const QString physical2 = QString::fromStdString(hs::memberLegend(mass, 2.0, w.units().factor(mass), "kg"));
    QVERIFY(physical2 != QStringLiteral("M = 2 kg"));
    QVERIFY2(w.studyPanel().legendText().contains(physical2), qPrintable(w.studyPanel().legendText()));
    QVERIFY(!w.studyPanel().legendText().contains(QStringLiteral("M = 2<")));
    QTRY_VERIFY(w.plotPanel().legendText().contains(physical2));
    QVERIFY(w.studyPanel().valuesText() != values);
    QVERIFY(w.studyPanel().valuesText().contains(QStringLiteral("nondimensional (docs/model.md)")));
    w.controlBar().physicalUnitsAction()->setChecked(false);
    QVERIFY(w.studyPanel().legendText().contains(QStringLiteral("M = 2<")));
}

QTEST_MAIN(TestGuiStudy)
#include "tst_gui_study.moc"
