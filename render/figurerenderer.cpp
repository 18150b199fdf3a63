// Static figures drawn with QPainter (see figurerenderer.hpp). The layout is computed once from
// the data (value ranges and ticks decide the width of the tick labels, hence the left margin);
// drawing then follows it: title, legend, four panels (grid, bands, curves, frame, ticks, axis
// titles), the time axis under the last panel. Curves and bands go through the decimator of the
// live plots (render/decimate.hpp: the extremes of each pixel column, close runs merged, a density
// when the runs are too many), so that a long run draws as fast as a short one and a figure shows
// what the GUI shows.
#include "figurerenderer.hpp"

#include "decimate.hpp"
#include "figurestyle.hpp"
#include "qtext.hpp"

#include <QFont>
#include <QFontMetricsF>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hsui {

namespace {

constexpr int kSubtitleLines = 3;

// A value axis: its range and the ticks inside it.
struct Axis {
    double min = -1, max = 1;
    std::vector<double> ticks;
    double toY(double v, const QRectF& area) const { return area.bottom() - (v - min) / (max - min) * area.height(); }
};

// Everything the drawing needs, derived from the figure and the size.
struct Layout {
    double scale = 1;
    QFont titleFont, subtitleFont, axisTitleFont, tickFont, legendFont;
    QRectF titleRect, subtitleRect, legendRect;
    FigureLayout figure;
    std::vector<Axis> values;
    std::vector<double> timeTicks; // display units
    double timeTickLabelTop = 0;
    double timeTitleTop = 0;
    double tickLabelRight = 0;  // right edge of the value tick labels
    double axisTitleCentre = 0; // x of the centre of the rotated value titles
    double gap = 0;
};

// Multiples of the interval inside [min, max], with values within rounding of zero set to zero.
std::vector<double> ticksIn(double min, double max, double interval)
{
    std::vector<double> ticks;
    const double first = std::ceil(min / interval - 1e-9);
    for (double k = first; k * interval <= max + 1e-9 * interval && ticks.size() < 200; k += 1.0) {
        const double v = k * interval;
        ticks.push_back(std::abs(v) < 1e-9 * interval ? 0.0 : v);
    }
    return ticks;
}

QString tickText(double v, int digits)
{
    return QString::number(v, 'g', digits);
}

QFont fontPx(double px)
{
    QFont font;
    font.setPixelSize(std::max(6, static_cast<int>(std::lround(px))));
    return font;
}

const hs::SignalSpec& panelSignal(const Figure& figure, std::size_t panel)
{
    return *hs::findSignal(figure.panels[panel]);
}

QString valueTitle(const Figure& figure, std::size_t panel)
{
    const hs::SignalSpec& spec = panelSignal(figure, panel);
    const QString name = spec.key == "friction"        ? QStringLiteral("F_f")
                         : spec.key == "driving_force" ? QStringLiteral("F_d")
                                                       : qs(spec.key);
    return QStringLiteral("%1 [%2]").arg(name, figure.units.unit(spec.dim, spec.unit));
}

QString timeTitle(const Figure& figure)
{
    return QStringLiteral("t [%1]").arg(figure.units.timeUnit());
}

double panelFactor(const Figure& figure, std::size_t panel)
{
    return figure.units.factor(panelSignal(figure, panel).dim);
}

bool isPressure(const Figure& figure, std::size_t panel)
{
    return figure.panels[panel] == "p1" || figure.panels[panel] == "p2";
}

// The dashed +-f_s lines of the driving-force panel, nondimensional (none when not asked for).
std::optional<double> thresholdOf(const Figure& figure, std::size_t panel)
{
    return figure.panels[panel] == "driving_force" ? figure.stictionLine : std::nullopt;
}

// The curves a panel draws: the members, then the live run; each cut to the window.
std::vector<FigureCurve> shownCurves(const Figure& figure, TimeWindow window)
{
    std::vector<FigureCurve> shown;
    for (const FigureCurve& c : figure.curves)
        shown.push_back({c.label, samplesIn(c.samples, window), c.events});
    if (figure.hasLive())
        shown.push_back({figure.live.label, samplesIn(figure.live.samples, window), figure.live.events});
    return shown;
}

// One legend entry: a swatch (a line for a curve, a block for a band) and its text.
struct LegendEntry {
    QString text;
    QColor color;
    bool line = false;
};

std::vector<LegendEntry> legendEntries(const Figure& figure)
{
    std::vector<LegendEntry> entries;
    if (figure.family())
        for (std::size_t i = 0; i < figure.curves.size(); ++i)
            entries.push_back({figure.curves[i].label, style::familyColor(i, figure.curves.size()), true});
    if (figure.hasLive())
        entries.push_back({figure.live.label, style::liveOverFamilyColor, true});
    entries.push_back({figure.family() ? QStringLiteral("stuck (one lane per member, top)") : QStringLiteral("stuck"),
                       figure.family() ? style::stuckShade(160) : style::stuckColor, false});
    entries.push_back({QStringLiteral("end stop (top strip)"), style::stopColor, false});
    entries.push_back({QStringLiteral("cavitation (bottom strip, p1 / p2)"), style::cavitationColor, false});
    return entries;
}

// The width of one legend entry and its swatch.
double swatchWidth(double scale)
{
    return 30 * scale;
}
double entryWidth(const LegendEntry& e, const QFontMetricsF& fm, double scale)
{
    return swatchWidth(scale) + 6 * scale + fm.horizontalAdvance(e.text) + 22 * scale;
}

// Rows of the legend: entries wrapped to the available width.
int legendRows(const std::vector<LegendEntry>& entries, const QFontMetricsF& fm, double scale, double width)
{
    int rows = 1;
    double x = 0;
    for (const LegendEntry& e : entries) {
        const double w = entryWidth(e, fm, scale);
        if (x > 0 && x + w > width) {
            ++rows;
            x = 0;
        }
        x += w;
    }
    return rows;
}

Layout computeLayout(const Figure& figure, QSize size)
{
    Layout L;
    const double w = size.width(), h = size.height();
    L.scale = std::clamp(std::min(w / 1600.0, h / 1000.0), 0.3, 4.0);
    const double s = L.scale;
    // Text shrinks more slowly than the figure, so that a small figure stays readable.
    const double f = s >= 1 ? s : std::sqrt(s);
    L.titleFont = fontPx(style::titleFontPx * f);
    L.titleFont.setBold(true);
    L.subtitleFont = fontPx(style::subtitleFontPx * f);
    L.axisTitleFont = fontPx(style::axisTitleFontPx * f);
    L.tickFont = fontPx(style::tickFontPx * f);
    L.legendFont = fontPx(style::legendFontPx * f);
    const QFontMetricsF titleFm(L.titleFont), subFm(L.subtitleFont), axisFm(L.axisTitleFont), tickFm(L.tickFont),
        legendFm(L.legendFont);
    const double margin = 14 * s;
    L.gap = 12 * s;

    // Time range: the figure's window, or all of every curve; ticks in display units.
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
    if (figure.window) {
        t0 = figure.window->t0;
        t1 = figure.window->t1;
    } else {
        for (const FigureCurve& c : figure.curves)
            if (!c.samples.empty()) {
                t0 = std::min(t0, c.samples.front().t);
                t1 = std::max(t1, c.samples.back().t);
            }
    }
    if (!(t1 > t0)) {
        t0 = std::isfinite(t0) ? t0 : 0.0;
        t1 = t0 + 1.0;
    }
    L.figure.t0 = t0;
    L.figure.t1 = t1;
    const double tf = figure.units.time();
    L.timeTicks = ticksIn(t0 * tf, t1 * tf, style::tickInterval(t0 * tf, t1 * tf, style::timeTicks));

    // Value ranges (display units): every curve in the window, 6 % headroom as in the GUI, ticks
    // at round multiples.
    const std::vector<FigureCurve> shown = shownCurves(figure, {t0, t1});
    double labelWidth = 0;
    const std::size_t panels = figure.panels.size();
    L.values.resize(panels);
    for (std::size_t p = 0; p < panels; ++p) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        const double factor = panelFactor(figure, p);
        for (const FigureCurve& c : shown)
            for (const hs::Sample& smp : c.samples) {
                const double v = panelSignal(figure, p).read(smp) * factor;
                if (std::isfinite(v)) {
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
            }
        if (const std::optional<double> fs = thresholdOf(figure, p); fs && hi >= lo) {
            lo = std::min(lo, -*fs * factor);
            hi = std::max(hi, *fs * factor);
        }
        if (!(hi >= lo)) {
            lo = -1;
            hi = 1;
        }
        double span = hi - lo;
        if (span <= 1e-12 * std::max(1.0, std::abs(hi)))
            span = std::max(1e-3, std::abs(hi) * 0.1);
        Axis& axis = L.values[p];
        axis.min = lo - 0.06 * span;
        axis.max = hi + 0.06 * span;
        axis.ticks = ticksIn(axis.min, axis.max, style::tickInterval(axis.min, axis.max, style::valueTicks));
        for (double t : axis.ticks)
            labelWidth = std::max(labelWidth, tickFm.horizontalAdvance(tickText(t, 3)));
    }

    // Title (when there is one), subtitle and legend rows from the top.
    double y = margin;
    L.titleRect = QRectF(margin, y, w - 2 * margin, figure.title.isEmpty() ? 0.0 : titleFm.height());
    if (!figure.title.isEmpty())
        y += titleFm.height() + 2 * s;
    if (!figure.subtitle.isEmpty()) {
        // Word-wrapped, at most kSubtitleLines lines.
        const QRectF room(margin, y, w - 2 * margin, 1e6);
        const double used = subFm.boundingRect(room, Qt::TextWordWrap, figure.subtitle).height();
        L.subtitleRect =
            QRectF(margin, y, w - 2 * margin, std::min(used, kSubtitleLines * subFm.lineSpacing()) + 2 * s);
        y += L.subtitleRect.height() + 2 * s;
    }
    L.axisTitleCentre = margin + axisFm.height() / 2;
    L.tickLabelRight = margin + axisFm.height() + 10 * s + labelWidth;
    const double left = L.tickLabelRight + 8 * s;
    const double right = w - margin - 12 * s;
    const double rowHeight = legendFm.height() + 6 * s;
    const int rows = legendRows(legendEntries(figure), legendFm, s, right - left);
    L.legendRect = QRectF(left, y + 4 * s, right - left, rows * rowHeight);
    y = L.legendRect.bottom() + 8 * s;

    // Panels between the legend and the time axis labels.
    const double bottom = h - margin - axisFm.height() - tickFm.height() - 8 * s;
    const double count = static_cast<double>(std::max<std::size_t>(1, panels));
    const double panelHeight = std::max(10.0, (bottom - y - (count - 1) * L.gap) / count);
    L.figure.panels.resize(panels);
    for (std::size_t p = 0; p < panels; ++p)
        L.figure.panels[p] =
            QRectF(left, y + static_cast<double>(p) * (panelHeight + L.gap), std::max(10.0, right - left), panelHeight);
    L.timeTickLabelTop = (panels ? L.figure.panels.back().bottom() : y) + 4 * s;
    L.timeTitleTop = L.timeTickLabelTop + tickFm.height() + 2 * s;
    return L;
}

// Fill [from, to] of a panel between the heights y0 and y1 (at least 1.5 pixels wide).
void fillInterval(QPainter& painter, const FigureLayout& fig, const QRectF& area, std::pair<double, double> iv,
                  double y0, double y1)
{
    const double x0 = fig.xAt(iv.first);
    const double x1 = std::max(fig.xAt(iv.second), x0 + 1.5);
    painter.drawRect(QRectF(x0, y0, x1 - x0, y1 - y0) & area);
}

// One panel's signal of one curve through the decimator of the live plots (render/decimate.hpp):
// at most two points per pixel column, and the stuck, end-stop and cavitation shading, with the
// same merging of close runs and the same density view when the runs are too many to tell apart.
struct PanelDigest {
    QPolygonF curve; // pixels
    Shading stuck, stop, cavitation;
};

PanelDigest panelDigest(const FigureCurve& curve, const Figure& figure, std::size_t panel, const FigureLayout& fig,
                        const Axis& axis, const QRectF& area)
{
    DigestRequest request;
    request.t0 = fig.t0;
    request.t1 = fig.t1;
    request.columns = std::max(1, static_cast<int>(std::lround(area.width())));
    request.values = {panelSignal(figure, panel).read};
    request.yFactors = {panelFactor(figure, panel)};
    request.flags = {[](const hs::Sample& x) { return x.stuck(); }, [](const hs::Sample& x) { return x.atStop(); },
                     figure.panels[panel] == "p1" ? FlagRead([](const hs::Sample& x) { return x.cavitating1; })
                                                  : FlagRead([](const hs::Sample& x) { return x.cavitating2; })};
    Digest d;
    const std::span<const hs::Sample> pieces[] = {curve.samples};
    digest(pieces, request, d);
    if (!curve.events.empty())
        snapRuns(d.shadings[0], stuckEdges(curve.events), fig.t0, fig.t1);
    PanelDigest out;
    out.curve.reserve(d.points[0].size());
    for (const QPointF& pt : d.points[0])
        out.curve.append(QPointF(fig.xAt(pt.x()), axis.toY(pt.y(), area)));
    out.stuck = std::move(d.shadings[0]);
    out.stop = std::move(d.shadings[1]);
    out.cavitation = std::move(d.shadings[2]);
    return out;
}

// Fill every interval of a shading between the heights y0 and y1, its weight scaling the colour's
// opacity (a column 10 % stuck is drawn at a tenth of the colour).
void fillShading(QPainter& painter, const FigureLayout& fig, const QRectF& area, const Shading& shading, QColor color,
                 double y0, double y1)
{
    const int alpha = color.alpha();
    for (std::size_t i = 0; i < shading.intervals.size(); ++i) {
        color.setAlpha(std::max(
            1, static_cast<int>(std::lround(static_cast<double>(alpha) * static_cast<double>(shading.weights[i])))));
        painter.setBrush(color);
        fillInterval(painter, fig, area, {shading.intervals[i].from, shading.intervals[i].to}, y0, y1);
    }
}

void drawLegend(QPainter& painter, const Figure& figure, const Layout& L)
{
    const double s = L.scale;
    const QFontMetricsF fm(L.legendFont);
    const double rowHeight = fm.height() + 6 * s;
    painter.setFont(L.legendFont);
    double x = L.legendRect.left(), y = L.legendRect.top();
    for (const LegendEntry& e : legendEntries(figure)) {
        const double w = entryWidth(e, fm, s);
        if (x > L.legendRect.left() && x + w > L.legendRect.right()) {
            x = L.legendRect.left();
            y += rowHeight;
        }
        const double mid = y + rowHeight / 2;
        if (e.line) {
            painter.setPen(QPen(e.color, 3 * s, Qt::SolidLine, Qt::FlatCap));
            painter.drawLine(QPointF(x, mid), QPointF(x + swatchWidth(s), mid));
        } else {
            painter.setPen(Qt::NoPen);
            painter.setBrush(e.color);
            painter.drawRect(QRectF(x, mid - 6 * s, swatchWidth(s), 12 * s));
        }
        painter.setPen(style::textColor);
        painter.drawText(QRectF(x + swatchWidth(s) + 6 * s, y, w, rowHeight), Qt::AlignLeft | Qt::AlignVCenter, e.text);
        x += w;
    }
}

void drawPanel(QPainter& painter, const Figure& figure, const Layout& L, std::size_t p)
{
    const std::vector<FigureCurve> shown = shownCurves(figure, {L.figure.t0, L.figure.t1});
    const double s = L.scale;
    const QRectF area = L.figure.panels[p];
    const Axis& axis = L.values[p];
    const FigureLayout& fig = L.figure;

    // Grid at the ticks of both axes.
    painter.setPen(QPen(style::gridColor, 1));
    for (double t : L.timeTicks)
        painter.drawLine(QPointF(fig.xAt(t / figure.units.time()), area.top()),
                         QPointF(fig.xAt(t / figure.units.time()), area.bottom()));
    for (double v : axis.ticks)
        painter.drawLine(QPointF(area.left(), axis.toY(v, area)), QPointF(area.right(), axis.toY(v, area)));

    // Bands: stuck (full height, or one lane per member), end stop (top strip), cavitation
    // (bottom strip of the pressure panels).
    // The curves are the members and then the live run, whose lane is the last.
    const double strip = style::bandStripHeight(s, area.height());
    painter.setPen(Qt::NoPen);
    const std::size_t members = figure.curves.size();
    const double lane = figure.family() ? style::laneHeight(s, area.height(), shown.size()) : 0;
    auto colorOf = [&](std::size_t k) {
        return k < members ? style::familyColor(k, members) : style::liveOverFamilyColor;
    };
    std::vector<PanelDigest> digests;
    digests.reserve(shown.size());
    for (std::size_t k = 0; k < shown.size(); ++k) {
        digests.push_back(panelDigest(shown[k], figure, p, fig, axis, area));
        const PanelDigest& d = digests.back();
        if (figure.family()) {
            QColor c = colorOf(k);
            c.setAlpha(style::laneAlpha);
            const double y0 = area.top() + strip + static_cast<double>(k) * lane;
            fillShading(painter, fig, area, d.stuck, c, y0, y0 + lane);
        } else {
            fillShading(painter, fig, area, d.stuck, style::stuckColor, area.top(), area.bottom());
        }
        fillShading(painter, fig, area, d.stop, style::stopColor, area.top(), area.top() + strip);
        if (isPressure(figure, p))
            fillShading(painter, fig, area, d.cavitation, style::cavitationColor, area.bottom() - strip, area.bottom());
    }

    // Curves, clipped to the plot area.
    painter.save();
    painter.setClipRect(area);
    painter.setRenderHint(QPainter::Antialiasing, true);
    painter.setBrush(Qt::NoBrush);
    for (std::size_t k = 0; k < shown.size(); ++k) {
        const QColor color = figure.family() ? colorOf(k) : style::signalColor(figure.panels[p]);
        const double width = (figure.family() ? style::familyCurveWidth : style::curveWidth) * s;
        QPen pen(color, std::max(1.0, width));
        pen.setJoinStyle(Qt::RoundJoin);
        painter.setPen(pen);
        painter.drawPolyline(digests[k].curve);
    }
    // The stiction threshold +-f_s of the driving-force panel, dashed.
    if (const std::optional<double> fs = thresholdOf(figure, p)) {
        painter.setPen(QPen(style::thresholdColor, std::max(1.0, 1.5 * s), Qt::DashLine));
        for (double sign : {1.0, -1.0}) {
            const double y = axis.toY(sign * *fs * panelFactor(figure, p), area);
            painter.drawLine(QPointF(area.left(), y), QPointF(area.right(), y));
        }
    }
    painter.restore();

    // Frame, value tick labels (those that fit beside the panel), the rotated value title.
    painter.setPen(QPen(style::plotFrame, 1));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(area);
    painter.setFont(L.tickFont);
    painter.setPen(style::textColor);
    const double labelHeight = QFontMetricsF(L.tickFont).height();
    for (double v : axis.ticks) {
        const double y = axis.toY(v, area);
        const QRectF label(0, y - labelHeight / 2, L.tickLabelRight, labelHeight);
        if (label.top() < area.top() - L.gap / 2 || label.bottom() > area.bottom() + L.gap / 2)
            continue;
        painter.drawText(label, Qt::AlignRight | Qt::AlignVCenter, tickText(v, 3));
        painter.drawLine(QPointF(area.left() - 4 * s, y), QPointF(area.left(), y));
    }
    painter.save();
    painter.setFont(L.axisTitleFont);
    painter.setPen(style::titleColor);
    painter.translate(L.axisTitleCentre, area.center().y());
    painter.rotate(-90);
    const double titleHeight = QFontMetricsF(L.axisTitleFont).height();
    painter.drawText(QRectF(-area.height() / 2, -titleHeight / 2, area.height(), titleHeight), Qt::AlignCenter,
                     valueTitle(figure, p));
    painter.restore();
}

void drawTimeAxis(QPainter& painter, const Figure& figure, const Layout& L)
{
    const double s = L.scale;
    if (L.figure.panels.empty())
        return;
    const QRectF area = L.figure.panels.back();
    const QFontMetricsF fm(L.tickFont);
    painter.setFont(L.tickFont);
    painter.setPen(style::textColor);
    // Labels centred on their ticks; one that would overlap the previous label is left out.
    double lastRight = -std::numeric_limits<double>::infinity();
    for (double t : L.timeTicks) {
        const double x = L.figure.xAt(t / figure.units.time());
        painter.drawLine(QPointF(x, area.bottom()), QPointF(x, area.bottom() + 4 * s));
        const QString text = tickText(t, 4);
        const double w = fm.horizontalAdvance(text);
        if (x - w / 2 < lastRight + 6 * s)
            continue;
        painter.drawText(QRectF(x - w / 2 - 2, L.timeTickLabelTop, w + 4, fm.height()), Qt::AlignCenter, text);
        lastRight = x + w / 2;
    }
    painter.setFont(L.axisTitleFont);
    painter.setPen(style::titleColor);
    painter.drawText(QRectF(area.left(), L.timeTitleTop, area.width(), QFontMetricsF(L.axisTitleFont).height()),
                     Qt::AlignCenter, timeTitle(figure));
}

} // namespace

