// The timeline over the whole history (see timelinewidget.hpp).
#include "timeline/timelinewidget.hpp"

#include "figurestyle.hpp"
#include "plot/signalchart.hpp"
#include "qtext.hpp"
#include "sim/simcontroller.hpp"
#include "timeline/timecursor.hpp"
#include "units/displayunits.hpp"

#include <QContextMenuEvent>
#include <QHelpEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace hsui {

namespace {
constexpr int axisTop = TimelineWidget::eventTop + TimelineWidget::eventHeight + 1;
constexpr int leftMargin = SignalChart::leftMargin;
constexpr int rightMargin = SignalChart::rightMargin;
const QColor cursorColor(200, 20, 20);
const QColor& markColor = style::markColor;
} // namespace

TimelineWidget::TimelineWidget(const SimController& controller, TimeCursor& cursor, const DisplayUnits& units,
                               QWidget* parent)
    : QWidget(parent), m_controller(controller), m_cursor(cursor), m_units(units)
{
    setObjectName(QStringLiteral("timeline"));
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    setMouseTracking(false);
    setCursor(Qt::SizeHorCursor);
    connect(&m_cursor, &TimeCursor::changed, this, qOverload<>(&QWidget::update));
    connect(&m_units, &DisplayUnits::changed, this, [this] {
        m_drawnSize = {};
        update();
    });
}

QSize TimelineWidget::sizeHint() const
{
    return {600, axisTop + fontMetrics().height() + 6};
}

QSize TimelineWidget::minimumSizeHint() const
{
    return {200, sizeHint().height()};
}

QColor TimelineWidget::stateColor(StripState state)
{
    switch (state) {
    case StripState::SlipForward: return {70, 170, 100};
    case StripState::SlipBackward: return {160, 110, 210};
    case StripState::Stuck: return style::stuckShade();
    case StripState::AtStop: return style::stopColor;
    case StripState::Cavitating: return style::cavitationColor;
    }
    return Qt::gray;
}

QColor TimelineWidget::eventColor(hs::EventKind kind)
{
    switch (kind) {
    case hs::EventKind::Stick: return {40, 80, 220};
    case hs::EventKind::Breakaway: return {20, 130, 60};
    case hs::EventKind::Reversal: return {110, 110, 110};
    case hs::EventKind::StopHit:
    case hs::EventKind::StopRelease: return {230, 120, 0};
    case hs::EventKind::CavitationStart:
    case hs::EventKind::CavitationEnd: return {210, 0, 0};
    case hs::EventKind::Count: break;
    }
    return Qt::black;
}

std::vector<Marker> TimelineWidget::markersIn(double t0, double t1, int columns) const
{
    // At most one mark per kind in each of `columns` equal parts of [t0, t1] (the first there):
    // a fast stick-slip puts thousands of events into a window, and marks closer than a pixel
    // look like one.
    const EventLog& events = m_controller.events();
    std::vector<Marker> out;
    std::array<long long, static_cast<std::size_t>(hs::EventKind::Count) + 1> lastColumn;
    lastColumn.fill(-1);
    const double perColumn = columns > 0 && t1 > t0 ? columns / (t1 - t0) : 0.0;
    for (std::size_t i = events.firstAtOrAfter(t0); i < events.size() && events.at(i).event.t <= t1; ++i) {
        const hs::Event& e = events.at(i).event;
        if (perColumn > 0) {
            const auto column = static_cast<long long>((e.t - t0) * perColumn);
            long long& last = lastColumn[static_cast<std::size_t>(e.kind)];
            if (column == last)
                continue;
            last = column;
        }
        out.push_back({e.t, eventColor(e.kind)});
    }
    return out;
}

TimeAxisMap TimelineWidget::map() const
{
    TimeAxisMap whole =
        timelineSpan(m_controller.history(), leftMargin, std::max(width() - rightMargin, leftMargin + 1));
    if (m_zoom) {
        // Inside the history: a zoom outlives samples dropped from the front.
        const double length = std::min(m_zoom->second - m_zoom->first, whole.t1 - whole.t0);
        const double from = std::clamp(m_zoom->first, whole.t0, whole.t1 - length);
        whole.t0 = from;
        whole.t1 = from + length;
    }
    return whole;
}

