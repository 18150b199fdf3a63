// The animated servo's picture painted from its scene (servoscene.hpp) with QPainter alone (Qt Gui,
// no Widgets), so that the GUI's tab, its PNG/SVG export, exported slides and the frames of an
// animation (also headless, `hydroservo-cli animate`) draw the same picture. The canvas is scaled
// uniformly into the target and centred; the labels are in the given units.
#pragma once

#include "figurerenderer.hpp"
#include "servoscene.hpp"

#include <QRectF>

class QPainter;

namespace hsui {

// textScale enlarges every label (Present mode's 1.6x; 1 elsewhere), the drawing itself unchanged.
void paintServo(QPainter& painter, const servo::ServoScene& scene, const FigureUnits& units, const QRectF& target,
                double textScale = 1.0);

} // namespace hsui
