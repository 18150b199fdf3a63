// The animated servo's picture (see servopainter.hpp): every part of the scene painted with
// QPainter, labels in the figure's units.
#include "servopainter.hpp"

#include "qtext.hpp"
#include "signals.hpp"

#include <QAbstractTextDocumentLayout>
#include <QCoreApplication>
#include <QFontMetricsF>
#include <QLinearGradient>
#include <QPainter>
#include <QPainterPath>
#include <QRegularExpression>
#include <QTextDocument>

#include <algorithm>
#include <cmath>

namespace hsui {

using namespace servo;

namespace {

// The labels keep the translation context of the view they were written for.
QString tr(const char* text)
{
    return QCoreApplication::translate("hsui::ServoView", text);
}

const QColor metal(85, 90, 100);
const QColor spoolFill(175, 180, 190);
const QColor loadFill(215, 215, 222);
const QColor stuckFill(255, 214, 160);
const QColor stuckColour(220, 90, 0); // the lock, the friction arrow and the margin while stuck
const QColor slipColour(20, 90, 200);
const QColor textColour(30, 30, 34);
const QColor flowColour(15, 15, 15);
const QColor stopColour(90, 90, 96);
const QColor stopHitColour(230, 0, 0);

QColor forceColour(Force f, bool stuck)
{
    switch (f) {
    case Force::Pressure: return QColor(200, 40, 40);
    case Force::Spring: return QColor(20, 140, 60);
    case Force::Damper: return QColor(130, 40, 170);
    case Force::Friction: return stuck ? stuckColour : slipColour;
    case Force::Stop: return stopColour;
    case Force::Net: return QColor(0, 0, 0);
    }
    return textColour;
}

// An arrow from tail to head with a filled head; a clipped one gets two strokes across its shaft.
void drawArrow(QPainter& p, const SceneArrow& a, const QColor& colour, double width, bool halo = false)
{
    if (!a.shown)
        return;
    const QLineF line(a.tail, a.head);
    const double length = line.length();
    if (length <= 0)
        return;
    const double head = std::min(4.0 + 1.6 * width, length * 0.6);
    const QPointF unit = (a.head - a.tail) / length;
    const QPointF normal(-unit.y(), unit.x());
    const QPointF base = a.head - unit * head;
    QPainterPath tip;
    tip.moveTo(a.head);
    tip.lineTo(base + normal * head * 0.5);
    tip.lineTo(base - normal * head * 0.5);
    tip.closeSubpath();
    if (halo) {
        p.setPen(QPen(QColor(255, 255, 255, 220), width + 2.5, Qt::SolidLine, Qt::RoundCap));
        p.drawLine(QLineF(a.tail, base));
        p.strokePath(tip, QPen(QColor(255, 255, 255, 220), 2.5));
    }
    p.setPen(QPen(colour, width, Qt::SolidLine, Qt::FlatCap));
    p.drawLine(QLineF(a.tail, base));
    p.fillPath(tip, colour);
    if (a.clipped) {
        const QPointF mid = a.tail + unit * (length * 0.45);
        p.setPen(QPen(colour, 1.2));
        for (double d : {-2.5, 2.5}) {
            const QPointF c = mid + unit * d;
            p.drawLine(QLineF(c - normal * 5 - unit * 2, c + normal * 5 + unit * 2));
        }
    }
}

// A padlock in `r`: shackle above, body below, keyhole.
void drawLock(QPainter& p, const QRectF& r, const QColor& colour)
{
    const QRectF body(r.left(), r.top() + r.height() * 0.42, r.width(), r.height() * 0.58);
    p.setPen(QPen(colour, r.width() * 0.16, Qt::SolidLine, Qt::FlatCap));
    p.setBrush(Qt::NoBrush);
    const QRectF shackle(r.left() + r.width() * 0.2, r.top(), r.width() * 0.6, r.height() * 0.7);
    p.drawArc(shackle, 0, 180 * 16);
    p.drawLine(QLineF(shackle.left(), shackle.center().y(), shackle.left(), body.top()));
    p.drawLine(QLineF(shackle.right(), shackle.center().y(), shackle.right(), body.top()));
    p.setPen(Qt::NoPen);
    p.setBrush(colour);
    p.drawRoundedRect(body, 2, 2);
    p.setBrush(Qt::white);
    p.drawEllipse(QPointF(body.center().x(), body.center().y() - 1), r.width() * 0.1, r.width() * 0.1);
}

// A chamber (or line) fill: the pressure colour; above supply and cavitation get a pattern too.
void fillPressure(QPainter& p, const QRectF& r, const QColor& colour, PressureBand band)
{
    p.fillRect(r, colour);
    if (band == PressureBand::Cavitation)
        p.fillRect(r, QBrush(QColor(120, 120, 120), Qt::Dense6Pattern));
    else if (band == PressureBand::AboveSupply)
        p.fillRect(r, QBrush(QColor(255, 255, 255, 160), Qt::BDiagPattern));
}

void drawHatchedGround(QPainter& p, const QRectF& r)
{
    p.setPen(QPen(metal, 1.2));
    p.drawLine(r.topLeft(), r.topRight());
    p.setPen(QPen(metal, 0.8));
    for (double x = r.left() + 4; x < r.right(); x += 7)
        p.drawLine(QPointF(x, r.top()), QPointF(x - 6, r.bottom()));
}

void drawSpring(QPainter& p, double x0, double x1, double y)
{
    QPainterPath path(QPointF(x0, y));
    const int turns = 8;
    const double lead = 8, width = x1 - x0 - 2 * lead;
    path.lineTo(x0 + lead, y);
    for (int i = 0; i < turns; ++i)
        path.lineTo(x0 + lead + width * (i + 0.5) / turns, y + (i % 2 == 0 ? -6 : 6));
    path.lineTo(x1 - lead, y);
    path.lineTo(x1, y);
    p.setPen(QPen(QColor(20, 140, 60), 1.4));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
}

void drawDamper(QPainter& p, double x0, double x1, double y)
{
    // Piston rod from the load into a cup fixed to the wall.
    const double cupLeft = x0 + (x1 - x0) * 0.45;
    p.setPen(QPen(QColor(130, 40, 170), 1.4));
    p.setBrush(Qt::NoBrush);
    p.drawLine(QPointF(cupLeft, y - 6), QPointF(x1 - 6, y - 6));
    p.drawLine(QPointF(cupLeft, y + 6), QPointF(x1 - 6, y + 6));
    p.drawLine(QPointF(x1 - 6, y - 6), QPointF(x1 - 6, y + 6));
    p.drawLine(QPointF(x1 - 6, y), QPointF(x1, y));
    const double plunger = std::min(cupLeft + 10, x1 - 10);
    p.drawLine(QPointF(x0, y), QPointF(plunger, y));
    p.drawLine(QPointF(plunger, y - 4), QPointF(plunger, y + 4));
}

// Three significant digits: a picture's label, not a read-out (the Cursor tab has six).
QString short3(double value)
{
    // Whole numbers from 1000 on (1260 N, not 1.26e+03).
    return std::abs(value) >= 999.5 ? QString::number(value, 'f', 0) : QString::number(value, 'g', 3);
}

QString withUnit(double shown, const QString& unit)
{
    return unit == QStringLiteral("-") ? short3(shown) : QStringLiteral("%1 %2").arg(short3(shown), unit);
}

// A label's symbols with subscripts: P_s, F_d, f_s, T_c, Z_max and p1, p2 (the rest escaped).
QString subscripted(const QString& plain)
{
    static const QRegularExpression letterIndex(QStringLiteral("\\b([A-Za-z])_([A-Za-z0-9]+)\\b"));
    static const QRegularExpression chamber(QStringLiteral("\\bp([12])\\b"));
    QString html = plain.toHtmlEscaped();
    html.replace(letterIndex, QStringLiteral("\\1<sub>\\2</sub>"));
    html.replace(chamber, QStringLiteral("p<sub>\\1</sub>"));
    return html;
}

// drawText for a label with symbols: in the painter's font and pen colour, aligned in `box` by
// `flags` as drawText aligns, with the symbols' indices as subscripts. Plain text is drawn as is.
void drawLabel(QPainter& p, const QRectF& box, int flags, const QString& plain)
{
    const QString html = subscripted(plain);
    if (!html.contains(QLatin1String("<sub>"))) {
        p.drawText(box, flags, plain);
        return;
    }
    QTextDocument doc;
    doc.documentLayout()->setPaintDevice(p.device());
    doc.setDocumentMargin(0);
    doc.setDefaultFont(p.font());
    doc.setHtml(html);
    const QSizeF size(doc.idealWidth(), doc.size().height());
    const double x = flags & Qt::AlignRight     ? box.right() - size.width()
                     : flags & Qt::AlignHCenter ? box.center().x() - size.width() / 2
                                                : box.left();
    const double y = flags & Qt::AlignBottom    ? box.bottom() - size.height()
                     : flags & Qt::AlignVCenter ? box.center().y() - size.height() / 2
                                                : box.top();
    p.save();
    p.translate(x, y);
    QAbstractTextDocumentLayout::PaintContext context;
    context.palette.setColor(QPalette::Text, p.pen().color());
    doc.documentLayout()->draw(&p, context);
    p.restore();
}

} // namespace

void paintServo(QPainter& p, const ServoScene& s, const FigureUnits& units, const QRectF& target, double textScale)
{
    const ServoState& st = s.state;
    p.save();
    const double scale = std::min(target.width() / canvasSize.width(), target.height() / canvasSize.height());
    p.translate(target.left() + (target.width() - canvasSize.width() * scale) / 2,
                target.top() + (target.height() - canvasSize.height() * scale) / 2);
    p.scale(scale, scale);
    p.setRenderHint(QPainter::Antialiasing);
    // Text keeps at least 8 (small 7) device pixels when the canvas is drawn small.
    QFont font = p.font();
    textScale = std::clamp(textScale, 0.5, 3.0);
    font.setPixelSize(static_cast<int>(std::lround(std::max(11.0, 8.0 / scale) * textScale)));
    p.setFont(font);
    QFont small = font;
    small.setPixelSize(static_cast<int>(std::lround(std::max(9.0, 7.0 / scale) * textScale)));
    QFont bold = font;
    bold.setBold(true);

    // Units of the read-outs.
    // Drawn small (a narrow dock), the labels drop their units: the pressure unit is on the
    // legend, the force unit in the free-body diagram's title, the others on the read-out tab.
    const bool compact = scale < 0.75;
    const auto shown = [&](std::string_view key, double value) {
        const hs::SignalSpec& spec = *hs::findSignal(key);
        return compact ? short3(value * units.factor(spec.dim))
                       : withUnit(value * units.factor(spec.dim), units.unit(spec.dim, spec.unit));
    };
    const QString forceUnit = units.unit(hs::findSignal("friction")->dim, hs::findSignal("friction")->unit);
    const QColor supplyColour = toQColor(pressureColour(1.0, false).rgb);
    const QColor returnColour = toQColor(pressureStops[0]);

    // Supply from the pump to both ends of the sleeve; return from the centre to the tank.
    const double pl = s.spool.portALeft - (s.spool.portALeft - s.sleeve.left()) * 0.5;
    const double pr = s.spool.portBRight + (s.sleeve.right() - s.spool.portBRight) * 0.5;
    p.setPen(QPen(supplyColour, 4));
    p.drawPolyline(QPolygonF{s.supplyIn, QPointF(pr, s.supplyIn.y()), QPointF(pr, s.sleeve.top())});
    p.drawLine(QPointF(pl, s.supplyIn.y()), QPointF(pl, s.sleeve.top()));
    p.setPen(QPen(metal, 1.4));
    p.setBrush(Qt::white);
    p.drawEllipse(s.supplyIn, 12, 12);
    p.setBrush(metal);
    p.drawPolygon(QPolygonF{s.supplyIn + QPointF(-5, 5), s.supplyIn + QPointF(5, 5), s.supplyIn + QPointF(0, -7)});
    p.setPen(textColour);
    drawLabel(p, QRectF(4, s.supplyIn.y() + 13, 120, 14), Qt::AlignLeft, tr("supply P_s"));
    p.setPen(QPen(returnColour, 4));
    p.drawLine(QPointF(s.returnOut.x(), s.sleeve.bottom()), s.returnOut);
    p.setPen(QPen(metal, 1.4));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(QPolygonF{s.returnOut + QPointF(-12, -6), s.returnOut + QPointF(-12, 6),
                             s.returnOut + QPointF(12, 6), s.returnOut + QPointF(12, -6)});
    p.setPen(textColour);
    p.setFont(small);
    p.drawText(QRectF(s.returnOut.x() + 15, s.returnOut.y() - 6, 40, 12), Qt::AlignLeft | Qt::AlignVCenter, tr("tank"));

    // Lines A and B to the chambers, in the chambers' colours.
    const double bend = s.lineA.bottom();
    const double dropA = s.bore.left() + 10, dropB = s.bore.right() - 10;
    p.setPen(QPen(s.chamber1Colour, 6, Qt::SolidLine, Qt::FlatCap, Qt::MiterJoin));
    p.drawPolyline(QPolygonF{QPointF(s.lineA.center().x(), s.sleeve.bottom()), QPointF(s.lineA.center().x(), bend),
                             QPointF(dropA, bend), QPointF(dropA, s.bore.top())});
    p.setPen(QPen(s.chamber2Colour, 6, Qt::SolidLine, Qt::FlatCap, Qt::MiterJoin));
    p.drawPolyline(QPolygonF{QPointF(s.lineB.center().x(), s.sleeve.bottom()), QPointF(s.lineB.center().x(), bend),
                             QPointF(dropB, bend), QPointF(dropB, s.bore.top())});
    // The oil moving: dashes along each line that travel with its flow (the valve's Q_1 - Q_2 into
    // chamber 1, Q_4 - Q_3 out of chamber 2), by a pattern length per unit of time at full flow,
    // so that a replay or an animation shows the flow's direction and size; none without flow.
    const auto movingDashes = [&](const QPolygonF& line, double q) {
        if (std::abs(q) < 1e-3)
            return;
        constexpr double pattern = 8; // dash 3 + gap 5, in pen widths
        const double phase = std::fmod(st.t * std::min(std::abs(q), 1.0) * pattern, pattern);
        QPen dashes(QColor(255, 255, 255, 170), 2, Qt::CustomDashLine, Qt::FlatCap, Qt::MiterJoin);
        dashes.setDashPattern({3, 5});
        dashes.setDashOffset(q > 0 ? pattern - phase : phase); // along the line when q > 0
        p.setPen(dashes);
        p.drawPolyline(line);
    };
    movingDashes(QPolygonF{QPointF(s.lineA.center().x(), s.sleeve.bottom()), QPointF(s.lineA.center().x(), bend),
                           QPointF(dropA, bend), QPointF(dropA, s.bore.top())},
                 st.q1 - st.q2);
    movingDashes(QPolygonF{QPointF(dropB, s.bore.top()), QPointF(dropB, bend), QPointF(s.lineB.center().x(), bend),
                           QPointF(s.lineB.center().x(), s.sleeve.bottom())},
                 st.q4 - st.q3);
    p.setPen(QPen(metal, 0.8));
    p.setBrush(Qt::NoBrush);
    for (double x : {dropA, dropB})
        p.drawRect(QRectF(x - 3, bend - 3, 6, s.bore.top() - bend + 3));
    p.setFont(font);
    p.setPen(textColour);
    p.drawText(QRectF(s.lineA.right() + 3, s.sleeve.bottom() + 8, 18, 14), Qt::AlignLeft, QStringLiteral("A"));
    p.drawText(QRectF(s.lineB.right() + 3, s.sleeve.bottom() + 8, 18, 14), Qt::AlignLeft, QStringLiteral("B"));

    // The sleeve: supply regions outside the lands, return between them, port A and B in their
    // chambers' colours; the lands over the ports show the lap (gap or overlap) to scale.
    const SpoolPlace& sp = s.spool;
    const QRectF bore(s.sleeve.left(), s.spoolTop, s.sleeve.width(), s.spoolBottom - s.spoolTop);
    p.fillRect(QRectF(QPointF(bore.left(), bore.top()), QPointF(sp.landALeft, bore.bottom())), supplyColour);
    p.fillRect(QRectF(QPointF(sp.landBRight, bore.top()), QPointF(bore.right(), bore.bottom())), supplyColour);
    p.fillRect(QRectF(QPointF(sp.landARight, bore.top()), QPointF(sp.landBLeft, bore.bottom())), returnColour);
    fillPressure(p, s.portA, s.chamber1Colour, s.chamber1Band);
    fillPressure(p, s.portB, s.chamber2Colour, s.chamber2Band);
    p.setPen(QPen(metal, 2));
    p.setBrush(Qt::NoBrush);
    p.drawLine(bore.topLeft(), bore.topRight());
    p.drawLine(bore.bottomLeft(), QPointF(sp.portALeft, bore.bottom()));
    p.drawLine(QPointF(sp.portARight, bore.bottom()), QPointF(sp.portBLeft, bore.bottom()));
    p.drawLine(QPointF(sp.portBRight, bore.bottom()), bore.bottomRight());
    // Spool: stem and lands.
    const double stemTop = bore.center().y() - 4, stemBottom = bore.center().y() + 4;
    p.setPen(QPen(metal, 1));
    p.setBrush(spoolFill);
    p.drawRect(QRectF(QPointF(sp.landALeft - 40, stemTop), QPointF(sp.landBRight + 40, stemBottom)));
    p.drawRect(QRectF(QPointF(sp.landALeft, bore.top() + 1), QPointF(sp.landARight, bore.bottom() - 1)));
    p.drawRect(QRectF(QPointF(sp.landBLeft, bore.top() + 1), QPointF(sp.landBRight, bore.bottom() - 1)));
    p.setPen(QPen(metal, 2));
    p.drawLine(bore.topLeft(), bore.bottomLeft());
    p.drawLine(bore.topRight(), bore.bottomRight());
    p.setPen(textColour);
    // The spool position and the lap, above the sleeve.
    const QString lap = s.geometry.lap > 0   ? tr("underlap")
                        : s.geometry.lap < 0 ? tr("overlap")
                                             : tr("critical centre");
    drawLabel(p, QRectF(s.sleeve.left() + 20, s.sleeve.top() - 18, s.sleeve.width() - 40, 14),
              Qt::AlignRight | Qt::AlignVCenter,
              QStringLiteral("z = %1, %2")
                  .arg(shown("z", st.z),
                       s.geometry.lap != 0 ? QStringLiteral("%1 Y = %2").arg(lap, shown("z", s.geometry.lap)) : lap));
    p.setFont(font);

    // Cylinder: chambers, stops, piston with a through rod, end caps.
    fillPressure(p, s.chamber1, s.chamber1Colour, s.chamber1Band);
    fillPressure(p, s.chamber2, s.chamber2Colour, s.chamber2Band);
    p.setPen(Qt::NoPen);
    for (const auto& [x, hit] :
         {std::pair{s.piston.stopLow - 3, s.stopHitLow}, std::pair{s.piston.stopHigh, s.stopHitHigh}}) {
        p.setBrush(hit ? stopHitColour : stopColour);
        p.drawRect(QRectF(x, s.bore.top(), 3, 10));
        p.drawRect(QRectF(x, s.bore.bottom() - 10, 3, 10));
    }
    p.setPen(QPen(metal, 1));
    p.setBrush(spoolFill);
    // A single-rod cylinder (alpha < 1) has no rod through chamber 1, and its rod in chamber 2 is
    // drawn to scale: diameter sqrt(1 - alpha) of the bore's (A_B = A_A - A_rod).
    const double alpha = s.geometry.areaRatio;
    if (alpha == 1.0)
        p.drawRect(s.rodLeft);
    QRectF rod = s.rodRight;
    if (alpha < 1.0) {
        const double h = std::max(rod.height(), s.bore.height() * std::sqrt(1.0 - alpha));
        rod = QRectF(rod.left(), s.bore.center().y() - h / 2, rod.width(), h);
    }
    p.drawRect(rod);
    p.setBrush(QColor(120, 125, 135));
    p.drawRect(s.pistonRect);
    p.setPen(QPen(metal, 3));
    p.setBrush(Qt::NoBrush);
    p.drawRect(s.bore.adjusted(-1.5, -1.5, 1.5, 1.5));
    p.setPen(textColour);
    const QString cavitates = tr(" (cav.)");
    // p1 under the left end, p2 under the right; where the two would meet (large text, a narrow
    // bore) they drop their unit, which the legend carries.
    const auto pressureLabel = [&](const char* name, double value, bool cavitating, bool withUnit) {
        const hs::SignalSpec& spec = *hs::findSignal(name);
        const QString number = withUnit && !compact ? shown(name, value) : short3(value * units.factor(spec.dim));
        return QString::fromLatin1(name) + QStringLiteral(" = ") + number + (cavitating ? cavitates : QString());
    };
    QString p1Text = pressureLabel("p1", st.p1, st.cavitating1, true),
            p2Text = pressureLabel("p2", st.p2, st.cavitating2, true);
    const QFontMetricsF labelFm(p.font());
    if (labelFm.horizontalAdvance(p1Text) + labelFm.horizontalAdvance(p2Text) + 12 > s.bore.width()) {
        p1Text = pressureLabel("p1", st.p1, st.cavitating1, false);
        p2Text = pressureLabel("p2", st.p2, st.cavitating2, false);
    }
    const double labelHeight = std::max(14.0, labelFm.height());
    drawLabel(p, QRectF(s.bore.left(), s.bore.bottom() + 4, s.bore.width() / 2, labelHeight), Qt::AlignLeft, p1Text);
    drawLabel(p, QRectF(s.bore.center().x(), s.bore.bottom() + 4, s.bore.width() / 2, labelHeight), Qt::AlignRight,
              p2Text);

    // The load on its surface, the spring and damper to the wall, the lock while stuck.
    drawHatchedGround(p, s.ground);
    p.fillRect(s.wall, QBrush(metal, Qt::BDiagPattern));
    p.setPen(QPen(metal, 1.2));
    p.setBrush(st.stuck() ? stuckFill : loadFill);
    p.drawRect(s.load);
    if (st.stuck()) {
        // Brake pads under the load.
        p.fillRect(QRectF(s.load.left() + 4, s.load.bottom() - 4, s.load.width() - 8, 5), stuckColour);
    }
    if (s.geometry.spring)
        drawSpring(p, s.load.right(), s.wall.left(), s.load.top() + 12);
    if (s.geometry.damper)
        drawDamper(p, s.load.right(), s.wall.left(), s.load.bottom() - 12);
    if (s.lockShown)
        drawLock(p, s.lockOnLoad, stuckColour);
    p.setPen(textColour);
    p.drawText(QRectF(s.load.center().x() - 20, s.load.bottom() - 20, 40, 14), Qt::AlignCenter,
               s.lockShown ? QString() : QStringLiteral("M"));
    // The zoomed position ruler: y over the travel the input asks for, ticks at -range, 0, range.
    {
        const QRectF& r = s.ruler;
        const double range = s.geometry.rulerRange;
        p.setPen(QPen(metal, 1));
        p.drawLine(QPointF(r.left(), r.center().y()), QPointF(r.right(), r.center().y()));
        p.setFont(small);
        for (double f : {-1.0, 0.0, 1.0}) {
            const double x = rulerPosition(f * range, range, r.left(), r.right());
            p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
            p.drawText(QRectF(x - 30, r.bottom() + 1, 60, 11), Qt::AlignCenter,
                       short3(f * range * units.factor(hs::findSignal("y")->dim)));
        }
        p.drawText(QRectF(r.left() - 40, r.top() - 5, 36, 11), Qt::AlignRight | Qt::AlignVCenter, QStringLiteral("y"));
        // The piston's drawn travel is magnified (servomaps.hpp); the ruler is to scale.
        if (s.geometry.travelScale > 1)
            p.drawText(QRectF(s.bore.left(), s.bore.bottom() + 5 + std::max(14.0, QFontMetricsF(font).height()),
                              s.bore.width(), QFontMetricsF(small).height()),
                       Qt::AlignHCenter | Qt::AlignTop, tr("piston travel drawn \u00d7%1").arg(s.geometry.travelScale));
        p.setFont(font);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(20, 140, 60)); // the y plot's colour
        p.drawPolygon(QPolygonF{QPointF(s.rulerPointer, r.center().y()), QPointF(s.rulerPointer - 5, r.top() - 6),
                                QPointF(s.rulerPointer + 5, r.top() - 6)});
    }
    drawArrow(p, s.velocity, slipColour, 2.2);
    p.setPen(textColour);
    drawLabel(p, QRectF(s.load.center().x() - 70, s.load.top() - 34, 140, 14), Qt::AlignCenter,
              QStringLiteral("v = ") + shown("v", st.v));

