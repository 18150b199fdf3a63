// What the time-cursor suites share (tst_timeline, tst_timeline_seek): a sample of a given motion,
// the default preset and its events from a Simulator of the test's own, a controller run to a
// time, and the time cursor alone on a controller.
#pragma once

#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "presets.hpp"
#include "sim/simcontroller.hpp"
#include "simulator.hpp"
#include "timeline/timecursor.hpp"

#include <QTest>

#include <vector>

namespace {

inline hs::Sample sampleAt(double t, hs::Motion motion, bool cav1 = false, bool cav2 = false)
{
    hs::Sample s;
    s.t = t;
    s.motion = motion;
    s.cavitating1 = cav1;
    s.cavitating2 = cav2;
    return s;
}

inline hs::Scenario defaultScenario()
{
    const hs::ScenarioResult r = hs::loadPreset(HS_PRESET_DIR, "default");
    if (!r.error.empty())
        qFatal("default preset: %s", r.error.c_str());
    return r.scenario;
}

// The events of the default preset up to tEnd, from a Simulator of the test's own.
inline std::vector<hs::Event> referenceEvents(double tEnd)
{
    const hs::Scenario scenario = defaultScenario();
    hs::SimulatorOptions options;
    options.outputStep = scenario.outputStep;
    options.recordEvents = true;
    hs::Simulator sim(scenario.parameters, options);
    std::vector<hs::Sample> samples;
    sim.runTo(tEnd, samples);
    return sim.events();
}

// A controller paused, with the default preset run at max speed until `t` is recorded and the
// model thread's last batch in the history.
inline void runUntil(hsui::SimController& c, double t)
{
    c.setMaxSpeed(true);
    c.setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!c.history().empty() && c.history().back().t >= t, 60000);
    c.setRunning(false);
    QTRY_VERIFY(hstest::pausedAndDrained(c));
}

inline void runUntil(hsui::MainWindow& w, double t)
{
    runUntil(w.controller(), t);
}

// The time cursor alone, on a controller with the default preset (as the main window makes it):
// for what the cursor does by itself (seeks, replay), without the views that follow it.
struct StandaloneCursor {
    hsui::SimController controller;
    hsui::TimeCursor cursor{controller};
    StandaloneCursor() { controller.loadScenario(defaultScenario()); }
};

} // namespace
