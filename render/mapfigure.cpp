// A regime map drawn with QPainter (mapfigure.hpp).
#include "mapfigure.hpp"

#include "figurestyle.hpp"

#include "parameters.hpp"
#include "qtext.hpp"
#include "text.hpp"
#include "units.hpp"

#include <QFontMetricsF>
#include <QLinearGradient>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <deque>

namespace hsui {

namespace {

// Font pixel sizes at scale 1 (a 1000 x 750 map).
constexpr double titlePx = 22, subtitlePx = 14, axisTitlePx = 16, tickPx = 14, legendPx = 14;

QFont font(double px, bool bold = false)
{
    QFont f;
    f.setPixelSize(std::max(6, static_cast<int>(std::lround(px))));
    f.setBold(bold);
    return f;
}

// Where the points that ran sit on the metric's colour ramp.
struct MetricRange {
    const hs::MapMetricSpec* spec = nullptr;
    double lo = 0, hi = 1;
    bool any = false;
};

bool ran(const hs::MapPoint& p)
{
    return p.value.status == hs::RunStatus::Ok || p.value.status == hs::RunStatus::Failed;
}

MetricRange metricRange(const MapFigure& f)
{
    MetricRange r;
    r.spec = f.metric.empty() ? nullptr : hs::findMapMetric(f.metric);
    if (!r.spec)
        return r;
    for (const hs::MapPoint& p : f.points) {
        if (!ran(p))
            continue;
        const double v = r.spec->read(p.value.metrics);
        if (!std::isfinite(v))
            continue;
        r.lo = r.any ? std::min(r.lo, v) : v;
        r.hi = r.any ? std::max(r.hi, v) : v;
        r.any = true;
    }
    if (!r.any)
        r.lo = 0, r.hi = 1;
    return r;
}

QColor pointColor(const hs::MapPoint& p, const MetricRange& r)
{
    if (!r.spec)
        return regimeColor(p.value.regime);
    if (!ran(p))
        return regimeColor(hs::Regime::None);
    const double v = r.spec->read(p.value.metrics);
    return metricColor(r.hi > r.lo ? (v - r.lo) / (r.hi - r.lo) : 0.5);
}

// Ticks of an axis: (fraction, label) inside [0, 1].
struct Tick {
    double fraction;
    QString label;
    int mantissa = 0; // a log axis's tick: 1 to 9 times a power of ten
};

std::vector<Tick> axisTicks(const hs::MapAxis& axis, const MapAxisView& view, double pixels)
{
    std::vector<Tick> ticks;
    const double lo = axis.lo * view.factor, hi = axis.hi * view.factor;
    const double dmin = std::min(lo, hi), dmax = std::max(lo, hi);
    if (axis.log && dmin > 0) {
        // Decades, with 2 and 5 between them (or every digit when the axis spans under a decade).
        const bool narrow = dmax / dmin < 10;
        const std::vector<int> mantissas =
            narrow ? std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9} : std::vector<int>{1, 2, 5};
        for (int k = static_cast<int>(std::floor(std::log10(dmin))) - 1;
             k <= static_cast<int>(std::ceil(std::log10(dmax))); ++k)
            for (int m : mantissas) {
                const double d = m * std::pow(10.0, k);
                if (d >= dmin * (1 - 1e-9) && d <= dmax * (1 + 1e-9))
                    ticks.push_back({axisFraction(axis, d / view.factor), QString::number(d, 'g', 6), m});
            }
        // Too many for the length: keep the decades' 1s and 5s, then the 1s.
        const auto thin = [&](std::initializer_list<int> keep) {
            std::vector<Tick> kept;
            for (const Tick& t : ticks)
                if (std::find(keep.begin(), keep.end(), t.mantissa) != keep.end())
                    kept.push_back(t);
            if (kept.size() >= 2)
                ticks = kept;
        };
        const double room = std::max(2.0, pixels / 45);
        if (double(ticks.size()) > room)
            thin({1, 2, 5});
        if (double(ticks.size()) > room)
            thin({1, 5});
        if (double(ticks.size()) > room)
            thin({1});
        if (ticks.size() >= 2)
            return ticks;
        ticks.clear();
    }
    const double interval = style::tickInterval(dmin, dmax, std::clamp(static_cast<int>(pixels / 90), 2, 10));
    const int decimals = style::tickDecimals(interval);
    for (double d = std::ceil(dmin / interval - 1e-9) * interval; d <= dmax + 1e-9 * interval; d += interval) {
        const double shown = std::abs(d) < 1e-9 * interval ? 0.0 : d;
        ticks.push_back({axisFraction(axis, shown / view.factor), QString::number(shown, 'f', decimals)});
    }
    return ticks;
}

// The classes a legend lists: those of the points, in the order of hs::Regime.
std::vector<hs::Regime> classesPresent(const MapFigure& f)
{
    std::vector<bool> seen(static_cast<std::size_t>(hs::Regime::None) + 1, false);
    for (const hs::MapPoint& p : f.points)
        seen[static_cast<std::size_t>(p.value.regime)] = true;
    std::vector<hs::Regime> out;
    for (std::size_t k = 0; k < seen.size(); ++k)
        if (seen[k])
            out.push_back(static_cast<hs::Regime>(k));
    return out;
}

bool drawn(const hs::OverlayLine& line)
{
    return line.why.empty() && !line.segments.empty();
}

QPen overlayPen(const hs::OverlayLine& line, double scale, bool halo)
{
    QPen pen(halo ? QColor(255, 255, 255, 220) : QColor(10, 10, 10), (halo ? 5.0 : 2.2) * scale);
    pen.setCapStyle(Qt::RoundCap);
    pen.setJoinStyle(Qt::RoundJoin);
    if (!halo && line.name == "frictionless")
        pen.setDashPattern({4, 2.5});
    return pen;
}

struct Frame {
    MapLayout layout;
    QFont title, subtitle, axisTitle, tick, legend;
    QRectF titleRect, subtitleRect;
    MapAxisView xView, yView;
    std::vector<Tick> xTicks, yTicks;
};

Frame frame(const MapFigure& f, QSize size)
{
    Frame F;
    const double w = size.width(), h = size.height();
    const double s = std::clamp(std::min(w / 1000.0, h / 750.0), 0.75, 4.0);
    F.layout.scale = s;
    F.title = font(titlePx * s, true);
    F.subtitle = font(subtitlePx * s);
    F.axisTitle = font(axisTitlePx * s);
    F.tick = font(tickPx * s);
    F.legend = font(legendPx * s);
    F.xView = mapAxisView(f.options.x, f.units);
    F.yView = mapAxisView(f.options.y, f.units);
    const double gap = 8 * s;
    double top = gap;
    if (!f.title.isEmpty()) {
        const double th = QFontMetricsF(F.title).height();
        F.titleRect = QRectF(gap, top, w - 2 * gap, th);
        top += th + 2 * s;
    }
    if (!f.subtitle.isEmpty()) {
        const double sh = QFontMetricsF(F.subtitle).height();
        F.subtitleRect = QRectF(gap, top, w - 2 * gap, sh);
        top += sh;
    }
    top += gap;
    const QFontMetricsF tm(F.tick), am(F.axisTitle), lm(F.legend);
    // The legend's width: the widest entry, or the colour bar with its labels.
    double legendWidth = 0;
    if (!f.metric.empty()) {
        legendWidth =
            std::max(lm.horizontalAdvance(qs(f.metric)), 22 * s + gap + tm.horizontalAdvance(QStringLiteral("-0.000")));
    } else {
        for (hs::Regime r : classesPresent(f))
            legendWidth = std::max(legendWidth, 22 * s + gap + lm.horizontalAdvance(qs(hs::regimeName(r))));
    }
    for (const hs::OverlayLine& l : f.overlays)
        if (drawn(l))
            legendWidth = std::max(legendWidth, 28 * s + gap + lm.horizontalAdvance(qs(l.label)));
    legendWidth = std::min(legendWidth, w * 0.3);
    // A first guess of the area for the tick counts, then the y labels' width.
    const double bottomSpace = tm.height() + am.height() + 3 * gap;
    const double areaH = std::max(40.0, h - top - bottomSpace);
    F.yTicks = axisTicks(f.options.y, F.yView, areaH);
    double yLabelWidth = 0;
    for (const Tick& t : F.yTicks)
        yLabelWidth = std::max(yLabelWidth, tm.horizontalAdvance(t.label));
    const double left = gap + am.height() + gap + yLabelWidth + gap;
    const double right = legendWidth > 0 ? legendWidth + 3 * gap : 2 * gap;
    F.layout.area = QRectF(left, top, std::max(40.0, w - left - right), areaH);
    F.layout.legend = QRectF(F.layout.area.right() + 2 * gap, top, legendWidth, areaH);
    F.xTicks = axisTicks(f.options.x, F.xView, F.layout.area.width());
    return F;
}

void paintLegend(QPainter& painter, const MapFigure& f, const Frame& F, const MetricRange& range)
{
    const QRectF L = F.layout.legend;
    const double s = F.layout.scale;
    if (L.width() <= 0)
        return;
    const QFontMetricsF lm(F.legend), tm(F.tick);
    double y = L.top();
    painter.setFont(F.legend);
    if (range.spec) {
        painter.setPen(style::textColor);
        painter.drawText(QRectF(L.left(), y, L.width(), lm.height()), Qt::AlignLeft | Qt::AlignVCenter, qs(f.metric));
        y += lm.height() + 6 * s;
        const QRectF bar(L.left(), y, 22 * s, std::max(40.0, std::min(L.height() * 0.6, L.bottom() - y - 80 * s)));
        QLinearGradient g(bar.bottomLeft(), bar.topLeft());
        for (int k = 0; k <= 8; ++k)
            g.setColorAt(k / 8.0, metricColor(k / 8.0));
        painter.fillRect(bar, g);
        painter.setPen(QPen(style::plotFrame, 1));
        painter.setBrush(Qt::NoBrush);
        painter.drawRect(bar);
        painter.setFont(F.tick);
        painter.setPen(style::textColor);
        if (range.any) {
            const double lo = range.lo, hi = range.hi > range.lo ? range.hi : range.lo + 1;
            const double interval = style::tickInterval(lo, hi, 4);
            const int decimals = style::tickDecimals(interval);
            std::vector<double> values;
            for (double v = std::ceil(lo / interval - 1e-9) * interval; v <= hi + 1e-9 * interval; v += interval)
                values.push_back(v);
            if (values.size() < 2)
                values = {lo, hi};
            for (double v : values) {
                const double ty = bar.bottom() - (v - lo) / (hi - lo) * bar.height();
                painter.drawLine(QPointF(bar.right(), ty), QPointF(bar.right() + 4 * s, ty));
                const QString label = QString::number(std::abs(v) < 1e-9 * interval ? 0.0 : v, 'f', decimals);
                painter.drawText(QRectF(bar.right() + 6 * s, ty - tm.height() / 2, L.width(), tm.height()),
                                 Qt::AlignLeft | Qt::AlignVCenter, label);
            }
        }
        y = bar.bottom() + 12 * s;
    } else {
        for (hs::Regime r : classesPresent(f)) {
            const QRectF swatch(L.left(), y + 2 * s, 22 * s, lm.height() - 4 * s);
            painter.fillRect(swatch, regimeColor(r));
            painter.setPen(QPen(style::plotFrame, 1));
            painter.drawRect(swatch);
            painter.setPen(style::textColor);
            painter.drawText(QRectF(swatch.right() + 8 * s, y, L.width(), lm.height()),
                             Qt::AlignLeft | Qt::AlignVCenter, qs(hs::regimeName(r)));
            y += lm.height() + 4 * s;
        }
        y += 8 * s;
    }
    painter.setFont(F.legend);
    for (const hs::OverlayLine& l : f.overlays) {
        if (!drawn(l))
            continue;
        const double cy = y + lm.height() / 2;
        for (bool halo : {true, false}) {
            painter.setPen(overlayPen(l, s, halo));
            painter.drawLine(QPointF(L.left(), cy), QPointF(L.left() + 24 * s, cy));
        }
        painter.setPen(style::textColor);
        painter.drawText(QRectF(L.left() + 30 * s, y, L.width() - 30 * s, lm.height()),
                         Qt::AlignLeft | Qt::AlignVCenter, qs(l.label));
        y += lm.height() + 4 * s;
    }
}

} // namespace

