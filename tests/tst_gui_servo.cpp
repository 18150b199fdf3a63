// The animated servo rendered offscreen: at a stuck instant the lock is drawn (its colour found at
// the lock's mapped place) and the friction arrow balances the driving force; at a slipping
// instant there is no lock and the arrows point as the state says (friction against the motion,
// velocity along it, flows by their signs); the chambers are painted in their pressure colours at
// their mapped places; PNG and SVG exports; the dock in the main window shows the newest sample;
// the paint time per frame. Set HS_SERVO_PNG_DIR to keep the pictures.
#include "gui_support.hpp"
#include "io/exporter.hpp"
#include "mainwindow.hpp"
#include "servo/servoview.hpp"
#include "simulator.hpp"
#include "sim/simcontroller.hpp"
#include "timing_support.hpp"
#include "units/displayunits.hpp"

#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QPainter>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using namespace hsui::servo;

namespace {

// A stuck instant of the default regime: F_d = 0.15 below f_s = 0.18, the spool open (z = 0.3)
// so that supply flows into chamber 1 and chamber 2 drains: Q1, Q4 > 0, Q2 = Q3 = 0.
hs::Sample stuckSample()
{
    hs::Sample s;
    s.t = 12.5;
    s.spool = 0.3;
    s.y = -4.0;
    s.v = 0.0;
    s.p1 = 0.6;
    s.p2 = 0.45;
    s.motion = hs::Motion::Stuck;
    s.drivingForce = 0.15;
    s.friction = 0.15;
    return s;
}

// Slipping backward: v < 0, friction -f_c, the spool reversed (z = -0.5): Q2, Q3 > 0.
hs::Sample slippingSample()
{
    hs::Sample s;
    s.t = 30.0;
    s.spool = -0.5;
    s.y = 3.0;
    s.v = -0.45;
    s.p1 = 0.3;
    s.p2 = 0.7;
    s.motion = hs::Motion::SlipBackward;
    s.drivingForce = -0.4;
    s.friction = -0.18;
    return s;
}

QImage render(hsui::ServoView& view)
{
    QImage image(view.size(), QImage::Format_ARGB32);
    image.fill(Qt::white);
    QPainter painter(&image);
    view.paintInto(painter, QRectF(QPointF(0, 0), QSizeF(view.size())));
    painter.end();
    return image;
}

void keep(const QImage& image, const QString& name)
{
    const QString dir = qEnvironmentVariable("HS_SERVO_PNG_DIR");
    if (!dir.isEmpty())
        image.save(dir + QLatin1Char('/') + name);
}

// Pixels of a colour (within a tolerance) in a rectangle of canvas coordinates.
int countColour(const QImage& image, const QTransform& toWidget, const QRectF& canvasRect, const QColor& colour,
                int tolerance = 12)
{
    const QRect r = toWidget.mapRect(canvasRect).toAlignedRect().intersected(image.rect());
    int n = 0;
    for (int y = r.top(); y <= r.bottom(); ++y)
        for (int x = r.left(); x <= r.right(); ++x) {
            const QColor c = image.pixelColor(x, y);
            if (std::abs(c.red() - colour.red()) <= tolerance && std::abs(c.green() - colour.green()) <= tolerance &&
                std::abs(c.blue() - colour.blue()) <= tolerance)
                ++n;
        }
    return n;
}

const SceneForce& force(const ServoScene& s, Force which)
{
    return s.forces[static_cast<std::size_t>(which)];
}

const QColor lockColour(220, 90, 0);

} // namespace

class TestGuiServo : public QObject {
    Q_OBJECT
private slots:
    void stuckInstantShowsTheLock();
    void slippingInstantHasNoLock();
    void chambersInTheirPressureColours();
    void simulatedStickAndSlip();
    void lapDrawnToScale();
    void singleRodDrawn();
    void flowDashesMoveWithTheFlow();
    void exportsPngAndSvg();
    void labelsFollowTheUnitSystem();
    void labelsUseSubscripts();
    void dockShowsTheNewestSample();
    void paintTimePerFrame();
};

