// The friction views' XY plots on slides (issue 10, section 3: "any of v, y, p1, p2, the friction
// views, the animated servo"), read back from the rendered pixels against what the physics says
// they must show, not against the renderer's own numbers:
// - F_f against v under Coulomb friction with f_s > f_c: the stick band is a vertical line at v = 0
//   reaching +-f_s, the sliding branches are flat at +-f_c (docs/model.md section 3), and every slipping
//   sample of the run lies on them;
// - the phase portrait: a stuck piston has v = 0, so every stick ring sits on the v = 0 line, at
//   the displacement where it stuck;
// - an animation frame's point is at its instant's (v, F_f);
// - the views parse, name themselves, lay out under the time panels and refuse nothing valid.
#include "animation.hpp"
#include "figurestyle.hpp"
#include "image_support.hpp"
#include "simulator.hpp"
#include "slide.hpp"
#include "xyfigure.hpp"

#include <QGuiApplication>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

// Stick-slip with a stiction peak: f_c = 0.12 slides, f_s = 0.3 holds.
hs::Parameters peakedFriction()
{
    hs::Parameters p;
    p.coulomb = 0.12;
    p.stiction = 0.3;
    return p;
}

std::vector<hs::Sample> runOf(const hs::Parameters& p, double duration)
{
    hs::Simulator sim(p);
    std::vector<hs::Sample> samples;
    const hs::AdvanceResult r = sim.runTo(duration, samples);
    return r.status == hs::AdvanceStatus::Ok ? samples : std::vector<hs::Sample>{};
}

hsui::Slide slideOf(const std::vector<hs::Sample>& run, const hs::Parameters& p, const QString& views)
{
    std::string error;
    const std::optional<hsui::SlideViews> chosen = hsui::parseViews(views, error);
    if (!chosen)
        qFatal("%s", error.c_str());
    hsui::Slide slide;
    slide.title = QStringLiteral("Stick-slip with a stiction peak");
    slide.caption = QStringLiteral("f_c = 0.12, f_s = 0.3");
    slide.parameters = p;
    hsui::setViews(slide, *chosen);
    slide.figure.curves.push_back({QString(), run});
    slide.figure.window = hsui::TimeWindow{run.back().t - 60, run.back().t};
    slide.servoRun = run;
    slide.servoTime = run.back().t;
    return slide;
}

// Dark pixels (the characteristic's colour) within `radius` of p.
int darkNear(const QImage& image, QPointF p, int radius = 2)
{
    const QRect r(static_cast<int>(std::lround(p.x())) - radius, static_cast<int>(std::lround(p.y())) - radius,
                  2 * radius + 1, 2 * radius + 1);
    return hstest::countNear(image, r, QColor(30, 30, 34), 90);
}

} // namespace

class TestSlidesXY : public QObject {
    Q_OBJECT
private slots:
    void viewsParseAndLayOut();
    void mapSpansTheAxes();
    void frictionLawShowsCoulombAndTheStickBand();
    void phasePortraitRingsSitAtRest();
    void animationFramePointIsTheInstant();
};

