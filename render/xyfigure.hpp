// The friction views' two XY plots, drawn with QPainter alone for slides and their animations (the
// GUI draws the same plots live in friction/frictionviews.*):
//   fv     the friction force against velocity (the paper's Fig. 4): the run's (v, F_f) over the
//          slide's range, and over it the static characteristic of the law (model/friction.hpp:
//          the sliding branches and the stick band from -f_s to +f_s at v = 0, at the pressures of
//          the range's last sample);
//   phase  velocity against displacement: the run's (y, v) over the range, and a ring where each
//          stick phase held the piston.
// A family draws one trajectory per member in the family's colours (and the live run over them).
// The axes span what is drawn (and the stick band), with round ticks in the figure's units. An
// animation frame adds the point of its instant (paintXYInstant).
#pragma once

#include "figurerenderer.hpp"

#include "parameters.hpp"
#include "signals.hpp"

#include <QPointF>
#include <QRectF>

#include <string>
#include <vector>

class QPainter;

namespace hsui {

inline const std::vector<std::string> xyViewKeys = {"fv", "phase"};

struct XYLayout {
    std::string key;                         // "fv" or "phase"
    QRectF frame;                            // the whole panel: title, axes and plot area
    QRectF area;                             // the plot area
    double x0 = -1, x1 = 1, y0 = -1, y1 = 1; // the axes' ranges, in display units
    double scale = 1;
    // A point in display units -> page coordinates.
    QPointF map(double x, double y) const;
};

// The panel of `key` in `frame`: its plot area and axes over the figure's curves within its window.
XYLayout layoutXY(const std::string& key, const Figure& figure, const hs::Parameters& p, QRectF frame, double scale);

// The panel without its instant: title, axes, ticks, trajectories, characteristic or stick rings.
void paintXY(QPainter& painter, const XYLayout& layout, const Figure& figure, const hs::Parameters& p);

// The point of the sample s (the state at an animation frame's instant) on the panel.
void paintXYInstant(QPainter& painter, const XYLayout& layout, const hs::Sample& s, const FigureUnits& units);

// The display coordinates of a sample on the panel of `key`: (v, F_f) or (y, v).
QPointF xyOf(const std::string& key, const hs::Sample& s, const FigureUnits& units);

} // namespace hsui