// Brightness down the middle of line A's first (vertical) run, from the valve towards the bend.
std::vector<double> lineAProfile(hsui::ServoView& view, double t, hs::Sample sample)
{
    sample.t = t;
    view.showSample(sample);
    const QImage image = render(view);
    const ServoScene& s = view.scene();
    const QTransform m = view.canvasToWidget();
    const QPointF top = m.map(QPointF(s.lineA.center().x(), s.sleeve.bottom() + 2));
    const QPointF bottom = m.map(QPointF(s.lineA.center().x(), s.lineA.bottom() - 4));
    std::vector<double> out;
    for (int y = qRound(top.y()); y <= qRound(bottom.y()); ++y)
        out.push_back(image.pixelColor(qRound(top.x()), y).lightnessF());
    return out;
}

void TestGuiServo::flowDashesMoveWithTheFlow()
{
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.setParameters(hs::Parameters{});
    view.resize(960, 630);
    const hs::Sample sample = stuckSample(); // supply into chamber 1: Q1 - Q2 > 0 down line A
    view.showSample(sample);
    const double q = view.scene().state.q1 - view.scene().state.q2;
    QVERIFY(q > 0.01);
    const double period = 1.0 / std::min(q, 1.0); // the pattern travels its length per period
    const std::vector<double> a = lineAProfile(view, 10.0, sample);
    QVERIFY(a.size() > 20);
    // Dashes are there (light and dark along the line), and a whole period later they are back.
    QVERIFY(*std::max_element(a.begin(), a.end()) - *std::min_element(a.begin(), a.end()) > 0.15);
    const std::vector<double> again = lineAProfile(view, 10.0 + period, sample);
    double most = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        most = std::max(most, std::abs(a[i] - again[i]));
    QVERIFY2(most < 0.05, qPrintable(QString::number(most)));
    // A quarter period later they have moved down the line (with the flow), by a quarter pattern.
    const std::vector<double> later = lineAProfile(view, 10.0 + period / 4, sample);
    const double pattern = 16 * view.canvasToWidget().m22(); // 8 pen widths of 2 canvas units
    int best = 0;
    double bestError = 1e9;
    for (int k = -qRound(pattern / 2); k <= qRound(pattern / 2); ++k) {
        double error = 0;
        int n = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
            const long j = static_cast<long>(i) + k;
            if (j >= 0 && j < static_cast<long>(later.size())) {
                error += std::pow(later[static_cast<std::size_t>(j)] - a[i], 2);
                ++n;
            }
        }
        if (n > 10 && error / n < bestError)
            bestError = error / n, best = k;
    }
    QVERIFY2(std::abs(best - pattern / 4) <= 1.5,
             qPrintable(QStringLiteral("moved %1 px, expected %2").arg(best).arg(pattern / 4)));
    // No flow (a closed, critically lapped valve): no dashes.
    hs::Sample closed = sample;
    closed.spool = 0;
    const std::vector<double> still = lineAProfile(view, 10.0, closed);
    QVERIFY(*std::max_element(still.begin(), still.end()) - *std::min_element(still.begin(), still.end()) < 0.05);
}

void TestGuiServo::stuckInstantShowsTheLock()
{
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.setParameters(hs::Parameters{}); // f_s = 0.18, K = B = 0
    view.resize(960, 630);
    view.showSample(stuckSample());
    const ServoScene& s = view.scene();
    QVERIFY(s.lockShown);
    // Friction balances the driving force: the pressure arrow points to +y, friction to -y, equal.
    const SceneForce& pressure = force(s, Force::Pressure);
    const SceneForce& friction = force(s, Force::Friction);
    QCOMPARE(pressure.arrow.direction, +1);
    QCOMPARE(friction.arrow.direction, -1);
    QVERIFY(std::abs(QLineF(pressure.arrow.tail, pressure.arrow.head).length() -
                     QLineF(friction.arrow.tail, friction.arrow.head).length()) < 1e-9);
    QVERIFY(pressure.arrow.head.x() > pressure.arrow.tail.x());
    QVERIFY(friction.arrow.head.x() < friction.arrow.tail.x());
    QVERIFY(!force(s, Force::Net).arrow.shown); // held: no net force
    // The margin |F_d| / f_s = 0.15 / 0.18.
    QVERIFY(std::abs(s.marginFill - 0.15 / 0.18) < 1e-9);
    // No velocity arrow while stuck; supply flows into chamber 1 (Q1 down into port A), chamber 2
    // drains (Q4 up out of port B); the closed edges carry nothing.
    QVERIFY(!s.velocity.shown);
    QVERIFY(s.flows[int(Flow::Q1)].shown && s.flows[int(Flow::Q1)].head.y() > s.flows[int(Flow::Q1)].tail.y());
    QVERIFY(s.flows[int(Flow::Q4)].shown && s.flows[int(Flow::Q4)].head.y() < s.flows[int(Flow::Q4)].tail.y());
    QVERIFY(!s.flows[int(Flow::Q2)].shown && !s.flows[int(Flow::Q3)].shown);
    QVERIFY(!s.flows[int(Flow::Qi)].shown && !s.flows[int(Flow::Qo1)].shown); // no leakage

    // The lock's colour where the scene puts it.
    const QImage image = render(view);
    keep(image, QStringLiteral("servo-stuck.png"));
    const int lockPixels = countColour(image, view.canvasToWidget(), s.lockOnLoad, lockColour);
    QVERIFY2(lockPixels > 40, qPrintable(QString::number(lockPixels)));
    QVERIFY(countColour(image, view.canvasToWidget(), s.lockOnBlock, lockColour) > 40);
}

