// Slide-ready pages (see slide.hpp): the layout of title, servo, plots and caption on a page, the
// caption of the parameters that differ from the preset, and the checks of size, range and views.
#include "slide.hpp"

#include "figurestyle.hpp"
#include "friction.hpp"
#include "qtext.hpp"
#include "servopainter.hpp"
#include "servoscene.hpp"
#include "study_io.hpp"

#include <QFileInfo>
#include <QFont>
#include <QFontMetricsF>
#include <QPainter>
#include <QStringList>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hsui {

namespace {

std::string number(double v)
{
    return hs::formatReadable(v);
}

QFont fontPx(double px, bool bold = false)
{
    QFont font;
    font.setPixelSize(std::max(6, static_cast<int>(std::lround(px))));
    font.setBold(bold);
    return font;
}

// The fonts of a page, scaled as the figure's (figurerenderer.cpp): text shrinks more slowly than
// the page, so that a small slide stays readable.
double fontScale(double scale)
{
    return scale >= 1 ? scale : std::sqrt(scale);
}

constexpr int kCaptionLines = 4;

// "servo, v, y, p1, p2, friction, fv, phase"
std::string viewList()
{
    std::string list;
    for (const std::string& name : slideViewNames)
        list += (list.empty() ? "" : ", ") + name;
    return list;
}

} // namespace

std::optional<SlideViews> parseViews(const QString& textList, std::string& error)
{
    SlideViews views;
    views.panels.clear();
    std::vector<bool> chosen(slideViewNames.size(), false);
    const QStringList names = textList.split(QLatin1Char(','), Qt::SkipEmptyParts);
    for (const QString& raw : names) {
        const std::string name = raw.trimmed().toStdString();
        const auto it = std::find(slideViewNames.begin(), slideViewNames.end(), name);
        if (it == slideViewNames.end()) {
            error = "unknown view '" + name + "': expected a comma-separated list of " + viewList();
            return std::nullopt;
        }
        chosen[static_cast<std::size_t>(it - slideViewNames.begin())] = true;
    }
    if (std::none_of(chosen.begin(), chosen.end(), [](bool c) { return c; })) {
        error = "no view: expected a comma-separated list of " + viewList();
        return std::nullopt;
    }
    views.servo = chosen[0];
    for (std::size_t i = 1; i < slideViewNames.size(); ++i) {
        if (!chosen[i])
            continue;
        if (slideViewNames[i] == "friction") {
            views.panels.push_back("friction");
            views.panels.push_back("driving_force");
        } else if (std::find(xyViewKeys.begin(), xyViewKeys.end(), slideViewNames[i]) != xyViewKeys.end()) {
            views.xy.push_back(slideViewNames[i]);
        } else {
            views.panels.push_back(slideViewNames[i]);
        }
    }
    return views;
}

QString viewsText(const SlideViews& views)
{
    QStringList names;
    if (views.servo)
        names << QStringLiteral("servo");
    for (const std::string& key : views.panels)
        if (key != "driving_force")
            names << qs(key);
    for (const std::string& key : views.xy)
        names << qs(key);
    return names.join(QLatin1Char(','));
}

std::optional<QSize> pixelsOf(double width, double height, bool centimetres, double dpi, std::string& error)
{
    if (centimetres && !(dpi >= minSlideDpi && dpi <= maxSlideDpi)) {
        error =
            "DPI " + number(dpi) + " is out of range: expected " + number(minSlideDpi) + " to " + number(maxSlideDpi);
        return std::nullopt;
    }
    const double f = centimetres ? dpi / 2.54 : 1.0;
    const double w = std::round(width * f), h = std::round(height * f);
    const std::string unit = centimetres ? " cm at " + number(dpi) + " DPI" : " pixels";
    if (!(w >= minSlideSide && w <= maxSlideSide && h >= minSlideSide && h <= maxSlideSide)) {
        error = "size " + number(width) + " x " + number(height) + unit +
                (centimetres ? " is " + number(w) + " x " + number(h) + " pixels" : std::string()) +
                ": each side must be " + std::to_string(minSlideSide) + " to " + std::to_string(maxSlideSide) +
                " pixels" +
                (centimetres ? " (" + number(minSlideSide * 2.54 / dpi) + " to " + number(maxSlideSide * 2.54 / dpi) +
                                   " cm at this DPI)"
                             : "");
        return std::nullopt;
    }
    return QSize(static_cast<int>(w), static_cast<int>(h));
}

