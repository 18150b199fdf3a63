// The scripted options of hydroservo (screenshots under Xvfb, the GUI tests, long runs for the
// memory measurement): --preset, --seek-event, --lesson, --present, --frequency, --quit-after,
// --view ... (gui_main.cpp lists them all). Parsed before the GUI exists, so that --help,
// --version and a bad option answer on a terminal without a display; applied to the main window
// once it is built.
#pragma once

#include "timeline/seekoptions.hpp"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>

#include <map>
#include <optional>

class QApplication;

namespace hsui {

class MainWindow;

class GuiScript {
public:
    GuiScript();
    // Reads the command line (--help and --version print and exit here): nothing to go on, or the
    // exit code of a bad option (its message already on stderr).
    std::optional<int> parse(int argc, char** argv);
    // Applies the options to `window`, shows it and runs the event loop: the program's exit code.
    int run(QApplication& app, MainWindow& window);

private:
    double number(const QCommandLineOption& option) const { return m_numbers.at(option.names().constFirst()); }
    std::optional<int> checkUsage();

    QCommandLineParser m_parser;
    const QCommandLineOption m_preset, m_scenarioFile, m_measured, m_speed, m_maxSpeed, m_physical, m_overlay, m_window,
        m_screenshot, m_exportSlide, m_slideViews, m_quitAfter, m_view, m_viewImage, m_seek, m_seekEvent, m_lesson,
        m_lessonStep, m_lessonAll, m_lessonPredict, m_lessonReport, m_present, m_map, m_frequency;
    SeekTimeParse m_seekTime;
    SeekEventParse m_seekTo;
    // A number option's value by its name, once checked.
    std::map<QString, double> m_numbers;
};

} // namespace hsui
