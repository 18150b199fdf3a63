// The friction views' XY plots for slides (see xyfigure.hpp).
#include "xyfigure.hpp"

#include "figurestyle.hpp"
#include "friction.hpp"
#include "qtext.hpp"

#include <QFont>
#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

#include <algorithm>
#include <cmath>
#include <span>

namespace hsui {

namespace {

const QColor characteristicColor(30, 30, 34);
const QColor stickRingColor(40, 80, 220);
const QColor instantColor(220, 30, 30);

QFont fontPx(double px, bool bold = false)
{
    QFont font;
    font.setPixelSize(std::max(6, static_cast<int>(std::lround(px))));
    font.setBold(bold);
    return font;
}

// The signals on the two axes of a panel: x, then y.
std::pair<const hs::SignalSpec*, const hs::SignalSpec*> axesOf(const std::string& key)
{
    if (key == "fv")
        return {hs::findSignal("v"), hs::findSignal("friction")};
    return {hs::findSignal("y"), hs::findSignal("v")};
}

QString axisTitle(const hs::SignalSpec& spec, const FigureUnits& units)
{
    return QStringLiteral("%1 [%2]").arg(qs(spec.key == "friction" ? std::string_view("F_f") : spec.key),
                                         units.unit(spec.dim, spec.unit));
}

QString panelTitle(const std::string& key)
{
    return key == "fv" ? QStringLiteral("Friction force against velocity")
                       : QStringLiteral("Phase portrait: v against y");
}

// The samples of a curve within the window (all of them without one).
std::span<const hs::Sample> within(std::span<const hs::Sample> samples, const std::optional<TimeWindow>& window)
{
    if (!window)
        return samples;
    const auto first = std::lower_bound(samples.begin(), samples.end(), window->t0,
                                        [](const hs::Sample& s, double t) { return s.t < t; });
    const auto last =
        std::upper_bound(first, samples.end(), window->t1, [](double t, const hs::Sample& s) { return t < s.t; });
    return {first, last};
}

// The curves drawn: the members (or the one run), then a family's live run.
std::vector<std::pair<std::span<const hs::Sample>, QColor>> drawnCurves(const std::string& key, const Figure& figure)
{
    std::vector<std::pair<std::span<const hs::Sample>, QColor>> out;
    const QColor single = key == "fv" ? style::frictionColor : style::signalColor("v");
    for (std::size_t i = 0; i < figure.curves.size(); ++i)
        out.emplace_back(within(figure.curves[i].samples, figure.window),
                         figure.family() ? style::familyColor(i, figure.curves.size()) : single);
    if (figure.hasLive())
        out.emplace_back(within(figure.live.samples, figure.window), style::liveOverFamilyColor);
    return out;
}

// The state of the range's last sample (for a threshold that moves with the pressures).
hs::StateVector lastState(const Figure& figure, const hs::Parameters& p)
{
    for (auto it = figure.curves.rbegin(); it != figure.curves.rend(); ++it) {
        const std::span<const hs::Sample> s = within(it->samples, figure.window);
        if (!s.empty())
            return s.back().state();
    }
    return {p.p1_initial, p.p2_initial, p.y_initial, 0.0};
}

// [lo, hi] widened by a margin on both sides (and to a unit span around a single value).
void pad(double& lo, double& hi)
{
    if (!(hi > lo)) {
        const double mid = std::isfinite(lo) ? lo : 0.0;
        lo = mid - 1;
        hi = mid + 1;
        return;
    }
    const double m = 0.06 * (hi - lo);
    lo -= m;
    hi += m;
}

std::vector<double> ticks(double lo, double hi, double& interval)
{
    interval = style::tickInterval(lo, hi, style::valueTicks);
    std::vector<double> out;
    for (double v = std::ceil(lo / interval - 1e-9) * interval; v <= hi + 1e-9 * interval; v += interval)
        out.push_back(std::abs(v) < 1e-12 * interval ? 0.0 : v);
    return out;
}

// A trajectory as a polyline thinned to about one point per pixel travelled.
QPolygonF pathOf(const XYLayout& L, const std::string& key, std::span<const hs::Sample> samples,
                 const FigureUnits& units)
{
    QPolygonF line;
    for (const hs::Sample& s : samples) {
        const QPointF q = L.map(xyOf(key, s, units).x(), xyOf(key, s, units).y());
        if (!line.isEmpty() && std::abs(q.x() - line.back().x()) < 0.75 && std::abs(q.y() - line.back().y()) < 0.75)
            continue;
        line << q;
    }
    if (!samples.empty())
        line << L.map(xyOf(key, samples.back(), units).x(), xyOf(key, samples.back(), units).y());
    return line;
}

} // namespace

QPointF XYLayout::map(double x, double y) const
{
    const double u = x1 > x0 ? (x - x0) / (x1 - x0) : 0.5, w = y1 > y0 ? (y - y0) / (y1 - y0) : 0.5;
    return {area.left() + u * area.width(), area.bottom() - w * area.height()};
}

QPointF xyOf(const std::string& key, const hs::Sample& s, const FigureUnits& units)
{
    const double fv = units.factor(hs::PhysicalDim::Velocity);
    if (key == "fv")
        return {s.v * fv, s.friction * units.factor(hs::PhysicalDim::Force)};
    return {s.y * units.factor(hs::PhysicalDim::Displacement), s.v * fv};
}

XYLayout layoutXY(const std::string& key, const Figure& figure, const hs::Parameters& p, QRectF frame, double scale)
{
    XYLayout L;
    L.key = key;
    L.frame = frame;
    L.scale = scale;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (const auto& [samples, color] : drawnCurves(key, figure))
        for (const hs::Sample& s : samples) {
            const QPointF q = xyOf(key, s, figure.units);
            x0 = std::min(x0, q.x());
            x1 = std::max(x1, q.x());
            y0 = std::min(y0, q.y());
            y1 = std::max(y1, q.y());
        }
    if (key == "fv") {
        // The stick band is part of the picture even where the run never reached it.
        const double fs = hs::stictionLimit(p, lastState(figure, p)) * figure.units.factor(hs::PhysicalDim::Force);
        y0 = std::min(y0, -fs);
        y1 = std::max(y1, fs);
        x0 = std::min(x0, 0.0);
        x1 = std::max(x1, 0.0);
    }
    pad(x0, x1);
    pad(y0, y1);
    L.x0 = x0;
    L.x1 = x1;
    L.y0 = y0;
    L.y1 = y1;
    const QFontMetricsF titleFm(fontPx(style::axisTitleFontPx * scale, true)),
        tickFm(fontPx(style::tickFontPx * scale));
    double interval = 1;
    double labelWidth = 0;
    for (double v : ticks(y0, y1, interval))
        labelWidth =
            std::max(labelWidth, tickFm.horizontalAdvance(QString::number(v, 'f', style::tickDecimals(interval))));
    const double left = frame.left() + titleFm.height() + 8 * scale + labelWidth;
    const double top = frame.top() + titleFm.height() + 6 * scale;
    const double bottom = frame.bottom() - tickFm.height() - titleFm.height() - 8 * scale;
    const double right = frame.right() - 10 * scale;
    L.area = QRectF(QPointF(left, top), QPointF(std::max(right, left + 10), std::max(bottom, top + 10)));
    return L;
}

void paintXY(QPainter& painter, const XYLayout& L, const Figure& figure, const hs::Parameters& p)
{
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing, true);
    painter.setRenderHint(QPainter::TextAntialiasing, true);
    const auto [xSpec, ySpec] = axesOf(L.key);
    const QFont titleFont = fontPx(style::axisTitleFontPx * L.scale, true),
                tickFont = fontPx(style::tickFontPx * L.scale);
    const QFontMetricsF titleFm(titleFont), tickFm(tickFont);