void TestGuiServo::slippingInstantHasNoLock()
{
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.setParameters(hs::Parameters{});
    view.resize(960, 630);
    view.showSample(stuckSample());
    const QRectF lockPlace = view.scene().lockOnLoad;
    view.showSample(slippingSample());
    const ServoScene& s = view.scene();
    QVERIFY(!s.lockShown);
    // Friction against the motion (v < 0: friction on the load points to +y), velocity along it.
    QCOMPARE(force(s, Force::Friction).arrow.direction, +1);
    QVERIFY(force(s, Force::Friction).arrow.head.x() > force(s, Force::Friction).arrow.tail.x());
    QCOMPARE(force(s, Force::Pressure).arrow.direction, -1);
    QVERIFY(s.velocity.shown && s.velocity.head.x() < s.velocity.tail.x());
    // Net = -0.4 + 0.18 = -0.22: towards -y.
    QCOMPARE(force(s, Force::Net).arrow.direction, -1);
    // The reversed spool: P -> B (Q3 down) and A -> T (Q2 up); Q1, Q4 closed.
    QVERIFY(s.flows[int(Flow::Q3)].shown && s.flows[int(Flow::Q3)].head.y() > s.flows[int(Flow::Q3)].tail.y());
    QVERIFY(s.flows[int(Flow::Q2)].shown && s.flows[int(Flow::Q2)].head.y() < s.flows[int(Flow::Q2)].tail.y());
    QVERIFY(!s.flows[int(Flow::Q1)].shown && !s.flows[int(Flow::Q4)].shown);

    const QImage image = render(view);
    keep(image, QStringLiteral("servo-slipping.png"));
    const QTransform toWidget = view.canvasToWidget();
    QCOMPARE(countColour(image, toWidget, s.lockOnLoad, lockColour), 0);
    QCOMPARE(countColour(image, toWidget, lockPlace, lockColour), 0);
    QCOMPARE(countColour(image, toWidget, s.lockOnBlock, lockColour), 0);
}

void TestGuiServo::chambersInTheirPressureColours()
{
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.setParameters(hs::Parameters{});
    view.resize(640, 420);
    hs::Sample sample = stuckSample();
    sample.p1 = 0.125; // halfway between the first two stops: (83, 114, 179)
    sample.p2 = 1.3;   // above supply
    view.showSample(sample);
    const ServoScene& s = view.scene();
    const QImage image = render(view);
    const QTransform toWidget = view.canvasToWidget();
    // A patch in chamber 1 above the rod, clear of the lines' drops.
    const QRectF c1(s.chamber1.center().x() - 4, s.chamber1.top() + 3, 8, 6);
    QVERIFY2(countColour(image, toWidget, c1, QColor(83, 114, 179), 3) > 10,
             qPrintable(image.pixelColor(toWidget.map(c1.center()).toPoint()).name()));
    // Chamber 2 above supply: the above-supply colour under its hatch.
    const QRectF c2(s.chamber2.center().x() - 8, s.chamber2.top() + 3, 16, 6);
    QVERIFY(countColour(image, toWidget, c2, QColor(120, 0, 150), 6) > 5);
    QVERIFY(s.chamber2Band == PressureBand::AboveSupply);
    // Cavitation: drawn white with a grey dot pattern, no scale colour.
    sample.p1 = 0.0;
    sample.cavitating1 = true;
    view.showSample(sample);
    QVERIFY(view.scene().chamber1Band == PressureBand::Cavitation);
    const QImage cav = render(view);
    QCOMPARE(countColour(cav, toWidget, c1, QColor(49, 54, 149), 20), 0);
    QVERIFY(countColour(cav, toWidget, c1, QColor(255, 255, 255), 3) > 0);
}