std::optional<TimeWindow> slideRange(const SlideRange& range, const hs::Parameters& p, double start, double end,
                                     TimeWindow shown, std::string& error)
{
    TimeWindow w = shown;
    switch (range.kind) {
    case RangeKind::Window: break;
    case RangeKind::LastCycles:
        if (p.input != hs::InputKind::Sine || !(p.omega > 0)) {
            error = "the last N input cycles need a sine input (this run's input is a step): choose the window or a "
                    "time range";
            return std::nullopt;
        }
        if (!(range.cycles > 0)) {
            error = "last " + number(range.cycles) + " cycles: expected a number of cycles > 0";
            return std::nullopt;
        }
        w = figureWindow(p, start, end, range.cycles);
        break;
    case RangeKind::Between:
        if (!(range.to > range.from)) {
            error = "from " + number(range.from) + " to " + number(range.to) + ": the end must be after the start";
            return std::nullopt;
        }
        if (range.to <= start || range.from >= end) {
            error = "from " + number(range.from) + " to " + number(range.to) + " is outside the run, which spans " +
                    number(start) + " to " + number(end);
            return std::nullopt;
        }
        w = {std::max(range.from, start), std::min(range.to, end)};
        break;
    }
    if (!(w.t1 > w.t0)) {
        error = "the range is empty: there are no samples to show yet";
        return std::nullopt;
    }
    return w;
}

QString parameterCaption(const hs::Parameters& p, const hs::Parameters& reference, const QString& presetName,
                         const FigureUnits& units)
{
    QStringList differing;
    for (const hs::ParamSpec& spec : hs::parameterTable()) {
        const double value = hs::getValue(p, spec);
        if (value == hs::getValue(reference, spec))
            continue;
        // A choice is named ("law = lugre"), a number in the figure's units ("M = 2 kg").
        if (spec.isChoice()) {
            differing << QStringLiteral("%1 = %2").arg(qs(spec.symbol),
                                                       qs(spec.choices[static_cast<std::size_t>(value)]));
            continue;
        }
        const QString unit = units.unit(spec.dim, spec.unit);
        differing << qs(hs::memberLegend(spec, value, units.factor(spec.dim),
                                         unit == QLatin1String("-") ? std::string() : unit.toStdString()));
    }
    const QString list = differing.join(QStringLiteral(", "));
    if (presetName.isEmpty())
        return differing.isEmpty() ? QStringLiteral("No preset; the default parameters")
                                   : QStringLiteral("No preset; differs from the defaults: %1").arg(list);
    return differing.isEmpty() ? QStringLiteral("Parameters of preset %1").arg(presetName)
                               : QStringLiteral("Differs from preset %1: %2").arg(presetName, list);
}

void setViews(Slide& slide, const SlideViews& views)
{
    slide.servo = views.servo;
    slide.figure.panels = views.panels;
    slide.xy = views.xy;
    const hs::Parameters& p = slide.parameters;
    slide.figure.stictionLine.reset();
    if (p.seal_friction == 0 && p.friction_model != hs::FrictionModel::LuGre)
        slide.figure.stictionLine = p.stiction;
}

namespace {
// Lines a title or the instant line may take before the rest is cut.
constexpr double kTitleLines = 2;

// Text wrapped at word boundaries inside `box` (its height from layoutSlide); a last line that
// does not fit ends in an ellipsis rather than being cut through.
void drawWrapped(QPainter& painter, const QRectF& box, const QString& text)
{
    const QFontMetricsF fm(painter.font());
    const QRectF all = fm.boundingRect(QRectF(box.left(), box.top(), box.width(), 1e6), Qt::TextWordWrap, text);
    if (all.height() <= box.height() + 0.5) {
        painter.drawText(box, Qt::AlignLeft | Qt::AlignVCenter | Qt::TextWordWrap, text);
        return;
    }
    // Too long: the words of the first line(s), then the rest elided on the last line.
    const int lines = std::max(1, static_cast<int>(box.height() / fm.lineSpacing()));
    QStringList words = text.split(QLatin1Char(' '));
    QString head;
    for (int line = 0; line < lines - 1 && !words.isEmpty(); ++line) {
        QString current;
        while (!words.isEmpty() &&
               fm.horizontalAdvance(current.isEmpty() ? words.front() : current + QLatin1Char(' ') + words.front()) <=
                   box.width())
            current += (current.isEmpty() ? QString() : QStringLiteral(" ")) + words.takeFirst();
        if (current.isEmpty())
            break;
        head += current + QLatin1Char('\n');
    }
    const QString shown = head + fm.elidedText(words.join(QLatin1Char(' ')), Qt::ElideRight, box.width());
    painter.drawText(box, Qt::AlignLeft | Qt::AlignTop, shown);
}
} // namespace

