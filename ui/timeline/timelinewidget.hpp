// The timeline under the plots: the whole recorded history on one time axis (not only the plotted
// window), with the state strip (slipping forward / backward, stuck, at a stop, cavitating: the
// share of each state in each pixel column), a tick per recorded event coloured by its kind, the
// plotted window as a frame, the two marks and the time cursor. Pressing or dragging on it pauses
// the run and moves the cursor (snapping to an event within a few pixels); the right button offers
// the marks and Live. The strip and the events are drawn into an image when the history changes,
// so a scrub repaints only the cursor over it.
#pragma once

#include "plot/band.hpp"
#include "timeline/statestrip.hpp"

#include <QColor>
#include <QImage>
#include <QWidget>

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace hsui {

class DisplayUnits;
class SimController;
class TimeCursor;

class TimelineWidget : public QWidget {
    Q_OBJECT
public:
    static constexpr int stripTop = 4;
    static constexpr int stripHeight = 14;
    static constexpr int eventTop = stripTop + stripHeight + 2;
    static constexpr int eventHeight = 9;
    static constexpr int snapPixels = 4;

    TimelineWidget(const SimController& controller, TimeCursor& cursor, const DisplayUnits& units,
                   QWidget* parent = nullptr);

    // Bring the strip up to date with the history (once per frame) and show the plotted window.
    void refresh(double windowFrom, double windowTo);

    // The recorded events in [t0, t1] as marks for the plots' time axis, in their kinds' colours;
    // with `columns`, at most one of each kind per column of that many (the plot's pixels).
    std::vector<Marker> markersIn(double t0, double t1, int columns = 0) const;

    // Time <-> x over the whole history (or the zoomed part of it), in widget pixels.
    TimeAxisMap map() const;
    // Zoom: the wheel zooms in and out about the time under the mouse (a factor of 1.25 a notch),
    // so that a single stick can be dragged through slowly; zoomed out to the whole history (or
    // "Whole history" in the menu) it follows the history again. The zoomed span stays inside the
    // recorded history. zoomTo(t0, t1) sets it; an empty optional: the whole history.
    void zoomTo(double t0, double t1);
    void zoomOut()
    {
        m_zoom.reset();
        rebuild();
        update();
    }
    std::optional<std::pair<double, double>> zoom() const { return m_zoom; }
    QRect stripRect() const;
    static QColor stateColor(StripState state);
    static QColor eventColor(hs::EventKind kind);

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    bool event(QEvent* event) override;

private:
    void scrubTo(double x);
    void rebuild();
    QString tipAt(double x) const;

    const SimController& m_controller;
    TimeCursor& m_cursor;
    const DisplayUnits& m_units;
    StateRuns m_runs;
    std::vector<std::array<float, kStripStates>> m_columns;
    QImage m_image; // strip and event ticks
    // What the image was drawn from.
    std::uint64_t m_drawnSamples = ~std::uint64_t(0);
    std::uint64_t m_drawnClears = ~std::uint64_t(0);
    std::size_t m_drawnEvents = 0;
    QSize m_drawnSize;
    double m_windowFrom = 0, m_windowTo = 0;
    std::optional<std::pair<double, double>> m_zoom;
};

} // namespace hsui