QString FigureUnits::unit(hs::PhysicalDim dim, std::string_view nondimensional) const
{
    const QString named = unitOf ? unitOf(dim) : QString();
    return named.isEmpty() ? qs(nondimensional) : named;
}

QString FigureUnits::timeUnit() const
{
    return unit(hs::PhysicalDim::Time, hs::findSignal("t")->unit);
}

double FigureLayout::xAt(double t) const
{
    if (panels.empty())
        return 0;
    const QRectF& area = panels[0];
    return area.left() + (t1 > t0 ? (t - t0) / (t1 - t0) : 0.0) * area.width();
}

FigureLayout layoutFigure(const Figure& figure, QSize size)
{
    return computeLayout(figure, size).figure;
}

void paintFigure(QPainter& painter, const Figure& figure, QSize size)
{
    const Layout L = computeLayout(figure, size);
    painter.save();
    painter.fillRect(QRectF(0, 0, size.width(), size.height()), style::background);
    painter.setRenderHint(QPainter::TextAntialiasing, true);

    // Title and subtitle, elided to the width.
    painter.setPen(style::titleColor);
    painter.setFont(L.titleFont);
    if (!figure.title.isEmpty())
        painter.drawText(L.titleRect, Qt::AlignLeft | Qt::AlignVCenter,
                         QFontMetricsF(L.titleFont).elidedText(figure.title, Qt::ElideRight, L.titleRect.width()));
    if (!figure.subtitle.isEmpty()) {
        painter.save();
        painter.setPen(style::textColor);
        painter.setFont(L.subtitleFont);
        painter.setClipRect(L.subtitleRect);
        painter.drawText(L.subtitleRect, Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, figure.subtitle);
        painter.restore();
    }
    drawLegend(painter, figure, L);
    for (std::size_t p = 0; p < figure.panels.size(); ++p)
        drawPanel(painter, figure, L, p);
    drawTimeAxis(painter, figure, L);
    painter.restore();
}

QImage renderFigure(const Figure& figure, QSize size)
{
    return Painting<Figure>{paintFigure, figure, size, figure.subtitle}.render();
}

QByteArray encodeFigure(const Figure& figure, QSize size, FigureFormat format)
{
    return Painting<Figure>{paintFigure, figure, size, figure.subtitle}.encode(format);
}

std::string saveFigure(const Figure& figure, QSize size, FigureFormat format, const QString& path)
{
    return Painting<Figure>{paintFigure, figure, size, figure.subtitle}.save(format, path, "the figure");
}

} // namespace hsui
