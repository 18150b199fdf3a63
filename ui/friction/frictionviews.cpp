// The friction views (see frictionviews.hpp).
#include "friction/frictionviews.hpp"

#include "plot/historydigest.hpp"
#include "units/displayunits.hpp"
#include "qtext.hpp"
#include "figurestyle.hpp"
#include "plot/signalchart.hpp"
#include "sim/simcontroller.hpp"
#include "plot/xychart.hpp"

#include "friction.hpp"
#include "roundoff.hpp"

#include <QHBoxLayout>
#include <QScreen>
#include <QLabel>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace hsui {

namespace {
const QColor characteristicColor(30, 30, 34);
const QColor trajectoryColor(20, 90, 200, 90);
const QColor phaseColor(20, 90, 200, 150);
const QColor liveColor(220, 30, 30);
const QColor stuckMarkerColor(60, 110, 240, 200);
const QColor forceColor(20, 120, 120);
const QColor thresholdColor(230, 120, 0);

// Keeps a point of a path only when it lies at least a pixel from the last one kept.
struct PathThinner {
    PathThinner(QList<QPointF>& points, double xScale, double yScale, double pixels = 1.0)
        : out(points), sx(xScale), sy(yScale), minPixels(pixels)
    {
    }
    QList<QPointF>& out;
    double sx, sy; // pixels per display unit
    double minPixels;
    bool any = false;
    QPointF last;
    void add(QPointF p)
    {
        if (any && std::hypot((p.x() - last.x()) * sx, (p.y() - last.y()) * sy) < minPixels)
            return;
        out.append(p);
        last = p;
        any = true;
    }
};

void extend(Range& r, double v)
{
    if (!r.valid)
        r = {v, v, true};
    r.min = std::min(r.min, v);
    r.max = std::max(r.max, v);
}

bool isStuck(const hs::Sample& s)
{
    return s.stuck();
}
double drivingForce(const hs::Sample& s)
{
    return s.drivingForce;
}

// A titled column of the views: the title, an optional line of text, the legend (wrapped, never
// cut) and the chart.
QWidget* titled(const QString& title, QWidget* chart, QLabel* extra, QWidget* parent, const QString& legend = {})
{
    auto* box = new QWidget(parent);
    auto* layout = new QVBoxLayout(box);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->setSpacing(1);
    auto* label = new QLabel(title, box);
    QFont bold = label->font();
    bold.setBold(true);
    label->setFont(bold);     // (a style sheet would keep the font from following the window's)
    label->setWordWrap(true); // a long title must not widen the main window
    layout->addWidget(label);
    if (extra)
        layout->addWidget(extra);
    if (!legend.isEmpty()) {
        // In the window's font, so that Present's larger font reaches it too.
        auto* key = new QLabel(legend, box);
        key->setWordWrap(true);
        layout->addWidget(key);
    }
    layout->addWidget(chart, 1);
    return box;
}
} // namespace