void TimelineWidget::zoomTo(double t0, double t1)
{
    const TimeAxisMap whole =
        timelineSpan(m_controller.history(), leftMargin, std::max(width() - rightMargin, leftMargin + 1));
    // At least ten output steps (or a thousandth of the history) across: a sample stays visible.
    const History& history = m_controller.history();
    const double step = history.size() >= 2 ? history.at(1).t - history.at(0).t : 0.0;
    const double minimum = std::max(10 * step, 1e-3 * (whole.t1 - whole.t0));
    if (t1 - t0 < minimum) {
        const double mid = 0.5 * (t0 + t1);
        t0 = mid - 0.5 * minimum;
        t1 = mid + 0.5 * minimum;
    }
    if (t0 <= whole.t0 && t1 >= whole.t1)
        m_zoom.reset();
    else
        m_zoom = std::pair{t0, t1};
    rebuild();
    update();
}

void TimelineWidget::wheelEvent(QWheelEvent* event)
{
    const int notches = event->angleDelta().y() / 120;
    if (notches == 0 || m_controller.history().empty()) {
        event->ignore();
        return;
    }
    const TimeAxisMap span = map();
    const double at = span.t(event->position().x());
    const double factor = std::pow(1.25, -notches);
    zoomTo(at - (at - span.t0) * factor, at + (span.t1 - at) * factor);
    event->accept();
}

QRect TimelineWidget::stripRect() const
{
    return {leftMargin, stripTop, std::max(width() - leftMargin - rightMargin, 1), stripHeight};
}

void TimelineWidget::refresh(double windowFrom, double windowTo)
{
    m_windowFrom = windowFrom;
    m_windowTo = windowTo;
    const History& history = m_controller.history();
    if (m_controller.samplesReceived() != m_drawnSamples || history.clears() != m_drawnClears ||
        m_controller.events().size() != m_drawnEvents || size() != m_drawnSize)
        rebuild();
    update();
}

void TimelineWidget::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    rebuild();
}

