// Tick rule of the live value axes (see axisticks.hpp).
#include "plot/axisticks.hpp"

#include "figurestyle.hpp"

#include <QChart>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace hsui {

bool setAxisTicks(QChart* chart, QValueAxis* axis, double min, double max, int ticks)
{
    if (!(max > min) || !std::isfinite(min) || !std::isfinite(max))
        return false;
    return setAxisTicksEvery(chart, axis, min, max, style::tickInterval(min, max, ticks));
}

double fitHorizontalLabels(double& min, double& max, int ticks, double pixels, const QFontMetricsF& labels)
{
    double interval = style::tickInterval(min, max, ticks);
    if (!(max > min) || !(pixels > 0) || !std::isfinite(min) || !std::isfinite(max))
        return interval;
    const auto widest = [&](double lo, double hi, double every) {
        const int decimals = style::tickDecimals(every);
        double width = 0;
        for (double k = std::ceil(lo / every - 1e-9); k <= std::floor(hi / every + 1e-9); k += 1)
            width = std::max(width, labels.horizontalAdvance(QString::number(k * every, 'f', decimals)));
        return width;
    };
    double lo = min, hi = max;
    for (int step = 0; step < 8 && pixels * interval / (hi - lo) < 1.3 * widest(lo, hi, interval); ++step) {
        const double magnitude = std::pow(10.0, std::floor(std::log10(interval) + 1e-9));
        const double mantissa = interval / magnitude;
        interval = (mantissa < 1.5 ? 2.0 : mantissa < 3.5 ? 5.0 : 10.0) * magnitude;
        lo = std::min(min, std::floor(min / interval + 1e-9) * interval);
        hi = std::max(max, std::ceil(max / interval - 1e-9) * interval);
        if (style::ticksInside(lo, hi, interval) < 2)
            hi = lo + 2 * interval;
    }
    min = lo;
    max = hi;
    return interval;
}

bool setAxisTicksEvery(QChart* chart, QValueAxis* axis, double min, double max, double interval)
{
    if (!(max > min) || !std::isfinite(min) || !std::isfinite(max) || !(interval > 0))
        return false;
    const QString format = QStringLiteral("%.%1f").arg(style::tickDecimals(interval));
    if (axis->tickType() == QValueAxis::TicksDynamic && axis->tickAnchor() == 0.0 && axis->labelFormat() == format &&
        axis->tickInterval() == interval && axis->min() == min && axis->max() == max)
        return false;
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setTickAnchor(0.0);
    axis->setLabelFormat(format);
    if (interval > axis->tickInterval()) {
        axis->setTickInterval(interval);
        axis->setRange(min, max);
    } else {
        axis->setRange(min, max);
        axis->setTickInterval(interval);
    }
    relayoutAxes(chart);
    return true;
}

void relayoutAxes(QChart* chart)
{
    if (!chart || !chart->layout())
        return;
    chart->layout()->invalidate();
    chart->layout()->activate();
}

int ticksForLength(double pixels, double minSpacing, int maxTicks)
{
    return std::clamp(static_cast<int>(pixels / std::max(1.0, minSpacing)), 2, std::max(2, maxTicks));
}

} // namespace hsui