void TestGuiServo::simulatedStickAndSlip()
{
    // The default regime run by the simulator: a stuck and a slipping sample after the first cycle.
    const hs::Parameters p;
    hs::Simulator sim(p);
    std::vector<hs::Sample> samples;
    QVERIFY(sim.runTo(80.0, samples).status == hs::AdvanceStatus::Ok);
    const hs::Sample* stuck = nullptr;
    const hs::Sample* slipping = nullptr;
    for (const hs::Sample& s : samples) {
        if (s.t < 35)
            continue;
        if (!stuck && s.stuck() && std::abs(s.drivingForce) > 0.05)
            stuck = &s;
        if (!slipping && s.motion == hs::Motion::SlipForward && s.v > 0.3)
            slipping = &s;
    }
    QVERIFY(stuck && slipping);
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.setParameters(p);
    view.resize(640, 680);

    view.showSample(*stuck);
    const ServoScene& a = view.scene();
    QVERIFY(a.lockShown);
    // K = 0: the friction arrow is the pressure arrow turned round.
    const SceneForce& pressure = force(a, Force::Pressure);
    const SceneForce& friction = force(a, Force::Friction);
    QCOMPARE(friction.arrow.direction, -pressure.arrow.direction);
    QVERIFY(std::abs(std::abs(friction.arrow.head.x() - friction.arrow.tail.x()) -
                     std::abs(pressure.arrow.head.x() - pressure.arrow.tail.x())) < 1e-6);
    QVERIFY(a.marginFill > 0 && a.marginFill <= 1.0 + 1e-9);
    // The line flows drawn are those the run recorded: Q1 - Q2 = qa, Q4 - Q3 = qb.
    QVERIFY(std::abs(a.state.q1 - a.state.q2 - stuck->qa) < 1e-9);
    QVERIFY(std::abs(a.state.q4 - a.state.q3 - stuck->qb) < 1e-9);
    QVERIFY(countColour(render(view), view.canvasToWidget(), a.lockOnLoad, lockColour) > 20);

    view.showSample(*slipping);
    const ServoScene& b = view.scene();
    QVERIFY(!b.lockShown);
    QCOMPARE(force(b, Force::Friction).arrow.direction, -1); // against v > 0
    QVERIFY(b.velocity.shown && b.velocity.head.x() > b.velocity.tail.x());
    QVERIFY(std::abs(b.state.q1 - b.state.q2 - slipping->qa) < 1e-9);
    QCOMPARE(countColour(render(view), view.canvasToWidget(), b.lockOnLoad, lockColour), 0);
}

void TestGuiServo::lapDrawnToScale()
{
    // At z = 0 an overlap of 0.25 Z_max covers each port edge by 0.25 of the spool scale; an
    // underlap of 0.25 leaves each open by as much; the piston and the ports do not move.
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    hs::Sample sample = stuckSample();
    sample.spool = 0;
    hs::Parameters p;
    p.underlap = -0.25;
    view.setParameters(p);
    view.showSample(sample);
    const SpoolPlace overlap = view.scene().spool;
    const double scale = (overlap.portARight - overlap.portALeft) / portWidth; // canvas units per Z_max
    QVERIFY(std::abs(overlap.landALeft - (overlap.portALeft - 0.25 * scale)) < 1e-9);
    QVERIFY(std::abs(overlap.landBRight - (overlap.portBRight + 0.25 * scale)) < 1e-9);
    p.underlap = 0.25;
    view.setParameters(p);
    const SpoolPlace underlap = view.scene().spool;
    QVERIFY(std::abs(underlap.landALeft - (underlap.portALeft + 0.25 * scale)) < 1e-9);
    QVERIFY(std::abs(underlap.gapAReturn - 0.25 * scale) < 1e-9);
    QCOMPARE(underlap.portALeft, overlap.portALeft);
}

