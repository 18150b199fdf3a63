// Pixel checks shared by the rendering tests.
#pragma once

#include <QColor>
#include <QImage>
#include <QRect>

#include <cstdlib>

namespace hstest {

// Pixels within a small distance of this colour inside rect (antialiased curves).
inline int countNear(const QImage& image, const QRect& rect, QColor colour, int tolerance = 60)
{
    int n = 0;
    const QRect r = rect & image.rect();
    for (int y = r.top(); y <= r.bottom(); ++y)
        for (int x = r.left(); x <= r.right(); ++x) {
            const QColor c(image.pixel(x, y));
            n += std::abs(c.red() - colour.red()) + std::abs(c.green() - colour.green()) +
                     std::abs(c.blue() - colour.blue()) <
                 tolerance;
        }
    return n;
}

} // namespace hstest