QColor regimeColor(hs::Regime r)
{
    switch (r) {
    case hs::Regime::NoStick: return {150, 210, 130};
    case hs::Regime::StickSlip: return {45, 95, 195};
    case hs::Regime::Hunting: return {240, 140, 30};
    case hs::Regime::Settled: return {120, 200, 200};
    case hs::Regime::EndStops: return {140, 70, 160};
    case hs::Regime::Cavitating: return {200, 35, 45};
    case hs::Regime::None: break;
    }
    return {215, 215, 215};
}

QColor metricColor(double f)
{
    // A perceptual ramp from dark blue through teal and green to yellow (viridis' five stops).
    static const std::array<QColor, 5> stops = {QColor(68, 1, 84), QColor(59, 82, 139), QColor(33, 145, 140),
                                                QColor(94, 201, 98), QColor(253, 231, 37)};
    if (!std::isfinite(f))
        return regimeColor(hs::Regime::None);
    f = std::clamp(f, 0.0, 1.0) * (stops.size() - 1);
    const std::size_t k = std::min(stops.size() - 2, static_cast<std::size_t>(f));
    const double t = f - static_cast<double>(k);
    const auto mix = [t](int a, int b) { return static_cast<int>(std::lround(a + t * (b - a))); };
    return {mix(stops[k].red(), stops[k + 1].red()), mix(stops[k].green(), stops[k + 1].green()),
            mix(stops[k].blue(), stops[k + 1].blue())};
}