// A single-rod cylinder (area_ratio < 1): no rod through chamber 1, where the chamber's colour
// shows instead, and the rod in chamber 2 sqrt(1 - alpha) of the bore wide; the free-body view's
// pressure force is p1 - alpha p2.
void TestGuiServo::singleRodDrawn()
{
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.resize(640, 420);
    const auto pixelsAt = [&](double alpha) {
        hs::Parameters p;
        p.area_ratio = alpha;
        view.setParameters(p);
        view.showSample(stuckSample());
        const ServoScene& s = view.scene();
        const QImage image = render(view);
        keep(image, QStringLiteral("servo-alpha-%1.png").arg(alpha));
        const QTransform toWidget = view.canvasToWidget();
        const auto at = [&](QPointF canvas) { return image.pixelColor(toWidget.map(canvas).toPoint()); };
        const QPointF chamber1(s.chamber1.center().x(), s.chamber1.top() + 6);
        const QPointF leftRod = s.rodLeft.center();
        const QPointF rodInChamber2(s.chamber2.center().x(), s.rodRight.center().y());
        const QPointF offRod(s.chamber2.center().x(), s.bore.center().y() - 0.3 * s.bore.height());
        return std::array<QColor, 4>{at(chamber1), at(leftRod), at(rodInChamber2), at(offRod)};
    };
    const auto doubleRod = pixelsAt(1.0);
    const auto singleRod = pixelsAt(0.5);
    QVERIFY(doubleRod[1] != doubleRod[0]);         // the through rod in chamber 1
    QCOMPARE(singleRod[1], singleRod[0]);          // none: chamber 1's colour
    QCOMPARE(doubleRod[3] == doubleRod[2], false); // a thin rod: chamber 2 above it
    QCOMPARE(singleRod[3], singleRod[2]);          // sqrt(0.5) of the bore: the rod reaches there
    QCOMPARE(forcesOn(view.scene().state, view.scene().geometry)[0].name, std::string_view("p1 - alpha p2"));
}

void TestGuiServo::exportsPngAndSvg()
{
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.resize(480, 315);
    view.showSample(stuckSample());
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString png = dir.filePath(QStringLiteral("servo.png"));
    const QString svg = dir.filePath(QStringLiteral("servo.svg"));
    QVERIFY(hsui::exportPng(png, view).ok);
    QVERIFY(hsui::exportSvg(svg, view).ok);
    const QImage image(png);
    QCOMPARE(image.size(), QSize(960, 630)); // twice the widget's pixels
    QFile file(svg);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QByteArray text = file.readAll();
    QVERIFY(text.contains("<svg"));
    QVERIFY(text.contains("STUCK")); // text stays text: vector output
}

void TestGuiServo::labelsFollowTheUnitSystem()
{
    // Physical units at the default base: P_s = 70 bar, P_s A_p = 7000 N; p1 = 0.6 -> 42 bar,
    // f_s = 0.18 -> 1260 N (whole numbers, no exponent). Drawn large: every label has its unit.
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.resize(912, 976);
    view.showSample(stuckSample());
    const auto svgText = [&view] {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("servo.svg"));
        if (!hsui::exportSvg(path, view).ok)
            return QByteArray();
        QFile file(path);
        return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
    };
    // The symbols' indices are subscripts: "p" then a smaller "1" then " = 42 bar" (three text
    // runs in the SVG), never a raw "p1" or "P_s" (checked in labelsUseSubscripts).
    const QByteArray nondimensional = svgText();
    QVERIFY2(nondimensional.contains(">1</text>") && nondimensional.contains("> = 0.6 P</text>"),
             nondimensional.constData());
    units.setPhysical(true);
    const QByteArray physical = svgText();
    QVERIFY2(physical.contains("> = 42 bar</text>"), physical.left(200).constData());
    QVERIFY(physical.contains("> = 1260 N</text>"));
    QVERIFY(!physical.contains("e+03"));
}