FrictionViews::FrictionViews(const SimController& controller, const DisplayUnits& units, QWidget* parent)
    : QWidget(parent), m_controller(controller), m_units(units)
{
    // Friction against velocity: the visited part of the characteristic glows under it.
    m_fv = new XYChart(this);
    m_fvTrajectory = m_fv->addLine(tr("recent"), trajectoryColor, 5.0);
    // "law": the friction law's characteristic (the tooltip says so); one short word keeps the
    // legend on one line in the narrow dock at 1280x720, where a second line cost the axis title.
    m_fvNegative = m_fv->addLine(tr("law"), characteristicColor, 1.6);
    m_fvSegment = m_fv->addLine(QString(), characteristicColor, 1.6);
    m_fvPositive = m_fv->addLine(QString(), characteristicColor, 1.6);
    m_fvLive = m_fv->addMarkers(tr("now"), liveColor, 10.0);

    // Phase portrait: the stick phases are points on v = 0.
    m_phase = new XYChart(this);
    m_phTrajectory = m_phase->addLine(tr("recent"), phaseColor, 1.2);
    m_phStuck = m_phase->addMarkers(tr("stuck"), stuckMarkerColor, 7.0);
    m_phLive = m_phase->addMarkers(tr("now"), liveColor, 10.0);

    // Driving force against the stiction threshold.
    m_driving = new SignalChart(this);
    m_driving->setSeriesCount(3);
    m_driving->setMinimumHeight(120);
    m_margin = new QLabel(this);
    m_margin->setTextFormat(Qt::RichText);
    m_margin->setWordWrap(true);

    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(4);
    // Short titles (a narrow dock at 1280x720 must not wrap them into the plot's room); the long
    // form is the tooltip.
    QWidget* fv = titled(tr("F<sub>f</sub> against v"), m_fv, nullptr, this, m_fv->legendHtml());
    fv->setToolTip(
        tr("Friction force against velocity (paper Fig. 4): the law's characteristic, the recent trajectory and "
           "the instant on show"));
    QWidget* phase = titled(tr("Phase portrait (v, y)"), m_phase, nullptr, this, m_phase->legendHtml());
    phase->setToolTip(tr("Phase portrait: velocity against displacement; the stick phases are points on v = 0"));
    // Its key above the plot as the other two views have it: inside the plot, at 1280x720, it ran
    // past the plot's right edge ("\u00b1f" for "\u00b1f_s") or, stacked, over the +f_s line.
    const QString key = QStringLiteral("<span style='color:%1'>&#9632;</span>&nbsp;F<sub>d</sub> &nbsp; "
                                       "<span style='color:%2'>&#9632;</span>&nbsp;\u00b1f<sub>s</sub>")
                            .arg(forceColor.name(), thresholdColor.name());
    QWidget* driving =
        titled(tr("F<sub>d</sub> = p<sub>1</sub> \u2212 p<sub>2</sub> \u2212 K y against \u00b1f<sub>s</sub>"),
               m_driving, m_margin, this, key);
    driving->setToolTip(
        tr("Driving force against the stiction threshold: the piston breaks away when |F_d| reaches f_s"));
    m_driving->setMinimumWidth(200);
    m_fvColumn = fv;
    m_phaseColumn = phase;
    layout->addWidget(fv, 2);
    layout->addWidget(phase, 2);
    layout->addWidget(driving, 3);

    connect(&controller, &SimController::frameReady, this, &FrictionViews::refresh);
    connect(&controller, &SimController::historyCleared, this, &FrictionViews::refresh);
    connect(&controller, &SimController::parametersChanged, this, &FrictionViews::refresh);
    connect(&units, &DisplayUnits::changed, this, [this] {
        restyle();
        refresh();
    });
    restyle();
}

void FrictionViews::restyle()
{
    const hs::SignalSpec* v = hs::findSignal("v");
    const hs::SignalSpec* y = hs::findSignal("y");
    const hs::SignalSpec* f = hs::findSignal("friction");
    const QString force = m_units.unit(*f);
    m_fv->setAxisTitles(QStringLiteral("v [%1]").arg(m_units.unit(*v)), QStringLiteral("F_f [%1]").arg(force));
    m_phase->setAxisTitles(QStringLiteral("y [%1]").arg(m_units.unit(*y)),
                           QStringLiteral("v [%1]").arg(m_units.unit(*v)));
    m_driving->setValueTitle(QStringLiteral("F_d [%1]").arg(force));
    m_driving->setTimeAxisVisible(
        true,
        QStringLiteral("%1 [%2]").arg(m_relativeToCursor ? QStringLiteral("t - t_cursor") : QStringLiteral("t - t_now"),
                                      m_units.timeUnit()));
    m_driving->setSeriesStyle(0, QString(), forceColor); // the key is above the plot
    m_driving->setSeriesStyle(1, QString(), thresholdColor);
    m_driving->setSeriesStyle(2, QString(), thresholdColor);
    m_driving->refitValues();
}

void FrictionViews::setPresentation(bool drivingOnly, double scale)
{
    m_fvColumn->setVisible(!drivingOnly);
    m_phaseColumn->setVisible(!drivingOnly);
    m_driving->setFontScale(scale);
    refresh();
}

QSize FrictionViews::sizeHint() const
{
    // A third of a 1000-pixel screen; less on a small one, where the four plots need the height.
    const QScreen* s = screen();
    const int available = s ? s->availableGeometry().height() : 1000;
    return {1000, std::clamp(available * 30 / 100, 190, 330)};
}

