// Slide-ready pages, composed in one place for the GUI's Export figure and Export animation, the
// CLI's `figures --views ...` and `animate`, and every frame of an animation: a title at the top,
// the animated servo at the left (when chosen), the chosen time plots at the right (the figure
// renderer's panels: any of v, y, p1, p2 and the friction view's forces F_f and F_d against
// +-f_s) with, under them, the friction views' XY plots when chosen (xyfigure.hpp: F_f against v
// with the law's characteristic, and the phase portrait v against y), and a caption at the bottom
// (by default the parameters that differ from the preset).
// No UI hints: nothing of the screen (mouse hints, buttons) is drawn, only what a slide shows.
//
//   size     pixels, or centimetres at a DPI (pixelsOf); each side in [minSlideSide, maxSlideSide]
//   range    the GUI's window, the last N input cycles of the run, or from t0 to t1 (slideRange)
//   views    "servo,v,y,p1,p2,friction,fv,phase" (parseViews); friction = the two time panels F_f
//            and F_d, fv = F_f against v, phase = v against y
//   formats  PNG (ARGB image), SVG (vectors, text as text), PDF (vectors, page of the size at the DPI)
//
// An animation frame is the static part (title, caption, plots over the range) painted once and
// the instant (the servo at t, a cursor line over the plots and the point of t on the XY plots)
// painted over it (animation.hpp).
#pragma once

#include "figurerenderer.hpp"
#include "figurewindow.hpp"
#include "xyfigure.hpp"

#include "parameters.hpp"
#include "signals.hpp"

#include <QImage>
#include <QRectF>
#include <QSize>
#include <QString>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

class QPainter;

namespace hsui {

inline constexpr int minSlideSide = 64;
inline constexpr int maxSlideSide = 8000;
inline constexpr double minSlideDpi = 10;
inline constexpr double maxSlideDpi = 2400;

// What a slide shows: the animated servo or not, the time panels top to bottom, and the XY plots
// left to right (xyViewKeys: "fv", "phase").
struct SlideViews {
    bool servo = false;
    std::vector<std::string> panels = defaultPanelKeys;
    std::vector<std::string> xy{};
    bool empty() const { return !servo && panels.empty() && xy.empty(); }
    bool operator==(const SlideViews&) const = default;
};
// The view names, in the order of a list: servo, v, y, p1, p2, friction, fv, phase.
inline const std::vector<std::string> slideViewNames = {"servo", "v", "y", "p1", "p2", "friction", "fv", "phase"};
// "servo,v,friction,fv" -> views (panels and XY plots in the canonical order); an error naming the
// bad name and the valid ones, or "no view" for an empty list.
std::optional<SlideViews> parseViews(const QString& text, std::string& error);
QString viewsText(const SlideViews& views);

// A slide's size in pixels: width x height in pixels, or in centimetres at dpi. Empty and an
// error naming the value and the valid range when a side or the DPI is out of range.
std::optional<QSize> pixelsOf(double width, double height, bool centimetres, double dpi, std::string& error);

// Which part of the run a slide shows.
enum class RangeKind { Window, LastCycles, Between };
struct SlideRange {
    RangeKind kind = RangeKind::Window;
    double cycles = 3;       // LastCycles: input periods
    double from = 0, to = 0; // Between: nondimensional time
};
// The window of `range` for a run spanning [start, end] (the shown window for RangeKind::Window).
// Empty and an error when it is empty, outside the run, or the input has no period (a step input
// with LastCycles).
std::optional<TimeWindow> slideRange(const SlideRange& range, const hs::Parameters& p, double start, double end,
                                     TimeWindow shown, std::string& error);

// The caption: the numeric (and choice) parameters of p that differ from the reference, as
// "symbol = value unit" in the figure's units: "Differs from preset default: M = 2, f_c = 0.3".
// Without a preset (presetName empty) the reference is the defaults ("No preset; differs from the
// defaults: ..."). Nothing differs: "Parameters of preset default".
QString parameterCaption(const hs::Parameters& p, const hs::Parameters& reference, const QString& presetName,
                         const FigureUnits& units);

struct Slide {
    QString title;
    QString caption;
    Figure figure; // the plots: curves, window, units, panels (its title unused)
    bool servo = false;
    hs::Parameters parameters;            // of the run the servo shows (geometry, force scale)
    std::span<const hs::Sample> servoRun; // the samples the servo's instant is read from
    double servoTime = 0;                 // the instant the servo and the cursor line show
    // The exact state at servoTime (the time cursor's: an event's own state, v = 0 and |F_d| = f_s
    // at a breakaway); unset: sampleAt(servoRun, servoTime). Only used at that instant.
    std::optional<hs::Sample> instant;
    bool cursor = false; // draw the cursor line at servoTime over the plots
    // A line of text under the title naming the instant: its time, the state (stuck, slipping, at
    // an end stop) and |F_d|/f_s (instantText); figures at an instant, not animations.
    bool instantLine = false;
    std::vector<double> marks;   // the timeline's marks (nondimensional), dashed on the plots
    std::vector<std::string> xy; // the XY plots, left to right (xyViewKeys)
    // Owns the events a curve's `events` span may point to (copies of a slide share it).
    std::shared_ptr<const std::vector<hs::Event>> eventStore;
};

// The state of the slide at time t: its exact instant when t is servoTime, else sampleAt.
hs::Sample slideSample(const Slide& slide, double t);
// "t = 33.09 s · stuck · |F_d|/f_s = 0.87" in the slide's units (the line under the title).
QString instantText(const Slide& slide, const hs::Sample& s);

// Give a slide its views: the servo, the panels, the XY plots, and the +-f_s lines of the driving-force panel
// where f_s is a constant of slide.parameters (no seal friction, not LuGre). Set the parameters first.
void setViews(Slide& slide, const SlideViews& views);

// Where the parts go on a page of `size`.
struct SlideLayout {
    double scale = 1;
    QRectF title, instant, caption, servo, plots;
    FigureLayout figure;      // the panels in page coordinates
    std::vector<XYLayout> xy; // the XY plots, in page coordinates (a row under the time panels)
};
SlideLayout layoutSlide(const Slide& slide, QSize size);

// The servo's state at time t: the recorded sample at t, interpolated linearly between the two
// around it (the mode and the cavitation flags of the earlier one); when the mode or a cavitation
// flag changes between them, the nearer of the two as it is (no blend across a jump).
hs::Sample sampleAt(std::span<const hs::Sample> samples, double t);

// The whole slide; or its static part (everything but the servo and the cursor) and its instant.
void paintSlide(QPainter& painter, const Slide& slide, QSize size);
void paintSlideStatic(QPainter& painter, const Slide& slide, const SlideLayout& layout, QSize size);
void paintSlideInstant(QPainter& painter, const Slide& slide, const SlideLayout& layout, double t);

QImage renderSlide(const Slide& slide, QSize size);
// PNG, SVG or PDF bytes (dpi: the PDF's page size and the PNG's resolution tag); empty on failure.
QByteArray encodeSlide(const Slide& slide, QSize size, FigureFormat format, double dpi = 96);
// Written atomically; empty, or a message naming the file.
std::string saveSlide(const Slide& slide, QSize size, FigureFormat format, double dpi, const QString& path);
// The format of a file name's suffix (png, svg, pdf), or empty.
std::optional<FigureFormat> formatOfSuffix(const QString& path);

} // namespace hsui
