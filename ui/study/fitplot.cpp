// The fit dialog's plots: see fitplot.hpp.
#include "study/fitplot.hpp"

#include "figurestyle.hpp"
#include "qtext.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QRubberBand>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hsui {

FitPlot::FitPlot(QWidget* parent, Kind kind) : QWidget(parent), m_kind(kind)
{
    setMinimumHeight(kind == Kind::Overlay ? 200 : 110);
    setMouseTracking(false);
    setToolTip(tr("Drag a rectangle to zoom, the wheel zooms time (Shift+wheel: values), double click: everything"));
}

void FitPlot::show(const hs::Measurement* m, hs::Measured signal, const std::vector<hs::Sample>* fitted,
                   const std::vector<hs::Sample>* start)
{
    m_measurement = m;
    m_signal = signal;
    m_fitted = fitted;
    m_start = start;
    update();
}

void FitPlot::setResiduals(const std::vector<double>* residuals, double noise)
{
    m_residuals = residuals;
    m_noise = std::isfinite(noise) ? noise : 0;
    update();
}

void FitPlot::setUnits(double timeFactor, double valueFactor, const QString& timeUnit, const QString& valueUnit)
{
    m_timeFactor = timeFactor;
    m_valueFactor = valueFactor;
    m_timeUnit = timeUnit;
    m_valueUnit = valueUnit;
    update();
}

void FitPlot::setTimeWindow(std::optional<std::pair<double, double>> window)
{
    if (window == m_timeWindow)
        return;
    m_timeWindow = window;
    if (!window)
        m_valueWindow.reset();
    update();
}

void FitPlot::zoomTo(std::pair<double, double> time, std::optional<std::pair<double, double>> value)
{
    if (!(time.second > time.first))
        return;
    m_timeWindow = time;
    m_valueWindow = value;
    update();
    emit timeWindowChanged(m_timeWindow);
}

void FitPlot::resetZoom()
{
    m_timeWindow.reset();
    m_valueWindow.reset();
    update();
    emit timeWindowChanged(m_timeWindow);
}

void FitPlot::zoomTimeAbout(double x, double factor)
{
    const Extent full = fullExtent(), shown = shownExtent();
    const double t = timeAt(x);
    double t0 = t - (t - shown.t0) * factor, t1 = t + (shown.t1 - t) * factor;
    t0 = std::max(t0, full.t0);
    t1 = std::min(t1, full.t1);
    if (t0 <= full.t0 && t1 >= full.t1) {
        m_timeWindow.reset();
        update();
        emit timeWindowChanged(m_timeWindow);
        return;
    }
    zoomTo({t0, t1}, m_valueWindow);
}

FitPlot::Extent FitPlot::fullExtent() const
{
    Extent e;
    if (!m_measurement || m_measurement->size() < 2)
        return e;
    e.t0 = m_measurement->t.front();
    e.t1 = m_measurement->t.back();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const auto take = [&](double v) {
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    };
    if (m_kind == Kind::Residual) {
        if (m_residuals)
            for (double r : *m_residuals)
                take(r);
        take(0);
        take(2 * m_noise);
        take(-2 * m_noise);
        const double reach = std::max(std::abs(lo), std::abs(hi)); // symmetric about 0
        lo = -reach;
        hi = reach;
    } else if (m_measurement->has(m_signal)) {
        for (double v : m_measurement->of(m_signal))
            take(v);
        for (const auto* run : {m_fitted, m_start})
            if (run)
                for (const hs::Sample& s : *run)
                    take(hs::measuredValue(s, m_signal));
    }
    if (!(hi > lo)) {
        lo = std::isfinite(lo) ? lo - 0.5 : 0;
        hi = lo + 1;
    }
    e.lo = lo;
    e.hi = hi;
    return e;
}

FitPlot::Extent FitPlot::shownExtent() const
{
    Extent e = fullExtent();
    if (m_timeWindow) {
        e.t0 = m_timeWindow->first;
        e.t1 = m_timeWindow->second;
    }
    if (m_valueWindow) {
        e.lo = m_valueWindow->first;
        e.hi = m_valueWindow->second;
    }
    return e;
}

QRectF FitPlot::plotArea(const QRectF& r) const
{
    return r.adjusted(64, 8, -10, -32);
}

