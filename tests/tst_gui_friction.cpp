// The friction views and the reference run, offscreen on the main window (or on the views alone
// with a SimController where nothing else of the window takes part: the operating point, the
// Stribeck and seal-friction presets):
//   - the friction characteristic sits at +-f_c and +-f_s of the current parameters and moves with
//     the sliders; the operating point and the phase point are the newest sample's; the driving-
//     force view's threshold lines are +-f_s, and its margin text matches the newest stuck sample;
//   - a pinned reference keeps its samples while the live run goes on and after a reset, is drawn
//     in the plots, is named by the parameter that differs from now, and clearing removes it.
#include "controls/controlbar.hpp"
#include "gui_support.hpp"
#include "model_support.hpp"
#include "friction/frictionviews.hpp"
#include "mainwindow.hpp"
#include "params/parameterpanel.hpp"
#include "plot/plotpanel.hpp"
#include "reference/referencerun.hpp"
#include "plot/referenceoverlay.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QAction>
#include <QDockWidget>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>

using hsui::MainWindow;

namespace {

using hstest::specIndex;

// A user drag of a parameter slider; returns the value the slider stands for.
double drag(MainWindow& w, std::string_view key, int to)
{
    const int index = specIndex(key);
    QSlider* slider = w.parameterPanel().slider(index);
    slider->setSliderDown(true);
    const int from = slider->value();
    for (int k = 1; k <= 5; ++k)
        slider->setSliderPosition(from + (to - from) * k / 5);
    slider->setSliderDown(false);
    return hsui::ParameterPanel::sliderToValue(hs::parameterTable()[static_cast<std::size_t>(index)], to);
}

// The characteristic on show equals that of f_c and f_s (nondimensional display).
bool characteristicIs(const hsui::FrictionViews& views, double fc, double fs)
{
    const QList<QPointF> negative = views.characteristicLine(0);
    const QList<QPointF> segment = views.characteristicLine(1);
    const QList<QPointF> positive = views.characteristicLine(2);
    if (negative.size() != 2 || segment.size() != 2 || positive.size() != 2)
        return false;
    return negative[0].y() == -fc && negative[1] == QPointF(0.0, -fc) && negative[0].x() < 0 &&
           segment[0] == QPointF(0.0, -fs) && segment[1] == QPointF(0.0, fs) && positive[0] == QPointF(0.0, fc) &&
           positive[1].y() == fc && positive[1].x() > 0;
}

bool thresholdsAre(const hsui::FrictionViews& views, double fs)
{
    const QList<QPointF> up = views.thresholdLine(0);
    const QList<QPointF> down = views.thresholdLine(1);
    return up.size() == 2 && down.size() == 2 && up[0].y() == fs && up[1].y() == fs && down[0].y() == -fs &&
           down[1].y() == -fs && up[0].x() < up[1].x();
}

// A fingerprint of every sample of a history.
double fingerprint(const hsui::History& h)
{
    double sum = 0;
    for (std::size_t i = 0; i < h.size(); ++i) {
        const hs::Sample& s = h.at(i);
        sum += s.t + 3 * s.v + 5 * s.y + 7 * s.p1 + 11 * s.p2;
    }
    return sum;
}

// The views alone, as the main window makes them (on its controller and display units, at about
// the size of their dock): they redraw from the controller's frames themselves. The default
// preset, not running.
struct StandaloneViews {
    hsui::DisplayUnits units;
    hsui::SimController controller;
    hsui::FrictionViews views{controller, units};
    StandaloneViews()
    {
        controller.loadScenario(hstest::defaultPreset());
        views.resize(520, 760);
        views.show();
    }
};

} // namespace

class TestGuiFriction : public QObject {
    Q_OBJECT
private slots:
    void viewsAreADockInTheViewMenu();
    void characteristicFollowsParameters();
    void operatingPointIsNewestSample();
    void drivingForceAgainstThreshold();
    void thresholdLinesDrawnAtTheirValues();
    void stribeckDipAndSealThreshold();
    void referenceIsASnapshot();
    void referenceLabelNamesTheChange();
    void clearingRemovesReference();
};

void TestGuiFriction::viewsAreADockInTheViewMenu()
{
    MainWindow w(hstest::testOptions());
    w.show();
    auto* dock = w.findChild<QDockWidget*>(QStringLiteral("friction"));
    QVERIFY(dock);
    QVERIFY(dock->isVisible());
    QCOMPARE(dock->windowTitle(), QStringLiteral("Friction views"));
    // The reference actions are on the toolbar.
    QVERIFY(w.controlBar().actions().contains(w.reference().pinAction()));
    QVERIFY(w.controlBar().actions().contains(w.reference().clearAction()));
    QTRY_VERIFY(w.frictionViews().trajectoryPoints() > 2);
    QVERIFY(w.frictionViews().trajectoryPoints() <= hsui::FrictionViews::trajectoryBudget);
}

