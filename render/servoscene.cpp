// The animated servo's scene (see servoscene.hpp): the places of the parts on the canvas.
#include "servoscene.hpp"

#include <algorithm>
#include <cmath>

namespace hsui::servo {

namespace {

// The canvas plan (logical units of the canvas, canvasSize).
constexpr double sleeveLeft = 60, sleeveRight = 360, sleeveTop = 70, sleeveBottom = 110;
constexpr double spoolHalfUnits = 4.75; // the sleeve's bore spans +-4.75 Z_max
constexpr double spoolScale = (sleeveRight - sleeveLeft) / (2 * spoolHalfUnits);
constexpr double spoolCentre = (sleeveLeft + sleeveRight) / 2;
constexpr double supplyY = 40, pumpX = 26;
constexpr double lineBendY = 160; // lines A and B turn towards the cylinder here
constexpr double boreLeft = 30, boreRight = 210, boreTop = 190, boreBottom = 246;
constexpr double pistonWidth = 20;
constexpr double rodHeight = 10;
constexpr double loadWidth = 50, loadHeight = 46, loadGapAtMid = 160; // rod length piston -> load
constexpr double leftRodLength = 170;
constexpr double wallX = 436;
constexpr double flowMin = 6, flowMaxGap = 34, flowMaxLine = 40;
constexpr double velocityMax = 44;
// Free-body diagram.
constexpr double blockLeft = 200, blockWidth = 50, firstRow = 318, rowStep = 20;
constexpr double forceMaxLength = 110;

// An arrow of a's length, centred on `centre`, pointing along `axis` (a unit vector: the line's
// positive sense) when a.direction is +1, against it when -1.
SceneArrow along(const Arrow& a, QPointF centre, QPointF axis)
{
    SceneArrow s;
    s.shown = a.shown;
    s.clipped = a.clipped;
    s.direction = a.direction;
    if (!a.shown)
        return s;
    const QPointF half = axis * (a.direction * a.length / 2);
    s.tail = centre - half;
    s.head = centre + half;
    return s;
}

// downIsPositive: +1 when the line's positive sense points down, -1 when up.
SceneArrow vertical(const Arrow& a, double x, double centreY, int downIsPositive)
{
    return along(a, {x, centreY}, {0.0, static_cast<double>(downIsPositive)});
}

SceneArrow horizontal(const Arrow& a, double centreX, double y)
{
    return along(a, {centreX, y}, {1.0, 0.0});
}

} // namespace

QColor toQColor(Rgb c)
{
    return QColor(c.r, c.g, c.b);
}

ServoScene buildScene(const ServoState& state, const ServoGeometry& geometry, double forceScale)
{
    ServoScene s;
    s.state = state;
    s.geometry = geometry;
    s.forceScale = forceScale > 0 ? forceScale : 1.0;

    // Valve: the spool at z in its sleeve; the ports A, B below it.
    s.sleeve = QRectF(QPointF(sleeveLeft, sleeveTop), QPointF(sleeveRight, sleeveBottom));
    s.spool = placeSpool(state.z, geometry.lap, spoolScale, spoolCentre);
    s.spoolTop = sleeveTop;
    s.spoolBottom = sleeveBottom;
    s.portA = QRectF(QPointF(s.spool.portALeft, sleeveBottom), QPointF(s.spool.portARight, sleeveBottom + 6));
    s.portB = QRectF(QPointF(s.spool.portBLeft, sleeveBottom), QPointF(s.spool.portBRight, sleeveBottom + 6));
    s.supplyIn = {pumpX, supplyY};
    s.returnOut = {spoolCentre, 146};

    // Cylinder: chamber lengths in proportion to the volumes K2 +- y, the stops at +-y_stop.
    s.bore = QRectF(QPointF(boreLeft, boreTop), QPointF(boreRight, boreBottom));
    s.piston = placePiston(state.y, geometry, {boreLeft, boreRight, pistonWidth});
    s.pistonRect = QRectF(QPointF(s.piston.left, boreTop), QPointF(s.piston.right, boreBottom));
    const double rodY = (boreTop + boreBottom) / 2 - rodHeight / 2;
    // A through rod (equal areas): long enough to leave the end caps over the whole stroke.
    const double loadLeft = s.piston.right + loadGapAtMid;
    s.rodLeft =
        QRectF(QPointF(std::max(0.0, s.piston.left - leftRodLength), rodY), QPointF(s.piston.left, rodY + rodHeight));
    s.rodRight = QRectF(QPointF(s.piston.right, rodY), QPointF(loadLeft, rodY + rodHeight));
    s.chamber1 = QRectF(QPointF(boreLeft, boreTop), QPointF(s.piston.left, boreBottom));
    s.chamber2 = QRectF(QPointF(s.piston.right, boreTop), QPointF(boreRight, boreBottom));
    const PressureColour c1 = pressureColour(state.p1, state.cavitating1);
    const PressureColour c2 = pressureColour(state.p2, state.cavitating2);
    s.chamber1Colour = toQColor(c1.rgb);
    s.chamber2Colour = toQColor(c2.rgb);
    s.chamber1Band = c1.band;
    s.chamber2Band = c2.band;
    s.load = QRectF(loadLeft, boreBottom - loadHeight, loadWidth, loadHeight);
    s.ground = QRectF(QPointF(boreRight + 6, boreBottom), QPointF(wallX + 8, boreBottom + 8));
    s.wall = QRectF(QPointF(wallX, boreTop - 6), QPointF(wallX + 8, boreBottom));
    s.ruler = QRectF(QPointF(boreRight + 40, boreBottom + 14), QPointF(wallX - 10, boreBottom + 20));
    s.rulerPointer = rulerPosition(state.y, geometry.rulerRange, s.ruler.left(), s.ruler.right());
    s.lineA = QRectF(QPointF(s.portA.center().x() - 3, sleeveBottom), QPointF(s.portA.center().x() + 3, lineBendY));
    s.lineB = QRectF(QPointF(s.portB.center().x() - 3, sleeveBottom), QPointF(s.portB.center().x() + 3, lineBendY));
    s.stopHitLow = state.atStopLow();
    s.stopHitHigh = state.atStopHigh();

    // The lock: on the load where it meets its surface, and on the free body.
    s.lockShown = state.stuck();
    s.lockOnLoad = QRectF(s.load.center().x() - 9, s.load.top() + 8, 18, 22);

    // Flows at the four metering edges (down = into the port for P -> A and P -> B, up = out of
    // the port for A -> T and B -> T), along the lines, in the supply and return, the leakages.
    const double gapY = (sleeveTop + sleeveBottom) / 2 + 6;
    const SpoolPlace& sp = s.spool;
    const auto gapArrow = [&](double q, double portEdge, double landEdge, int downIsPositive) {
        return vertical(flowArrow(q, flowMin, flowMaxGap), (portEdge + landEdge) / 2, gapY, downIsPositive);
    };
    s.flows[int(Flow::Q1)] = gapArrow(state.q1, sp.portALeft, sp.landALeft, +1);
    s.flows[int(Flow::Q2)] = gapArrow(state.q2, sp.portARight, sp.landARight, -1);
    s.flows[int(Flow::Q3)] = gapArrow(state.q3, sp.portBRight, sp.landBRight, +1);
    s.flows[int(Flow::Q4)] = gapArrow(state.q4, sp.portBLeft, sp.landBLeft, -1);
    const double lineMid = (sleeveBottom + 6 + lineBendY) / 2;
    s.flows[int(Flow::QA)] =
        vertical(flowArrow(state.q1 - state.q2, flowMin, flowMaxLine), s.lineA.center().x() - 12, lineMid, +1);
    s.flows[int(Flow::QB)] =
        vertical(flowArrow(state.q4 - state.q3, flowMin, flowMaxLine), s.lineB.center().x() - 12, lineMid, -1);
    s.flows[int(Flow::Supply)] =
        horizontal(flowArrow(state.q1 + state.q3, flowMin, flowMaxLine), pumpX + 40, supplyY - 10);
    s.flows[int(Flow::Return)] = vertical(flowArrow(state.q2 + state.q4, flowMin, 24), spoolCentre + 12, 128, +1);
    s.flows[int(Flow::Qi)] = horizontal(flowArrow(state.qi, flowMin, 30), s.pistonRect.center().x(), boreBottom - 8);
    s.flows[int(Flow::Qo1)] = vertical(flowArrow(state.qo1, flowMin, 20), boreLeft + 14, boreBottom + 14, +1);
    s.flows[int(Flow::Qo2)] = vertical(flowArrow(state.qo2, flowMin, 20), boreRight - 14, boreBottom + 14, +1);
    // The load's velocity, above it (1 = the velocity of a full spool opening with no load).
    const Arrow vArrow =
        state.stuck() || state.atStopHigh() || state.atStopLow() ? Arrow{} : flowArrow(state.v, 4, velocityMax);
    s.velocity = horizontal(vArrow, s.load.center().x(), s.load.top() - 8);

    // Free-body diagram: one row per force present, each arrow from the side of the block it
    // points to, on one scale.
    const auto items = forcesOn(state, geometry);
    int row = 0;
    for (std::size_t i = 0; i < items.size(); ++i) {
        SceneForce& f = s.forces[i];
        f.item = items[i];
        if (!f.item.present)
            continue;
        f.row = firstRow + rowStep * row++;
        const Arrow a = forceArrow(f.item.value, s.forceScale, forceMaxLength);
        f.arrow.shown = a.shown;
        f.arrow.clipped = a.clipped;
        f.arrow.direction = a.direction;
        if (a.shown) {
            const double from = a.direction > 0 ? blockLeft + blockWidth : blockLeft;
            f.arrow.tail = {from, f.row};
            f.arrow.head = {from + a.direction * a.length, f.row};
        }
    }
    s.block = QRectF(blockLeft, firstRow - 12, blockWidth, std::max(1, row) * rowStep + 4);
    s.lockOnBlock = QRectF(s.block.center().x() - 9, s.block.center().y() - 11, 18, 22);
    s.marginBar = QRectF(100, s.block.bottom() + 36, 300, 14); // under the free body
    s.marginFill = std::clamp(stictionUse(state), 0.0, 1.2);

    // The legend: P_s at the top, 0 at the bottom.
    s.legendBar = QRectF(404, 36, 14, 100);
    s.legendAbove = QRectF(404, 20, 14, 12);
    s.legendCavitation = QRectF(404, 140, 14, 12);
    return s;
}

} // namespace hsui::servo
