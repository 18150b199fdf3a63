// The headless figure renderer (render/): an image of the requested size; the stuck shading
// drawn exactly where the samples are stuck (pixel colours at a stuck time against a slipping
// time, in every panel); family lanes in the members' colours; PNG and SVG encodings; atomic save
// refusing an unwritable path.
#include "decimate.hpp"
#include "figurerenderer.hpp"
#include "figurestyle.hpp"
#include "run.hpp"
#include "simulator.hpp"

#include <QBuffer>
#include <QGuiApplication>
#include <QImageReader>
#include <QTemporaryDir>
#include <QTest>

#include <vector>

namespace {

// The default regime (stick-slip under a slow sine) for `cycles` periods.
std::vector<hs::Sample> stickSlipRun(double cycles, double mass = 0.5)
{
    hs::Parameters p;
    p.mass = mass;
    hs::Simulator sim(p);
    std::vector<hs::Sample> samples;
    const hs::AdvanceResult r = sim.runTo(cycles * 2 * 3.14159265358979 / p.omega, samples);
    return r.status == hs::AdvanceStatus::Ok ? samples : std::vector<hs::Sample>{};
}

// The middle of the longest stuck run and of the longest slipping run (times).
std::pair<double, double> stuckAndSlipTimes(const std::vector<hs::Sample>& s)
{
    std::size_t bestStuck = 0, bestSlip = 0;
    double stuckMid = 0, slipMid = 0;
    for (std::size_t i = 0; i < s.size();) {
        std::size_t j = i;
        while (j < s.size() && s[j].stuck() == s[i].stuck())
            ++j;
        const std::size_t length = j - i;
        const double mid = 0.5 * (s[i].t + s[j - 1].t);
        if (s[i].stuck() && length > bestStuck) {
            bestStuck = length;
            stuckMid = mid;
        } else if (!s[i].stuck() && length > bestSlip) {
            bestSlip = length;
            slipMid = mid;
        }
        i = j;
    }
    return {stuckMid, slipMid};
}

// Fraction of the pixels of column x inside rect whose colour is the stuck shading over white.
double shadedFraction(const QImage& image, int x, const QRectF& rect)
{
    const QColor& c = hsui::style::stuckColor;
    const double a = c.alphaF();
    const QColor expected(qRound(255 * (1 - a) + c.red() * a), qRound(255 * (1 - a) + c.green() * a),
                          qRound(255 * (1 - a) + c.blue() * a));
    int hits = 0, total = 0;
    for (int y = static_cast<int>(rect.top()) + 2; y < static_cast<int>(rect.bottom()) - 2; ++y) {
        const QColor p = image.pixelColor(x, y);
        ++total;
        if (std::abs(p.red() - expected.red()) <= 3 && std::abs(p.green() - expected.green()) <= 3 &&
            std::abs(p.blue() - expected.blue()) <= 3)
            ++hits;
    }
    return total > 0 ? static_cast<double>(hits) / total : 0.0;
}

} // namespace

class TestRender : public QObject {
    Q_OBJECT
private slots:
    void imageSize_data();
    void imageSize();
    void stuckShadingWhereStuck();
    void runsSnapToEdges();
    void stuckShadingFromTheEvents();
    void familyLanes();
    void windowAndLiveRun();
    void encodings();
    void saveRefusesUnwritable();
};

void TestRender::imageSize_data()
{
    QTest::addColumn<QSize>("size");
    QTest::newRow("1600x1000") << QSize(1600, 1000);
    QTest::newRow("800x500") << QSize(800, 500);
    QTest::newRow("tall 600x1200") << QSize(600, 1200);
}

