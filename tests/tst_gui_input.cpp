// The GUI as a new user meets it: typed input, presets and keys, offscreen.
//  - A typed value out of range, or one that breaks a rule (f_s >= f_c), is refused at its field
//    with the CLI's message (the table's range, hs::validate's rule): the typed text stays, the
//    field is marked and the status bar says it; no parameter changes. A friction slider that
//    moves the other friction parameter says so.
//  - Every preset sets the view it shows: after a family preset, fig10, fig12 and step-hunting
//    open with the default window, running, without the family; the sweep dialog's duration is
//    the scenario's own, not the simulated time.
//  - After Enter the focus leaves the field, and the shortcuts (Ctrl+U, Space) work; a field with
//    an uncommitted edit keeps its editing keys.
#include "controls/controlbar.hpp"
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "model_support.hpp"
#include "params/parameterpanel.hpp"
#include "params/valuespinbox.hpp"
#include "plot/familyoverlay.hpp"
#include "plot/plotpanel.hpp"
#include "presets.hpp"
#include "sim/simcontroller.hpp"
#include "study/studypanel.hpp"
#include "study/sweepdialog.hpp"
#include "units/displayunits.hpp"

#include <QAction>
#include <QApplication>
#include <QLineEdit>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTest>

#include <cmath>
#include <QToolTip>

using hstest::specIndex;
using hsui::MainWindow;
using hsui::ValueSpinBox;

namespace {

// The status bar's message in full: a message wider than the room left of the read-outs is shown
// cut with an ellipsis, the whole text in the status bar's tooltip (StatusView).
QString statusMessage(const MainWindow& w)
{
    return w.statusBar()->toolTip();
}

// What a user does: click into the field, select its text, type, press Enter.
void typeInto(QAbstractSpinBox* field, const QString& text)
{
    field->setFocus(Qt::MouseFocusReason);
    field->selectAll();
    QTest::keyClicks(field, text);
    QTest::keyClick(field, Qt::Key_Return);
}

// True when the keyboard focus is in this field (its line edit).
bool hasFocusIn(QWidget* field)
{
    QWidget* focus = QApplication::focusWidget();
    return focus && (focus == field || field->isAncestorOf(focus));
}

// A key sent where the focus is, as the keyboard sends it (shortcuts included).
void keyAtFocus(Qt::Key key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
    QWidget* focus = QApplication::focusWidget();
    QVERIFY(focus);
    QTest::keyClick(focus, key, modifiers);
}

} // namespace

class TestGuiInput : public QObject {
    Q_OBJECT
private slots:
    void outOfRangeIsRefusedAtTheField_data();
    void outOfRangeIsRefusedAtTheField();
    void stictionBelowCoulombIsRefusedAsInTheCli();
    void refusalSpeaksTheShownUnits();
    void typedValueChangesOnlyItsParameter();
    void frictionSliderSaysWhatFollowed();
    void presetsSetTheViewTheyShow();
    void nextSessionSweepsTheScenarioDuration();
    void shortcutsWorkAfterEnter();
};

void TestGuiInput::outOfRangeIsRefusedAtTheField_data()
{
    QTest::addColumn<QString>("typed");
    QTest::newRow("500") << QStringLiteral("500");
    QTest::newRow("-5") << QStringLiteral("-5");
    QTest::newRow("0.001") << QStringLiteral("0.001");
    QTest::newRow("99999") << QStringLiteral("99999");
}

void TestGuiInput::outOfRangeIsRefusedAtTheField()
{
    QFETCH(QString, typed);
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    const hs::Parameters before = w.controller().parameters();
    ValueSpinBox* mass = w.parameterPanel().spinBox(specIndex("mass"));
    typeInto(mass, typed);

    // The CLI's message for --set mass=<typed>, at the field and in the status bar.
    hs::Parameters cli;
    const std::string expected = hs::setFromText(cli, "mass", typed.toStdString());
    QVERIFY(!expected.empty());
    QVERIFY2(mass->problem().contains(QString::fromStdString(expected)), qPrintable(mass->problem()));
    QVERIFY(mass->problem().startsWith(QStringLiteral("M = %1 not changed").arg(typed)));
    QCOMPARE(statusMessage(w), mass->problem());
    QVERIFY(mass->toolTip().contains(QStringLiteral("not changed")));
    QTRY_COMPARE(QToolTip::text(), mass->problem());
    // The typed text stays and keeps the focus; nothing changed.
    QCOMPARE(mass->text(), typed);
    QVERIFY(hasFocusIn(mass));
    QVERIFY(w.controller().parameters() == before);
    QCOMPARE(w.undoStack().count(), 0);

    // Escape restores the value and ends the refusal.
    QTest::keyClick(mass, Qt::Key_Escape);
    QCOMPARE(mass->text(), QStringLiteral("0.5"));
    QVERIFY(mass->problem().isEmpty());
    QVERIFY(!hasFocusIn(mass));
    QVERIFY(w.controller().parameters() == before);
}

