// The GUI thread's longest block while a sweep's family arrives and while its CSVs are exported
// (docs/performance-studies.md, issue 27 item 6). A timer that fires every millisecond on the GUI
// thread records the longest gap between two of its ticks (wall time) and the GUI thread's own CPU
// time in that gap (CLOCK_THREAD_CPUTIME_ID): what the GUI thread did instead of handling events.
//
//   hs_gui_family_block [--members N] [--duration T] [--out DIR]
//
// Offscreen unless QT_QPA_PLATFORM says otherwise (QT_QPA_PLATFORM=xcb under Xvfb and a window
// manager, with hs_wm_ping_probe --pid beside it: bench/wm_ping_probe.cpp). The phases are printed
// with their CLOCK_MONOTONIC times, the probe's clock, to tell its replies apart.
//
// The main window offscreen at 1280 x 720, a sweep of mass over N values (log-spaced from 0.5
// to 8, the default preset, each run T long) from the sweep dialog; measured from the start of
// the sweep until 2 s after the family is shown; and when the family's curves were on screen
// (the plots paint them from an image made off the GUI thread: frozencurves.hpp). Then the
// family's CSVs into DIR (a temporary folder by default) as Export CSVs writes them
// (StudyPanel::exportCsvInBackground): measured from the click until the files are written. Then
// Whole run on and off (the window of the whole runs, then of their last periods again), each
// measured until 0.5 s after the curves are on screen.
#include "mainwindow.hpp"
#include "plot/familyoverlay.hpp"
#include "plot/plotpanel.hpp"
#include "plot/signalchart.hpp"
#include "study/family.hpp"
#include "study/studypanel.hpp"
#include "study/studyrunner.hpp"
#include "study/sweepdialog.hpp"

#if __has_include("plot/frozencurves.hpp")
#define HS_FROZEN_CURVES 1
#else
#define HS_FROZEN_CURVES 0
#endif

#include <QApplication>
#include <QCheckBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTemporaryDir>
#include <QTimer>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

namespace {

double monotonic()
{
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double threadCpuSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The longest gap between ticks of a 1 ms timer, and the GUI thread's CPU time in it.
class BlockMeter : public QObject {
public:
    BlockMeter()
    {
        m_timer.setTimerType(Qt::PreciseTimer);
        m_timer.setInterval(1);
        connect(&m_timer, &QTimer::timeout, this, [this] { tick(); });
    }
    void start()
    {
        m_longestWall = m_longestCpu = 0;
        m_clock.start();
        m_lastWall = 0;
        m_lastCpu = threadCpuSeconds();
        m_timer.start();
    }
    void stop()
    {
        m_timer.stop();
        tick();
    }
    double longestWall() const { return m_longestWall; }
    double longestCpu() const { return m_longestCpu; }

private:
    void tick()
    {
        const double wall = static_cast<double>(m_clock.nsecsElapsed()) * 1e-9;
        const double cpu = threadCpuSeconds();
        if (wall - m_lastWall > m_longestWall) {
            m_longestWall = wall - m_lastWall;
            m_cpuOfLongest = cpu - m_lastCpu;
        }
        m_longestCpu = std::max(m_longestCpu, cpu - m_lastCpu);
        m_lastWall = wall;
        m_lastCpu = cpu;
    }
    QTimer m_timer;
    QElapsedTimer m_clock;
    double m_lastWall = 0, m_lastCpu = 0;
    double m_longestWall = 0, m_longestCpu = 0, m_cpuOfLongest = 0;
};

void waitFor(int ms)
{
    QEventLoop loop;
    QTimer::singleShot(ms, &loop, &QEventLoop::quit);
    loop.exec();
}

} // namespace

int main(int argc, char** argv)
{
    if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    int members = 32;
    double duration = 5000;
    QString out;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string arg = argv[i];
        if (arg == "--members")
            members = std::atoi(argv[i + 1]);
        else if (arg == "--duration")
            duration = std::atof(argv[i + 1]);
        else if (arg == "--out")
            out = QString::fromLocal8Bit(argv[i + 1]);
    }
    QTemporaryDir temporary;
    if (out.isEmpty())
        out = temporary.path();

    hsui::MainWindowOptions options;
    options.useSettings = false;
    options.startRunning = false;
    hsui::MainWindow w(options);
    w.resize(1280, 720);
    w.show();
    waitFor(300);