void TestGuiServo::labelsUseSubscripts()
{
    // Every text of the drawing, in both unit systems, stuck and slipping: no raw "P_s", "F_d",
    // "f_s", "T_c" and no "p1" / "p2" written flat (the "never raw P s").
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.resize(912, 976);
    for (bool physical : {false, true}) {
        units.setPhysical(physical);
        for (const hs::Sample& state : {stuckSample(), slippingSample()}) {
            view.showSample(state);
            QTemporaryDir dir;
            const QString path = dir.filePath(QStringLiteral("servo.svg"));
            QVERIFY(hsui::exportSvg(path, view).ok);
            QFile file(path);
            QVERIFY(file.open(QIODevice::ReadOnly));
            const QString svg = QString::fromUtf8(file.readAll());
            static const QRegularExpression text(QStringLiteral(">([^<]*)</text>"));
            static const QRegularExpression raw(QStringLiteral("[A-Za-z]_[A-Za-z0-9]|\\bp[12]\\b"));
            int texts = 0;
            for (const QRegularExpressionMatch& m : text.globalMatch(svg)) {
                ++texts;
                QVERIFY2(!raw.match(m.captured(1)).hasMatch(), qPrintable(m.captured(1)));
            }
            QVERIFY(texts > 20);
        }
    }
}

void TestGuiServo::dockShowsTheNewestSample()
{
    hsui::MainWindowOptions o;
    o.useSettings = false;
    hsui::MainWindow w(o);
    w.resize(1280, 720);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* dock = w.findChild<QDockWidget*>(QStringLiteral("servo"));
    QVERIFY(dock);
    QVERIFY(dock->isVisible());
    QVERIFY(w.servoView().isVisible());
    // The cursor read-out is the other tab of the group, a click away.
    auto* cursor = w.findChild<QDockWidget*>(QStringLiteral("cursor"));
    QVERIFY(cursor && w.tabifiedDockWidgets(dock).contains(cursor));
    QTRY_VERIFY_WITH_TIMEOUT(w.controller().history().size() > 50, 20000);
    // Fed while running: the dock shows samples of the run.
    QTRY_VERIFY(w.servoView().scene().state.t > 0);
    w.controller().setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(w.controller()));
    QTRY_COMPARE(w.servoView().scene().state.t, w.controller().history().back().t);
    const hs::Sample& last = w.controller().history().back();
    QCOMPARE(w.servoView().scene().state.p1, last.p1);
    QCOMPARE(w.servoView().scene().lockShown, last.stuck());
}

void TestGuiServo::paintTimePerFrame()
{
    // The widget painted as a frame does (a full repaint into an image the size of the dock at
    // 1600x1000), alternating a stuck and a slipping instant. CTest bounds the GUI thread's own CPU
    // time per frame; the wall time is printed, and bounded in the perf mode (HS_PERF_FULL=1).
    hsui::DisplayUnits units;
    hsui::ServoView view(units);
    view.resize(480, 320);
    QImage image(view.size(), QImage::Format_ARGB32_Premultiplied);
    const hs::Sample a = stuckSample(), b = slippingSample();
    const int frames = 300;
    QElapsedTimer timer;
    timer.start();
    const qint64 cpu0 = hstest::threadCpuNs();
    for (int i = 0; i < frames; ++i) {
        view.showSample(i % 2 ? a : b);
        image.fill(Qt::white);
        QPainter painter(&image);
        view.paintInto(painter, QRectF(image.rect()));
    }
    const double cpuMs = static_cast<double>(hstest::threadCpuNs() - cpu0) / 1e6 / frames;
    const double ms = static_cast<double>(timer.nsecsElapsed()) / 1e6 / frames;
    qInfo("servo view: %.3f ms per frame, %.3f ms of it GUI thread CPU (state, scene and paint, 480x320); load %s", ms,
          cpuMs, hstest::loadAverage().constData());
    // A frame at 60 frames/s has 16.7 ms for everything; the servo may take a small part of it
    // (0.5-1.2 ms measured, docs/performance.md), never the whole: the CPU bound is the frame's
    // budget, room for a sanitizer build (2-3 times slower) with more to spare; the perf mode asks
    // for the 8 ms of wall time this test used to assert.
    QVERIFY2(cpuMs < 16.0, qPrintable(QString::number(cpuMs)));
    if (hstest::perfMode())
        QVERIFY2(ms < 8.0, qPrintable(QString::number(ms)));
}

QTEST_MAIN(TestGuiServo)
#include "tst_gui_servo.moc"
