// hydroservo: the interactive simulator. Starts the Qt application and shows the main window,
// with the default preset (or the last session's parameters) already running.
//
// Options for scripted use (screenshots under Xvfb, long runs for the memory measurement):
//   --preset NAME        start this preset instead of the last session's parameters
//   --speed X            speed in times real time; --max-speed: as fast as the machine goes
//   --physical           show physical units
//   --overlay            P1 and P2 in one plot
//   --window T           time window length (nondimensional)
//   --screenshot FILE    after --quit-after seconds, save the window as PNG and quit
//   --quit-after S       quit after S seconds
#include "controls/controlbar.hpp"
#include "io/exporter.hpp"
#include "mainwindow.hpp"
#include "plot/plotpanel.hpp"

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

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

} // namespace

int main(int argc, char** argv)
{
    try {
        Application app(argc, argv);
        QApplication::setOrganizationName(QStringLiteral("HydroServo"));
        QApplication::setApplicationName(QStringLiteral("hydroservo"));
        QApplication::setApplicationDisplayName(QStringLiteral("HydroServo"));
        QApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
        QApplication::setDesktopFileName(QStringLiteral("hydroservo"));

        QCommandLineParser parser;
        parser.setApplicationDescription(QStringLiteral("Interactive simulator of a hydraulic servo with stick-slip friction"));
        parser.addHelpOption();
        parser.addVersionOption();
        const QCommandLineOption preset(QStringLiteral("preset"), QStringLiteral("Start this preset."), QStringLiteral("NAME"));
        const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("Speed, times real time."), QStringLiteral("X"));
        const QCommandLineOption maxSpeed(QStringLiteral("max-speed"), QStringLiteral("Run as fast as possible."));
        const QCommandLineOption physical(QStringLiteral("physical"), QStringLiteral("Physical units."));
        const QCommandLineOption overlay(QStringLiteral("overlay"), QStringLiteral("Overlay P1 and P2."));
        const QCommandLineOption window(QStringLiteral("window"), QStringLiteral("Time window length."), QStringLiteral("T"));
        const QCommandLineOption screenshot(QStringLiteral("screenshot"), QStringLiteral("Save the window as PNG, then quit."),
                                            QStringLiteral("FILE"));
        const QCommandLineOption quitAfter(QStringLiteral("quit-after"), QStringLiteral("Quit after S seconds."), QStringLiteral("S"));
        parser.addOptions({preset, speed, maxSpeed, physical, overlay, window, screenshot, quitAfter});
        parser.process(app);

        hsui::MainWindow mainWindow;
        if (parser.isSet(preset) && !mainWindow.loadPreset(parser.value(preset)))
            return 2;
        if (parser.isSet(speed))
            mainWindow.controlBar().setSpeed(parser.value(speed).toDouble());
        if (parser.isSet(maxSpeed))
            mainWindow.controlBar().maxSpeedAction()->setChecked(true);
        if (parser.isSet(physical))
            mainWindow.controlBar().physicalUnitsAction()->setChecked(true);
        if (parser.isSet(overlay))
            mainWindow.plotPanel().setOverlayPressures(true);
        if (parser.isSet(window))
            mainWindow.controlBar().setWindowLength(parser.value(window).toDouble());
        mainWindow.show();

        const double seconds = parser.isSet(quitAfter) ? parser.value(quitAfter).toDouble() : (parser.isSet(screenshot) ? 5.0 : 0.0);
        if (seconds > 0) {
            QTimer::singleShot(static_cast<int>(seconds * 1000), &app, [&] {
                if (parser.isSet(screenshot)) {
                    const hsui::ExportResult r = hsui::exportPng(parser.value(screenshot), mainWindow);
                    std::fprintf(stderr, "%s\n", r.message.toUtf8().constData());
                }
                mainWindow.close();
            });
        }
        return app.exec();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hydroservo: %s\n", e.what());
        return 1;
    }
}