void TimelineWidget::rebuild()
{
    const History& history = m_controller.history();
    m_drawnSamples = m_controller.samplesReceived();
    m_drawnClears = history.clears();
    m_drawnEvents = m_controller.events().size();
    m_drawnSize = size();
    m_runs.update(history, &m_controller.events());
    const QRect strip = stripRect();
    const TimeAxisMap span = map();
    m_runs.columns(span, strip.width(), m_columns);

    // The strip and the event row are written pixel by pixel: a fillRect or a drawLine per column
    // and state cost most of a frame of a long stick-slip run (tens of thousands of events).
    if (m_image.size() != size())
        m_image = QImage(size(), QImage::Format_ARGB32_Premultiplied);
    m_image.fill(Qt::transparent);
    const auto fillColumn = [this](int x, int top, int bottom, QRgb color) { // rows [top, bottom)
        if (x < 0 || x >= m_image.width())
            return;
        for (int y = std::max(top, 0); y < std::min(bottom, m_image.height()); ++y)
            reinterpret_cast<QRgb*>(m_image.scanLine(y))[x] = color;
    };
    // Each column stacks the shares of its states, in the legend's order, from the bottom (a state's
    // rows are its share of the column's height, rounded at the running sum so that they add up).
    // A translucent state colour is laid over the strip's background here, as a fill would.
    const QColor background(245, 245, 247);
    const QRgb stripBackground = background.rgba();
    std::array<QRgb, kStripStates> stateRgb{};
    for (std::size_t s = 0; s < kStripStates; ++s) {
        const QColor c = stateColor(static_cast<StripState>(s));
        const double a = c.alphaF();
        stateRgb[s] = qRgb(static_cast<int>(std::lround(c.red() * a + background.red() * (1 - a))),
                           static_cast<int>(std::lround(c.green() * a + background.green() * (1 - a))),
                           static_cast<int>(std::lround(c.blue() * a + background.blue() * (1 - a))));
    }
    for (int k = 0; k < strip.width(); ++k) {
        const int x = strip.left() + k;
        fillColumn(x, strip.top(), strip.bottom() + 1, stripBackground);
        if (k >= static_cast<int>(m_columns.size()))
            continue;
        const auto& shares = m_columns[static_cast<std::size_t>(k)];
        float total = 0;
        for (float f : shares)
            total += f;
        if (total <= 0)
            continue;
        double below = 0;
        int bottom = strip.bottom() + 1;
        for (std::size_t s = 0; s < kStripStates; ++s) {
            if (shares[s] <= 0)
                continue;
            below += static_cast<double>(shares[s] / total);
            const int top = strip.bottom() + 1 - static_cast<int>(std::lround(below * strip.height()));
            fillColumn(x, top, bottom, stateRgb[s]);
            bottom = top;
        }
    }

    // One tick per column with events, in the colour of the latest event in it.
    const EventLog& events = m_controller.events();
    const QRect row(strip.left(), eventTop, strip.width(), eventHeight);
    const QRgb rowBackground = QColor(250, 250, 252).rgba();
    for (int x = row.left(); x <= row.right(); ++x)
        fillColumn(x, row.top(), row.bottom() + 1, rowBackground);
    std::array<QRgb, static_cast<std::size_t>(hs::EventKind::Count) + 1> kindRgb{};
    for (std::size_t k = 0; k < kindRgb.size(); ++k)
        kindRgb[k] = qPremultiply(eventColor(static_cast<hs::EventKind>(k)).rgba());
    int pendingX = -1;
    QRgb pendingColor = 0;
    for (std::size_t i = 0; i < events.size(); ++i) {
        const hs::Event& e = events.at(i).event;
        if (e.t > span.t1)
            break;
        const int x = std::clamp(static_cast<int>(std::floor(span.x(e.t))), row.left(), row.right());
        if (x != pendingX && pendingX >= 0)
            fillColumn(pendingX, row.top(), row.bottom() + 1, pendingColor);
        pendingX = x;
        pendingColor = kindRgb[static_cast<std::size_t>(e.kind)];
    }
    if (pendingX >= 0)
        fillColumn(pendingX, row.top(), row.bottom() + 1, pendingColor);

    QPainter p(&m_image);
    p.setPen(style::plotFrame);
    p.drawRect(strip.adjusted(0, 0, -1, -1));

    // The time axis: round ticks over the whole span, in the units on show.
    const double tf = m_units.timeFactor();
    const double interval = style::tickInterval(span.t0 * tf, span.t1 * tf, std::clamp(strip.width() / 110, 2, 10));
    const int decimals = style::tickDecimals(interval);
    p.setPen(style::textColor);
    const QFontMetrics fm = fontMetrics();
    if (interval > 0)
        for (double v = std::ceil(span.t0 * tf / interval - 1e-9) * interval; v <= span.t1 * tf + 1e-9 * interval;
             v += interval) {
            const double x = span.x(v / tf);
            p.drawLine(QPointF(x, axisTop), QPointF(x, axisTop + 3));
            const QString label = QString::number(v, 'f', decimals);
            const int w = fm.horizontalAdvance(label);
            p.drawText(QRectF(std::clamp(x - w / 2.0, 0.0, width() - w - 1.0), axisTop + 3, w + 1, fm.height()),
                       Qt::AlignCenter, label);
        }
    p.drawText(QRect(2, stripTop, leftMargin - 6, stripHeight), Qt::AlignRight | Qt::AlignVCenter, tr("state"));
    p.drawText(QRect(2, eventTop - 1, leftMargin - 6, eventHeight + 2), Qt::AlignRight | Qt::AlignVCenter,
               tr("events"));
    // (Clear of the first tick's label, which may stand at the left end.)
    p.drawText(QRect(2, axisTop + 3, leftMargin - 14, fm.height()), Qt::AlignRight | Qt::AlignVCenter,
               QStringLiteral("t [%1]").arg(m_units.timeUnit()));
}

void TimelineWidget::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    p.drawImage(0, 0, m_image);
    const TimeAxisMap span = map();
    const QRect strip = stripRect();
    const int top = strip.top() - 2, bottom = eventTop + eventHeight + 1;

    // The plotted window.
    if (m_windowTo > m_windowFrom) {
        const double x0 = std::max(span.x(m_windowFrom), span.x0), x1 = std::min(span.x(m_windowTo), span.x1);
        p.setPen(QPen(QColor(30, 30, 34), 1.5));
        p.setBrush(QColor(30, 30, 34, 25));
        p.drawRect(QRectF(x0, top, std::max(x1 - x0, 2.0), bottom - top));
    }
    // The marks, and the range between them.
    if (const auto range = m_cursor.markedRange()) {
        QColor fill = markColor;
        fill.setAlpha(40);
        p.fillRect(QRectF(span.x(range->first), top, span.x(range->second) - span.x(range->first), bottom - top), fill);
    }
    for (int which : {1, 2})
        if (const auto t = m_cursor.mark(which)) {
            const double x = span.x(*t);
            p.setPen(QPen(markColor, 1.5));
            p.drawLine(QPointF(x, top), QPointF(x, bottom));
            p.drawText(QRectF(x + 2, top - 1, 12, 12), Qt::AlignLeft | Qt::AlignTop, QString::number(which));
        }
    // The cursor: a line with a handle.
    if (!m_cursor.live()) {
        const double x = span.x(m_cursor.time());
        p.setPen(QPen(cursorColor, 2));
        p.drawLine(QPointF(x, top), QPointF(x, bottom));
        p.setBrush(cursorColor);
        p.setPen(Qt::NoPen);
        p.drawPolygon(QPolygonF({QPointF(x - 5, top - 4), QPointF(x + 5, top - 4), QPointF(x, top + 2)}));
    }
}

