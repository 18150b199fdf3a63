// Tick rule of the live value axes (see axisticks.hpp).
#include "plot/axisticks.hpp"

#include "render/figurestyle.hpp"

#include <QChart>
#include <QGraphicsLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace hsui {

bool setAxisTicks(QChart* chart, QValueAxis* axis, double min, double max, int ticks)
{
    if (!(max > min) || !std::isfinite(min) || !std::isfinite(max))
        return false;
    const double interval = style::tickInterval(min, max, ticks);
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