void TestGuiInput::stictionBelowCoulombIsRefusedAsInTheCli()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    const hs::Parameters before = w.controller().parameters();
    ValueSpinBox* stiction = w.parameterPanel().spinBox(specIndex("stiction"));
    typeInto(stiction, QStringLiteral("0.1"));

    // The CLI refuses --set stiction=0.1 with hs::validate's rule; so does the field.
    hs::Parameters cli;
    QVERIFY(hs::setFromText(cli, "stiction", "0.1").empty());
    const std::vector<std::string> rule = hs::validate(cli);
    QCOMPARE(rule.size(), std::size_t(1));
    QVERIFY2(stiction->problem().contains(QString::fromStdString(rule[0])), qPrintable(stiction->problem()));
    QVERIFY(stiction->problem().contains(QStringLiteral("stiction must be >= coulomb (0.18)")));
    QCOMPARE(statusMessage(w), stiction->problem());
    QCOMPARE(stiction->text(), QStringLiteral("0.1"));
    // Neither friction parameter moved.
    QVERIFY(w.controller().parameters() == before);
    QCOMPARE(w.parameterPanel().spinBox(specIndex("coulomb"))->value(), before.coulomb);

    // Fixing the text: the value goes in, the mark goes away.
    QTest::keyClick(stiction, Qt::Key_Backspace);
    QTest::keyClicks(stiction, QStringLiteral("3"));
    QTest::keyClick(stiction, Qt::Key_Return);
    QVERIFY(stiction->problem().isEmpty());
    QCOMPARE(w.controller().parameters().stiction, 0.3);
    QCOMPARE(w.controller().parameters().coulomb, before.coulomb);
}

void TestGuiInput::refusalSpeaksTheShownUnits()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    w.controlBar().physicalUnitsAction()->setChecked(true);
    const hs::Parameters before = w.controller().parameters();
    const hs::ParamSpec& coulomb = hs::specOf(&hs::Parameters::coulomb);
    const QString fc = hsui::formatDisplay(before.coulomb * w.units().factor(coulomb));

    // The range and the rule in newtons, as the fields show them.
    ValueSpinBox* stiction = w.parameterPanel().spinBox(specIndex("stiction"));
    typeInto(stiction, QStringLiteral("100"));
    QCOMPARE(stiction->problem(),
             QStringLiteral("f_s = 100 N not changed: stiction must be >= coulomb (%1 N), got 100 N: "
                            "the static friction force cannot be below the sliding one")
                 .arg(fc));
    QTest::keyClick(stiction, Qt::Key_Escape);
    ValueSpinBox* mass = w.parameterPanel().spinBox(specIndex("mass"));
    typeInto(mass, QStringLiteral("1e9"));
    QVERIFY2(mass->problem().startsWith(QStringLiteral("M = 1e9 kg not changed: mass must be in [")),
             qPrintable(mass->problem()));
    QVERIFY(mass->problem().endsWith(QStringLiteral("] (kg), got ") + QString::fromStdString(hs::formatNumber(1e9))));
    QVERIFY(w.controller().parameters() == before);
    // Closing the window with a refused text in a field is quiet (no message into a dying window).
}

void TestGuiInput::typedValueChangesOnlyItsParameter()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    hs::Parameters expected = w.controller().parameters();
    ValueSpinBox* stiction = w.parameterPanel().spinBox(specIndex("stiction"));
    typeInto(stiction, QStringLiteral("0.3"));
    expected.stiction = 0.3;
    QVERIFY(stiction->problem().isEmpty());
    QVERIFY(w.controller().parameters() == expected);
    QCOMPARE(w.undoStack().count(), 1);
    // Two typed edits are two undo steps.
    typeInto(w.parameterPanel().spinBox(specIndex("mass")), QStringLiteral("2"));
    QCOMPARE(w.undoStack().count(), 2);
    w.undoStack().undo();
    QVERIFY(w.controller().parameters() == expected);
}

void TestGuiInput::frictionSliderSaysWhatFollowed()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QSlider* stiction = w.parameterPanel().slider(specIndex("stiction"));
    stiction->setSliderDown(true);
    stiction->setSliderPosition(100);
    stiction->setSliderDown(false);
    const hs::Parameters p = w.controller().parameters();
    QCOMPARE(p.coulomb, p.stiction);
    const QString message = statusMessage(w);
    QVERIFY2(message.startsWith(QStringLiteral("f_c lowered with f_s to keep f_s >= f_c: now f_c = ")),
             qPrintable(message));
    QVERIFY(message.endsWith(w.parameterPanel().spinBox(specIndex("coulomb"))->text()));
}