SlideLayout layoutSlide(const Slide& slide, QSize size)
{
    SlideLayout L;
    const double w = size.width(), h = size.height();
    L.scale = std::clamp(std::min(w / 1600.0, h / 1000.0), 0.1, 4.0);
    const double f = fontScale(L.scale);
    const double margin = 14 * L.scale;
    const QFontMetricsF titleFm(fontPx(style::titleFontPx * f, true)), captionFm(fontPx(style::subtitleFontPx * f));
    double top = margin;
    // A long title or instant line wraps (to two lines; beyond that it is cut with an ellipsis).
    const auto wrapped = [&](const QFontMetricsF& fm, const QString& text) {
        const QRectF room(margin, 0, w - 2 * margin, 1e6);
        const double used = text.isEmpty() ? fm.height() : fm.boundingRect(room, Qt::TextWordWrap, text).height();
        return std::clamp(used, fm.height(), kTitleLines * fm.lineSpacing());
    };
    if (!slide.title.isEmpty()) {
        L.title = QRectF(margin, top, w - 2 * margin, wrapped(titleFm, slide.title));
        top = L.title.bottom() + 4 * L.scale;
    }
    if (slide.instantLine) {
        const QFontMetricsF instantFm(fontPx(style::subtitleFontPx * f, true));
        const QString text =
            slide.servoRun.empty() ? QString() : instantText(slide, slideSample(slide, slide.servoTime));
        L.instant = QRectF(margin, top, w - 2 * margin, wrapped(instantFm, text));
        top = L.instant.bottom() + 4 * L.scale;
    }
    double bottom = h - margin;
    if (!slide.caption.isEmpty()) {
        const QRectF room(margin, 0, w - 2 * margin, 1e6);
        const double used = captionFm.boundingRect(room, Qt::TextWordWrap, slide.caption).height();
        const double height = std::min(used, kCaptionLines * captionFm.lineSpacing()) + 2 * L.scale;
        L.caption = QRectF(margin, bottom - height, w - 2 * margin, height);
        bottom = L.caption.top() - 4 * L.scale;
    }
    const QRectF body(0, top, w, std::max(1.0, bottom - top));
    const bool plots = !slide.figure.panels.empty() || !slide.xy.empty();
    if (slide.servo) {
        // The servo in its canvas's proportions, at most 45 % of the width beside plots.
        const double aspect = servo::canvasSize.width() / servo::canvasSize.height();
        const double width = plots ? std::min(body.height() * aspect, w * 0.45) : body.width();
        L.servo = QRectF(body.left() + (plots ? margin : 0), body.top(), width - (plots ? margin : 0), body.height());
    }
    if (plots) {
        const double left = slide.servo ? L.servo.right() : 0.0;
        QRectF column(left, body.top(), w - left, body.height());
        if (!slide.xy.empty()) {
            // A row of XY plots under the time panels (the whole column without them), each at
            // most a little wider than high.
            const double rowHeight = slide.figure.panels.empty() ? column.height() : std::round(column.height() * 0.42);
            const double each = column.width() / static_cast<double>(slide.xy.size());
            const double width = std::min(each, rowHeight * 1.5);
            for (std::size_t i = 0; i < slide.xy.size(); ++i) {
                const QRectF frame(column.left() + margin + static_cast<double>(i) * each, column.bottom() - rowHeight,
                                   width - 2 * margin, rowHeight);
                L.xy.push_back(layoutXY(slide.xy[i], slide.figure, slide.parameters, frame, fontScale(L.scale)));
            }
            column.setBottom(column.bottom() - rowHeight - 6 * L.scale);
        }
        if (!slide.figure.panels.empty()) {
            L.plots = column;
            L.figure = layoutFigure(slide.figure, L.plots.size().toSize());
            for (QRectF& panel : L.figure.panels)
                panel.translate(L.plots.topLeft());
        }
    }
    return L;
}