    // Title, grid, ticks and axis titles.
    painter.setFont(titleFont);
    painter.setPen(style::titleColor);
    painter.drawText(QRectF(L.area.left(), L.frame.top(), L.area.width(), titleFm.height()),
                     Qt::AlignLeft | Qt::AlignVCenter,
                     titleFm.elidedText(panelTitle(L.key), Qt::ElideRight, L.frame.right() - L.area.left()));
    double xi = 1, yi = 1;
    const std::vector<double> xt = ticks(L.x0, L.x1, xi), yt = ticks(L.y0, L.y1, yi);
    painter.setFont(tickFont);
    for (double v : xt) {
        const double x = L.map(v, L.y0).x();
        painter.setPen(QPen(style::gridColor, 1));
        painter.drawLine(QPointF(x, L.area.top()), QPointF(x, L.area.bottom()));
        painter.setPen(style::textColor);
        const QString label = QString::number(v, 'f', style::tickDecimals(xi));
        const double w = tickFm.horizontalAdvance(label);
        painter.drawText(QRectF(x - w / 2 - 2, L.area.bottom() + 3 * L.scale, w + 4, tickFm.height()), Qt::AlignCenter,
                         label);
    }
    for (double v : yt) {
        const double y = L.map(L.x0, v).y();
        painter.setPen(QPen(style::gridColor, 1));
        painter.drawLine(QPointF(L.area.left(), y), QPointF(L.area.right(), y));
        painter.setPen(style::textColor);
        const QString label = QString::number(v, 'f', style::tickDecimals(yi));
        painter.drawText(QRectF(L.frame.left(), y - tickFm.height() / 2, L.area.left() - L.frame.left() - 4 * L.scale,
                                tickFm.height()),
                         Qt::AlignRight | Qt::AlignVCenter, label);
    }
    painter.setFont(titleFont);
    painter.setPen(style::titleColor);
    painter.drawText(
        QRectF(L.area.left(), L.area.bottom() + tickFm.height() + 4 * L.scale, L.area.width(), titleFm.height()),
        Qt::AlignCenter, axisTitle(*xSpec, figure.units));
    painter.save();
    painter.translate(L.frame.left() + titleFm.height() / 2 + 1, L.area.center().y());
    painter.rotate(-90);
    painter.drawText(QRectF(-L.area.height() / 2, -titleFm.height() / 2, L.area.height(), titleFm.height()),
                     Qt::AlignCenter, axisTitle(*ySpec, figure.units));
    painter.restore();
    painter.setPen(QPen(style::plotFrame, 1));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(L.area);