void TestSlidesXY::viewsParseAndLayOut()
{
    std::string error;
    const std::optional<hsui::SlideViews> views = hsui::parseViews(QStringLiteral("phase,v,fv"), error);
    QVERIFY2(views, error.c_str());
    QCOMPARE(views->xy, (std::vector<std::string>{"fv", "phase"})); // the canonical order
    QCOMPARE(views->panels, (std::vector<std::string>{"v"}));
    QCOMPARE(hsui::viewsText(*views), QStringLiteral("v,fv,phase"));
    QVERIFY(!hsui::parseViews(QStringLiteral("fv,torque"), error));
    QVERIFY2(QString::fromStdString(error).contains(QStringLiteral("servo, v, y, p1, p2, friction, fv, phase")),
             error.c_str());

    const hs::Parameters p = peakedFriction();
    const std::vector<hs::Sample> run = runOf(p, 120);
    QVERIFY(!run.empty());
    for (const QSize size : {QSize(1280, 720), QSize(1600, 1000), QSize(480, 320)}) {
        // With the servo and a time panel: the XY row under the panel, right of the servo, inside.
        const hsui::Slide slide = slideOf(run, p, QStringLiteral("servo,v,fv,phase"));
        const hsui::SlideLayout L = hsui::layoutSlide(slide, size);
        QCOMPARE(L.xy.size(), std::size_t(2));
        QCOMPARE(L.figure.panels.size(), std::size_t(1));
        const QRectF page(QPointF(0, 0), QSizeF(size));
        for (const hsui::XYLayout& xy : L.xy) {
            QVERIFY(page.contains(xy.frame));
            QVERIFY(xy.frame.contains(xy.area));
            QVERIFY(xy.area.width() > 20 && xy.area.height() > 20);
            QVERIFY(xy.frame.left() >= L.servo.right());
            QVERIFY(xy.frame.top() > L.figure.panels.back().bottom());
            QVERIFY(xy.frame.bottom() <= L.caption.top());
        }
        QVERIFY(L.xy[0].frame.right() <= L.xy[1].frame.left());
        // Alone, the XY plots take the body.
        const hsui::SlideLayout alone = hsui::layoutSlide(slideOf(run, p, QStringLiteral("fv")), size);
        QCOMPARE(alone.xy.size(), std::size_t(1));
        QVERIFY(alone.figure.panels.empty());
        QVERIFY(alone.xy[0].frame.height() > 0.6 * (alone.caption.top() - alone.title.bottom()));
    }
}

void TestSlidesXY::mapSpansTheAxes()
{
    hsui::XYLayout L;
    L.area = QRectF(100, 50, 400, 300);
    L.x0 = -2;
    L.x1 = 6;
    L.y0 = -1;
    L.y1 = 0.5;
    QCOMPARE(L.map(-2, -1), QPointF(100, 350));
    QCOMPARE(L.map(6, 0.5), QPointF(500, 50));
    QCOMPARE(L.map(2, -0.25), QPointF(300, 200));
}

void TestSlidesXY::frictionLawShowsCoulombAndTheStickBand()
{
    const hs::Parameters p = peakedFriction();
    const std::vector<hs::Sample> run = runOf(p, 200);
    QVERIFY(!run.empty());
    hsui::Slide slide = slideOf(run, p, QStringLiteral("fv"));
    const QSize size(1200, 900);
    const QImage image = hsui::renderSlide(slide, size);
    const hsui::XYLayout L = hsui::layoutSlide(slide, size).xy.at(0);
    // The axes hold the stick band: +-f_s inside the value range.
    QVERIFY(L.y0 < -p.stiction && L.y1 > p.stiction);
    // The stick band: dark along v = 0 from -f_s to +f_s, and not beyond f_s (1.15 f_s is clear).
    int band = 0;
    for (int k = -9; k <= 9; ++k)
        band += darkNear(image, L.map(0, p.stiction * k / 10.0), 1) > 0;
    QCOMPARE(band, 19);
    QCOMPARE(darkNear(image, L.map(0, 1.15 * p.stiction), 1), 0);
    QCOMPARE(darkNear(image, L.map(0, -1.15 * p.stiction), 1), 0);
    // The sliding branches: flat at +f_c for v > 0 and -f_c for v < 0, nowhere at +-f_s away from 0.
    const double vRight = 0.8 * L.x1, vLeft = 0.8 * L.x0;
    for (double u : {0.25, 0.5, 0.75}) {
        QVERIFY2(darkNear(image, L.map(u * vRight, p.coulomb)) > 0,
                 qPrintable(QStringLiteral("no +f_c branch at v = %1").arg(u * vRight)));
        QVERIFY2(darkNear(image, L.map(u * vLeft, -p.coulomb)) > 0,
                 qPrintable(QStringLiteral("no -f_c branch at v = %1").arg(u * vLeft)));
        QCOMPARE(darkNear(image, L.map(u * vRight, p.stiction)), 0);
    }
    // The run's slipping samples: F_f = +-f_c exactly (Coulomb), drawn in the friction colour.
    int checked = 0;
    for (std::size_t i = 0; i < run.size(); i += 7) {
        const hs::Sample& s = run[i];
        if (s.t < slide.figure.window->t0 || s.stuck() || s.atStop())
            continue;
        QCOMPARE(std::abs(s.friction), p.coulomb);
        const QPointF q = L.map(s.v, s.friction);
        const QRect around(static_cast<int>(q.x()) - 3, static_cast<int>(q.y()) - 3, 7, 7);
        if (hstest::countNear(image, around, hsui::style::frictionColor) + darkNear(image, q, 3) == 0)
            QFAIL(qPrintable(QStringLiteral("nothing drawn at the slipping sample t = %1, v = %2").arg(s.t).arg(s.v)));
        ++checked;
    }
    QVERIFY(checked > 20);
}