    // Flows: black arrows with a white halo, over the oil.
    for (const SceneArrow& a : s.flows)
        drawArrow(p, a, flowColour, 1.6, true);

    // Free-body diagram.
    p.setFont(bold);
    p.setPen(textColour);
    drawLabel(p, QRectF(8, s.block.top() - 20, 300, 14), Qt::AlignLeft,
              tr("Forces on the load [%1], one scale").arg(forceUnit));
    p.setFont(font);
    p.setPen(QPen(metal, 1.2));
    p.setBrush(st.stuck() ? stuckFill : loadFill);
    p.drawRect(s.block);
    if (s.lockShown)
        drawLock(p, s.lockOnBlock, stuckColour);
    for (const SceneForce& f : s.forces) {
        if (!f.item.present)
            continue;
        const QColor c = forceColour(f.item.which, st.stuck());
        const bool net = f.item.which == Force::Net;
        drawArrow(p, f.arrow, c, net ? 3.0 : 2.2);
        // Name and value on the side away from the arrow.
        p.setPen(c);
        const QString name = f.item.which == Force::Friction && st.stuck() ? tr("-F_f (stiction)") : qs(f.item.name);
        const QString text = QStringLiteral("%1  %2").arg(name, shown("friction", f.item.value));
        if (f.arrow.direction < 0)
            drawLabel(p, QRectF(s.block.right() + 5, f.row - 8, 200, 16), Qt::AlignLeft | Qt::AlignVCenter, text);
        else
            drawLabel(p, QRectF(s.block.left() - 205, f.row - 8, 200, 16), Qt::AlignRight | Qt::AlignVCenter, text);
    }