double FitPlot::timeAt(double x) const
{
    const QRectF area = plotArea(QRectF(rect()));
    const Extent e = shownExtent();
    return e.t0 + (x - area.left()) / std::max(1.0, area.width()) * (e.t1 - e.t0);
}

void FitPlot::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    paintTo(p, QRectF(rect()));
}

void FitPlot::paintTo(QPainter& p, const QRectF& r)
{
    p.save();
    p.fillRect(r, Qt::white);
    m_points = 0;
    m_vertices = 0;
    const bool residual = m_kind == Kind::Residual;
    if (!m_measurement || m_measurement->size() < 2 || (!residual && !m_measurement->has(m_signal)) ||
        (residual && !m_residuals)) {
        p.restore();
        return;
    }
    const Extent e = shownExtent();
    const QRectF area = plotArea(r);
    const auto at = [&](double t, double v) {
        return QPointF(area.left() + (t - e.t0) / (e.t1 - e.t0) * area.width(),
                       area.bottom() - (v - e.lo) / (e.hi - e.lo) * area.height());
    };
    QFont font = p.font();
    font.setPointSizeF(std::max(7.0, font.pointSizeF() * 0.9));
    p.setFont(font);
    // Ticks and grid in the units shown.
    const auto ticks = [&](double lo, double hi, double factor, int count, auto&& draw) {
        const double interval = style::tickInterval(lo * factor, hi * factor, count);
        if (!(interval > 0) || !std::isfinite(interval))
            return;
        const int decimals = style::tickDecimals(interval);
        for (double v = std::ceil(lo * factor / interval - 1e-9) * interval; v <= hi * factor + 1e-9 * interval;
             v += interval)
            draw(v / factor, QString::number(std::abs(v) < 1e-12 * interval ? 0.0 : v, 'f', decimals));
    };
    p.setPen(QColor(232, 232, 236));
    ticks(e.lo, e.hi, m_valueFactor, std::max(2, static_cast<int>(area.height() / 40)),
          [&](double v, const QString& text) {
              const double y = at(e.t0, v).y();
              p.setPen(QColor(232, 232, 236));
              p.drawLine(QPointF(area.left(), y), QPointF(area.right(), y));
              p.setPen(Qt::black);
              p.drawText(QRectF(r.left(), y - 8, area.left() - r.left() - 4, 16), Qt::AlignRight | Qt::AlignVCenter,
                         text);
          });
    ticks(e.t0, e.t1, m_timeFactor, std::max(2, static_cast<int>(area.width() / 90)),
          [&](double t, const QString& text) {
              const double x = at(t, e.lo).x();
              p.setPen(QColor(232, 232, 236));
              p.drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
              p.setPen(Qt::black);
              p.drawText(QRectF(x - 40, area.bottom() + 1, 80, 14), Qt::AlignCenter, text);
          });
    p.setPen(QColor(170, 170, 178));
    p.drawRect(area);
    const QString name = qs(hs::measuredKey(m_signal));
    const QString unit = m_valueUnit.isEmpty() || m_valueUnit == QLatin1String("-")
                             ? QString()
                             : QStringLiteral(" [%1]").arg(m_valueUnit);
    const QString caption =
        residual ? tr("%1 residual (model - measured)%2 at the record's times; band: +-1 noise of the record; t [%3]")
                       .arg(name, unit, m_timeUnit)
                 : tr("%1%2: measured (dots), start (dashed), fitted (line); t [%3]").arg(name, unit, m_timeUnit);
    p.setPen(Qt::black);
    p.drawText(QRectF(area.left(), area.bottom() + 15, area.width(), 15), Qt::AlignCenter, caption);
    p.setClipRect(area.adjusted(-2, -2, 2, 2));
    p.setRenderHint(QPainter::Antialiasing);
    // The visible rows of the record.
    const std::vector<double>& t = m_measurement->t;
    const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), e.t0) - t.begin());
    const auto last = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), e.t1) - t.begin());
    const std::size_t visible = last > first ? last - first : 0;
    const std::size_t stride =
        std::max<std::size_t>(1, visible / static_cast<std::size_t>(std::max(1.0, area.width())));
    if (residual) {
        if (m_noise > 0) {
            const QPointF a = at(e.t0, m_noise), b = at(e.t1, -m_noise);
            p.fillRect(QRectF(a, b), QColor(230, 240, 225));
        }
        p.setPen(QPen(QColor(120, 120, 120), 1.0));
        p.drawLine(at(e.t0, 0), at(e.t1, 0));
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(200, 70, 40));
        for (std::size_t i = first; i < last && i < m_residuals->size(); i += stride)
            if (std::isfinite((*m_residuals)[i])) {
                p.drawEllipse(at(t[i], (*m_residuals)[i]), 1.6, 1.6);
                ++m_points;
            }
        p.restore();
        return;
    }
    const std::vector<double>& values = m_measurement->of(m_signal);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(140, 60, 170));
    for (std::size_t i = first; i < last; i += stride)
        if (std::isfinite(values[i])) {
            p.drawEllipse(at(t[i], values[i]), 1.8, 1.8);
            ++m_points;
        }
    // The runs: two vertices per pixel column at most (every sample when fewer).
    const auto drawRun = [&](const std::vector<hs::Sample>* run, const QPen& pen) {
        if (!run || run->empty())
            return;
        const auto begin =
            std::lower_bound(run->begin(), run->end(), e.t0, [](const hs::Sample& s, double v) { return s.t < v; });
        const auto end =
            std::upper_bound(run->begin(), run->end(), e.t1, [](double v, const hs::Sample& s) { return v < s.t; });
        const auto from = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, begin - run->begin() - 1));
        const auto to = std::min(run->size(), static_cast<std::size_t>(end - run->begin()) + 1);
        QPainterPath path;
        const std::size_t step =
            std::max<std::size_t>(1, (to - from) / static_cast<std::size_t>(2 * std::max(1.0, area.width())));
        bool started = false;
        for (std::size_t i = from; i < to; i += step) {
            const hs::Sample& s = (*run)[i];
            const QPointF q = at(s.t, hs::measuredValue(s, m_signal));
            started ? path.lineTo(q) : path.moveTo(q);
            started = true;
            ++m_vertices;
        }
        p.setBrush(Qt::NoBrush);
        p.setPen(pen);
        p.drawPath(path);
    };
    drawRun(m_start, QPen(QColor(120, 120, 120), 1.2, Qt::DashLine));
    drawRun(m_fitted, QPen(QColor(20, 90, 200), 1.6));
    p.restore();
}

