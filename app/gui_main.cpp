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
#include "controls/controlbar.hpp"
#include "study/frequencywindow.hpp"
#include "io/exporter.hpp"
#include "io/slideexport.hpp"
#include "lesson/lessonsession.hpp"
#include "lesson/lessonui.hpp"
#include "memory_budget.hpp"
#include "mainwindow.hpp"
#include "present/presentmode.hpp"
#include "plot/plotpanel.hpp"
#include "sim/simcontroller.hpp"
#include "study/mapdialog.hpp"
#include "timeline/seekoptions.hpp"
#include "timeline/timecursor.hpp"

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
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

} // namespace

int main(int argc, char** argv)
{
    try {
        // The options are parsed before the GUI exists: --help, --version and a bad option answer
        // on a terminal without a display (QApplication would abort first without one).
        const auto describe = [] {
            QCoreApplication::setOrganizationName(QStringLiteral("HydroServo"));
            QCoreApplication::setApplicationName(QStringLiteral("hydroservo"));
            QCoreApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
        };
        describe();
        // The studies' memory cap defaults to half of the memory available now, at start
        // (memory_budget.hpp; HYDROSERVO_MAX_MEMORY overrides it).
        hs::defaultMemoryCap();
        QCommandLineParser parser;
        parser.setApplicationDescription(QStringLiteral("Interactive simulator of a hydraulic servo with stick-slip friction"));
        parser.addHelpOption();
        parser.addVersionOption();
        const QCommandLineOption preset(QStringLiteral("preset"), QStringLiteral("Start this preset."), QStringLiteral("NAME"));
        const QCommandLineOption scenarioFile(QStringLiteral("scenario"), QStringLiteral("Start this scenario file."),
                                              QStringLiteral("FILE"));
        const QCommandLineOption measured(QStringLiteral("measured"), QStringLiteral("Import this measurement (CSV)."),
                                          QStringLiteral("FILE"));
        const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("Speed, times real time."), QStringLiteral("X"));
        const QCommandLineOption maxSpeed(QStringLiteral("max-speed"), QStringLiteral("Run as fast as possible."));
        const QCommandLineOption physical(QStringLiteral("physical"), QStringLiteral("Physical units."));
        const QCommandLineOption overlay(QStringLiteral("overlay"), QStringLiteral("Overlay P1 and P2."));
        const QCommandLineOption window(QStringLiteral("window"), QStringLiteral("Time window length."), QStringLiteral("T"));
        const QCommandLineOption screenshot(QStringLiteral("screenshot"), QStringLiteral("Save the window as PNG, then quit."),
                                            QStringLiteral("FILE"));
        const QCommandLineOption exportSlide(QStringLiteral("export-slide"),
                                             QStringLiteral("Write the slide at the time cursor's instant (PNG, SVG or PDF by the suffix), then quit."),
                                             QStringLiteral("FILE"));
        const QCommandLineOption slideViews(QStringLiteral("slide-views"),
                                            QStringLiteral("With --export-slide: the views (%1; default servo,v,y,friction,fv).")
                                                .arg(QString::fromStdString([] {
                                                    std::string all;
                                                    for (const std::string& v : hsui::slideViewNames)
                                                        all += (all.empty() ? "" : ",") + v;
                                                    return all;
                                                }())),
                                            QStringLiteral("LIST"));
        const QCommandLineOption quitAfter(QStringLiteral("quit-after"), QStringLiteral("Quit after S seconds."), QStringLiteral("S"));
        // The docks by object name (mainwindow.cpp).
        const QStringList views{QStringLiteral("servo"),    QStringLiteral("cursor"), QStringLiteral("marks"),      QStringLiteral("lesson"),
                                QStringLiteral("friction"), QStringLiteral("study"),  QStringLiteral("parameters"), QStringLiteral("measured")};
        const QCommandLineOption view(QStringLiteral("view"), QStringLiteral("Bring a view to the front: %1.").arg(views.join(QStringLiteral(", "))),
                                      QStringLiteral("NAME"));
        const QCommandLineOption viewImage(QStringLiteral("view-image"),
                                           QStringLiteral("With --view: save that view alone (PNG, or SVG for *.svg), then quit."),
                                           QStringLiteral("FILE"));
        const QCommandLineOption seek(QStringLiteral("seek"), QStringLiteral("Run to time T, then pause with the time cursor there."),
                                      QStringLiteral("T"));
        const QCommandLineOption seekEvent(
            QStringLiteral("seek-event"),
            QStringLiteral("Run to the N-th event of a kind (%1), then pause on its exact instant.").arg(hsui::eventKindList()),
            QStringLiteral("KIND:N"));
        const QCommandLineOption lesson(QStringLiteral("lesson"), QStringLiteral("Open a guided lesson (a name or a file) and run its first step."),
                                        QStringLiteral("NAME|FILE"));
        const QCommandLineOption lessonStep(QStringLiteral("lesson-step"), QStringLiteral("With --lesson: the step to show and run (from 1)."),
                                            QStringLiteral("N"));
        const QCommandLineOption lessonAll(QStringLiteral("lesson-all"),
                                           QStringLiteral("With --lesson: run every step in turn (a whole lab report)."));
        const QCommandLineOption lessonPredict(QStringLiteral("lesson-predict"),
                                               QStringLiteral("With --lesson: choose answer K (from 1) of the step's question first."),
                                               QStringLiteral("K"));
        const QCommandLineOption lessonReport(QStringLiteral("lesson-report"),
                                              QStringLiteral("With --lesson: after the run, export the lesson report (HTML, or PDF for *.pdf), then quit."),
                                              QStringLiteral("FILE"));
        const QCommandLineOption present(QStringLiteral("present"), QStringLiteral("Start in View > Present, the classroom layout (F5)."));
        const QCommandLineOption map(QStringLiteral("map"),
                                     QStringLiteral("Open Study > Regime map with the scenario's map and run it."));
        const QCommandLineOption frequency(QStringLiteral("frequency"),
                                           QStringLiteral("Open Study > Frequency response with the current parameters and run it."));
        parser.addOptions({preset, scenarioFile, measured, speed, maxSpeed, physical, overlay, window, screenshot, quitAfter, view,
                           viewImage, seek, seekEvent, lesson, lessonStep, lessonAll, lessonPredict, lessonReport, map,
                           frequency, exportSlide, slideViews, present});
        hsui::SeekTimeParse seekTime;
        hsui::SeekEventParse seekTo;
        // A number option: its value, or a message naming the option, what was given and what is valid.
        std::map<QString, double> numbers;
        {
            QCoreApplication parsing(argc, argv);
            parser.process(parsing);
            struct NumberOption {
                const QCommandLineOption& option;
                double min, max;
            };
            for (const NumberOption& n : {NumberOption{speed, hsui::ControlBar::minSpeed, hsui::ControlBar::maxSpeedFactor},
                                          NumberOption{window, 1.0, 1e6}, NumberOption{quitAfter, 0.0, 1e6},
                                          NumberOption{lessonStep, 1.0, static_cast<double>(hs::kMaxLessonSteps)},
                                          NumberOption{lessonPredict, 1.0, 8.0}}) {
                const QString name = n.option.names().constFirst();
                if (!parser.isSet(n.option))
                    continue;
                bool ok = false;
                const double v = parser.value(n.option).toDouble(&ok);
                if (!ok || !std::isfinite(v) || v < n.min || v > n.max) {
                    std::fprintf(stderr, "hydroservo: --%s %s: expected a number from %g to %g\n", qPrintable(name),
                                 qPrintable(parser.value(n.option)), n.min, n.max);
                    return 2;
                }
                numbers[name] = v;
            }
            if (parser.isSet(exportSlide) && !hsui::formatOfSuffix(parser.value(exportSlide))) {
                std::fprintf(stderr, "hydroservo: --export-slide %s: expected a file ending in .png, .svg or .pdf\n",
                             qPrintable(parser.value(exportSlide)));
                return 2;
            }
            if (parser.isSet(slideViews)) {
                std::string why;
                if (!parser.isSet(exportSlide)) {
                    std::fprintf(stderr, "hydroservo: --slide-views needs --export-slide FILE\n");
                    return 2;
                }
                if (!hsui::parseViews(parser.value(slideViews), why)) {
                    std::fprintf(stderr, "hydroservo: --slide-views %s: %s\n", qPrintable(parser.value(slideViews)), why.c_str());
                    return 2;
                }
            }
            if (parser.isSet(view) && !views.contains(parser.value(view))) {
                std::fprintf(stderr, "hydroservo: --view %s: expected one of %s\n", qPrintable(parser.value(view)),
                             qPrintable(views.join(QLatin1Char('|'))));
                return 2;
            }
            if (parser.isSet(seek) && parser.isSet(seekEvent)) {
                std::fprintf(stderr, "hydroservo: --seek and --seek-event: give one of them\n");
                return 2;
            }
            if (parser.isSet(seek) && !(seekTime = hsui::parseSeekTime(parser.value(seek))).time) {
                std::fprintf(stderr, "hydroservo: %s\n", qPrintable(seekTime.error));
                return 2;
            }
            if (parser.isSet(seekEvent) && !(seekTo = hsui::parseSeekEvent(parser.value(seekEvent))).event) {
                std::fprintf(stderr, "hydroservo: %s\n", qPrintable(seekTo.error));
                return 2;
            }
            if ((parser.isSet(lessonStep) || parser.isSet(lessonAll) || parser.isSet(lessonPredict) || parser.isSet(lessonReport)) &&
                !parser.isSet(lesson)) {
                std::fprintf(stderr, "hydroservo: --lesson-step, --lesson-all, --lesson-predict and --lesson-report need --lesson NAME|FILE\n");
                return 2;
            }
            if ((parser.isSet(lesson)) && (parser.isSet(seek) || parser.isSet(seekEvent))) {
                std::fprintf(stderr, "hydroservo: --lesson: the step puts the cursor itself; leave out --seek and --seek-event\n");
                return 2;
            }
            if (parser.isSet(viewImage) && !parser.isSet(view)) {
                std::fprintf(stderr, "hydroservo: --view-image needs --view NAME\n");
                return 2;
            }
        }

        Application app(argc, argv);
        describe();
        QApplication::setApplicationDisplayName(QStringLiteral("HydroServo"));
        QApplication::setDesktopFileName(QStringLiteral("hydroservo"));

        hsui::MainWindow mainWindow;
        if (parser.isSet(preset) && !mainWindow.loadPreset(parser.value(preset)))
            return 2;
        if (parser.isSet(scenarioFile) && !mainWindow.openScenarioFile(parser.value(scenarioFile)))
            return 2;
        if (parser.isSet(measured))
            mainWindow.importMeasurementFrom(parser.value(measured));
        if (parser.isSet(speed))
            mainWindow.controlBar().setSpeed(numbers.at(QStringLiteral("speed")));
        if (parser.isSet(maxSpeed))
            mainWindow.controlBar().maxSpeedAction()->setChecked(true);
        if (parser.isSet(physical))
            mainWindow.controlBar().physicalUnitsAction()->setChecked(true);
        if (parser.isSet(overlay))
            mainWindow.overlayAction()->setChecked(true);
        if (parser.isSet(window))
            mainWindow.controlBar().setWindowLength(numbers.at(QStringLiteral("window")));
        // A seek runs there at max speed (unless a speed was given), then pauses on the instant.
        hsui::TimeCursor& cursor = mainWindow.timeCursor();
        if (seekTime.time || seekTo.event) {
            const bool fast = !parser.isSet(speed) && !parser.isSet(maxSpeed);
            if (fast)
                mainWindow.controlBar().maxSpeedAction()->setChecked(true);
            QObject::connect(&cursor, &hsui::TimeCursor::seekDone, &mainWindow, [&mainWindow, fast] {
                if (fast)
                    mainWindow.controlBar().maxSpeedAction()->setChecked(false);
            });
            if (seekTime.time)
                cursor.seekWhenReached(*seekTime.time);
            else
                cursor.seekEventWhenReached(seekTo.event->kind, seekTo.event->n);
            mainWindow.controller().setRunning(true);
        }
        // A lesson at a step, run (its checks verified meanwhile); a screenshot waits for the run.
        hsui::LessonSession& session = mainWindow.lessons().session();
        if (parser.isSet(lesson)) {
            if (const QString error = mainWindow.lessons().open(parser.value(lesson)); !error.isEmpty()) {
                std::fprintf(stderr, "hydroservo: --lesson %s: %s\n", qPrintable(parser.value(lesson)), qPrintable(error));
                return 2;
            }
            const auto step = static_cast<std::size_t>(parser.isSet(lessonStep) ? numbers.at(QStringLiteral("lesson-step")) : 1.0);
            if (step > session.stepCount()) {
                std::fprintf(stderr, "hydroservo: --lesson-step %zu: the lesson has %zu steps\n", step, session.stepCount());
                return 2;
            }
            session.goTo(step - 1);
            if (parser.isSet(lessonPredict)) {
                const int choice = static_cast<int>(numbers.at(QStringLiteral("lesson-predict"))) - 1;
                const auto& predict = session.step().predict;
                if (!predict || choice >= static_cast<int>(predict->choices.size())) {
                    std::fprintf(stderr, "hydroservo: --lesson-predict %d: step %zu has %zu choices\n", choice + 1, step,
                                 predict ? predict->choices.size() : std::size_t{0});
                    return 2;
                }
                session.setPrediction(choice);
            }
            session.run();
            if (parser.isSet(lessonAll))
                // Each step done, the next one runs, to the last.
                QObject::connect(&session, &hsui::LessonSession::stateChanged, &session, [&session] {
                    if (session.state() == hsui::LessonSession::State::Done && session.stepIndex() + 1 < session.stepCount())
                        QTimer::singleShot(0, &session, [&session] {
                            session.next();
                            session.run();
                        });
                });
        }
        mainWindow.show();
        QDockWidget* shownDock = parser.isSet(view) ? mainWindow.findChild<QDockWidget*>(parser.value(view)) : nullptr;
        if (shownDock) {
            // Also after the window's first layout, over a tab brought forward at the start.
            shownDock->show();
            shownDock->raise();
            QTimer::singleShot(0, shownDock, [shownDock] {
                shownDock->lower();
                shownDock->raise();
            });
        } else if (session.isOpen()) {
            mainWindow.lessons().showPanel();
        }

        if (parser.isSet(present))
            mainWindow.presentMode().enter();

        if (parser.isSet(map)) {
            hsui::MapDialog& dialog = mainWindow.mapDialog();
            dialog.setBaseScenario(mainWindow.controller().studyScenario());
            dialog.show();
            if (const QString error = dialog.start(); !error.isEmpty()) {
                std::fprintf(stderr, "hydroservo: --map: %s\n", qPrintable(error));
                return 2;
            }
        }

        if (parser.isSet(frequency)) {
            hsui::FrequencyWindow& response = mainWindow.frequencyWindow();
            response.setBaseParameters(mainWindow.controller().parameters());
            response.show();
            if (const QString error = response.start(); !error.isEmpty()) {
                std::fprintf(stderr, "hydroservo: --frequency: %s\n", qPrintable(error));
                return 2;
            }
        }

        const bool saves = parser.isSet(screenshot) || parser.isSet(viewImage) || parser.isSet(lessonReport) || parser.isSet(exportSlide);
        const double seconds = parser.isSet(quitAfter) ? numbers.at(QStringLiteral("quit-after")) : (saves ? 5.0 : 0.0);
        // A screenshot waits for a pending seek, up to a minute more.
        constexpr int seekWaitMs = 60'000;
        QElapsedTimer waited;
        std::function<void()> finish;
        finish = [&] {
            if (!cursor.seekFailed().isEmpty()) {
                std::fprintf(stderr, "hydroservo: %s; nothing saved\n", qPrintable(cursor.seekFailed()));
                QCoreApplication::exit(3);
                return;
            }
            const bool stepsLeft = parser.isSet(lessonAll) && session.isOpen() &&
                                   session.state() != hsui::LessonSession::State::Failed &&
                                   session.stepIndex() + 1 < session.stepCount();
            if (cursor.seekPending() || session.state() == hsui::LessonSession::State::Running || stepsLeft) {
                if (!waited.isValid())
                    waited.start();
                // A whole lesson may take longer than one seek: ten minutes.
                if (waited.elapsed() < (parser.isSet(lessonAll) ? 10 * seekWaitMs : seekWaitMs)) {
                    QTimer::singleShot(200, &app, finish);
                    return;
                }
                std::fprintf(stderr, "hydroservo: seek to %s not reached within %g s; nothing saved\n",
                             qPrintable(cursor.pendingText()), seconds + seekWaitMs / 1000.0);
                QCoreApplication::exit(3);
                return;
            }
            if (parser.isSet(screenshot)) {
                const hsui::ExportResult r = hsui::exportPng(parser.value(screenshot), mainWindow, 1.0);
                std::fprintf(stderr, "%s\n", r.message.toUtf8().constData());
            }
            if (parser.isSet(exportSlide)) {
                hsui::SlideChoice choice;
                choice.title = mainWindow.slideExporter().defaultTitle();
                choice.caption = mainWindow.slideExporter().defaultCaption();
                std::string why;
                choice.views = *hsui::parseViews(parser.isSet(slideViews) ? parser.value(slideViews) : QStringLiteral("servo,v,y,friction,fv"), why);
                choice.format = *hsui::formatOfSuffix(parser.value(exportSlide));
                const hsui::ExportResult r = mainWindow.slideExporter().writeFigure(choice, parser.value(exportSlide));
                std::fprintf(stderr, "%s\n", r.message.toUtf8().constData());
                if (!r.ok) {
                    QCoreApplication::exit(1);
                    return;
                }
            }
            if (parser.isSet(lessonReport)) {
                const hsui::ExportResult r = mainWindow.lessons().exportReport(parser.value(lessonReport));
                std::fprintf(stderr, "%s\n", r.message.toUtf8().constData());
                if (!r.ok) {
                    QCoreApplication::exit(1);
                    return;
                }
            }
            if (parser.isSet(viewImage) && shownDock && shownDock->widget()) {
                const QString file = parser.value(viewImage);
                QWidget& shown = *shownDock->widget();
                const hsui::ExportResult r = file.endsWith(QStringLiteral(".svg"), Qt::CaseInsensitive)
                                                 ? hsui::exportSvg(file, shown)
                                                 : hsui::exportPng(file, shown);
                std::fprintf(stderr, "%s\n", r.message.toUtf8().constData());
            }
            mainWindow.close();
        };
        if (seconds > 0)
            QTimer::singleShot(static_cast<int>(seconds * 1000), &app, finish);
        return app.exec();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hydroservo: %s\n", e.what());
        return 1;
    }
}
