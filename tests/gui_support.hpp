// Checks shared by the GUI tests.
#pragma once

#include "friction/frictionviews.hpp"
#include "mainwindow.hpp"
#include "presets.hpp"
#include "sim/simcontroller.hpp"

#include <QColor>
#include <QImage>
#include <QStringList>
#include <QTest>
#include <QTimer>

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

// The default preset, the scenario a main window opens at the start: a panel tested without the
// window gets it through its own SimController.
inline hs::Scenario defaultPreset()
{
    const hs::ScenarioResult r = hs::loadPreset(HS_PRESET_DIR, "default");
    if (!r.error.empty())
        qFatal("default preset: %s", r.error.c_str());
    return r.scenario;
}

// The model thread has stopped (after setRunning(false)) and everything it made is in the
// history: the state to wait for (QTRY_VERIFY) before reading the last sample of a paused run.
inline bool pausedAndDrained(const hsui::SimController& c)
{
    return !c.modelStatus().running && !c.history().empty() && c.history().back().t == c.modelStatus().time;
}

// Spin the event loop until a timer of `intervalMs` has fired `ticks` times (false if that takes
// longer than timeoutMs). For a check that nothing happens while a timer of the program would
// fire: on a loaded machine a fixed wall time may hold only one or two turns of the event loop,
// while this counts the turns that timer would have had.
inline bool waitTimerTicks(int intervalMs, int ticks, int timeoutMs = 60000)
{
    QTimer timer;
    int fired = 0;
    QObject::connect(&timer, &QTimer::timeout, [&fired] { ++fired; });
    timer.start(intervalMs);
    return QTest::qWaitFor([&fired, ticks] { return fired >= ticks; }, timeoutMs);
}

// What is wrong with the +-f_s lines in the painted driving-force plot, or an empty string when
// both lie within 2 px of where the axis maps +-f_s (found in the pixels of the window as painted,
// in the threshold colour). A QTRY_VERIFY2 can wait for it to be empty.
inline QString thresholdRowsProblem(const hsui::FrictionViews& views, double fs, const QString& what)
{
    const QImage image = views.drivingImage();
    const QRect area = views.drivingPlotArea();
    if (area.height() <= 30)
        return QStringLiteral("%1: the driving-force plot area is %2 px high").arg(what).arg(area.height());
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
        if (!found)
            return QStringLiteral("%1: no threshold line within 2 px of row %2 (value %3); orange rows %4")
                .arg(what)
                .arg(expected)
                .arg(value)
                .arg(seen.join(QLatin1Char(',')));
    }
    return {};
}

// The same as a check.
inline void checkThresholdRows(const hsui::FrictionViews& views, double fs, const QString& what)
{
    const QString problem = thresholdRowsProblem(views, fs, what);
    QVERIFY2(problem.isEmpty(), qPrintable(problem));
}

} // namespace hstest
