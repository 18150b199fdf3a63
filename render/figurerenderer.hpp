// Static figures of a run or a family of runs, drawn with QPainter alone (Qt Gui, no Widgets, no
// Charts), so that the command line can render them headlessly: the four time-aligned panels of
// the GUI (velocity, displacement, P1, P2, one shared time axis), stuck intervals shaded,
// end-stop contacts as a strip at the top and cavitation as a strip at the bottom of the pressure
// panels, ticks and axis titles with units, a title, and for a family one curve per member with a
// legend. Output: a QImage, PNG or SVG bytes, or a file written atomically (hs::AtomicFile).
//
// A single run shades its stuck intervals over the full height of every panel, as the GUI does.
// In a family every member has its own lane: a thin strip of the member's colour along the top of
// each panel, so that the stick phases of the members can be told apart. A family figure may carry
// the live run of the GUI, drawn over the members in style::liveOverFamilyColor with the last lane.
// The time window (figurewindow.hpp) and the display units are the caller's, so that the GUI
// exports what its plots show.
#pragma once

#include "figurewindow.hpp"
#include "signals.hpp"
#include "simulator.hpp"

#include <QByteArray>
#include <QImage>
#include <QRectF>
#include <QSize>
#include <QString>

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

class QPainter;

namespace hsui {

// One curve of a figure: a label for the legend and the samples (owned by the caller).
struct FigureCurve {
    FigureCurve() = default;
    FigureCurve(QString text, std::span<const hs::Sample> run, std::span<const hs::Event> transitions = {})
        : label(std::move(text)), samples(run), events(transitions)
    {
    }
    QString label;
    std::span<const hs::Sample> samples;
    // The run's events (time order; may be empty): the stuck shading runs from the exact stick to
    // the exact breakaway (decimate.hpp snapRuns), not from the first to the last stuck sample.
    std::span<const hs::Event> events;
};

// The units of the axes and labels: display value = nondimensional value * factor(dim), named
// unit(dim) (default: nondimensional, the units of the signal and parameter tables). The GUI fills
// it from its DisplayUnits (study/family.hpp figureUnits), the CLI from --physical.
struct FigureUnits {
    std::function<double(hs::PhysicalDim)> factorOf; // unset: 1
    std::function<QString(hs::PhysicalDim)> unitOf;  // unset or empty result: the table's unit
    double factor(hs::PhysicalDim dim) const { return factorOf ? factorOf(dim) : 1.0; }
    QString unit(hs::PhysicalDim dim, std::string_view nondimensional) const;
    double time() const { return factor(hs::PhysicalDim::Time); }
    QString timeUnit() const;
};

// The signals a figure can plot against time, top to bottom in this order when chosen: the GUI's
// four plots and the friction view's two forces (F_f, and F_d against +-f_s).
inline const std::vector<std::string> allPanelKeys = {"v", "y", "p1", "p2", "friction", "driving_force"};
inline const std::vector<std::string> defaultPanelKeys = {"v", "y", "p1", "p2"};

struct Figure {
    QString title;
    QString subtitle;                 // one line under the title (may be empty)
    std::vector<FigureCurve> curves;  // one: a single run; more: a family
    FigureCurve live;                 // a family's live run over the members (no samples: none)
    std::optional<TimeWindow> window; // the time range shown (unset: all of every curve)
    FigureUnits units;
    std::vector<std::string> panels = defaultPanelKeys; // signal keys, top to bottom (allPanelKeys)
    std::optional<double> stictionLine{};               // f_s: dashed +-f_s on the driving-force panel (unset: none)
    bool family() const { return curves.size() > 1; }
    bool hasLive() const { return family() && !live.samples.empty(); }
};

// Where the panels are, for a figure of a given size: the plot areas (top to bottom, as
// Figure::panels) and the shared time range (nondimensional).
struct FigureLayout {
    std::vector<QRectF> panels;
    double t0 = 0, t1 = 1;
    double xAt(double t) const;
};

enum class FigureFormat { Png, Svg, Pdf };

FigureLayout layoutFigure(const Figure& figure, QSize size);

// Draw the whole figure into the rectangle (0, 0, size) of the painter.
void paintFigure(QPainter& painter, const Figure& figure, QSize size);

// A painting as an image of `size` (ARGB32, white background); figures and slides are drawn so.
QImage renderPainting(QSize size, const std::function<void(QPainter&)>& paint);

// The figure as an image (ARGB32, white background).
QImage renderFigure(const Figure& figure, QSize size);

// A painting of `size` pixels encoded as PNG (an ARGB image on white, tagged with dpi), SVG or PDF
// (a page of size at dpi); empty on failure. Figures and slides (slide.hpp) are encoded by it.
QByteArray encodePainting(QSize size, FigureFormat format, double dpi, const QString& title, const QString& description,
                          const std::function<void(QPainter&)>& paint);

// encodePainting written to path atomically; an error message naming `what` and the file, or empty.
std::string savePainting(QSize size, FigureFormat format, double dpi, const QString& title, const QString& description,
                         const std::function<void(QPainter&)>& paint, const QString& path, std::string_view what);

// A figure of any kind (Figure, MapFigure, Slide) that paint() draws whole at `size`, as an image,
// encoded bytes or a file, with its title and `description` as the file's metadata: the one way
// every kind is rendered, encoded and saved.
template <class F> struct Painting {
    void (*paint)(QPainter&, const F&, QSize);
    const F& figure;
    QSize size;
    QString description;
    double dpi = 96;

    std::function<void(QPainter&)> painter() const
    {
        return [this](QPainter& p) { paint(p, figure, size); };
    }
    QImage render() const { return renderPainting(size, painter()); }
    QByteArray encode(FigureFormat format) const
    {
        return encodePainting(size, format, dpi, figure.title, description, painter());
    }
    std::string save(FigureFormat format, const QString& path, std::string_view what) const
    {
        return savePainting(size, format, dpi, figure.title, description, painter(), path, what);
    }
};

// The figure encoded as PNG, SVG or PDF; empty on failure.
QByteArray encodeFigure(const Figure& figure, QSize size, FigureFormat format);

// Write the figure to path atomically; an error message naming the file, or empty on success.
std::string saveFigure(const Figure& figure, QSize size, FigureFormat format, const QString& path);

} // namespace hsui