void FrictionViews::setWindowLength(double length)
{
    m_window = std::max(length, 1e-6);
    refresh();
}

void FrictionViews::setWindowEnd(double t)
{
    if (t == m_windowEnd || (std::isnan(t) && std::isnan(m_windowEnd)))
        return;
    m_windowEnd = t;
    refresh();
}

void FrictionViews::setMarkTimes(std::vector<double> times)
{
    if (times == m_markTimes)
        return;
    m_markTimes = std::move(times);
    refresh();
}

std::pair<double, double> FrictionViews::drivingTimeRange() const
{
    return {m_driving->timeMin(), m_driving->timeMax()};
}

void FrictionViews::showEvent(QShowEvent* event)
{
    QWidget::showEvent(event);
    refresh();
}

void FrictionViews::refresh()
{
    if (!isVisible())
        return;
    drawTrajectories();
    drawDrivingForce();
}

void FrictionViews::setCursorSample(std::optional<hs::Sample> sample)
{
    // Redrawn only when the instant changes (the main window sets it on every frame).
    const auto same = [](const hs::Sample& a, const hs::Sample& b) {
        return a.t == b.t && a.y == b.y && a.v == b.v && a.p1 == b.p1 && a.p2 == b.p2 && a.motion == b.motion;
    };
    const bool changed =
        sample.has_value() != m_cursorSample.has_value() || (sample && !same(*sample, *m_cursorSample));
    m_cursorSample = sample;
    if (changed)
        refresh();
}

const hs::Sample* FrictionViews::shownSample() const
{
    const History& history = m_controller.history();
    if (m_cursorSample)
        return &*m_cursorSample;
    return history.empty() ? nullptr : &history.back();
}

void FrictionViews::drawTrajectories()
{
    const History& history = m_controller.history();
    const hs::Parameters& p = m_controller.parameters();
    const double fv = m_units.factor(hs::PhysicalDim::Velocity);
    const double fy = m_units.factor(hs::PhysicalDim::Displacement);
    const double ff = m_units.factor(hs::PhysicalDim::Force);
    // The threshold of the state on show (the law may move it with the pressures).
    const hs::Sample* shown = shownSample();
    const hs::StateVector now = shown ? shown->state() : hs::StateVector{p.p1_initial, p.p2_initial, p.y_initial, 0.0};
    const double fs = hs::stictionLimit(p, now) * ff;

    // The recent trajectories, walking back from the newest sample until the window or the budget
    // ends; thinned to a pixel with the current axes.
    m_fvPoints.clear();
    m_phPoints.clear();
    m_stuckPoints.clear();
    const QSizeF fvSize = m_fv->plotSize();
    const QSizeF phSize = m_phase->plotSize();
    PathThinner fvPath{m_fvPoints, fvSize.width() / (m_fv->xMax() - m_fv->xMin()),
                       fvSize.height() / (m_fv->yMax() - m_fv->yMin())};
    PathThinner phPath{m_phPoints, phSize.width() / (m_phase->xMax() - m_phase->xMin()),
                       phSize.height() / (m_phase->yMax() - m_phase->yMin())};
    PathThinner stuckMarks{m_stuckPoints, phPath.sx, phPath.sy, 4.0};
    Range vRange, fRange, yRange;
    extend(vRange, 0.0);
    extend(fRange, fs);
    extend(fRange, -fs);
    if (!history.empty()) {
        // The trail that led to the instant on show (the cursor's), not to the newest sample.
        const double end = shown ? std::min(shown->t, history.back().t) : history.back().t;
        const auto [first, last] = history.spanning(end - m_window, end);
        const auto segments = history.segments(first, last);
        bool newerStuck = false;
        bool full = false;
        for (auto seg = segments.rbegin(); seg != segments.rend() && !full; ++seg) {
            for (auto s = seg->rbegin(); s != seg->rend(); ++s) {
                const double v = s->v * fv, y = s->y * fy, f = s->friction * ff;
                extend(vRange, v);
                extend(fRange, f);
                extend(yRange, y);
                fvPath.add({v, f});
                phPath.add({y, v});
                // One marker per stick phase (seen from its end, walking back).
                if (s->stuck() && !newerStuck)
                    stuckMarks.add({y, 0.0});
                newerStuck = s->stuck();
                if (m_fvPoints.size() >= trajectoryBudget || m_phPoints.size() >= trajectoryBudget) {
                    full = true;
                    break;
                }
            }
        }
    }
    std::reverse(m_fvPoints.begin(), m_fvPoints.end());
    std::reverse(m_phPoints.begin(), m_phPoints.end());

    // Axes first: the characteristic's branches run to the edges of the velocity axis.
    m_fv->fit(vRange, fRange, true, true);
    m_phase->fit(yRange, vRange, false, true);
    // The characteristic of the law (friction.hpp) over the velocity axis.
    const hs::FrictionCharacteristic law = hs::frictionCharacteristic(p, m_fv->xMin() / fv, m_fv->xMax() / fv, now);
    const auto scaled = [fv, ff](const std::vector<hs::FrictionCharacteristic::Point>& points) {
        QList<QPointF> out;
        out.reserve(static_cast<qsizetype>(points.size()));
        for (const auto& [v, f] : points)
            out.append(QPointF(v * fv, f * ff));
        return out;
    };
    m_fv->replace(m_fvNegative, scaled(law.backward));
    m_fv->replace(m_fvSegment, scaled(law.stick));
    m_fv->replace(m_fvPositive, scaled(law.forward));
    m_fv->replace(m_fvTrajectory, m_fvPoints);
    m_phase->replace(m_phTrajectory, m_phPoints);
    m_phase->replace(m_phStuck, m_stuckPoints);

    // The live points.
    if (!shown) {
        m_fv->replace(m_fvLive, {});
        m_phase->replace(m_phLive, {});
        return;
    }
    const hs::Sample& newest = *shown;
    m_fv->replace(m_fvLive, {QPointF(newest.v * fv, newest.friction * ff)});
    m_phase->replace(m_phLive, {QPointF(newest.y * fy, newest.v * fv)});
}