    painter.setClipRect(L.area.adjusted(-1, -1, 1, 1));
    // The trajectories.
    for (const auto& [samples, color] : drawnCurves(L.key, figure)) {
        painter.setPen(
            QPen(color, std::max(1.0, (figure.family() ? style::familyCurveWidth : style::curveWidth) * L.scale)));
        painter.drawPolyline(pathOf(L, L.key, samples, figure.units));
    }
    if (L.key == "fv") {
        // The static characteristic over the velocity axis, at the range's last pressures.
        const double fv = figure.units.factor(hs::PhysicalDim::Velocity),
                     ff = figure.units.factor(hs::PhysicalDim::Force);
        const hs::FrictionCharacteristic law =
            hs::frictionCharacteristic(p, L.x0 / fv, L.x1 / fv, lastState(figure, p));
        painter.setPen(QPen(characteristicColor, std::max(1.0, 1.6 * L.scale)));
        for (const auto* branch : {&law.backward, &law.stick, &law.forward}) {
            QPolygonF line;
            for (const hs::FrictionCharacteristic::Point& q : *branch)
                line << L.map(q[0] * fv, q[1] * ff);
            painter.drawPolyline(line);
        }
    } else {
        // A ring where each stick phase held the piston (the first stuck sample of each).
        painter.setPen(QPen(stickRingColor, std::max(1.0, 1.8 * L.scale)));
        painter.setBrush(Qt::NoBrush);
        const double r = 4.5 * L.scale;
        for (const auto& [samples, color] : drawnCurves(L.key, figure))
            for (std::size_t i = 0; i < samples.size(); ++i)
                if (samples[i].stuck() && (i == 0 || !samples[i - 1].stuck())) {
                    const QPointF q = xyOf(L.key, samples[i], figure.units);
                    painter.drawEllipse(L.map(q.x(), q.y()), r, r);
                }
    }
    painter.restore();
}

void paintXYInstant(QPainter& painter, const XYLayout& L, const hs::Sample& s, const FigureUnits& units)
{
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing, true);
    painter.setClipRect(L.area.adjusted(-6 * L.scale, -6 * L.scale, 6 * L.scale, 6 * L.scale));
    painter.setPen(QPen(Qt::white, std::max(1.0, 1.5 * L.scale)));
    painter.setBrush(instantColor);
    const QPointF q = xyOf(L.key, s, units);
    const double r = 5.5 * L.scale;
    painter.drawEllipse(L.map(q.x(), q.y()), r, r);
    painter.restore();
}

} // namespace hsui
