// The main window, offscreen: it opens with the default preset running and receives samples;
// moving a slider changes exactly that parameter in the model thread (and the friction order is
// kept while dragging either friction slider); one drag is one undo step; switching units changes
// labels and values consistently in the panel, the plots and the cursor read-out.
#include "controls/controlbar.hpp"
#include "model_support.hpp"
#include "units/displayunits.hpp"
#include "io/exporter.hpp"
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "params/parameterpanel.hpp"
#include "plot/plotpanel.hpp"
#include "qtext.hpp"
#include "controls/readoutpanel.hpp"
#include "sim/simcontroller.hpp"
#include "params/valuespinbox.hpp"

#include <QApplication>
#include <QFile>
#include <QMouseEvent>
#include <QImage>
#include <QLabel>
#include <QSettings>
#include <QStandardPaths>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>

using hsui::MainWindow;
using hsui::MainWindowOptions;
using hsui::ParameterPanel;

namespace {

using hstest::specIndex;

// A user drag: press, move through a few positions, release.
void drag(QSlider* slider, int to)
{
    slider->setSliderDown(true);
    const int from = slider->value();
    for (int k = 1; k <= 5; ++k)
        slider->setSliderPosition(from + (to - from) * k / 5);
    slider->setSliderDown(false);
}

// Wait until the model thread runs the parameters the GUI last sent.
bool modelCaughtUp(const hsui::SimController& c)
{
    return c.modelStatus().parameterVersion == c.parameterVersion();
}

} // namespace

class TestGui : public QObject {
    Q_OBJECT
private slots:
    void opensAndReceivesSamples();
    void sliderChangesExactlyThatParameter_data();
    void sliderChangesExactlyThatParameter();
    void frictionOrderKeptWhileDragging();
    void oneDragIsOneUndoStep();
    void unitSwitchIsConsistent();
    void cursorReadsOutEverySignal();
    void plotsExportAsPngAndSvg();
    void settingsKeepParametersAndView();
};

void TestGui::opensAndReceivesSamples()
{
    MainWindow w(hstest::testOptions());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.controller().isRunning());
    QTRY_VERIFY(w.controller().samplesReceived() > 20);
    QTRY_VERIFY(w.plotPanel().pointsInSeries(0) > 20);
    QTRY_VERIFY(w.plotPanel().paintCount() > 2);
    // The newest sample is on show in the read-out.
    QVERIFY(!w.readoutPanel().valueText(0).isEmpty());
}

void TestGui::sliderChangesExactlyThatParameter_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<int>("position");
    QTest::newRow("mass (log)") << "mass" << 800;
    QTest::newRow("viscous") << "viscous" << 100;
    QTest::newRow("stiction up") << "stiction" << 400;
    QTest::newRow("underlap") << "underlap" << 700;
    QTest::newRow("omega (log)") << "omega" << 300;
    QTest::newRow("k2 (log)") << "k2" << 100;
}

void TestGui::sliderChangesExactlyThatParameter()
{
    QFETCH(QString, key);
    QFETCH(int, position);
    MainWindow w(hstest::testOptions());
    w.show();
    QTRY_VERIFY(w.controller().samplesReceived() > 5);
    QTRY_VERIFY(modelCaughtUp(w.controller()));
    const hs::Parameters before = w.controller().modelStatus().parameters;

    const int index = specIndex(key.toStdString());
    QVERIFY(index >= 0);
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(index)];
    drag(w.parameterPanel().slider(index), position);
    QTRY_VERIFY(modelCaughtUp(w.controller()));

    // In the model thread: this parameter has the slider's value, every other one is unchanged.
    const hs::Parameters after = w.controller().modelStatus().parameters;
    QCOMPARE(hs::getValue(after, spec), ParameterPanel::sliderToValue(spec, position));
    for (const hs::ParamSpec& other : hs::parameterTable()) {
        if (other.key != spec.key)
            QVERIFY2(hs::getValue(after, other) == hs::getValue(before, other), other.key.data());
    }
    // The run went on without a restart.
    QCOMPARE(w.controller().history().at(0).t, 0.0);
}