void FrictionViews::drawDrivingForce()
{
    const History& history = m_controller.history();
    const double ff = m_units.factor(hs::PhysicalDim::Force);
    const double tf = m_units.timeFactor();
    const hs::Parameters& p = m_controller.parameters();
    const hs::Sample* shown = shownSample();
    const double fs =
        hs::stictionLimit(p, shown ? shown->state() : hs::StateVector{p.p1_initial, p.p2_initial, p.y_initial, 0.0}) *
        ff;

    // The same window as the main plots: it ends at the newest sample (or at its own length at the
    // start of a run), or where the main window holds it for the time cursor. Time is drawn relative
    // to the cursor's instant, or to the newest sample (short tick labels in a narrow plot:
    // "-100 ... 0"). While scrolling it is decimated incrementally, as the main plots are
    // (WindowDigest: a frame visits only the new samples); the window moves in whole pixel columns.
    const double newest = history.empty() ? 0.0 : history.back().t;
    const bool relative = m_cursorSample.has_value();
    const double origin = relative ? m_cursorSample->t : newest;
    if (relative != m_relativeToCursor) {
        m_relativeToCursor = relative;
        restyle();
    }
    m_axisOrigin = origin;
    const double tEnd = origin;
    DigestRequest request;
    request.columns = m_driving->plotWidth();
    request.xFactor = tf;
    request.values = {drivingForce};
    request.yFactors = {ff};
    request.flags = {isStuck};
    Digest& result = m_drivingResult;
    if (std::isfinite(m_windowEnd) && !history.empty()) {
        request.t1 = std::min(m_windowEnd, newest);
        request.t0 = request.t1 - m_window;
        const auto [first, last] = history.spanning(request.t0, request.t1);
        digest(history, first, last, request, result);
    } else {
        m_drivingDigest.update(history, m_window, request, result);
    }
    const double t0 = request.t0, t1 = request.t1;

    if (result.shadings[0].runs)
        snapRuns(result.shadings[0], m_controller.events().stuckEdges(t0, t1), t0, t1);
    std::vector<Band> bands(1);
    bands[0].color = style::stuckColor;
    bands[0].weights = std::move(result.shadings[0].weights);
    bands[0].intervals = std::move(result.shadings[0].intervals);
    for (Interval& iv : bands[0].intervals) {
        iv.from = (iv.from - tEnd) * tf;
        iv.to = (iv.to - tEnd) * tf;
    }
    for (QPointF& point : result.points[0])
        point.rx() -= tEnd * tf;
    const double x0 = (t0 - tEnd) * tf, x1 = (t1 - tEnd) * tf;
    m_thresholds[0] = {QPointF(x0, fs), QPointF(x1, fs)};
    m_thresholds[1] = {QPointF(x0, -fs), QPointF(x1, -fs)};
    Range range = result.ranges[0];
    extend(range, fs);
    extend(range, -fs);
    m_driving->setTimeRange(x0, x1);
    m_driving->replaceSeries(0, result.points[0]);
    m_driving->replaceSeries(1, m_thresholds[0]);
    m_driving->replaceSeries(2, m_thresholds[1]);
    m_driving->fitValues(range);
    m_driving->setBands(std::move(bands));
    m_driving->setCursorTime(m_cursorSample ? (m_cursorSample->t - tEnd) * tf : std::nan(""));
    std::vector<double> marks;
    for (double m : m_markTimes)
        marks.push_back((m - tEnd) * tf);
    m_driving->setMarkTimes(std::move(marks));

    // The margin to breakaway: the piston breaks away when |F_d| - f_s reaches zero.
    if (!shown) {
        m_margin->setText(QString());
        return;
    }
    const hs::Sample& now = *shown;
    // At a breakaway instant the two are equal: 0, not their round-off (hs::withoutRoundoff).
    const double margin =
        hs::withoutRoundoff(std::abs(now.drivingForce) * ff - fs, std::abs(now.drivingForce) * ff + fs);
    if (p.friction_model == hs::FrictionModel::LuGre)
        // LuGre is smooth: never stuck, no breakaway; its characteristic is the steady state.
        m_margin->setText(tr("LuGre: <b>no stick mode</b>, no breakaway (the bristles deflect: presliding below f_s); "
                             "the characteristic drawn is the steady state g(v) sgn(v), the recent loop of F_f "
                             "against v its hysteresis: F_f = %1")
                              .arg(formatDisplay(now.friction * ff)));
    else if (now.stuck())
        m_margin->setText(tr("<b>stuck</b>: |F_d| - f_s = %1 %2 (breaks away when it reaches 0)")
                              .arg(formatDisplay(margin), m_units.unit(*hs::findSignal("friction"))));
    else if (now.atStop())
        m_margin->setText(tr("at an end stop"));
    else
        m_margin->setText(tr("slipping: F_f = %1").arg(formatDisplay(now.friction * ff)));
}