MapAxisView mapAxisView(const hs::MapAxis& axis, const FigureUnits& units)
{
    MapAxisView v;
    const std::string_view key = axis.key;
    QString symbol;
    if (key.starts_with("physical.")) {
        if (const hs::PhysicalKey* pk = hs::findPhysicalKey(key.substr(9))) {
            v.unit = qs(pk->unit);
            symbol = qs(pk->symbol);
        }
    } else if (const hs::ParamSpec* spec = hs::findParameter(key)) {
        v.factor = units.factor(spec->dim);
        v.unit = units.unit(spec->dim, spec->unit);
        symbol = qs(spec->symbol);
    } else if (key == "duration" || key == "output_step") {
        v.factor = units.time();
        v.unit = units.timeUnit();
    } else if (key == "cycles") {
        v.unit = QStringLiteral("-");
    }
    if (!(v.factor > 0) || !std::isfinite(v.factor))
        v.factor = 1;
    v.title = qs(key) + (symbol.isEmpty() ? QString() : QLatin1Char(' ') + symbol) +
              (v.unit.isEmpty() ? QString() : QStringLiteral(" (") + v.unit + QLatin1Char(')')) +
              (axis.log ? QStringLiteral(", log") : QString());
    return v;
}

double axisFraction(const hs::MapAxis& axis, double value)
{
    if (axis.log)
        return std::log(value / axis.lo) / std::log(axis.hi / axis.lo);
    return (value - axis.lo) / (axis.hi - axis.lo);
}