void TestGuiFriction::characteristicFollowsParameters()
{
    MainWindow w(hstest::testOptions());
    w.show();
    const hsui::FrictionViews& views = w.frictionViews();
    QTRY_VERIFY(w.controller().samplesReceived() > 5);
    const hs::Parameters& p = w.controller().parameters();
    QTRY_VERIFY(characteristicIs(views, p.coulomb, p.stiction));

    // Stiction up: the segment at v = 0 grows, the branches stay.
    const double fs = drag(w, "stiction", 400);
    QCOMPARE(w.controller().parameters().stiction, fs);
    QTRY_VERIFY(characteristicIs(views, p.coulomb, fs));
    // Coulomb down: the branches move.
    const double fc = drag(w, "coulomb", 100);
    QCOMPARE(w.controller().parameters().coulomb, fc);
    QTRY_VERIFY(characteristicIs(views, fc, fs));
    // Paused, a change still redraws at once.
    w.controller().setRunning(false);
    const double fs2 = drag(w, "stiction", 300);
    QTRY_VERIFY(characteristicIs(views, fc, fs2));
}

void TestGuiFriction::operatingPointIsNewestSample()
{
    StandaloneViews standalone;
    const hsui::FrictionViews& views = standalone.views;
    hsui::SimController& controller = standalone.controller;
    const hsui::History& history = controller.history();
    auto onNewest = [&] {
        if (history.empty())
            return false;
        const hs::Sample& s = history.back();
        return views.operatingPoint() == QPointF(s.v, s.friction) && views.phasePoint() == QPointF(s.y, s.v);
    };
    controller.setRunning(true);
    QTRY_VERIFY(controller.samplesReceived() > 50);
    QTRY_VERIFY(onNewest());
    // Paused: the point stays on the last sample; one step moves it to the new one.
    controller.setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(controller));
    QTRY_VERIFY(onNewest());
    const double before = history.back().t;
    controller.step();
    QTRY_VERIFY(history.back().t > before);
    QTRY_VERIFY(onNewest());
}

void TestGuiFriction::drivingForceAgainstThreshold()
{
    MainWindow w(hstest::testOptions());
    w.show();
    const hsui::FrictionViews& views = w.frictionViews();
    QTRY_VERIFY(w.controller().samplesReceived() > 5);
    QTRY_VERIFY(thresholdsAre(views, w.controller().parameters().stiction));
    const double fs = drag(w, "stiction", 350);
    QTRY_VERIFY(thresholdsAre(views, fs));

    // The default run sticks at every reversal: some frame ends in a stick phase, and then the
    // margin names it with |F_d| - f_s of that sample.
    w.controller().setMaxSpeed(true);
    const hsui::History& history = w.controller().history();
    auto stuckShown = [&] {
        if (history.empty() || !history.back().stuck())
            return false;
        const double margin = std::abs(history.back().drivingForce) - fs;
        return views.marginText().contains(QStringLiteral("stuck")) &&
               views.marginText().contains(QString::number(margin, 'g', 6));
    };
    QTRY_VERIFY_WITH_TIMEOUT(stuckShown(), 30000);
    QVERIFY(std::abs(history.back().drivingForce) <= fs + 1e-9);
}

// On screen, the +-f_s lines sit where the value axis puts +-f_s, within 2 px. (In the running
// program under Xvfb a plot area moved down for the legend once put them at +0.20 and -0.13 for
// +-0.18; this test, offscreen, did not reproduce that case, which was found by looking.)
void TestGuiFriction::thresholdLinesDrawnAtTheirValues()
{
    MainWindow w(hstest::testOptions());
    w.resize(1500, 900);
    w.show();
    const hsui::FrictionViews& views = w.frictionViews();
    // Several seconds of the default run, so that the value axis has settled after growing.
    QTRY_VERIFY_WITH_TIMEOUT(w.controller().samplesReceived() > 700, 20000);
    QTRY_VERIFY(thresholdsAre(views, w.controller().parameters().stiction));
    QVERIFY(views.drivingPlotArea().height() > 60);
    hstest::checkThresholdRows(views, w.controller().parameters().stiction, QStringLiteral("1500x900"));
}