void TestRender::imageSize()
{
    QFETCH(QSize, size);
    const std::vector<hs::Sample> samples = stickSlipRun(2);
    QVERIFY(!samples.empty());
    const hsui::Figure figure{QStringLiteral("title"), QStringLiteral("subtitle"), {{QString(), samples}}, {}, {}, {}};
    const QImage image = hsui::renderFigure(figure, size);
    QCOMPARE(image.size(), size);
    // The panels lie inside the image, top to bottom, and share the time axis.
    const hsui::FigureLayout layout = hsui::layoutFigure(figure, size);
    for (std::size_t p = 0; p < 4; ++p) {
        QVERIFY(QRectF(QPointF(0, 0), QSizeF(size)).contains(layout.panels[p]));
        QVERIFY(layout.panels[p].height() > 20);
        QCOMPARE(layout.panels[p].left(), layout.panels[0].left());
        QCOMPARE(layout.panels[p].width(), layout.panels[0].width());
        if (p > 0)
            QVERIFY(layout.panels[p].top() > layout.panels[p - 1].bottom());
    }
    QCOMPARE(layout.t0, samples.front().t);
    QCOMPARE(layout.t1, samples.back().t);
}

void TestRender::stuckShadingWhereStuck()
{
    const std::vector<hs::Sample> samples = stickSlipRun(3);
    QVERIFY(!samples.empty());
    const auto [stuckTime, slipTime] = stuckAndSlipTimes(samples);
    QVERIFY(stuckTime > 0 && slipTime > 0);
    const hsui::Figure figure{QStringLiteral("stick-slip"), QString(), {{QString(), samples}}, {}, {}, {}};
    const QSize size(1600, 1000);
    const QImage image = hsui::renderFigure(figure, size);
    const hsui::FigureLayout layout = hsui::layoutFigure(figure, size);

    // In every panel the column at a stuck time is mostly shading, the one at a slipping time not.
    const int xStuck = qRound(layout.xAt(stuckTime));
    const int xSlip = qRound(layout.xAt(slipTime));
    QVERIFY(std::abs(xStuck - xSlip) > 5);
    for (const QRectF& panel : layout.panels) {
        QVERIFY2(shadedFraction(image, xStuck, panel) > 0.7, qPrintable(QString::number(stuckTime)));
        QCOMPARE(shadedFraction(image, xSlip, panel), 0.0);
    }
}

void TestRender::runsSnapToEdges()
{
    // Samples every 1.0; stuck from the event at 2.3 to the one at 5.6 (samples 3..5), from 7.2 to
    // the window's end (samples 8..9), and stuck from the start with no event (samples 0..0).
    const hsui::FlagEdges edges{{-4.0, 2.3, 7.2}, {-3.0, 0.4, 5.6}};
    hsui::Shading runs{{{0, 0}, {3, 5}, {8, 9}}, {1, 1, 1}, true};
    hsui::snapRuns(runs, edges, 0.0, 9.5);
    QCOMPARE(runs.intervals[0].from, 0.0); // the on edge at -4 was followed by an off edge at -3
    QCOMPARE(runs.intervals[0].to, 0.4);
    QCOMPARE(runs.intervals[1].from, 2.3);
    QCOMPARE(runs.intervals[1].to, 5.6);
    QCOMPARE(runs.intervals[2].from, 7.2);
    QCOMPARE(runs.intervals[2].to, 9.0); // still stuck: no off edge
    // Clipped to the window; a density shading is left alone.
    hsui::Shading clipped{{{3, 5}}, {1}, true};
    hsui::snapRuns(clipped, edges, 2.5, 5.2);
    QCOMPARE(clipped.intervals[0].from, 2.5);
    QCOMPARE(clipped.intervals[0].to, 5.2);
    hsui::Shading density{{{3, 4}}, {0.5f}, false};
    hsui::snapRuns(density, edges, 0.0, 10.0);
    QCOMPARE(density.intervals[0].from, 3.0);
    QCOMPARE(density.intervals[0].to, 4.0);
}

