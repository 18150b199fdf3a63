// Study > Regime map, offscreen: the dialog's map is the model's map (buildMap with the batch
// runner's runs, point for point, bit for bit), it fills in while it runs (more than one hand-over)
// and Cancel stops it; a bad range is refused with the CLI's message; the fields follow the unit
// switch without changing the map; hovering a cell rings the point whose colour the cell shows; a
// click loads that point's parameters into the main window as one undo step, which Undo takes
// back; Export writes a PNG of the picture's size, an SVG, and the CLI's CSV, and refuses a name
// it cannot write without leaving a file. The map picture also draws the analytic line where it
// applies and names the classes present.
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "sim/simcontroller.hpp"
#include "study/mapdialog.hpp"
#include "study/maprunner.hpp"
#include "study/mapview.hpp"
#include "units/displayunits.hpp"

#include "map_overlay.hpp"
#include "map_table.hpp"
#include "presets.hpp"
#include "regime_map.hpp"

#include <QFile>
#include <QImage>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <algorithm>
#include <cstring>

namespace {

hs::Scenario mapPreset(const char* name, int cycles = 0, double duration = 0)
{
    const hs::ScenarioResult r = hs::loadPreset(HS_PRESET_DIR, name);
    if (!r.error.empty())
        qFatal("%s: %s", name, r.error.c_str());
    hs::Scenario s = r.scenario;
    if (cycles > 0)
        s.cycles = cycles;
    if (duration > 0)
        s.duration = duration, s.cycles = 0;
    return s;
}

bool sameMetrics(const hs::MapMetrics& a, const hs::MapMetrics& b)
{
    for (const hs::MapMetricSpec& m : hs::mapMetricTable()) {
        const double x = m.read(a), y = m.read(b);
        if (std::memcmp(&x, &y, sizeof x) != 0)
            return false;
    }
    return true;
}

} // namespace

class TestGuiMap : public QObject {
    Q_OBJECT
private slots:
    void mapIsTheModelsMap();
    void cancelStops();
    void refusesBadRanges();
    void unitsChangeTheFieldsOnly();
    void hoverAndClickLoadThePoint();
    void exports();
    void presetFillsTheForm();
    void pictureShowsEachPointsColour();
};