hs::Sample sampleAt(std::span<const hs::Sample> samples, double t)
{
    if (samples.empty())
        return {};
    const auto after =
        std::lower_bound(samples.begin(), samples.end(), t, [](const hs::Sample& s, double x) { return s.t < x; });
    if (after == samples.begin())
        return samples.front();
    if (after == samples.end())
        return samples.back();
    const hs::Sample& a = *(after - 1);
    const hs::Sample& b = *after;
    if (!(b.t > a.t))
        return b;
    const double u = (t - a.t) / (b.t - a.t);
    // A mode change between the two (a stick, a breakaway, a stop, cavitation): the friction and
    // the flags jump there, so a blend would show a state the model never had (slipping with
    // F_f = 0.13 between stuck 0.08 and slipping 0.18). The nearer sample is shown whole.
    if (a.motion != b.motion || a.cavitating1 != b.cavitating1 || a.cavitating2 != b.cavitating2)
        return u < 0.5 ? a : b;
    const auto mix = [u](double x, double y) { return x + u * (y - x); };
    hs::Sample s = a; // the mode and flags of the earlier sample
    s.t = t;
    s.spool = mix(a.spool, b.spool);
    s.y = mix(a.y, b.y);
    s.v = a.stuck() ? a.v : mix(a.v, b.v); // a stuck piston does not move until its breakaway sample
    s.p1 = mix(a.p1, b.p1);
    s.p2 = mix(a.p2, b.p2);
    s.friction = mix(a.friction, b.friction);
    s.drivingForce = mix(a.drivingForce, b.drivingForce);
    s.qa = mix(a.qa, b.qa);
    s.qb = mix(a.qb, b.qb);
    s.u = mix(a.u, b.u);
    if (a.stuck())
        s.y = a.y;
    return s;
}

hs::Sample slideSample(const Slide& slide, double t)
{
    if (slide.instant && t == slide.servoTime)
        return *slide.instant;
    return sampleAt(slide.servoRun, t);
}

QString instantText(const Slide& slide, const hs::Sample& s)
{
    const FigureUnits& u = slide.figure.units;
    QString state = s.stuck()    ? QStringLiteral("stuck")
                    : s.atStop() ? QStringLiteral("at an end stop")
                                 : QStringLiteral("slipping");
    QString text =
        QStringLiteral("t = %1 %2 \u00b7 %3").arg(QString::number(s.t * u.time(), 'f', 2), u.timeUnit(), state);
    const hs::Parameters& p = slide.parameters;
    if (p.friction_model != hs::FrictionModel::LuGre) {
        const double fs = hs::stictionLimit(p, s.state());
        if (fs > 0) {
            // Rounded to the digits shown: an event's |F_d| = f_s to the last bit reads 1.00.
            double ratio = std::abs(s.drivingForce) / fs;
            if (s.stuck())
                ratio = std::min(ratio, 1.0); // stuck means |F_d| <= f_s; 1 + 1e-15 is rounding
            text += QStringLiteral(" \u00b7 |F_d|/f_s = %1").arg(QString::number(ratio, 'f', 2));
        }
    }
    return text;
}

