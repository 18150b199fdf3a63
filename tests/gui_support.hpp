// Checks shared by the GUI tests.
#pragma once

#include "friction/frictionviews.hpp"
#include "mainwindow.hpp"

#include <QColor>
#include <QImage>
#include <QStringList>
#include <QTest>

#include <cmath>

namespace hstest {

// A main window for a test: no saved settings read or written; running from the start or not.
inline hsui::MainWindowOptions testOptions(bool startRunning = true)
{
    hsui::MainWindowOptions o;
    o.useSettings = false;
    o.startRunning = startRunning;
    return o;
}

// The +-f_s lines in the painted driving-force plot lie within 2 px of where the axis maps f_s
// (found in the pixels of the window as painted, in the threshold colour).
inline void checkThresholdRows(const hsui::FrictionViews& views, double fs, const QString& what)
{
    const QImage image = views.drivingImage();
    const QRect area = views.drivingPlotArea();
    QVERIFY2(area.height() > 30, qPrintable(what));
    const auto [lo, hi] = views.drivingValueRange();
    const QColor orange(230, 120, 0);
    const int x = area.left() + area.width() / 2;
    QList<int> rows;
    for (int y = area.top(); y <= area.bottom(); ++y)
        if (image.pixelColor(x, y) == orange)
            rows << y;
    for (double value : {fs, -fs}) {
        const double expected = area.top() + (hi - value) / (hi - lo) * area.height();
        bool found = false;
        for (int y : rows)
            found = found || std::abs(y - expected) <= 2.0;
        QStringList seen;
        for (int y : rows)
            seen << QString::number(y);
        QVERIFY2(found, qPrintable(QStringLiteral("%1: no threshold line within 2 px of row %2 (value %3); orange rows %4")
                                       .arg(what).arg(expected).arg(value).arg(seen.join(QLatin1Char(',')))));
    }
}

} // namespace hstest