void TestGuiMap::mapIsTheModelsMap()
{
    hsui::DisplayUnits units;
    hsui::MapDialog dialog(units);
    const hs::Scenario base = mapPreset("map-stick-slip", 3);
    dialog.setBaseScenario(base);
    QVERIFY(dialog.setAxis(0, {"stiction", 0.18, 0.6, false}));
    QVERIFY(dialog.setAxis(1, {"omega", 0.05, 2, true}));
    dialog.setGrid(5, 2);
    QSignalSpy added(&dialog.runner(), &hsui::MapRunner::pointsAdded);
    QCOMPARE(dialog.start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(!dialog.runner().busy(), 120000);
    QVERIFY(added.count() >= 2); // the coarse grid and at least one refinement round, handed over as they ran

    QString error;
    const std::optional<hs::MapOptions> o = dialog.options(error);
    QVERIFY2(o, qPrintable(error));
    hs::BatchOptions batch;
    batch.threads = 1;
    const hs::MapResult expected = hs::buildMap(*o, hs::scenarioEvaluator(base, *o, batch));
    const std::vector<hs::MapPoint>& got = dialog.runner().points();
    QCOMPARE(got.size(), expected.points.size());
    bool boundary = false;
    for (std::size_t k = 0; k < got.size(); ++k) {
        const hs::MapPoint &a = got[k], &b = expected.points[k];
        QCOMPARE(a.i, b.i);
        QCOMPARE(a.j, b.j);
        QCOMPARE(a.level, b.level);
        QCOMPARE(a.x, b.x);
        QCOMPARE(a.y, b.y);
        QCOMPARE(a.value.regime, b.value.regime);
        QVERIFY(sameMetrics(a.value.metrics, b.value.metrics));
        boundary = boundary || a.value.regime != got.front().value.regime;
    }
    QVERIFY(boundary); // both classes are on this map, so the refinement had something to follow
    QVERIFY(expected.runsPerLevel.size() > 1 && expected.runsPerLevel[1] > 0);
    QVERIFY(dialog.message().startsWith(QStringLiteral("Done: ")));
}

void TestGuiMap::cancelStops()
{
    hsui::DisplayUnits units;
    hsui::MapDialog dialog(units);
    dialog.setBaseScenario(mapPreset("map-stick-slip", 20));
    QVERIFY(dialog.setAxis(0, {"stiction", 0.18, 0.6, false}));
    QVERIFY(dialog.setAxis(1, {"omega", 0.05, 2, true}));
    dialog.setGrid(33, 4);
    QSignalSpy added(&dialog.runner(), &hsui::MapRunner::pointsAdded);
    QCOMPARE(dialog.start(), QString());
    QVERIFY(dialog.runner().busy());
    QCOMPARE(dialog.start(), QStringLiteral("A map is running: cancel it first"));
    QTRY_VERIFY_WITH_TIMEOUT(added.count() >= 1, 120000);
    dialog.cancel();
    QTRY_VERIFY_WITH_TIMEOUT(!dialog.runner().busy(), 120000);
    QVERIFY(dialog.runner().result().cancelled);
    // The points that had not run when Cancel came are there as cancelled (class none), and no
    // refinement round started after it.
    std::size_t ran = 0, cancelled = 0;
    for (const hs::MapPoint& p : dialog.runner().points()) {
        ran += p.value.status == hs::RunStatus::Ok ? 1 : 0;
        cancelled += p.value.status == hs::RunStatus::Cancelled ? 1 : 0;
        QVERIFY(p.value.status != hs::RunStatus::Cancelled || p.value.regime == hs::Regime::None);
    }
    QVERIFY(cancelled > 0);
    QVERIFY(ran < std::size_t(33 * 33));
    QVERIFY(dialog.message().startsWith(QStringLiteral("Cancelled: ")));
}

void TestGuiMap::refusesBadRanges()
{
    hsui::DisplayUnits units;
    hsui::MapDialog dialog(units);
    dialog.setBaseScenario(mapPreset("map-stick-slip", 3));
    QVERIFY(dialog.setAxis(1, {"omega", 0.05, 2, true}));
    // From above to: the CLI's message for the same axis.
    QVERIFY(dialog.setAxis(0, {"stiction", 0.5, 0.2, false}));
    hs::MapAxis axis;
    const std::string cli = hs::parseMapAxis("stiction=0.5:0.2", axis);
    QVERIFY(!cli.empty());
    const QString message = dialog.start();
    QVERIFY2(message.contains(QString::fromStdString(cli)), qPrintable(message));
    QVERIFY(message.startsWith(QStringLiteral("The x axis stiction=0.5:0.2: ")));
    QVERIFY(!dialog.runner().busy());
    // A log axis through zero.
    QVERIFY(dialog.setAxis(0, {"stiction", 0.0, 0.5, true}));
    QVERIFY(dialog.start().startsWith(QStringLiteral("The x axis stiction=0:0.5:log: ")));
    // Not a number.
    QVERIFY(dialog.setAxis(0, {"stiction", 0.2, 0.5, false}));
    dialog.findChildren<QLineEdit*>().at(0)->setText(QStringLiteral("abc"));
    QVERIFY(dialog.start().contains(QStringLiteral("must be numbers")));
}

void TestGuiMap::unitsChangeTheFieldsOnly()
{
    hsui::DisplayUnits units;
    hsui::MapDialog dialog(units);
    dialog.setBaseScenario(mapPreset("map-stick-slip", 3));
    QVERIFY(dialog.setAxis(0, {"stiction", 0.18, 0.6, false}));
    QString error;
    const hs::MapOptions before = *dialog.options(error);
    QLineEdit* lo = dialog.findChildren<QLineEdit*>().at(0);
    QCOMPARE(lo->text(), QStringLiteral("0.18"));
    units.setPhysical(true);
    // f_s in newtons: P_s A_p times the nondimensional value (70 bar on 10 cm^2: 7000 N).
    QCOMPARE(lo->text().toDouble(), 0.18 * units.scales().force);
    const hs::MapOptions after = *dialog.options(error);
    QVERIFY(std::abs(after.x.lo - before.x.lo) <= 1e-9 * before.x.lo);
    QVERIFY(std::abs(after.x.hi - before.x.hi) <= 1e-9 * before.x.hi);
    QVERIFY(dialog.commandLine().contains(QStringLiteral("--x stiction=0.18:0.6")));
}

void TestGuiMap::hoverAndClickLoadThePoint()
{
    hsui::MainWindow w(hstest::testOptions(false));
    QVERIFY(w.loadPreset(QStringLiteral("map-stick-slip")));
    hsui::MapDialog& dialog = w.mapDialog();
    hs::Scenario base = w.controller().studyScenario();
    dialog.setBaseScenario(base);
    QVERIFY(dialog.setAxis(0, {"stiction", 0.18, 0.6, false}));
    QVERIFY(dialog.setAxis(1, {"omega", 0.05, 2, true}));
    dialog.setGrid(3, 0);
    dialog.resize(1100, 640);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    QCOMPARE(dialog.start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(!dialog.runner().busy(), 120000);
    QCOMPARE(dialog.runner().points().size(), std::size_t(9));

    // The centre point (i = j = 1 on a 3 x 3 grid): hover rings it, a click loads it.
    hsui::MapView& view = dialog.view();
    std::size_t centre = 0;
    for (std::size_t k = 0; k < dialog.runner().points().size(); ++k)
        if (dialog.runner().points()[k].i == 1 && dialog.runner().points()[k].j == 1)
            centre = k;
    const QPoint at = view.positionOf(centre).toPoint();
    QCOMPARE(view.pointAt(at), std::optional<std::size_t>(centre));
    QTest::mouseMove(&view, at);
    QTRY_COMPARE(view.highlighted(), std::optional<std::size_t>(centre));
    QSignalSpy chosen(&dialog, &hsui::MapDialog::pointChosen);
    const int steps = w.undoStack().count();
    QTest::mouseClick(&view, Qt::LeftButton, {}, at);
    QCOMPARE(chosen.count(), 1);
    const hs::MapPoint& p = dialog.runner().points()[centre];
    const hs::BatchCase c = hs::mapCase(base, dialog.runner().options(), p.x, p.y);
    QVERIFY(c.error.empty());
    QCOMPARE(w.controller().parameters().stiction, c.scenario.parameters.stiction);
    QCOMPARE(w.controller().parameters().omega, c.scenario.parameters.omega);
    QVERIFY(w.controller().parameters() == c.scenario.parameters);
    QCOMPARE(w.undoStack().count(), steps + 1);
    QVERIFY(w.controller().isRunning());
    w.undoStack().undo();
    QCOMPARE(w.controller().parameters().stiction, base.parameters.stiction);
    QCOMPARE(w.controller().parameters().omega, base.parameters.omega);
    // Outside the plot area: no point.
    QCOMPARE(view.pointAt(QPointF(2, 2)), std::nullopt);
}

void TestGuiMap::exports()
{
    hsui::DisplayUnits units;
    hsui::MapDialog dialog(units);
    QTemporaryDir dir;
    QCOMPARE(dialog.exportTo(dir.filePath("early.png")), QStringLiteral("Nothing to export yet: run a map first"));
    QVERIFY(!QFile::exists(dir.filePath("early.png")));
    // The hunting preset with its step and feedback: the sliding line does not cross this map,
    // which draws the classes of a step.
    const hs::Scenario base = mapPreset("map-hunting", 0, 60);
    dialog.setBaseScenario(base);
    QVERIFY(dialog.setAxis(0, {"feedback_gain", 0.05, 1.2, false}));
    QVERIFY(dialog.setAxis(1, {"stiction", 0.18, 0.6, false}));
    dialog.setGrid(3, 1);
    QCOMPARE(dialog.start(), QString());
    QTRY_VERIFY_WITH_TIMEOUT(!dialog.runner().busy(), 120000);

    QCOMPARE(dialog.exportTo(dir.filePath("map.png")), QString());
    const QImage png(dir.filePath("map.png"));
    QCOMPARE(png.size(), QSize(1200, 900));
    QCOMPARE(dialog.exportTo(dir.filePath("map.svg")), QString());
    QFile svg(dir.filePath("map.svg"));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QByteArray svgText = svg.readAll();
    QVERIFY(svgText.contains("<svg"));
    QVERIFY(svgText.contains("</svg>"));
    QCOMPARE(dialog.exportTo(dir.filePath("map.csv")), QString());
    QFile csv(dir.filePath("map.csv"));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QCOMPARE(csv.readAll().toStdString(), hs::mapCsv(dialog.runner().options(), dialog.runner().points()));

    QVERIFY(dialog.exportTo(dir.filePath("map.txt")).contains(QStringLiteral("ending in .png, .svg or .csv")));
    QVERIFY(!QFile::exists(dir.filePath("map.txt")));
    const QString missing = dir.filePath("no/such/dir/map.png");
    QVERIFY(!dialog.exportTo(missing).isEmpty());
    QVERIFY(!QFile::exists(missing));
}

void TestGuiMap::presetFillsTheForm()
{
    // Each map preset's description names its CLI command; the dialog reads the same axes.
    for (const char* name : {"map-stick-slip", "map-hunting"}) {
        const hs::Scenario base = mapPreset(name);
        const std::optional<hs::MapOptions> o = hs::mapOptionsInText(base.description);
        QVERIFY2(o, name);
        hsui::DisplayUnits units;
        hsui::MapDialog dialog(units);
        dialog.setBaseScenario(base);
        QString error;
        const std::optional<hs::MapOptions> form = dialog.options(error);
        QVERIFY2(form, qPrintable(error));
        QCOMPARE(form->x.key, o->x.key);
        QCOMPARE(form->y.key, o->y.key);
        QCOMPARE(form->x.lo, o->x.lo);
        QCOMPARE(form->y.hi, o->y.hi);
        QCOMPARE(form->y.log, o->y.log);
        QCOMPARE(form->n, o->n);
        QCOMPARE(form->levels, o->levels);
    }
    // The same scenario again (the parameters changed) keeps the user's form; another one fills it.
    {
        hsui::DisplayUnits units;
        hsui::MapDialog dialog(units);
        hs::Scenario base = mapPreset("map-stick-slip");
        dialog.setBaseScenario(base);
        QVERIFY(dialog.setAxis(0, {"viscous", 0.0, 0.5, false}));
        base.parameters.mass = 1.0;
        dialog.setBaseScenario(base);
        QString error;
        QCOMPARE(dialog.options(error)->x.key, std::string("viscous"));
        QCOMPARE(dialog.baseScenario().parameters.mass, 1.0);
        dialog.setBaseScenario(mapPreset("map-hunting"));
        QCOMPARE(dialog.options(error)->x.key, std::string("feedback_gain"));
    }
    // A scenario without a command: the sine's default axes.
    QVERIFY(!hs::mapOptionsInText("no command here"));
    QVERIFY(!hs::mapOptionsInText("hydroservo-cli map --x stiction=0.5:0.2 --y omega=0.1:1"));
}

void TestGuiMap::pictureShowsEachPointsColour()
{
    // A synthetic 3 x 3 map, a class per column: every cell shows its point's class colour (a
    // refined map's leaves at their size: the nearest point's), by a metric its place on the ramp,
    // and an overlay line is drawn dark over the cells.
    hsui::MapFigure f;
    QVERIFY(hs::parseMapAxis("stiction=0.2:0.6", f.options.x).empty());
    QVERIFY(hs::parseMapAxis("omega=0.1:10:log", f.options.y).empty());
    f.options.n = 3;
    const hs::Regime classes[3] = {hs::Regime::NoStick, hs::Regime::StickSlip, hs::Regime::Cavitating};
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            hs::MapPoint p;
            p.i = i, p.j = j;
            p.x = hs::axisValue(f.options.x, i / 2.0);
            p.y = hs::axisValue(f.options.y, j / 2.0);
            p.value.regime = classes[i];
            p.value.metrics.stuckFraction = j / 2.0;
            f.points.push_back(p);
        }
    const QSize size(900, 700);
    const hsui::MapLayout layout = hsui::layoutMap(f, size);
    QVERIFY(layout.area.width() > 400 && layout.area.height() > 400);
    const auto colourAt = [&](const QImage& image, double fx, double fy) {
        return image.pixelColor(layout.at(fx, fy).toPoint());
    };
    const QImage byClass = hsui::renderMap(f, size);
    for (int i = 0; i < 3; ++i)
        for (double fy : {0.1, 0.5, 0.9}) {
            // A little off the point itself, inside its cell (the nearest-point fill).
            const double fx = std::clamp(i / 2.0 + 0.1, 0.05, 0.95);
            QCOMPARE(colourAt(byClass, fx, fy), hsui::regimeColor(classes[i]));
        }
    f.metric = "stuck_fraction";
    const QImage byMetric = hsui::renderMap(f, size);
    QCOMPARE(colourAt(byMetric, 0.5, 0.02), hsui::metricColor(0));
    QCOMPARE(colourAt(byMetric, 0.5, 0.98), hsui::metricColor(1));
    QCOMPARE(colourAt(byMetric, 0.5, 0.5), hsui::metricColor(0.5));
    // A horizontal line at omega = 1 (the middle of the log axis).
    f.metric.clear();
    f.overlays.push_back({"sliding", "a line", {{{0.2, 1.0}, {0.6, 1.0}}}, {}});
    const QImage withLine = hsui::renderMap(f, size);
    // The darkest pixel within 3 pixels of the line's centre (it is antialiased).
    const QPoint centre = layout.at(0.15, 0.5).toPoint();
    int darkest = 255;
    for (int dy = -3; dy <= 3; ++dy)
        darkest = std::min(darkest, withLine.pixelColor(centre + QPoint(0, dy)).lightness());
    QVERIFY2(darkest < 40, qPrintable(QString::number(darkest)));
    QCOMPARE(colourAt(withLine, 0.15, 0.6), hsui::regimeColor(classes[0]));
}

QTEST_MAIN(TestGuiMap)
#include "tst_gui_map.moc"