void FitPlot::mousePressEvent(QMouseEvent* event)
{
    if (event->button() != Qt::LeftButton)
        return QWidget::mousePressEvent(event);
    m_pressed = event->position().toPoint();
    if (!m_band)
        m_band = new QRubberBand(QRubberBand::Rectangle, this);
    m_band->setGeometry(QRect(m_pressed, QSize()));
    m_band->show();
}

void FitPlot::mouseMoveEvent(QMouseEvent* event)
{
    if (m_band && m_band->isVisible())
        m_band->setGeometry(QRect(m_pressed, event->position().toPoint()).normalized());
}

void FitPlot::mouseReleaseEvent(QMouseEvent* event)
{
    if (!m_band || !m_band->isVisible())
        return QWidget::mouseReleaseEvent(event);
    m_band->hide();
    const QRect band = QRect(m_pressed, event->position().toPoint()).normalized();
    if (band.width() < 6)
        return; // a click, not a drag
    const QRectF area = plotArea(QRectF(rect()));
    const Extent e = shownExtent();
    const double t0 = timeAt(band.left()), t1 = timeAt(band.right());
    const auto valueAt = [&](double y) {
        return e.lo + (area.bottom() - y) / std::max(1.0, area.height()) * (e.hi - e.lo);
    };
    std::optional<std::pair<double, double>> value;
    if (band.height() >= 6)
        value = std::pair{valueAt(band.bottom()), valueAt(band.top())};
    zoomTo({t0, t1}, value);
}

void FitPlot::mouseDoubleClickEvent(QMouseEvent*)
{
    resetZoom();
}

void FitPlot::wheelEvent(QWheelEvent* event)
{
    const double factor = event->angleDelta().y() > 0 ? 0.8 : 1.25;
    if (event->modifiers() & Qt::ShiftModifier) {
        const Extent e = shownExtent();
        const double mid = 0.5 * (e.lo + e.hi), half = 0.5 * (e.hi - e.lo) * factor;
        zoomTo({e.t0, e.t1}, std::pair{mid - half, mid + half});
    } else {
        zoomTimeAbout(event->position().x(), factor);
    }
    event->accept();
}

} // namespace hsui
