// Frozen curves painted into an image on a thread of their own (see frozencurves.hpp).
#include "plot/frozencurves.hpp"

#include <QLineF>
#include <QPainter>
#include <QPolygonF>

#include <algorithm>
#include <cmath>

namespace hsui {

QRectF frozenClip(const QRectF& area)
{
    return area.adjusted(0, 0, 0.5, 0.5);
}

void paintFrozenCurves(QPainter& painter, const std::vector<FrozenCurve>& curves, const FrozenMapping& m)
{
    const QRectF& area = m.area;
    if (!(m.t1 > m.t0) || !(m.v1 > m.v0) || area.isEmpty())
        return;
    const double sx = area.width() / (m.t1 - m.t0), sy = area.height() / (m.v1 - m.v0);
    QPolygonF polyline;
    QList<QLineF> lines;
    painter.setBrush(Qt::NoBrush);
    for (const FrozenCurve& curve : curves) {
        if (curve.points.size() < 2)
            continue;
        polyline.resize(curve.points.size());
        for (qsizetype i = 0; i < curve.points.size(); ++i) {
            const QPointF& p = curve.points[i];
            polyline[i] = QPointF(area.left() + (p.x() - m.t0) * sx,
                                  std::clamp(area.top() + (m.v1 - p.y()) * sy, area.top() - 1e4, area.bottom() + 1e4));
        }
        painter.setPen(curve.pen);
        // A solid line segment by segment, as Qt Charts drew its series: as one polyline, a wide
        // pen strokes the whole zigzag of a dense curve (two points a pixel column) as one
        // self-overlapping outline, which cost 45 ms a curve at a 476-pixel plot of the whole
        // run, against 0.5 ms for its segments. A dashed line stays one polyline, so that the
        // dashes run on across the points (Qt Charts did the same).
        if (curve.pen.style() == Qt::SolidLine) {
            lines.resize(polyline.size() - 1);
            for (qsizetype i = 0; i + 1 < polyline.size(); ++i)
                lines[i] = QLineF(polyline[i], polyline[i + 1]);
            painter.drawLines(lines);
        } else {
            painter.drawPolyline(polyline);
        }
    }
}

FrozenRaster::FrozenRaster(std::function<void()> ready) : m_ready(std::move(ready))
{
    m_thread = std::thread([this] { run(); });
}

FrozenRaster::~FrozenRaster()
{
    {
        const std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_wake.notify_all();
    m_thread.join();
}

void FrozenRaster::request(const Key& key, std::vector<FrozenCurve> curves)
{
    {
        const std::lock_guard lock(m_mutex);
        if (m_wanted && *m_wanted == key)
            return;
        m_wanted = key;
        m_curves = std::move(curves);
        m_waiting = true;
    }
    m_wake.notify_all();
}

std::optional<FrozenRaster::Image> FrozenRaster::latest() const
{
    const std::lock_guard lock(m_mutex);
    return m_latest;
}

std::uint64_t FrozenRaster::painted() const
{
    const std::lock_guard lock(m_mutex);
    return m_painted;
}

void FrozenRaster::waitIdle() const
{
    std::unique_lock lock(m_mutex);
    m_wake.wait(lock, [this] { return m_stop || (!m_waiting && !m_busy); });
}

void FrozenRaster::run()
{
    std::unique_lock lock(m_mutex);
    for (;;) {
        m_wake.wait(lock, [this] { return m_stop || m_waiting; });
        if (m_stop)
            return;
        const Key key = *m_wanted;
        const std::vector<FrozenCurve> curves = std::move(m_curves);
        m_curves.clear();
        m_waiting = false;
        m_busy = true;
        lock.unlock();

        // The plot area from its top left corner, in device pixels (cosmetic pens keep their
        // width in device pixels, as in the plot's own painting), and the half pixel more of
        // frozenClip.
        const QRectF& area = key.mapping.area;
        const QRectF clip = frozenClip(QRectF(QPointF(0, 0), area.size()));
        const QSize pixels(std::max(1, static_cast<int>(std::ceil(clip.width() * key.dpr))),
                           std::max(1, static_cast<int>(std::ceil(clip.height() * key.dpr))));
        QImage image(pixels, QImage::Format_ARGB32_Premultiplied);
        image.setDevicePixelRatio(key.dpr);
        image.fill(Qt::transparent);
        {
            QPainter painter(&image);
            painter.setClipRect(clip);
            FrozenMapping local = key.mapping;
            local.area = QRectF(QPointF(0, 0), area.size());
            paintFrozenCurves(painter, curves, local);
        }

        lock.lock();
        m_latest = Image{key, std::move(image)};
        ++m_painted;
        m_busy = false;
        m_wake.notify_all();
        lock.unlock();
        m_ready();
        lock.lock();
    }
}

FrozenCurves::FrozenCurves(std::function<void()> ready) : m_ready(std::move(ready)) {}

FrozenCurves::~FrozenCurves() = default;

void FrozenCurves::set(const void* layer, int depth, std::uint64_t content, std::vector<FrozenCurve> curves)
{
    auto it = std::find_if(m_layers.begin(), m_layers.end(), [layer](const Layer& l) { return l.id == layer; });
    if (curves.empty()) {
        if (it == m_layers.end())
            return;
        m_layers.erase(it);
        ++m_content;
        ++m_version;
        m_upToDate = m_layers.empty();
        return;
    }
    m_upToDate = false; // until a paint shows them
    if (it == m_layers.end()) {
        it = m_layers.insert(std::upper_bound(m_layers.begin(), m_layers.end(), depth,
                                              [](int d, const Layer& l) { return d < l.depth; }),
                             Layer{layer, depth, content, {}});
        ++m_content;
    } else if (it->content != content) {
        it->content = content;
        ++m_content;
    }
    it->curves = std::move(curves);
    ++m_version;
    if (!m_raster)
        m_raster = std::make_unique<FrozenRaster>(m_ready);
}

std::vector<FrozenCurve> FrozenCurves::curves() const
{
    std::vector<FrozenCurve> all;
    for (const Layer& layer : m_layers)
        all.insert(all.end(), layer.curves.begin(), layer.curves.end());
    return all;
}

int FrozenCurves::count() const
{
    std::size_t n = 0;
    for (const Layer& layer : m_layers)
        n += layer.curves.size();
    return static_cast<int>(n);
}

void FrozenCurves::paint(QPainter& painter, const FrozenMapping& mapping, double dpr, bool toFile)
{
    m_upToDate = true;
    if (m_layers.empty())
        return;
    painter.save();
    painter.setClipRect(frozenClip(mapping.area));
    if (toFile) {
        paintFrozenCurves(painter, curves(), mapping);
        painter.restore();
        return;
    }
    const FrozenRaster::Key key{m_version, m_content, mapping, dpr};
    m_raster->request(key, curves());
    const std::optional<FrozenRaster::Image> done = m_raster->latest();
    if (done && done->key == key) {
        painter.drawImage(mapping.area.topLeft(), done->image);
    } else {
        m_upToDate = false;
        // The same runs for another window or value range: the old image where its window falls
        // now, until the new one is ready.
        const FrozenMapping& m = mapping;
        const FrozenMapping& old = done ? done->key.mapping : m;
        if (done && done->key.content == key.content && m.t1 > m.t0 && m.v1 > m.v0) {
            const double sx = m.area.width() / (m.t1 - m.t0), sy = m.area.height() / (m.v1 - m.v0);
            const QRectF target(QPointF(m.area.left() + (old.t0 - m.t0) * sx, m.area.top() + (m.v1 - old.v1) * sy),
                                QPointF(m.area.left() + (old.t1 - m.t0) * sx, m.area.top() + (m.v1 - old.v0) * sy));
            if (target.isValid())
                painter.drawImage(target, done->image);
        }
    }
    painter.restore();
}

QImage FrozenCurves::image() const
{
    if (!m_raster)
        return {};
    m_raster->waitIdle();
    const std::optional<FrozenRaster::Image> done = m_raster->latest();
    return done ? done->image : QImage();
}

} // namespace hsui
