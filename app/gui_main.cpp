// hydroservo: the interactive simulator. Starts the Qt application and shows the main window,
// with the default preset (or the last session's parameters) already running.
//
// Options for scripted use (screenshots under Xvfb, long runs for the memory measurement):
//   --preset NAME        start this preset instead of the last session's parameters
//   --speed X            speed in times real time; --max-speed: as fast as the machine goes
//   --physical           show physical units
//   --overlay            P1 and P2 in one plot
//   --window T           time window length (nondimensional)
//   --view NAME          bring a dock to the front: servo (the animated servo), cursor, friction,
//                        study or parameters
//   --view-image FILE    with --view: after --quit-after seconds, save that view alone (PNG, or SVG
//                        when FILE ends in .svg) and quit
//   --screenshot FILE    after --quit-after seconds, save the window as PNG and quit
//   --export-slide FILE  the same, but write the slide of File > Export figure at the time cursor's
//                        instant (PNG, SVG or PDF by the suffix; 1600x1000 of the window on show)
//   --slide-views LIST   with --export-slide: the views (default servo,v,y,friction,fv)
//   --quit-after S       quit after S seconds
//   --seek T             run to time T (nondimensional) at max speed, then pause with the time
//                        cursor there (the views show that instant)
//   --seek-event KIND:N  the same, at the exact time and state of the N-th event of a kind
//                        (stick, breakaway, reversal, stop_hit, stop_release, cavitation_start,
//                        cavitation_end); a screenshot waits for the seek
//   --lesson NAME|FILE   open a guided lesson (a name of `hydroservo-cli lesson --list`, or a file)
//                        and run its first step (or --lesson-step N); a screenshot waits for the run
//   --lesson-step N      with --lesson: the step to show and run (from 1)
//   --lesson-all         with --lesson: run every step in turn from the first (or from --lesson-step),
//                        e.g. for a whole lab report
//   --lesson-predict K   with --lesson: choose answer K (from 1) of the step's question first
//   --lesson-report FILE with --lesson: after the run, export the lesson report (HTML, or PDF for
//                        *.pdf) and quit
//   --present            start in View > Present, the classroom layout (F5)
//   --map                open Study > Regime map with the scenario's map (a map preset's command)
//                        and run it
//   --frequency          open Study > Frequency response with the current parameters and run it
//
// The options and what they do: gui_script.cpp.
#include "gui_script.hpp"
#include "mainwindow.hpp"
#include "memory_budget.hpp"

#include <QApplication>

#include <cstdio>
#include <exception>

namespace {

// The last safety net: an exception from an event handler is reported here instead of crossing
// the Qt event loop (the panels return errors as values; this should never fire).
class Application : public QApplication {
public:
    using QApplication::QApplication;
    bool notify(QObject* receiver, QEvent* event) override
    {
        try {
            return QApplication::notify(receiver, event);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "hydroservo: unexpected error: %s\n", e.what());
        } catch (...) {
            std::fprintf(stderr, "hydroservo: unexpected error\n");
        }
        return false;
    }
};

void describe()
{
    QCoreApplication::setOrganizationName(QStringLiteral("HydroServo"));
    QCoreApplication::setApplicationName(QStringLiteral("hydroservo"));
    QCoreApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
}

} // namespace

int main(int argc, char** argv)
{
    try {
        // The options are parsed before the GUI exists: --help, --version and a bad option answer
        // on a terminal without a display (QApplication would abort first without one).
        describe();
        // The studies' memory cap defaults to half of the memory available now, at start
        // (memory_budget.hpp; HYDROSERVO_MAX_MEMORY overrides it).
        hs::defaultMemoryCap();
        hsui::GuiScript script;
        if (const std::optional<int> refused = script.parse(argc, argv))
            return *refused;

        Application app(argc, argv);
        describe();
        QApplication::setApplicationDisplayName(QStringLiteral("HydroServo"));
        QApplication::setDesktopFileName(QStringLiteral("hydroservo"));
        hsui::MainWindow mainWindow;
        return script.run(app, mainWindow);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hydroservo: %s\n", e.what());
        return 1;
    }
}