QPointF MapLayout::at(double fx, double fy) const
{
    return {area.left() + fx * area.width(), area.bottom() - fy * area.height()};
}

std::optional<std::array<double, 2>> MapLayout::fractionsAt(QPointF page) const
{
    if (!area.contains(page) || area.isEmpty())
        return std::nullopt;
    return std::array<double, 2>{(page.x() - area.left()) / area.width(), (area.bottom() - page.y()) / area.height()};
}

MapLayout layoutMap(const MapFigure& figure, QSize size)
{
    return frame(figure, size).layout;
}

namespace {

// Each pixel of a side x side image of the finest grid: the index of the nearest point that ran
// (4-neighbour distance, filled breadth first from every point at once), -1 where none has.
std::vector<int> owners(const MapFigure& f, int& side)
{
    const int finest = hs::finestPoints(f.options);
    side = std::clamp(finest, 1, maxMapImageSide);
    std::vector<int> owner(static_cast<std::size_t>(side) * side, -1);
    std::deque<int> queue;
    const double per = finest > 1 ? double(side - 1) / (finest - 1) : 0.0;
    for (std::size_t k = 0; k < f.points.size(); ++k) {
        const int px = static_cast<int>(std::lround(f.points[k].i * per));
        const int py = static_cast<int>(std::lround(f.points[k].j * per));
        if (px < 0 || py < 0 || px >= side || py >= side)
            continue;
        int& o = owner[static_cast<std::size_t>(py) * side + px];
        if (o < 0) {
            o = static_cast<int>(k);
            queue.push_back(py * side + px);
        }
    }
    while (!queue.empty()) {
        const int c = queue.front();
        queue.pop_front();
        const int cx = c % side, cy = c / side;
        const int o = owner[static_cast<std::size_t>(c)];
        for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
            const int nx = cx + dx, ny = cy + dy;
            if (nx < 0 || ny < 0 || nx >= side || ny >= side)
                continue;
            int& n = owner[static_cast<std::size_t>(ny) * side + nx];
            if (n < 0) {
                n = o;
                queue.push_back(ny * side + nx);
            }
        }
    }
    return owner;
}

} // namespace