void TestRender::stuckShadingFromTheEvents()
{
    // A coarse output step (0.5 T_c): the first stuck sample comes up to 0.5 after the stick.
    hs::Scenario scenario;
    scenario.parameters.mass = 0.5;
    scenario.duration = 2 * 2 * 3.14159265358979 / scenario.parameters.omega;
    scenario.outputStep = 0.5;
    const hs::RunOutcome run = hs::runScenario(scenario);
    QVERIFY(run.ok());
    // The stick whose first stuck sample lies furthest after it, and the breakaway furthest
    // after the last stuck sample.
    double stickT = 0, stickGap = 0, breakT = 0, breakGap = 0;
    for (const hs::Event& e : run.events) {
        const auto after = std::lower_bound(run.samples.begin(), run.samples.end(), e.t,
                                            [](const hs::Sample& s, double t) { return s.t < t; });
        if (after == run.samples.begin() || after == run.samples.end())
            continue;
        if (e.to == hs::Motion::Stuck && after->t - e.t > stickGap && after->stuck())
            stickGap = after->t - e.t, stickT = e.t;
        if (e.from == hs::Motion::Stuck && e.t - (after - 1)->t > breakGap && (after - 1)->stuck())
            breakGap = e.t - (after - 1)->t, breakT = e.t;
    }
    QVERIFY2(stickGap > 0.3 && breakGap > 0.3, qPrintable(QStringLiteral("%1 %2").arg(stickGap).arg(breakGap)));
    const QSize size(1600, 1000);
    hsui::Figure figure{QStringLiteral("exact"), QString(), {{QString(), run.samples, run.events}}, {}, {}, {}};
    figure.window = hsui::TimeWindow{run.samples.front().t, run.samples.back().t};
    const QImage exact = hsui::renderFigure(figure, size);
    figure.curves[0].events = {};
    const QImage bySamples = hsui::renderFigure(figure, size);
    const hsui::FigureLayout layout = hsui::layoutFigure(figure, size);
    const QRectF panel = layout.panels[0];
    // Just after the stick and just before the breakaway: shaded from the events, not by samples.
    const double pixel = (layout.t1 - layout.t0) / panel.width();
    for (double t : {stickT + 0.5 * stickGap, breakT - 0.5 * breakGap}) {
        const int x = qRound(layout.xAt(t));
        QVERIFY2(shadedFraction(exact, x, panel) > 0.7, qPrintable(QString::number(t)));
        QVERIFY2(shadedFraction(bySamples, x, panel) < 0.1, qPrintable(QString::number(t)));
    }
    // Just before the stick and just after the breakaway: not shaded.
    for (double t : {stickT - 3 * pixel, breakT + 3 * pixel})
        QVERIFY2(shadedFraction(exact, qRound(layout.xAt(t)), panel) < 0.1, qPrintable(QString::number(t)));
}

void TestRender::familyLanes()
{
    // Two members: each has a lane at the top of the panels in its colour where it is stuck.
    const std::vector<hs::Sample> light = stickSlipRun(2, 0.5);
    const std::vector<hs::Sample> heavy = stickSlipRun(2, 4.0);
    const hsui::Figure figure{QStringLiteral("family"),
                              QString(),
                              {{QStringLiteral("mass = 0.5"), light}, {QStringLiteral("mass = 4"), heavy}},
                              {},
                              {},
                              {}};
    QVERIFY(figure.family());
    const QSize size(1600, 1000);
    const QImage image = hsui::renderFigure(figure, size);
    const hsui::FigureLayout layout = hsui::layoutFigure(figure, size);
    const double stuckTime = stuckAndSlipTimes(light).first;
    const QRectF panel = layout.panels[1];
    // Somewhere in the top rows of the column there is the first member's blue (blended).
    bool found = false;
    for (int y = static_cast<int>(panel.top()); y < static_cast<int>(panel.top()) + 20 && !found; ++y) {
        const QColor p = image.pixelColor(qRound(layout.xAt(stuckTime)), y);
        found = p.blue() > p.red() + 60 && p.blue() > p.green() + 20;
    }
    QVERIFY(found);
    // No full-height shading in a family.
    QCOMPARE(shadedFraction(image, qRound(layout.xAt(stuckTime)), panel), 0.0);
}