void TestGui::frictionOrderKeptWhileDragging()
{
    MainWindow w(hstest::testOptions());
    w.show();
    const int coulomb = specIndex("coulomb");
    const int stiction = specIndex("stiction");
    const hs::ParamSpec& fc = hs::parameterTable()[static_cast<std::size_t>(coulomb)];

    // Coulomb above stiction: stiction follows it up, and its slider shows that.
    drag(w.parameterPanel().slider(coulomb), 500);
    QTRY_VERIFY(modelCaughtUp(w.controller()));
    hs::Parameters p = w.controller().modelStatus().parameters;
    QCOMPARE(p.coulomb, ParameterPanel::sliderToValue(fc, 500));
    QCOMPARE(p.stiction, p.coulomb);
    QCOMPARE(w.parameterPanel().slider(stiction)->value(), 500);

    // Stiction below coulomb: coulomb follows it down.
    drag(w.parameterPanel().slider(stiction), 100);
    QTRY_VERIFY(modelCaughtUp(w.controller()));
    p = w.controller().modelStatus().parameters;
    QCOMPARE(p.coulomb, p.stiction);
    QVERIFY(p.stiction >= p.coulomb);
    QCOMPARE(w.parameterPanel().slider(coulomb)->value(), 100);
}

void TestGui::oneDragIsOneUndoStep()
{
    MainWindow w(hstest::testOptions());
    w.show();
    const int mass = specIndex("mass");
    const hs::Parameters start = w.controller().parameters();
    drag(w.parameterPanel().slider(mass), 900);
    QCOMPARE(w.undoStack().count(), 1);
    drag(w.parameterPanel().slider(mass), 200);
    QCOMPARE(w.undoStack().count(), 2);
    w.undoStack().undo();
    w.undoStack().undo();
    QVERIFY(w.controller().parameters() == start);
    QTRY_VERIFY(modelCaughtUp(w.controller()));
    QVERIFY(w.controller().modelStatus().parameters == start);
    QCOMPARE(w.parameterPanel().slider(mass)->value(),
             ParameterPanel::valueToSlider(hs::parameterTable()[static_cast<std::size_t>(mass)], start.mass));
    w.undoStack().redo();
    QCOMPARE(w.controller().parameters().mass,
             ParameterPanel::sliderToValue(hs::parameterTable()[static_cast<std::size_t>(mass)], 900));
}

void TestGui::unitSwitchIsConsistent()
{
    MainWindow w(hstest::testOptions());
    w.show();
    QTRY_VERIFY(w.controller().samplesReceived() > 20);
    w.controller().setRunning(false);
    QTRY_VERIFY(!w.controller().modelStatus().running);
    const hs::Scales scales = hs::computeScales(hs::PhysicalBase{});
    const hs::Parameters p = w.controller().parameters();

    // Nondimensional first: table units, values as in the model.
    const int mass = specIndex("mass");
    const int omega = specIndex("omega");
    QCOMPARE(w.parameterPanel().spinBox(mass)->value(), p.mass);
    QCOMPARE(w.parameterPanel().unitLabel(mass)->text(), hsui::qs(hs::parameterTable()[std::size_t(mass)].unit));
    QVERIFY(w.plotPanel().valueTitle(2).contains(QStringLiteral("P_s")));
    const QString vNondim = w.readoutPanel().valueText(3);

    // Physical: the factor and unit of each dimension, everywhere at once.
    w.controlBar().physicalUnitsAction()->setChecked(true);
    QVERIFY(w.units().physical());
    QCOMPARE(w.parameterPanel().unitLabel(mass)->text(), QStringLiteral("kg"));
    QCOMPARE(w.parameterPanel().unitLabel(omega)->text(), QStringLiteral("rad/s"));
    QVERIFY(qAbs(w.parameterPanel().spinBox(mass)->value() - p.mass * scales.factor(hs::PhysicalDim::Mass)) <=
            1e-9 * p.mass * scales.factor(hs::PhysicalDim::Mass));
    QVERIFY(qAbs(w.parameterPanel().spinBox(omega)->value() - p.omega / scales.tc) <= 1e-9 * p.omega / scales.tc);
    QVERIFY(w.plotPanel().valueTitle(2).contains(QStringLiteral("bar")));
    QVERIFY(w.plotPanel().valueTitle(0).contains(QStringLiteral("mm/s")));
    const double vPhys = w.readoutPanel().valueText(3).toDouble();
    QVERIFY(qAbs(vPhys - vNondim.toDouble() * scales.factor(hs::PhysicalDim::Velocity)) <= 1e-4 * qAbs(vPhys) + 1e-9);

    // The same run and parameters: switching changes only what is shown.
    QVERIFY(w.controller().parameters() == p);

    // An edit in physical units arrives nondimensional.
    w.parameterPanel().spinBox(mass)->setValue(2.0 * scales.factor(hs::PhysicalDim::Mass));
    QVERIFY(qAbs(w.controller().parameters().mass - 2.0) < 1e-9);

    // And back.
    w.controlBar().physicalUnitsAction()->setChecked(false);
    QVERIFY(qAbs(w.parameterPanel().spinBox(mass)->value() - 2.0) < 1e-9);
    QVERIFY(w.plotPanel().valueTitle(2).contains(QStringLiteral("P_s")));
}