void paintSlideStatic(QPainter& painter, const Slide& slide, const SlideLayout& L, QSize size)
{
    painter.save();
    painter.fillRect(QRectF(0, 0, size.width(), size.height()), style::background);
    painter.setRenderHint(QPainter::TextAntialiasing, true);
    const double f = fontScale(L.scale);
    if (!slide.title.isEmpty()) {
        const QFont font = fontPx(style::titleFontPx * f, true);
        painter.setFont(font);
        painter.setPen(style::titleColor);
        drawWrapped(painter, L.title, slide.title);
    }
    if (!slide.caption.isEmpty()) {
        painter.save();
        painter.setFont(fontPx(style::subtitleFontPx * f));
        painter.setPen(style::textColor);
        painter.setClipRect(L.caption);
        painter.drawText(L.caption, Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, slide.caption);
        painter.restore();
    }
    if (!slide.figure.panels.empty()) {
        painter.save();
        painter.translate(L.plots.topLeft());
        Figure plots = slide.figure;
        plots.title.clear();
        paintFigure(painter, plots, L.plots.size().toSize());
        painter.restore();
    }
    for (const XYLayout& xy : L.xy)
        paintXY(painter, xy, slide.figure, slide.parameters);
    // The timeline's marks: dashed lines over the time panels.
    if (!slide.marks.empty() && !L.figure.panels.empty()) {
        painter.setPen(QPen(style::markColor, std::max(1.0, 1.5 * L.scale), Qt::DashLine));
        for (double m : slide.marks)
            if (m >= L.figure.t0 && m <= L.figure.t1)
                for (const QRectF& panel : L.figure.panels)
                    painter.drawLine(QPointF(L.figure.xAt(m), panel.top()), QPointF(L.figure.xAt(m), panel.bottom()));
    }
    painter.restore();
}

void paintSlideInstant(QPainter& painter, const Slide& slide, const SlideLayout& L, double t)
{
    painter.save();
    if (slide.servo && !L.servo.isEmpty()) {
        painter.fillRect(L.servo, style::background);
        const servo::ServoGeometry geometry = servo::servoGeometryOf(slide.parameters);
        const servo::ServoState state = servo::servoStateOf(slideSample(slide, t), slide.parameters);
        const servo::ServoScene scene = servo::buildScene(state, geometry, servo::forceFullScale(slide.parameters));
        paintServo(painter, scene, slide.figure.units, L.servo);
    }
    if (slide.cursor && !L.figure.panels.empty() && t >= L.figure.t0 && t <= L.figure.t1) {
        const double x = L.figure.xAt(t);
        painter.setRenderHint(QPainter::Antialiasing, true);
        painter.setPen(QPen(QColor(20, 20, 20), std::max(1.5, 2.0 * L.scale)));
        for (const QRectF& panel : L.figure.panels)
            painter.drawLine(QPointF(x, panel.top()), QPointF(x, panel.bottom()));
    }
    // The instant on the XY plots: an animation's frame, or the servo's instant on a figure.
    if ((slide.cursor || slide.servo) && !L.xy.empty() && !slide.servoRun.empty()) {
        const hs::Sample s = slideSample(slide, t);
        for (const XYLayout& xy : L.xy)
            paintXYInstant(painter, xy, s, slide.figure.units);
    }
    if (slide.instantLine && !L.instant.isEmpty() && !slide.servoRun.empty()) {
        const QFont font = fontPx(style::subtitleFontPx * fontScale(L.scale), true);
        painter.setFont(font);
        painter.setPen(style::titleColor);
        drawWrapped(painter, L.instant, instantText(slide, slideSample(slide, t)));
    }
    painter.restore();
}

void paintSlide(QPainter& painter, const Slide& slide, QSize size)
{
    const SlideLayout L = layoutSlide(slide, size);
    paintSlideStatic(painter, slide, L, size);
    paintSlideInstant(painter, slide, L, slide.servoTime);
}

QImage renderSlide(const Slide& slide, QSize size)
{
    return Painting<Slide>{paintSlide, slide, size, slide.caption}.render();
}

QByteArray encodeSlide(const Slide& slide, QSize size, FigureFormat format, double dpi)
{
    return Painting<Slide>{paintSlide, slide, size, slide.caption, dpi}.encode(format);
}

std::string saveSlide(const Slide& slide, QSize size, FigureFormat format, double dpi, const QString& path)
{
    return Painting<Slide>{paintSlide, slide, size, slide.caption, dpi}.save(format, path, "the slide");
}

std::optional<FigureFormat> formatOfSuffix(const QString& path)
{
    const QString suffix = QFileInfo(path).suffix().toLower();
    if (suffix == QLatin1String("png"))
        return FigureFormat::Png;
    if (suffix == QLatin1String("svg"))
        return FigureFormat::Svg;
    if (suffix == QLatin1String("pdf"))
        return FigureFormat::Pdf;
    return std::nullopt;
}

} // namespace hsui