QImage mapCellImage(const MapFigure& figure)
{
    int side = 0;
    const std::vector<int> owner = owners(figure, side);
    QImage image(side, side, QImage::Format_ARGB32);
    image.fill(Qt::transparent);
    const MetricRange range = metricRange(figure);
    std::vector<QRgb> colours(figure.points.size());
    for (std::size_t k = 0; k < figure.points.size(); ++k)
        colours[k] = pointColor(figure.points[k], range).rgba();
    for (int py = 0; py < side; ++py) {
        QRgb* line = reinterpret_cast<QRgb*>(image.scanLine(side - 1 - py));
        for (int px = 0; px < side; ++px)
            if (const int o = owner[static_cast<std::size_t>(py) * side + px]; o >= 0)
                line[px] = colours[static_cast<std::size_t>(o)];
    }
    return image;
}

std::optional<std::size_t> nearestMapPoint(const MapFigure& figure, double fx, double fy)
{
    // The point whose colour the cell under (fx, fy) shows: the same fill as the image.
    int side = 0;
    const std::vector<int> owner = owners(figure, side);
    const int px = std::clamp(static_cast<int>(std::lround(fx * (side - 1))), 0, side - 1);
    const int py = std::clamp(static_cast<int>(std::lround(fy * (side - 1))), 0, side - 1);
    const int o = owner[static_cast<std::size_t>(py) * side + px];
    if (o < 0)
        return std::nullopt;
    return static_cast<std::size_t>(o);
}

QString describeMapPoint(const MapFigure& figure, const hs::MapPoint& p)
{
    QStringList lines;
    for (const auto& [axis, value] : {std::pair{&figure.options.x, p.x}, std::pair{&figure.options.y, p.y}}) {
        const MapAxisView view = mapAxisView(*axis, figure.units);
        lines << QStringLiteral("%1 = %2%3")
                     .arg(qs(axis->key), QString::number(value * view.factor, 'g', 6),
                          view.unit.isEmpty() || view.unit == QLatin1String("-") ? QString()
                                                                                 : QLatin1Char(' ') + view.unit);
    }
    lines << QStringLiteral("class: %1").arg(qs(hs::regimeName(p.value.regime)));
    if (ran(p))
        for (const hs::MapMetricSpec& m : hs::mapMetricTable())
            lines << QStringLiteral("%1: %2").arg(qs(m.name), QString::number(m.read(p.value.metrics), 'g', 4));
    if (!p.value.message.empty())
        lines << qs(p.value.message);
    lines << QStringLiteral("grid (%1, %2), level %3").arg(p.i).arg(p.j).arg(p.level);
    return lines.join(QLatin1Char('\n'));
}