void TimelineWidget::scrubTo(double x)
{
    if (m_controller.history().empty())
        return;
    // Snap to an event within a few pixels: the cursor then shows its exact instant.
    const TimeAxisMap span = map();
    const EventLog& events = m_controller.events();
    const double t = span.t(x);
    const double reach = snapPixels * (span.t1 - span.t0) / std::max(span.x1 - span.x0, 1.0);
    const std::size_t after = events.firstAtOrAfter(t);
    std::optional<std::size_t> best;
    for (std::size_t i : {after, after - 1})
        if (i < events.size() && events.at(i).event.t <= span.t1 && std::abs(events.at(i).event.t - t) <= reach &&
            (!best || std::abs(events.at(i).event.t - t) < std::abs(events.at(*best).event.t - t)))
            best = i;
    m_cursor.replay(0);
    if (best)
        m_cursor.seekEvent(*best);
    else
        m_cursor.seek(t);
}

void TimelineWidget::mousePressEvent(QMouseEvent* event)
{
    if (event->button() == Qt::LeftButton)
        scrubTo(event->position().x());
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* event)
{
    if (event->buttons() & Qt::LeftButton)
        scrubTo(event->position().x());
}

void TimelineWidget::contextMenuEvent(QContextMenuEvent* event)
{
    QMenu menu(this);
    const double x = event->pos().x();
    menu.addAction(tr("Move the cursor here"), this, [this, x] { scrubTo(x); });
    menu.addSeparator();
    menu.addAction(m_cursor.mark1Action());
    menu.addAction(m_cursor.mark2Action());
    menu.addAction(m_cursor.clearMarksAction());
    menu.addSeparator();
    menu.addAction(m_cursor.liveAction());
    menu.addSeparator();
    menu.addAction(tr("Zoom in here (wheel)"), this, [this, x] {
        const TimeAxisMap span = map();
        const double at = span.t(x);
        zoomTo(at - 0.25 * (span.t1 - span.t0), at + 0.25 * (span.t1 - span.t0));
    });
    menu.addAction(tr("Whole history"), this, [this] { zoomOut(); })->setEnabled(m_zoom.has_value());
    menu.exec(event->globalPos());
}

QString TimelineWidget::tipAt(double x) const
{
    const TimeAxisMap span = map();
    const double t = span.t(x);
    const double tf = m_units.timeFactor();
    QString legend;
    for (std::size_t s = 0; s < kStripStates; ++s)
        legend +=
            QStringLiteral("<span style='background-color:%1'>&nbsp;&nbsp;&nbsp;</span> %2&nbsp; ")
                .arg(stateColor(static_cast<StripState>(s)).name(), qs(stripStateName(static_cast<StripState>(s))));
    return tr("<p>The whole recorded history. t = %1 %2 here.</p><p>State: %3</p><p>Press or drag: pause and move the "
              "time cursor (it snaps to an event within %4 px). Right button: marks, Live. Wheel: zoom about the "
              "mouse. Keys: \u2190 / \u2192 one sample, Shift+\u2190 / Shift+\u2192 or E / Shift+E next / "
              "previous event, R / Shift+R replay forwards / backwards, L live, Ctrl+1 / Ctrl+2 marks.</p>")
        .arg(formatDisplay(t * tf), m_units.timeUnit(), legend)
        .arg(snapPixels);
}

bool TimelineWidget::event(QEvent* event)
{
    if (event->type() == QEvent::ToolTip) {
        auto* help = static_cast<QHelpEvent*>(event);
        QToolTip::showText(help->globalPos(), tipAt(help->pos().x()), this);
        return true;
    }
    return QWidget::event(event);
}

} // namespace hsui