// The friction ladder's presets: the characteristic drawn is the Stribeck dip (forward branch from
// f_s at v = 0 down to about f_c), and under seal friction the threshold lines are the law's
// f_s + c (p1 + p2) at the newest sample's pressures, painted where the axis maps them.
void TestGuiFriction::stribeckDipAndSealThreshold()
{
    StandaloneViews standalone;
    const hsui::FrictionViews& views = standalone.views;
    hsui::SimController& controller = standalone.controller;
    const auto load = [&controller](const char* name) {
        const hs::ScenarioResult r = hs::loadPreset(HS_PRESET_DIR, name);
        if (!r.error.empty())
            return false;
        controller.loadScenario(r.scenario);
        return true;
    };
    QVERIFY(load("stribeck"));
    controller.setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(controller.history().size() > 300, 20000);
    const hs::Parameters& p = controller.parameters();
    QCOMPARE(p.friction_model, hs::FrictionModel::Stribeck);
    QTRY_VERIFY(views.characteristicLine(2).size() > 10);
    const QList<QPointF> forward = views.characteristicLine(2);
    QCOMPARE(forward.front().y(), p.stiction);
    QVERIFY(std::abs(forward.back().y() - p.coulomb) < 0.01 * p.coulomb);
    QTRY_VERIFY(thresholdsAre(views, p.stiction));
    hstest::checkThresholdRows(views, p.stiction, QStringLiteral("stribeck"));

    QVERIFY(load("seal-friction"));
    QTRY_VERIFY_WITH_TIMEOUT(!controller.history().empty() && controller.history().back().t > 20, 20000);
    controller.setRunning(false);
    // The threshold of the last sample of the paused run: wait until it is in.
    QTRY_VERIFY(hstest::pausedAndDrained(controller));
    const hs::Sample& now = controller.history().back();
    const double fs = controller.parameters().stiction + controller.parameters().seal_friction * (now.p1 + now.p2);
    QTRY_VERIFY(thresholdsAre(views, fs));
    hstest::checkThresholdRows(views, fs, QStringLiteral("seal-friction"));
}

void TestGuiFriction::referenceIsASnapshot()
{
    MainWindow w(hstest::testOptions());
    w.show();
    hsui::ReferenceRun& reference = w.reference();
    QVERIFY(!reference.pinned());
    QTRY_VERIFY(w.controller().history().size() > 200);
    QSignalSpy changed(&reference, &hsui::ReferenceRun::changed);
    reference.pinAction()->trigger();
    QCOMPARE(changed.count(), 1);
    QVERIFY(reference.pinned());
    const hsui::History* snapshot = reference.overlay().history();
    QVERIFY(snapshot);
    QVERIFY(snapshot != &w.controller().history());
    const std::size_t size = snapshot->size();
    const double last = snapshot->back().t;
    const double print = fingerprint(*snapshot);
    QVERIFY(size > 200);
    // Drawn in every plot.
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        QTRY_VERIFY(!reference.overlay().points(i).isEmpty());

    // The live run goes on; the reference does not.
    QTRY_VERIFY(w.controller().history().size() > size + 200);
    QCOMPARE(snapshot->size(), size);
    QCOMPARE(snapshot->back().t, last);
    QCOMPARE(fingerprint(*snapshot), print);

    // A reset keeps it, and it is drawn over the new run's window.
    QSignalSpy cleared(&w.controller(), &hsui::SimController::historyCleared);
    w.controlBar().resetAction()->trigger();
    QTRY_VERIFY(cleared.count() > 0);
    QTRY_VERIFY(w.controller().history().size() > 20);
    QVERIFY(reference.pinned());
    QCOMPARE(reference.overlay().history(), snapshot);
    QCOMPARE(snapshot->size(), size);
    QCOMPARE(fingerprint(*snapshot), print);
    QTRY_VERIFY(!reference.overlay().points(0).isEmpty());
    // Its points lie in the plots' time window.
    const QList<QPointF> points = reference.overlay().points(0);
    QVERIFY(points.front().x() <= w.plotPanel().windowLength());
}

void TestGuiFriction::referenceLabelNamesTheChange()
{
    MainWindow w(hstest::testOptions());
    w.show();
    hsui::ReferenceRun& reference = w.reference();
    QTRY_VERIFY(w.controller().history().size() > 20);
    reference.pin();
    QCOMPARE(reference.label(), QStringLiteral("same parameters as now"));
    const double before = w.controller().parameters().coulomb;
    drag(w, "coulomb", 100);
    QCOMPARE(reference.label(), QStringLiteral("f_c = %1").arg(before));
    QCOMPARE(reference.overlay().label(), reference.label());
}

void TestGuiFriction::clearingRemovesReference()
{
    MainWindow w(hstest::testOptions());
    w.show();
    hsui::ReferenceRun& reference = w.reference();
    QVERIFY(!reference.clearAction()->isEnabled());
    QTRY_VERIFY(w.controller().history().size() > 20);
    reference.pinAction()->trigger();
    QVERIFY(reference.clearAction()->isEnabled());
    QTRY_VERIFY(!reference.overlay().points(0).isEmpty());
    reference.clearAction()->trigger();
    QVERIFY(!reference.pinned());
    QVERIFY(reference.overlay().history() == nullptr);
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        QVERIFY(reference.overlay().points(i).isEmpty());
    QVERIFY(!reference.clearAction()->isEnabled());
    // The live plots go on.
    const int paints = static_cast<int>(w.plotPanel().paintCount());
    QTRY_VERIFY(static_cast<int>(w.plotPanel().paintCount()) > paints);
}

QTEST_MAIN(TestGuiFriction)
#include "tst_gui_friction.moc"