    // The stiction margin: |F_d| against f_s (the lock breaks at 1), on a bar to 1.2 f_s.
    const QRectF bar = s.marginBar;
    const bool held = st.atStopHigh() || st.atStopLow();
    p.setFont(bold);
    p.setPen(st.stuck() ? stuckColour : held ? stopHitColour : slipColour);
    p.drawText(QRectF(8, bar.top() - 22, 120, 16), Qt::AlignLeft | Qt::AlignVCenter,
               st.stuck() ? tr("STUCK")
               : held     ? tr("AT A STOP")
                          : tr("SLIPPING"));
    p.setFont(font);
    p.setPen(textColour);
    drawLabel(p, QRectF(bar.left(), bar.top() - 22, 400, 16), Qt::AlignLeft | Qt::AlignVCenter,
              QStringLiteral("|F_d| = %1, f_s = %2")
                  .arg(shown("friction", std::abs(st.drivingForce)), shown("friction", st.stictionLimit)));
    const double full = 1.2;
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(235, 235, 240));
    p.drawRect(bar);
    p.setBrush(st.stuck() ? stuckColour : slipColour);
    p.drawRect(QRectF(bar.left(), bar.top(), bar.width() * s.marginFill / full, bar.height()));
    const double fsX = bar.left() + bar.width() / full;
    p.setPen(QPen(textColour, 1.5));
    p.drawLine(QPointF(fsX, bar.top() - 3), QPointF(fsX, bar.bottom() + 3));
    p.setFont(small);
    drawLabel(p, QRectF(0, bar.top(), bar.left() - 4, bar.height()), Qt::AlignRight | Qt::AlignVCenter,
              QStringLiteral("|F_d|/f_s %1").arg(QString::number(stictionUse(st), 'f', 2)));
    p.drawText(QRectF(fsX + 4, bar.top(), 120, bar.height()), Qt::AlignLeft | Qt::AlignVCenter, tr("breakaway"));
    p.drawText(QRectF(bar.left() - 20, bar.bottom() + 2, 40, 12), Qt::AlignCenter, QStringLiteral("0"));
    p.drawText(QRectF(fsX - 20, bar.bottom() + 2, 40, 12), Qt::AlignCenter, QStringLiteral("1"));

    // The pressure legend: 0 .. P_s, above supply, cavitation.
    const QRectF lb = s.legendBar;
    QLinearGradient gradient(lb.bottomLeft(), lb.topLeft());
    for (std::size_t i = 0; i < pressureStops.size(); ++i)
        gradient.setColorAt(double(i) / (pressureStops.size() - 1), toQColor(pressureStops[i]));
    p.fillRect(lb, gradient);
    fillPressure(p, s.legendAbove, toQColor(aboveSupplyColour), PressureBand::AboveSupply);
    fillPressure(p, s.legendCavitation, toQColor(cavitationColour), PressureBand::Cavitation);
    p.setPen(QPen(metal, 0.8));
    p.setBrush(Qt::NoBrush);
    for (const QRectF& r : {lb, s.legendAbove, s.legendCavitation})
        p.drawRect(r);
    p.setPen(textColour);
    const hs::SignalSpec& pressure = *hs::findSignal("p1");
    for (double v : {0.0, 0.5, 1.0}) {
        const double y = s.legendY(v);
        p.drawLine(QPointF(lb.right(), y), QPointF(lb.right() + 3, y));
        p.drawText(QRectF(lb.right() + 5, y - 6, 60, 12), Qt::AlignLeft | Qt::AlignVCenter,
                   short3(v * units.factor(pressure.dim)));
    }
    drawLabel(p, QRectF(lb.right() + 5, s.legendAbove.top(), 60, 12), Qt::AlignLeft | Qt::AlignVCenter, tr("> P_s"));
    p.drawText(QRectF(lb.right() + 5, s.legendCavitation.top(), 60, 12), Qt::AlignLeft | Qt::AlignVCenter, tr("cav."));
    drawLabel(p, QRectF(lb.left() - 20, s.legendCavitation.bottom() + 2, 80, 12), Qt::AlignLeft,
              QStringLiteral("p [%1]").arg(units.unit(pressure.dim, pressure.unit)));
    p.setFont(font);
    drawLabel(p, QRectF(8, 4, 200, 14), Qt::AlignLeft,
              QStringLiteral("t = ") + withUnit(st.t * units.time(), units.timeUnit()));
    p.restore();
}

} // namespace hsui
