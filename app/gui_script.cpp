// The scripted options of hydroservo (see gui_script.hpp).
#include "gui_script.hpp"

#include "controls/controlbar.hpp"
#include "docknames.hpp"
#include "io/exporter.hpp"
#include "io/slideexport.hpp"
#include "lesson.hpp"
#include "lesson/lessonsession.hpp"
#include "lesson/lessonui.hpp"
#include "mainwindow.hpp"
#include "present/presentmode.hpp"
#include "sim/simcontroller.hpp"
#include "study/frequencywindow.hpp"
#include "study/mapdialog.hpp"
#include "timeline/timecursor.hpp"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <functional>

namespace hsui {

namespace {

// What --export-slide shows without --slide-views.
const QString kDefaultSlideViews = QStringLiteral("servo,v,y,friction,fv");

QString slideViewList()
{
    std::string all;
    for (const std::string& v : slideViewNames)
        all += (all.empty() ? "" : ",") + v;
    return QString::fromStdString(all);
}

// A file written by a scripted save: its message on stderr.
bool report(const ExportResult& r)
{
    std::fprintf(stderr, "%s\n", r.message.toUtf8().constData());
    return r.ok;
}

} // namespace

GuiScript::GuiScript()
    : m_preset(QStringLiteral("preset"), QStringLiteral("Start this preset."), QStringLiteral("NAME")),
      m_scenarioFile(QStringLiteral("scenario"), QStringLiteral("Start this scenario file."), QStringLiteral("FILE")),
      m_measured(QStringLiteral("measured"), QStringLiteral("Import this measurement (CSV)."), QStringLiteral("FILE")),
      m_speed(QStringLiteral("speed"), QStringLiteral("Speed, times real time."), QStringLiteral("X")),
      m_maxSpeed(QStringLiteral("max-speed"), QStringLiteral("Run as fast as possible.")),
      m_physical(QStringLiteral("physical"), QStringLiteral("Physical units.")),
      m_overlay(QStringLiteral("overlay"), QStringLiteral("Overlay P1 and P2.")),
      m_window(QStringLiteral("window"), QStringLiteral("Time window length."), QStringLiteral("T")),
      m_screenshot(QStringLiteral("screenshot"), QStringLiteral("Save the window as PNG, then quit."),
                   QStringLiteral("FILE")),
      m_exportSlide(
          QStringLiteral("export-slide"),
          QStringLiteral("Write the slide at the time cursor's instant (PNG, SVG or PDF by the suffix), then quit."),
          QStringLiteral("FILE")),
      m_slideViews(
          QStringLiteral("slide-views"),
          QStringLiteral("With --export-slide: the views (%1; default %2).").arg(slideViewList(), kDefaultSlideViews),
          QStringLiteral("LIST")),
      m_quitAfter(QStringLiteral("quit-after"), QStringLiteral("Quit after S seconds."), QStringLiteral("S")),
      m_view(QStringLiteral("view"),
             QStringLiteral("Bring a view to the front: %1.").arg(docks::all.join(QStringLiteral(", "))),
             QStringLiteral("NAME")),
      m_viewImage(QStringLiteral("view-image"),
                  QStringLiteral("With --view: save that view alone (PNG, or SVG for *.svg), then quit."),
                  QStringLiteral("FILE")),
      m_seek(QStringLiteral("seek"), QStringLiteral("Run to time T, then pause with the time cursor there."),
             QStringLiteral("T")),
      m_seekEvent(
          QStringLiteral("seek-event"),
          QStringLiteral("Run to the N-th event of a kind (%1), then pause on its exact instant.").arg(eventKindList()),
          QStringLiteral("KIND:N")),
      m_lesson(QStringLiteral("lesson"),
               QStringLiteral("Open a guided lesson (a name or a file) and run its first step."),
               QStringLiteral("NAME|FILE")),
      m_lessonStep(QStringLiteral("lesson-step"), QStringLiteral("With --lesson: the step to show and run (from 1)."),
                   QStringLiteral("N")),
      m_lessonAll(QStringLiteral("lesson-all"),
                  QStringLiteral("With --lesson: run every step in turn (a whole lab report).")),
      m_lessonPredict(QStringLiteral("lesson-predict"),
                      QStringLiteral("With --lesson: choose answer K (from 1) of the step's question first."),
                      QStringLiteral("K")),
      m_lessonReport(
          QStringLiteral("lesson-report"),
          QStringLiteral("With --lesson: after the run, export the lesson report (HTML, or PDF for *.pdf), then quit."),
          QStringLiteral("FILE")),
      m_present(QStringLiteral("present"), QStringLiteral("Start in View > Present, the classroom layout (F5).")),
      m_map(QStringLiteral("map"), QStringLiteral("Open Study > Regime map with the scenario's map and run it.")),
      m_frequency(QStringLiteral("frequency"),
                  QStringLiteral("Open Study > Frequency response with the current parameters and run it."))
{
    m_parser.setApplicationDescription(
        QStringLiteral("Interactive simulator of a hydraulic servo with stick-slip friction"));
    m_parser.addHelpOption();
    m_parser.addVersionOption();
    m_parser.addOptions({m_preset,       m_scenarioFile, m_measured,   m_speed,       m_maxSpeed,   m_physical,
                         m_overlay,      m_window,       m_screenshot, m_quitAfter,   m_view,       m_viewImage,
                         m_seek,         m_seekEvent,    m_lesson,     m_lessonStep,  m_lessonAll,  m_lessonPredict,
                         m_lessonReport, m_map,          m_frequency,  m_exportSlide, m_slideViews, m_present});
}

std::optional<int> GuiScript::parse(int argc, char** argv)
{
    QCoreApplication parsing(argc, argv);
    m_parser.process(parsing);
    // A number option: its value, or a message naming the option, what was given and what is valid.
    struct NumberOption {
        const QCommandLineOption& option;
        double min, max;
    };
    for (const NumberOption& n : {NumberOption{m_speed, ControlBar::minSpeed, ControlBar::maxSpeedFactor},
                                  NumberOption{m_window, 1.0, 1e6}, NumberOption{m_quitAfter, 0.0, 1e6},
                                  NumberOption{m_lessonStep, 1.0, static_cast<double>(hs::kMaxLessonSteps)},
                                  NumberOption{m_lessonPredict, 1.0, 8.0}}) {
        const QString name = n.option.names().constFirst();
        if (!m_parser.isSet(n.option))
            continue;
        bool ok = false;
        const double v = m_parser.value(n.option).toDouble(&ok);
        if (!ok || !std::isfinite(v) || v < n.min || v > n.max) {
            std::fprintf(stderr, "hydroservo: --%s %s: expected a number from %g to %g\n", qPrintable(name),
                         qPrintable(m_parser.value(n.option)), n.min, n.max);
            return 2;
        }
        m_numbers[name] = v;
    }
    return checkUsage();
}

std::optional<int> GuiScript::checkUsage()
{
    const QCommandLineParser& p = m_parser;
    // A usage error: its message on stderr, exit code 2.
    const auto refuse = [](const QString& message) {
        std::fprintf(stderr, "hydroservo: %s\n", qPrintable(message));
        return 2;
    };
    if (p.isSet(m_exportSlide) && !formatOfSuffix(p.value(m_exportSlide)))
        return refuse(QStringLiteral("--export-slide %1: expected a file ending in .png, .svg or .pdf")
                          .arg(p.value(m_exportSlide)));
    if (p.isSet(m_slideViews)) {
        std::string why;
        if (!p.isSet(m_exportSlide))
            return refuse(QStringLiteral("--slide-views needs --export-slide FILE"));
        if (!parseViews(p.value(m_slideViews), why))
            return refuse(
                QStringLiteral("--slide-views %1: %2").arg(p.value(m_slideViews), QString::fromStdString(why)));
    }
    if (p.isSet(m_view) && !docks::all.contains(p.value(m_view)))
        return refuse(
            QStringLiteral("--view %1: expected one of %2").arg(p.value(m_view), docks::all.join(QLatin1Char('|'))));
    if (p.isSet(m_seek) && p.isSet(m_seekEvent))
        return refuse(QStringLiteral("--seek and --seek-event: give one of them"));
    if (p.isSet(m_seek) && !(m_seekTime = parseSeekTime(p.value(m_seek))).time)
        return refuse(m_seekTime.error);
    if (p.isSet(m_seekEvent) && !(m_seekTo = parseSeekEvent(p.value(m_seekEvent))).event)
        return refuse(m_seekTo.error);
    if ((p.isSet(m_lessonStep) || p.isSet(m_lessonAll) || p.isSet(m_lessonPredict) || p.isSet(m_lessonReport)) &&
        !p.isSet(m_lesson))
        return refuse(QStringLiteral(
            "--lesson-step, --lesson-all, --lesson-predict and --lesson-report need --lesson NAME|FILE"));
    if (p.isSet(m_lesson) && (p.isSet(m_seek) || p.isSet(m_seekEvent)))
        return refuse(QStringLiteral("--lesson: the step puts the cursor itself; leave out --seek and --seek-event"));
    if (p.isSet(m_viewImage) && !p.isSet(m_view))
        return refuse(QStringLiteral("--view-image needs --view NAME"));
    return std::nullopt;
}

int GuiScript::run(QApplication& app, MainWindow& mainWindow)
{
    const QCommandLineParser& parser = m_parser;
    if (parser.isSet(m_preset) && !mainWindow.loadPreset(parser.value(m_preset)))
        return 2;
    if (parser.isSet(m_scenarioFile) && !mainWindow.openScenarioFile(parser.value(m_scenarioFile)))
        return 2;
    if (parser.isSet(m_measured))
        mainWindow.importMeasurementFrom(parser.value(m_measured));
    if (parser.isSet(m_speed))
        mainWindow.controlBar().setSpeed(number(m_speed));
    if (parser.isSet(m_maxSpeed))
        mainWindow.controlBar().maxSpeedAction()->setChecked(true);
    if (parser.isSet(m_physical))
        mainWindow.controlBar().physicalUnitsAction()->setChecked(true);
    if (parser.isSet(m_overlay))
        mainWindow.overlayAction()->setChecked(true);
    if (parser.isSet(m_window))
        mainWindow.controlBar().setWindowLength(number(m_window));
    // A seek runs there at max speed (unless a speed was given), then pauses on the instant.
    TimeCursor& cursor = mainWindow.timeCursor();
    if (m_seekTime.time || m_seekTo.event) {
        const bool fast = !parser.isSet(m_speed) && !parser.isSet(m_maxSpeed);
        if (fast)
            mainWindow.controlBar().maxSpeedAction()->setChecked(true);
        QObject::connect(&cursor, &TimeCursor::seekDone, &mainWindow, [&mainWindow, fast] {
            if (fast)
                mainWindow.controlBar().maxSpeedAction()->setChecked(false);
        });
        if (m_seekTime.time)
            cursor.seekWhenReached(*m_seekTime.time);
        else
            cursor.seekEventWhenReached(m_seekTo.event->kind, m_seekTo.event->n);
        mainWindow.controller().setRunning(true);
    }
    // A lesson at a step, run (its checks verified meanwhile); a screenshot waits for the run.
    LessonSession& session = mainWindow.lessons().session();
    if (parser.isSet(m_lesson)) {
        if (const QString error = mainWindow.lessons().open(parser.value(m_lesson)); !error.isEmpty()) {
            std::fprintf(stderr, "hydroservo: --lesson %s: %s\n", qPrintable(parser.value(m_lesson)),
                         qPrintable(error));
            return 2;
        }
        const auto step = static_cast<std::size_t>(parser.isSet(m_lessonStep) ? number(m_lessonStep) : 1.0);
        if (step > session.stepCount()) {
            std::fprintf(stderr, "hydroservo: --lesson-step %zu: the lesson has %zu steps\n", step,
                         session.stepCount());
            return 2;
        }
        session.goTo(step - 1);
        if (parser.isSet(m_lessonPredict)) {
            const int choice = static_cast<int>(number(m_lessonPredict)) - 1;
            const auto& predict = session.step().predict;
            if (!predict || choice >= static_cast<int>(predict->choices.size())) {
                std::fprintf(stderr, "hydroservo: --lesson-predict %d: step %zu has %zu choices\n", choice + 1, step,
                             predict ? predict->choices.size() : std::size_t{0});
                return 2;
            }
            session.setPrediction(choice);
        }
        session.run();
        if (parser.isSet(m_lessonAll))
            // Each step done, the next one runs, to the last.
            QObject::connect(&session, &LessonSession::stateChanged, &session, [&session] {
                if (session.state() == LessonSession::State::Done && session.stepIndex() + 1 < session.stepCount())
                    QTimer::singleShot(0, &session, [&session] {
                        session.next();
                        session.run();
                    });
            });
    }
    mainWindow.show();
    QDockWidget* shownDock = parser.isSet(m_view) ? mainWindow.findChild<QDockWidget*>(parser.value(m_view)) : nullptr;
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

    if (parser.isSet(m_present))
        mainWindow.presentMode().enter();

    if (parser.isSet(m_map)) {
        MapDialog& dialog = mainWindow.mapDialog();
        dialog.setBaseScenario(mainWindow.controller().studyScenario());
        dialog.show();
        if (const QString error = dialog.start(); !error.isEmpty()) {
            std::fprintf(stderr, "hydroservo: --map: %s\n", qPrintable(error));
            return 2;
        }
    }

    if (parser.isSet(m_frequency)) {
        FrequencyWindow& response = mainWindow.frequencyWindow();
        response.setBaseParameters(mainWindow.controller().parameters());
        response.show();
        if (const QString error = response.start(); !error.isEmpty()) {
            std::fprintf(stderr, "hydroservo: --frequency: %s\n", qPrintable(error));
            return 2;
        }
    }

    const bool saves = parser.isSet(m_screenshot) || parser.isSet(m_viewImage) || parser.isSet(m_lessonReport) ||
                       parser.isSet(m_exportSlide);
    const double seconds = parser.isSet(m_quitAfter) ? number(m_quitAfter) : (saves ? 5.0 : 0.0);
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
        const bool stepsLeft = parser.isSet(m_lessonAll) && session.isOpen() &&
                               session.state() != LessonSession::State::Failed &&
                               session.stepIndex() + 1 < session.stepCount();
        if (cursor.seekPending() || session.state() == LessonSession::State::Running || stepsLeft) {
            if (!waited.isValid())
                waited.start();
            // A whole lesson may take longer than one seek: ten minutes.
            if (waited.elapsed() < (parser.isSet(m_lessonAll) ? 10 * seekWaitMs : seekWaitMs)) {
                QTimer::singleShot(200, &app, finish);
                return;
            }
            std::fprintf(stderr, "hydroservo: seek to %s not reached within %g s; nothing saved\n",
                         qPrintable(cursor.pendingText()), seconds + seekWaitMs / 1000.0);
            QCoreApplication::exit(3);
            return;
        }
        if (parser.isSet(m_screenshot))
            report(exportPng(parser.value(m_screenshot), mainWindow, 1.0));
        if (parser.isSet(m_exportSlide)) {
            SlideChoice choice;
            choice.title = mainWindow.slideExporter().defaultTitle();
            choice.caption = mainWindow.slideExporter().defaultCaption();
            std::string why;
            choice.views =
                *parseViews(parser.isSet(m_slideViews) ? parser.value(m_slideViews) : kDefaultSlideViews, why);
            choice.format = *formatOfSuffix(parser.value(m_exportSlide));
            if (!report(mainWindow.slideExporter().writeFigure(choice, parser.value(m_exportSlide)))) {
                QCoreApplication::exit(1);
                return;
            }
        }
        if (parser.isSet(m_lessonReport) && !report(mainWindow.lessons().exportReport(parser.value(m_lessonReport)))) {
            QCoreApplication::exit(1);
            return;
        }
        if (parser.isSet(m_viewImage) && shownDock && shownDock->widget()) {
            const QString file = parser.value(m_viewImage);
            QWidget& shown = *shownDock->widget();
            report(file.endsWith(QStringLiteral(".svg"), Qt::CaseInsensitive) ? exportSvg(file, shown)
                                                                              : exportPng(file, shown));
        }
        mainWindow.close();
    };
    if (seconds > 0)
        QTimer::singleShot(static_cast<int>(seconds * 1000), &app, finish);
    return app.exec();
}

} // namespace hsui