void TestSlidesXY::phasePortraitRingsSitAtRest()
{
    const hs::Parameters p = peakedFriction();
    const std::vector<hs::Sample> run = runOf(p, 200);
    hsui::Slide slide = slideOf(run, p, QStringLiteral("phase"));
    const QSize size(1200, 900);
    const QImage image = hsui::renderSlide(slide, size);
    const hsui::XYLayout L = hsui::layoutSlide(slide, size).xy.at(0);
    const QColor ring(40, 80, 220);
    int rings = 0;
    for (std::size_t i = 1; i < run.size(); ++i) {
        const hs::Sample& s = run[i];
        if (s.t < slide.figure.window->t0 || !s.stuck() || run[i - 1].stuck())
            continue;
        QCOMPARE(s.v, 0.0); // at rest: the ring is on the v = 0 line
        const QPointF q = L.map(s.y, 0.0);
        const int r = static_cast<int>(std::ceil(4.5 * L.scale)) + 2;
        QVERIFY2(hstest::countNear(
                     image, QRect(static_cast<int>(q.x()) - r, static_cast<int>(q.y()) - r, 2 * r + 1, 2 * r + 1), ring,
                     40) > 4,
                 qPrintable(QStringLiteral("no stick ring at y = %1 (t = %2)").arg(s.y).arg(s.t)));
        ++rings;
    }
    QVERIFY2(rings >= 4, "the run should stick several times in its last 60 T_c");
    // Nothing of the ring colour far from v = 0: the rows at 0.6 of the largest speed, which the
    // trajectory crosses (in its own colour) and no stuck piston reaches.
    const int row = static_cast<int>(L.map(0, 0.6 * L.y1).y());
    QCOMPARE(hstest::countNear(image, QRect(L.area.toRect().left(), row - 3, L.area.toRect().width(), 7), ring, 20), 0);
}

void TestSlidesXY::animationFramePointIsTheInstant()
{
    const hs::Parameters p = peakedFriction();
    const std::vector<hs::Sample> run = runOf(p, 120);
    hsui::Slide slide = slideOf(run, p, QStringLiteral("fv,phase"));
    slide.cursor = true;
    const QSize size(1280, 720);
    const hsui::SlideLayout L = hsui::layoutSlide(slide, size);
    const QColor red(220, 30, 30);
    for (const double t : {run.back().t - 50, run.back().t - 31.7, run.back().t - 5}) {
        const QImage frame = hsui::renderPainting(size, [&](QPainter& painter) {
            hsui::paintSlideStatic(painter, slide, L, size);
            hsui::paintSlideInstant(painter, slide, L, t);
        });
        const hs::Sample s = hsui::sampleAt(slide.servoRun, t);
        for (const hsui::XYLayout& xy : L.xy) {
            const QPointF q =
                xy.map(hsui::xyOf(xy.key, s, slide.figure.units).x(), hsui::xyOf(xy.key, s, slide.figure.units).y());
            const QRect centre(static_cast<int>(q.x()) - 2, static_cast<int>(q.y()) - 2, 5, 5);
            QVERIFY2(hstest::countNear(frame, centre, red, 40) >= 9,
                     qPrintable(QStringLiteral("%1 at t = %2").arg(QString::fromStdString(xy.key)).arg(t)));
            // And only there: no red point elsewhere in the panel.
            QVERIFY(hstest::countNear(frame, xy.area.toRect(), red, 40) < 200);
        }
    }
    // Its coordinates are the sample's own: (v, F_f) and (y, v).
    const hs::Sample s = run[run.size() / 2];
    QCOMPARE(hsui::xyOf("fv", s, {}), QPointF(s.v, s.friction));
    QCOMPARE(hsui::xyOf("phase", s, {}), QPointF(s.y, s.v));
}

QTEST_MAIN(TestSlidesXY)
#include "tst_slides_xy.moc"
