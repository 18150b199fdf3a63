// A regime map (model/regime_map.hpp, docs/model.md 12) drawn with QPainter alone, for the GUI's
// Study > Regime map and for `hydroservo-cli map --png`: one picture, one code.
//
// - The cells: an image of the finest grid (at most maxMapImageSide pixels a side), each pixel the
//   colour of the evaluated point nearest to it in grid units, so that a refined map shows its
//   quadtree leaves at their own size and a map still filling in shows what is known so far.
//   Drawn as one image (nearest-neighbour scaling), never a shape per cell.
// - Colour: by class (a legend of the classes present) or by a metric (a colour bar from the
//   metric's smallest to its largest value over the points that ran, a perceptual blue-to-yellow
//   ramp); a point that did not run is light grey.
// - Axes: the parameters' values in the figure's units (a parameter axis through its physical
//   dimension, a physical.KEY axis in SI), linear or logarithmic as the map's axis is, with round
//   ticks; the axis titles name the key, the symbol and the unit.
// - Overlays: the analytic lines of map_overlay.hpp, with a legend entry each.
// - The GUI's hover: one point ringed (MapFigure::highlight).
#pragma once

#include "figurerenderer.hpp"

#include "map_overlay.hpp"
#include "regime_map.hpp"

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QSize>
#include <QString>

#include <array>
#include <optional>
#include <string>
#include <vector>

class QPainter;

namespace hsui {

inline constexpr int maxMapImageSide = 1025;

struct MapFigure {
    QString title;
    QString subtitle;
    hs::MapOptions options;           // the axes and the grid (finestPoints)
    std::vector<hs::MapPoint> points; // the points run so far, in any order
    std::string metric;               // empty: colour by class; else a metric of mapMetricTable()
    std::vector<hs::OverlayLine> overlays;
    FigureUnits units;
    std::optional<std::size_t> highlight; // index into points: ringed
};

// The colour of a class (None: light grey).
QColor regimeColor(hs::Regime r);
// The colour of a metric's value at fraction f in [0, 1] of its range.
QColor metricColor(double f);

// How an axis shows: the display factor (display value = value * factor) and the title.
struct MapAxisView {
    double factor = 1;
    QString title; // "stiction f_s (N)"
    QString unit;  // "N"
};
MapAxisView mapAxisView(const hs::MapAxis& axis, const FigureUnits& units);

// The fraction in [0, 1] of a value along an axis (the inverse of hs::axisValue).
double axisFraction(const hs::MapAxis& axis, double value);

struct MapLayout {
    QRectF area;   // the plot area
    QRectF legend; // the class legend or the colour bar, right of the area
    double scale = 1;
    // Fractions along the axes (x right, y up) -> page coordinates, and back (nullopt outside).
    QPointF at(double fx, double fy) const;
    std::optional<std::array<double, 2>> fractionsAt(QPointF page) const;
};
MapLayout layoutMap(const MapFigure& figure, QSize size);

// The cells as an image (see the header): side min(finestPoints, maxMapImageSide); transparent
// where nothing has run yet.
QImage mapCellImage(const MapFigure& figure);

// The point nearest (in grid units) to the fractions (fx, fy), or nullopt when none has run.
std::optional<std::size_t> nearestMapPoint(const MapFigure& figure, double fx, double fy);

// A point's values as lines of text (the GUI's hover, a tooltip): its two parameter values in the
// figure's units, the class and every metric.
QString describeMapPoint(const MapFigure& figure, const hs::MapPoint& point);

void paintMap(QPainter& painter, const MapFigure& figure, QSize size);
QImage renderMap(const MapFigure& figure, QSize size);
QByteArray encodeMap(const MapFigure& figure, QSize size, FigureFormat format);
// Written atomically; an error message naming the file, or empty on success.
std::string saveMap(const MapFigure& figure, QSize size, FigureFormat format, const QString& path);

} // namespace hsui