QList<QPointF> FrictionViews::characteristicLine(int index) const
{
    const int series[] = {m_fvNegative, m_fvSegment, m_fvPositive};
    return index >= 0 && index < 3 ? m_fv->points(series[index]) : QList<QPointF>{};
}

QPointF FrictionViews::operatingPoint() const
{
    const QList<QPointF> p = m_fv->points(m_fvLive);
    return p.isEmpty() ? QPointF(std::nan(""), std::nan("")) : p.front();
}

QPointF FrictionViews::phasePoint() const
{
    const QList<QPointF> p = m_phase->points(m_phLive);
    return p.isEmpty() ? QPointF(std::nan(""), std::nan("")) : p.front();
}

int FrictionViews::trajectoryPoints() const
{
    return static_cast<int>(m_fv->points(m_fvTrajectory).size());
}

QString FrictionViews::marginText() const
{
    return m_margin->text();
}

QImage FrictionViews::drivingImage() const
{
    // Cut from the whole window as painted, not a fresh render of the chart alone.
    QWidget* top = m_driving->window();
    const QImage whole = top->grab().toImage();
    const QPoint origin = m_driving->mapTo(top, QPoint(0, 0)) * whole.devicePixelRatio();
    return whole.copy(QRect(origin, m_driving->size() * whole.devicePixelRatio()));
}

QRect FrictionViews::drivingPlotArea() const
{
    return m_driving->plotAreaRect();
}

std::pair<double, double> FrictionViews::drivingValueRange() const
{
    return {m_driving->valueMin(), m_driving->valueMax()};
}

} // namespace hsui