void TestGuiInput::presetsSetTheViewTheyShow()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));

    // A family preset: its family drawn, the window its figure's (not the default), the run waiting.
    QSignalSpy shown(&w.studyPanel(), &hsui::StudyPanel::familyShown);
    QVERIFY(w.loadPreset(QStringLiteral("lap")));
    QTRY_COMPARE_WITH_TIMEOUT(shown.count(), 1, 60000);
    QVERIFY(w.familyOverlay().curveCount() > 1);
    QVERIFY(std::abs(w.plotPanel().windowLength() - w.plotPanel().shownWindow().length()) <
            1e-9 * w.plotPanel().windowLength());
    QVERIFY(w.plotPanel().windowLength() != hsui::ControlBar::defaultWindowLength);
    QVERIFY(!w.controller().isRunning());

    // Presets without a family: the default window, running, no family.
    for (const char* name : {"fig10", "fig12", "step-hunting"}) {
        QVERIFY(w.loadPreset(QString::fromLatin1(name)));
        QCOMPARE(w.plotPanel().windowLength(), hsui::ControlBar::defaultWindowLength);
        QCOMPARE(w.controlBar().windowLength(), hsui::ControlBar::defaultWindowLength);
        QVERIFY2(w.controller().isRunning(), name);
        QCOMPARE(w.familyOverlay().curveCount(), 0);
        QVERIFY(!w.clearFamilyAction()->isEnabled());
    }

    // The sweep's duration is the scenario's own (step-hunting: 300), not the time run so far.
    w.controller().setMaxSpeed(true);
    QTRY_VERIFY(w.controller().modelStatus().time > 5);
    const hs::ScenarioResult preset = hs::loadPreset(HS_PRESET_DIR, "step-hunting");
    QVERIFY(preset.error.empty());
    hsui::SweepDialog& dialog = w.sweepDialog();
    QCOMPARE(dialog.duration(), preset.scenario.effectiveDuration());
    QVERIFY(dialog.duration() != w.controller().recordedScenario().duration);
}

void TestGuiInput::nextSessionSweepsTheScenarioDuration()
{
    // QSettings in the test-mode location, never the user's.
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("HydroServoTest"));
    QSettings().clear();
    hsui::MainWindowOptions o;
    o.useSettings = true;
    const hs::ScenarioResult preset = hs::loadPreset(HS_PRESET_DIR, "step-hunting");
    QVERIFY(preset.error.empty());
    {
        MainWindow w(o);
        w.show();
        QVERIFY(w.loadPreset(QStringLiteral("step-hunting")));
        w.controller().setMaxSpeed(true);
        QTRY_VERIFY(w.controller().modelStatus().time > 5);
        w.close();
    }
    MainWindow again(o);
    QCOMPARE(again.sweepDialog().duration(), preset.scenario.effectiveDuration());
    QSettings().clear();
}

void TestGuiInput::shortcutsWorkAfterEnter()
{
    MainWindow w(hstest::testOptions(false));
    w.show();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    auto* window = w.controlBar().findChild<ValueSpinBox*>();
    QVERIFY(window);

    // A window length out of range is refused at the box, with the range.
    typeInto(window, QStringLiteral("0.5"));
    QVERIFY2(
        window->problem().startsWith(QStringLiteral("Window = 0.5 not changed: the window length must be in [1, ")),
        qPrintable(window->problem()));
    QCOMPARE(statusMessage(w), window->problem());
    QCOMPARE(w.plotPanel().windowLength(), hsui::ControlBar::defaultWindowLength);
    QTest::keyClick(window, Qt::Key_Escape);

    // Enter in the Window box: the window changes and the focus goes back to the plots.
    typeInto(window, QStringLiteral("250"));
    QCOMPARE(w.plotPanel().windowLength(), 250.0);
    QVERIFY(!hasFocusIn(window));
    QVERIFY(hasFocusIn(&w.plotPanel()));

    // Ctrl+U switches units (the box is not emptied), Space runs and pauses.
    keyAtFocus(Qt::Key_U, Qt::ControlModifier);
    QVERIFY(w.units().physical());
    QVERIFY(!window->text().isEmpty());
    keyAtFocus(Qt::Key_Space);
    QVERIFY(w.controller().isRunning());
    keyAtFocus(Qt::Key_Space);
    QVERIFY(!w.controller().isRunning());

    // In a focused field without an edit, the shortcuts still work.
    window->setFocus(Qt::MouseFocusReason);
    keyAtFocus(Qt::Key_U, Qt::ControlModifier);
    QVERIFY(!w.units().physical());
    QCOMPARE(window->text(), QStringLiteral("250"));

    // While a text is being typed, the field keeps its keys: Ctrl+U does not switch units.
    QTest::keyClicks(window, QStringLiteral("9"));
    QVERIFY(window->editing());
    keyAtFocus(Qt::Key_U, Qt::ControlModifier);
    QVERIFY(!w.units().physical());
    QVERIFY(hasFocusIn(window));

    // And in a parameter field, Enter also hands the focus back.
    typeInto(w.parameterPanel().spinBox(specIndex("mass")), QStringLiteral("2"));
    QCOMPARE(w.controller().parameters().mass, 2.0);
    QVERIFY(hasFocusIn(&w.plotPanel()));
    keyAtFocus(Qt::Key_U, Qt::ControlModifier);
    QVERIFY(w.units().physical());
}

QTEST_MAIN(TestGuiInput)
#include "tst_gui_input.moc"