void TestGui::cursorReadsOutEverySignal()
{
    MainWindow w(hstest::testOptions());
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.controller().setMaxSpeed(true);
    QTRY_VERIFY(w.controller().modelStatus().time > 2 * w.plotPanel().windowLength());
    w.controller().setRunning(false);
    QTRY_VERIFY(!w.controller().modelStatus().running);
    QTRY_COMPARE(w.controller().history().back().t, w.controller().modelStatus().time);

    // The mouse in the middle of the velocity plot: the read-out shows the sample at that time.
    const QRect area = w.plotPanel().plotArea(0);
    // A mouse move as the window system delivers it (QTest::mouseMove only moves the cursor on the
    // offscreen platform, which sends no move event to a widget).
    QWidget* viewport = w.plotPanel().plotViewport(0);
    QMouseEvent move(QEvent::MouseMove, QPointF(area.center()), viewport->mapToGlobal(QPointF(area.center())),
                     Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(viewport, &move);
    QTRY_VERIFY(w.readoutPanel().valueText(0).toDouble() < w.controller().history().back().t);
    const double tEnd = w.controller().history().back().t;
    const double tCursor = w.readoutPanel().valueText(0).toDouble();
    QVERIFY2(qAbs(tCursor - (tEnd - 0.5 * w.plotPanel().windowLength())) < 0.02 * w.plotPanel().windowLength(),
             qPrintable(QStringLiteral("cursor at t = %1, the window ends at %2 and is %3 long")
                            .arg(tCursor)
                            .arg(tEnd)
                            .arg(w.plotPanel().windowLength())));
    const auto& h = w.controller().history();
    const hs::Sample& s = h.at(h.nearest(tCursor));
    const auto signals_ = hs::signalTable();
    for (std::size_t i = 0; i < signals_.size(); ++i)
        QCOMPARE(w.readoutPanel().valueText(i).toDouble(), hsui::formatDisplay(signals_[i].read(s)).toDouble());
}

void TestGui::plotsExportAsPngAndSvg()
{
    MainWindow w(hstest::testOptions());
    w.resize(1200, 800);
    w.show();
    QTRY_VERIFY(w.plotPanel().pointsInSeries(0) > 20);
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("plots.png"));
    const QString svg = dir.filePath(QStringLiteral("plots.svg"));
    const auto labels = w.plotPanel().findChildren<QLabel*>();
    const auto hint = std::find_if(labels.begin(), labels.end(),
                                   [](const QLabel* l) { return l->text().contains(QStringLiteral("wheel")); });
    QVERIFY(hint != labels.end());
    const bool hintShown = (*hint)->isVisible();
    QVERIFY(hsui::exportPng(png, w.plotPanel()).ok);
    QVERIFY(hsui::exportSvg(svg, w.plotPanel()).ok);
    const QImage image(png);
    // At least twice the panel's pixels, for slides.
    QCOMPARE(image.size(), w.plotPanel().size() * hsui::minimumPngScale);
    QFile file(svg);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QByteArray text = file.readAll();
    // The mouse hint is for the screen only: in neither image, and shown again afterwards.
    QVERIFY(!text.contains("wheel or right click"));
    QVERIFY(text.contains("stuck"));
    QCOMPARE((*hint)->isVisible(), hintShown);
    QVERIFY(text.contains("<svg"));
    QVERIFY(text.contains("<polyline") || text.contains("<path"));
    // A folder that does not exist: an error, no file.
    QVERIFY(!hsui::exportPng(dir.filePath(QStringLiteral("missing/plots.png")), w.plotPanel()).ok);
}

void TestGui::settingsKeepParametersAndView()
{
    // QSettings in the test-mode location, never the user's.
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("HydroServoTest"));
    QSettings().clear();
    MainWindowOptions o;
    o.useSettings = true;
    o.startRunning = false;
    const int mass = specIndex("mass");
    {
        MainWindow w(o);
        w.show();
        drag(w.parameterPanel().slider(mass), 700);
        w.controlBar().setWindowLength(250);
        w.controlBar().physicalUnitsAction()->setChecked(true);
        w.close();
    }
    MainWindow again(o);
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(mass)];
    QCOMPARE(again.controller().parameters().mass, ParameterPanel::sliderToValue(spec, 700));
    QCOMPARE(again.plotPanel().windowLength(), 250.0);
    QVERIFY(again.units().physical());
    QSettings().clear();
}

QTEST_MAIN(TestGui)
#include "tst_gui.moc"
