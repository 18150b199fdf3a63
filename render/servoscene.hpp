// The animated servo's scene: where every part of the picture goes for one ServoState, in the
// logical coordinates of a fixed canvas (canvasSize; the view scales it uniformly into its
// rectangle, so the drawing is vector graphics, sharp at any size). Built by a pure function of the
// state, the geometry and the force scale (the maps of servomaps.hpp); the view paints it and the
// tests read it (lock mark shown or not, arrow directions, chamber colours at mapped places).
//
// Layout: the valve on top (sleeve, spool with its two lands, supply at both ends from the pump,
// return in the centre to the tank, the pressure legend at the right), lines A and B down to the
// double-rod cylinder (chamber 1 left, chamber 2 right, equal areas as in the model), the rod to
// the load on its surface with the spring and damper to the wall, and under them the free-body
// diagram of the load with the stiction margin |F_d| against f_s.
#pragma once

#include "servomaps.hpp"

#include <QColor>
#include <QPointF>
#include <QRectF>
#include <QSizeF>
#include <QString>

#include <array>

namespace hsui::servo {

inline constexpr QSizeF canvasSize{456, 498};

struct SceneArrow {
    bool shown = false;
    QPointF tail, head;
    bool clipped = false;
    int direction = 0; // of the underlying Arrow: +1 along the line's positive sense
};

// The flows drawn: the four metering edges, the two lines, supply and return, the leakages.
enum class Flow { Q1, Q2, Q3, Q4, QA, QB, Supply, Return, Qi, Qo1, Qo2 };
inline constexpr int flowCount = 11;

struct SceneForce {
    ForceItem item{};
    double row = 0; // y of the arrow's row
    SceneArrow arrow;
};

struct ServoScene {
    ServoState state;
    ServoGeometry geometry;
    double forceScale = 1; // the force that maps to the longest arrow

    // Valve.
    QRectF sleeve;    // the bore of the sleeve
    SpoolPlace spool; // x positions (canvas) of ports, lands and gaps
    double spoolTop = 0, spoolBottom = 0;
    QRectF portA, portB;         // the sleeve's openings to lines A and B
    QPointF supplyIn, returnOut; // pump and tank connections
    // Cylinder.
    QRectF bore;
    PistonPlace piston;
    QRectF pistonRect, rodLeft, rodRight, chamber1, chamber2;
    QColor chamber1Colour, chamber2Colour;
    PressureBand chamber1Band = PressureBand::Normal, chamber2Band = PressureBand::Normal;
    QRectF load, ground, wall;
    QRectF ruler;            // the zoomed position ruler under the ground (-range .. range)
    double rulerPointer = 0; // x of y on it
    QRectF lineA, lineB;     // the vertical parts of lines A and B
    // Marks.
    bool lockShown = false; // stuck: a lock on the load and on the free-body block
    QRectF lockOnLoad, lockOnBlock;
    bool stopHitLow = false, stopHitHigh = false;
    // Arrows.
    std::array<SceneArrow, flowCount> flows;
    SceneArrow velocity;
    // Free-body diagram.
    QRectF block; // the load as a free body
    std::array<SceneForce, forceCount> forces;
    QRectF marginBar;      // |F_d| against f_s
    double marginFill = 0; // |F_d| / f_s, clamped to [0, 1.2]
    // The pressure legend: a bar from 0 (bottom) to P_s (top), swatches above supply and cavitation.
    QRectF legendBar, legendAbove, legendCavitation;
    double legendY(double p) const { return legendBar.bottom() - p * legendBar.height(); }
};

ServoScene buildScene(const ServoState& state, const ServoGeometry& geometry, double forceScale);

QColor toQColor(Rgb c);

} // namespace hsui::servo