    // The sweep.
    hsui::SweepDialog& dialog = w.sweepDialog();
    dialog.setParameter(QStringLiteral("mass"));
    dialog.setRange(QStringLiteral("0.5"), QStringLiteral("8"), members, true);
    dialog.setDuration(duration);
    BlockMeter meter;
    bool shown = false;
    QObject::connect(&w.studyPanel(), &hsui::StudyPanel::familyShown, &app, [&] { shown = true; });
    meter.start();
    QElapsedTimer clock;
    clock.start();
    std::printf("monotonic %.3f: the sweep starts\n", monotonic());
    if (const QString e = dialog.start(); !e.isEmpty()) {
        std::fprintf(stderr, "sweep refused: %s\n", qPrintable(e));
        return 2;
    }
    while (!shown)
        waitFor(10);
    const double computed = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
    std::printf("monotonic %.3f: the family is shown\n", monotonic());
    // Until every plot on show has painted the image of the family's curves for its window (a
    // build from before the frozen curves painted them in the first paint after the family came).
    const auto onScreen = [&] {
#if HS_FROZEN_CURVES
        for (int i = 0; i < hsui::PlotPanel::plotCount; ++i) {
            const hsui::SignalChart* chart = w.plotPanel().chart(i);
            if (chart->isVisible() && (chart->frozenCurveCount() == 0 || !chart->frozenUpToDate()))
                return false;
        }
#endif
        return true;
    };
    while (!onScreen() && clock.nsecsElapsed() < 60'000'000'000LL)
        waitFor(2);
    const double painted = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
    std::printf("monotonic %.3f: the family's curves are on screen\n", monotonic());
    waitFor(2000);
    meter.stop();
    std::printf("sweep of %d members x %g T_c (%d curves): family shown after %.2f s, its curves on screen "
                "%.0f ms later; GUI thread's longest block %.3f s wall, longest CPU between two ticks %.3f s\n",
                members, duration, w.familyOverlay().curveCount(), computed, 1e3 * (painted - computed),
                meter.longestWall(), meter.longestCpu());

    // The CSVs, as Export CSVs writes them: on a thread of the study panel's own.
    meter.start();
    QElapsedTimer exportClock;
    exportClock.start();
    std::printf("monotonic %.3f: Export CSVs\n", monotonic());
    bool written = false;
    hsui::ExportResult result;
    QObject::connect(&w.studyPanel(), &hsui::StudyPanel::exported, &app, [&](const hsui::ExportResult& r) {
        result = r;
        written = true;
    });
    if (!w.studyPanel().exportCsvInBackground(out)) {
        std::fprintf(stderr, "the export did not start\n");
        return 2;
    }
    while (!written)
        waitFor(10);
    const double exported = static_cast<double>(exportClock.nsecsElapsed()) * 1e-9;
    std::printf("monotonic %.3f: the CSVs are written\n", monotonic());
    waitFor(200);
    meter.stop();
    std::printf("export of the CSVs: %s in %.2f s; GUI thread's longest block %.3f s wall, longest CPU between "
                "two ticks %.3f s\n",
                result.ok ? "written" : qPrintable(result.message), exported, meter.longestWall(), meter.longestCpu());

    // Whole run and back: the plots' window becomes the whole 5,000 T_c of the members, then the
    // last periods again (every member decimated anew, its curves painted anew).
    for (const bool whole : {true, false}) {
        meter.start();
        QElapsedTimer toggleClock;
        toggleClock.start();
        std::printf("monotonic %.3f: Whole run %s\n", monotonic(), whole ? "on" : "off");
        w.studyPanel().wholeRunBox()->setChecked(whole);
        waitFor(20);
        while (!onScreen() && toggleClock.nsecsElapsed() < 60'000'000'000LL)
            waitFor(2);
        const double onScreenAfter = static_cast<double>(toggleClock.nsecsElapsed()) * 1e-9;
        waitFor(500);
        meter.stop();
        std::printf("Whole run %s: curves on screen after %.0f ms; GUI thread's longest block %.3f s wall, longest "
                    "CPU between two ticks %.3f s\n",
                    whole ? "on" : "off", 1e3 * onScreenAfter, meter.longestWall(), meter.longestCpu());
    }
    std::printf("monotonic %.3f: done\n", monotonic());
    std::fflush(stdout);
    return result.ok ? 0 : 1;
}