// A figure with a window shows that time range; a family's live run is drawn in the live colour
// (never a member's) and listed in the legend.
void TestRender::windowAndLiveRun()
{
    const std::vector<hs::Sample> light = stickSlipRun(4, 0.5);
    const std::vector<hs::Sample> heavy = stickSlipRun(4, 4.0);
    const std::vector<hs::Sample> live = stickSlipRun(4, 1.0);
    hsui::Figure figure{QStringLiteral("family"),
                        QString(),
                        {{QStringLiteral("M = 0.5"), light}, {QStringLiteral("M = 4"), heavy}},
                        {},
                        {},
                        {}};
    const hsui::TimeWindow window = hsui::figureWindow(hs::Parameters{}, 0.0, light.back().t, 2);
    QVERIFY(window.t0 > 0);
    figure.window = window;
    figure.live = {QStringLiteral("live run"), live};
    QVERIFY(figure.hasLive());
    const QSize size(1600, 1000);
    const hsui::FigureLayout layout = hsui::layoutFigure(figure, size);
    QCOMPARE(layout.t0, window.t0);
    QCOMPARE(layout.t1, window.t1);
    for (std::size_t k = 0; k < 2; ++k)
        QVERIFY(hsui::style::familyColor(k, 2) != hsui::style::liveOverFamilyColor);

    // Pixels of the live colour inside the displacement panel.
    const QImage image = hsui::renderFigure(figure, size);
    const QRect panel = layout.panels[1].toRect();
    const QColor c = hsui::style::liveOverFamilyColor;
    int dark = 0;
    for (int x = panel.left() + 2; x < panel.right() - 2; x += 2)
        for (int y = panel.top() + 30; y < panel.bottom() - 2; ++y) {
            const QColor p = image.pixelColor(x, y);
            dark += std::abs(p.red() - c.red()) + std::abs(p.green() - c.green()) + std::abs(p.blue() - c.blue()) < 30;
        }
    QVERIFY2(dark > 100, qPrintable(QString::number(dark)));
}

void TestRender::encodings()
{
    const std::vector<hs::Sample> samples = stickSlipRun(1);
    const hsui::Figure figure{QStringLiteral("enc"), QString(), {{QString(), samples}}, {}, {}, {}};
    const QByteArray png = hsui::encodeFigure(figure, QSize(640, 400), hsui::FigureFormat::Png);
    QVERIFY(png.startsWith("\x89PNG"));
    QBuffer buffer(const_cast<QByteArray*>(&png));
    QImageReader reader(&buffer, "PNG");
    QCOMPARE(reader.size(), QSize(640, 400));
    const QByteArray svg = hsui::encodeFigure(figure, QSize(640, 400), hsui::FigureFormat::Svg);
    QVERIFY(svg.contains("<svg"));
    QVERIFY(svg.contains("enc"));
}

void TestRender::saveRefusesUnwritable()
{
    QTemporaryDir dir;
    const std::vector<hs::Sample> samples = stickSlipRun(1);
    const hsui::Figure figure{QStringLiteral("save"), QString(), {{QString(), samples}}, {}, {}, {}};
    const QString good = dir.filePath(QStringLiteral("a.png"));
    QCOMPARE(hsui::saveFigure(figure, QSize(400, 300), hsui::FigureFormat::Png, good), std::string());
    QCOMPARE(QImage(good).size(), QSize(400, 300));
    const QString bad = dir.filePath(QStringLiteral("missing/dir/a.png"));
    const std::string error = hsui::saveFigure(figure, QSize(400, 300), hsui::FigureFormat::Png, bad);
    QVERIFY(!error.empty());
    QVERIFY(error.find("missing/dir/a.png") != std::string::npos);
}

QTEST_MAIN(TestRender)
#include "tst_render.moc"