void paintMap(QPainter& painter, const MapFigure& f, QSize size)
{
    const Frame F = frame(f, size);
    const MapLayout& L = F.layout;
    const double s = L.scale;
    const MetricRange range = metricRange(f);
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing, true);
    if (!f.title.isEmpty()) {
        painter.setFont(F.title);
        painter.setPen(style::titleColor);
        painter.drawText(F.titleRect, Qt::AlignLeft | Qt::AlignVCenter, f.title);
    }
    if (!f.subtitle.isEmpty()) {
        painter.setFont(F.subtitle);
        painter.setPen(style::textColor);
        painter.drawText(F.subtitleRect, Qt::AlignLeft | Qt::AlignVCenter, f.subtitle);
    }
    // The cells: one image, each finest pixel centred on its grid point, clipped to the area.
    painter.fillRect(L.area, QColor(245, 245, 247));
    if (!f.points.empty()) {
        const QImage cells = mapCellImage(f);
        const double side = cells.width();
        const double half = side > 1 ? 0.5 / (side - 1) : 0.5;
        const QRectF target(L.at(-half, 1 + half), L.at(1 + half, -half));
        painter.save();
        painter.setClipRect(L.area);
        painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
        painter.drawImage(target, cells);
        painter.restore();
    }
    // The overlays, with a white halo so that they read over any colour.
    painter.save();
    painter.setClipRect(L.area);
    for (const hs::OverlayLine& line : f.overlays) {
        if (!drawn(line))
            continue;
        for (bool halo : {true, false}) {
            painter.setPen(overlayPen(line, s, halo));
            for (const auto& segment : line.segments) {
                QPainterPath path;
                for (std::size_t k = 0; k < segment.size(); ++k) {
                    const QPointF q =
                        L.at(axisFraction(f.options.x, segment[k][0]), axisFraction(f.options.y, segment[k][1]));
                    k == 0 ? path.moveTo(q) : path.lineTo(q);
                }
                if (segment.size() == 1)
                    painter.drawPoint(path.currentPosition());
                else
                    painter.drawPath(path);
            }
        }
    }
    if (f.highlight && *f.highlight < f.points.size()) {
        const hs::MapPoint& p = f.points[*f.highlight];
        const QPointF q = L.at(axisFraction(f.options.x, p.x), axisFraction(f.options.y, p.y));
        painter.setBrush(Qt::NoBrush);
        painter.setPen(QPen(Qt::white, 4 * s));
        painter.drawEllipse(q, 6 * s, 6 * s);
        painter.setPen(QPen(Qt::black, 2 * s));
        painter.drawEllipse(q, 6 * s, 6 * s);
    }
    painter.restore();
    // The frame, the ticks and their labels, the axis titles.
    painter.setBrush(Qt::NoBrush);
    painter.setPen(QPen(style::plotFrame, 1));
    painter.drawRect(L.area);
    const QFontMetricsF tm(F.tick), am(F.axisTitle);
    painter.setFont(F.tick);
    const double tickLength = 5 * s;
    for (const Tick& t : F.xTicks) {
        const QPointF q = L.at(t.fraction, 0);
        painter.setPen(QPen(style::textColor, 1));
        painter.drawLine(q, q + QPointF(0, tickLength));
        const double width = tm.horizontalAdvance(t.label) + 4;
        painter.drawText(QRectF(q.x() - width / 2, q.y() + tickLength + 2, width, tm.height()), Qt::AlignCenter,
                         t.label);
    }
    for (const Tick& t : F.yTicks) {
        const QPointF q = L.at(0, t.fraction);
        painter.setPen(QPen(style::textColor, 1));
        painter.drawLine(q, q - QPointF(tickLength, 0));
        painter.drawText(QRectF(0, q.y() - tm.height() / 2, q.x() - tickLength - 3, tm.height()),
                         Qt::AlignRight | Qt::AlignVCenter, t.label);
    }
    painter.setFont(F.axisTitle);
    painter.setPen(style::titleColor);
    painter.drawText(
        QRectF(L.area.left(), L.area.bottom() + tickLength + tm.height() + 6 * s, L.area.width(), am.height()),
        Qt::AlignCenter, F.xView.title);
    painter.save();
    painter.translate(8 * s + am.height() / 2, L.area.center().y());
    painter.rotate(-90);
    painter.drawText(QRectF(-L.area.height() / 2, -am.height() / 2, L.area.height(), am.height()), Qt::AlignCenter,
                     F.yView.title);
    painter.restore();
    paintLegend(painter, f, F, range);
    painter.restore();
}

QImage renderMap(const MapFigure& figure, QSize size)
{
    return Painting<MapFigure>{paintMap, figure, size, figure.subtitle}.render();
}

QByteArray encodeMap(const MapFigure& figure, QSize size, FigureFormat format)
{
    return Painting<MapFigure>{paintMap, figure, size, figure.subtitle}.encode(format);
}

std::string saveMap(const MapFigure& figure, QSize size, FigureFormat format, const QString& path)
{
    return Painting<MapFigure>{paintMap, figure, size, figure.subtitle}.save(format, path, "the map");
}

} // namespace hsui
