// The frozen runs of one plot (a family's members, a pinned reference: staticlayer.hpp), painted
// by the plot itself rather than by Qt Charts, and rasterized off the GUI thread.
//
// (decision) As QLineSeries, the 4 x 32 curves of a family cost the GUI thread 0.2 s each time the
// family arrived (and again on every change of the window or of a value axis): Qt Charts rebuilds
// every series' geometry and strokes a hit-test shape for it (QPainterPathStroker) whenever its
// points or an axis change, though nothing here hit-tests a curve (docs/performance.md). Now each
// plot holds the curves' decimated points (at most two a pixel column, render/decimate.hpp) and a
// thread of its own paints them into an image of the plot area with the same pens; the plot shows
// the image of its current window, value range and size. Until that image is ready (some tens of
// ms) the plot shows the last image of the same runs mapped onto the new window (a scrolling
// reference moves with the window, a rescaled axis stretches it for a frame), or nothing when the
// runs are new. Painting into a file (PNG, SVG, the --screenshot) paints the curves directly, as
// vectors.
#pragma once

#include <QImage>
#include <QList>
#include <QPen>
#include <QPointF>
#include <QRectF>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

class QPainter;

namespace hsui {

// One frozen curve in a plot: its pen and its points (display units, time order).
struct FrozenCurve {
    QPen pen;
    QList<QPointF> points;
};

// Where the curves are drawn: the display window [t0, t1] x [v0, v1] onto the plot area.
struct FrozenMapping {
    double t0 = 0, t1 = 1, v0 = 0, v1 = 1;
    QRectF area;
    bool operator==(const FrozenMapping&) const = default;
};

// Paint the curves with the mapping of SignalChart's live curves, values far outside the plot
// clamped; clipped (by the caller) to frozenClip, the plot area and half a pixel to the right and
// below, as Qt Charts clipped its series (so that a line along the area's edge shows).
QRectF frozenClip(const QRectF& area);
void paintFrozenCurves(QPainter& painter, const std::vector<FrozenCurve>& curves, const FrozenMapping& mapping);

// A thread that paints frozen curves into images, the newest request first: a request that has
// not started yet is replaced by the next one, so a busy plot never queues work.
class FrozenRaster {
public:
    // What an image shows: the curves' version (a change of points or pens), the runs they belong
    // to (`content`: the same runs redrawn for another window keep it), the mapping, the
    // device-pixel ratio.
    struct Key {
        std::uint64_t version = 0;
        std::uint64_t content = 0;
        FrozenMapping mapping;
        double dpr = 1;
        bool operator==(const Key&) const = default;
    };
    struct Image {
        Key key;
        QImage image; // of frozenClip(mapping.area) in device pixels, transparent where no curve is
    };

    // `ready` is called on the raster's thread after each image (it may only post to the GUI).
    explicit FrozenRaster(std::function<void()> ready);
    ~FrozenRaster();
    FrozenRaster(const FrozenRaster&) = delete;
    FrozenRaster& operator=(const FrozenRaster&) = delete;

    // Paint these curves for `key` (unless that key is the one requested or done already).
    void request(const Key& key, std::vector<FrozenCurve> curves);
    // The newest finished image (none before the first).
    std::optional<Image> latest() const;
    // Images painted so far (for tests).
    std::uint64_t painted() const;
    // Block until no request is waiting or being painted (for tests and measurements).
    void waitIdle() const;

private:
    void run();

    std::function<void()> m_ready;
    mutable std::mutex m_mutex;
    mutable std::condition_variable m_wake;
    std::optional<Key> m_wanted; // the newest request, waiting or being painted or done
    std::vector<FrozenCurve> m_curves;
    bool m_waiting = false; // m_wanted has not been started
    bool m_busy = false;
    std::optional<Image> m_latest;
    std::uint64_t m_painted = 0;
    bool m_stop = false;
    std::thread m_thread;
};

// The frozen curves of one plot, layer by layer, and their images: SignalChart's part.
class FrozenCurves {
public:
    // `ready` is called on the raster's thread when an image is done (it may only post a repaint).
    explicit FrozenCurves(std::function<void()> ready);
    ~FrozenCurves();

    // A layer's curves (`layer` only names it), drawn in the order of `depth`, lower first;
    // `content` changes when the layer's runs do (not when they are redrawn for another window).
    // No curves: the layer has none in this plot.
    void set(const void* layer, int depth, std::uint64_t content, std::vector<FrozenCurve> curves);
    // All curves in the order of drawing.
    std::vector<FrozenCurve> curves() const;
    int count() const;
    // Paint them onto the plot area of `mapping`: into a file as vectors; on screen the image for
    // this mapping, asked of the raster when it is not there (meanwhile the last image of the
    // same runs, mapped; none when the runs changed).
    void paint(QPainter& painter, const FrozenMapping& mapping, double dpr, bool toFile);
    // Whether the last paint on screen showed the image of its own mapping and of the curves set
    // since (true without curves).
    bool upToDate() const { return m_upToDate; }
    // For the tests: the image being painted or the last one, once it is done (null without one).
    QImage image() const;
    std::uint64_t imagesPainted() const { return m_raster ? m_raster->painted() : 0; }

private:
    struct Layer {
        const void* id = nullptr;
        int depth = 0;
        std::uint64_t content = 0;
        std::vector<FrozenCurve> curves;
    };
    std::vector<Layer> m_layers; // sorted by depth
    std::uint64_t m_version = 0;
    std::uint64_t m_content = 0;
    std::function<void()> m_ready;
    std::unique_ptr<FrozenRaster> m_raster; // made with the first curves
    bool m_upToDate = true;
};

} // namespace hsui
