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
//   --quit-after S       quit after S seconds
//   --seek T             run to time T (nondimensional) at max speed, then pause with the time
//                        cursor there (the views show that instant)
//   --seek-event KIND:N  the same, at the exact time and state of the N-th event of a kind
//                        (stick, breakaway, reversal, stop_hit, stop_release, cavitation_start,
//                        cavitation_end); a screenshot waits for the seek
#include "controls/controlbar.hpp"
#include "io/exporter.hpp"
#include "mainwindow.hpp"
#include "plot/plotpanel.hpp"
#include "sim/simcontroller.hpp"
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
        const QCommandLineOption quitAfter(QStringLiteral("quit-after"), QStringLiteral("Quit after S seconds."), QStringLiteral("S"));
        // The docks by object name (mainwindow.cpp).
        const QStringList views{QStringLiteral("servo"), QStringLiteral("cursor"), QStringLiteral("friction"), QStringLiteral("study"),
                                QStringLiteral("parameters"), QStringLiteral("measured")};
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
        parser.addOptions({preset, scenarioFile, measured, speed, maxSpeed, physical, overlay, window, screenshot, quitAfter, view,
                           viewImage, seek, seekEvent});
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
                                          NumberOption{window, 1.0, 1e6}, NumberOption{quitAfter, 0.0, 1e6}}) {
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
        mainWindow.show();
        QDockWidget* shownDock = parser.isSet(view) ? mainWindow.findChild<QDockWidget*>(parser.value(view)) : nullptr;
        if (shownDock) {
            shownDock->show();
            shownDock->raise();
        }

        const bool saves = parser.isSet(screenshot) || parser.isSet(viewImage);
        const double seconds = parser.isSet(quitAfter) ? numbers.at(QStringLiteral("quit-after")) : (saves ? 5.0 : 0.0);
        // A screenshot waits for a pending seek, up to a minute more.
        constexpr int seekWaitMs = 60'000;
        QElapsedTimer waited;
        std::function<void()> finish;
        finish = [&] {
            if (cursor.seekPending()) {
                if (!waited.isValid())
                    waited.start();
                if (waited.elapsed() < seekWaitMs) {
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
