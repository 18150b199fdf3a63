// Tick rule of the live value axes (see axisticks.hpp).
#include "plot/axisticks.hpp"

#include "render/figurestyle.hpp"

#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace hsui {

void setAxisTicks(QValueAxis* axis, double min, double max, int ticks)
{
    if (!(max > min) || !std::isfinite(min) || !std::isfinite(max))
        return;
    const double interval = style::tickInterval(min, max, ticks);
    axis->setTickType(QValueAxis::TicksDynamic);
    axis->setTickAnchor(0.0);
    axis->setLabelFormat(QStringLiteral("%.%1f").arg(style::tickDecimals(interval)));
    if (interval > axis->tickInterval()) {
        axis->setTickInterval(interval);
        axis->setRange(min, max);
    } else {
        axis->setRange(min, max);
        axis->setTickInterval(interval);
    }
}

int ticksForLength(double pixels, double minSpacing, int maxTicks)
{
    return std::clamp(static_cast<int>(pixels / std::max(1.0, minSpacing)), 2, std::max(2, maxTicks));
}

} // namespace hsui
