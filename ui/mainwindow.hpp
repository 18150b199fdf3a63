// The main window: composes the panels (plots, parameters, cursor read-out, controls, status) and
// wires their signals to the SimController. It holds no physics, no file formats and no parameter
// names; each of those lives in the panel or module that owns it. Its rooms: the Parameters dock
// (params/parameterdock), the Study menu and windows (study/studywindows), the CSV export's
// progress (io/csvexportprogress), the presets and scenario files (scenarioloader), the place on the
// screen (screenfit), the dock names (docknames).
#pragma once

#include "io/exporter.hpp"
#include "scenario.hpp"
#include "scenarioloader.hpp"
#include "screenfit.hpp"
#include "study/studywindows.hpp"

#include <QMainWindow>
#include <QSize>
#include <QUndoStack>

class QDockWidget;

#include <cmath>
#include <filesystem>
#include <cstddef>
#include <optional>
#include <utility>

namespace hs {
struct Measurement;
struct ScenarioResult;
} // namespace hs

namespace hsui {

class ControlBar;
class CsvExport;
class FamilyOverlay;
class FitDialog;
class MapDialog;
class FrequencyWindow;
class StudyPanel;
class SweepDialog;
class DisplayUnits;
class FrictionViews;
class MeasuredData;
class ParameterDock;
class PhysicalBasePanel;
class LessonUi;
class MarksReadout;
class ParameterPanel;
class PlotPanel;
class ReadoutPanel;
class ReferenceRun;
class ServoView;
class SimController;
class SlideExporter;
class PresentMode;
class StatusView;
class TimeCursor;
class TimelineWidget;

struct MainWindowOptions {
    bool useSettings = true;  // restore and save QSettings
    bool startRunning = true; // the default preset runs at once
    std::size_t historyCapacity = 1'000'000;
};

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(MainWindowOptions options = {}, QWidget* parent = nullptr);
    ~MainWindow() override;

    // The panels, for the tests and the measurements.
    SimController& controller() const { return *m_controller; }
    ParameterPanel& parameterPanel() const;
    PlotPanel& plotPanel() const { return *m_plots; }
    ReadoutPanel& readoutPanel() const { return *m_readout; }
    FrictionViews& frictionViews() const { return *m_friction; }
    // The animated servo: the instant the read-out shows (the newest sample, or the cursor's).
    ServoView& servoView() const { return *m_servo; }
    ReferenceRun& reference() const { return *m_reference; }
    ControlBar& controlBar() const { return *m_controls; }
    DisplayUnits& units() const { return *m_units; }
    QUndoStack& undoStack() { return m_undo; }
    // The study parts: what to look for and the family legend beside the plots, the family in the
    // plots, the sweep dialog and the frequency response window (both made on first use).
    StudyPanel& studyPanel() const { return *m_study; }
    FamilyOverlay& familyOverlay() const { return *m_family; }
    SweepDialog& sweepDialog() { return m_studyWindows->sweepDialog(); }
    FrequencyWindow& frequencyWindow() { return m_studyWindows->frequencyWindow(); }
    FitDialog& fitDialog() { return m_studyWindows->fitDialog(); }
    // Study > Regime map (made on first use).
    MapDialog& mapDialog() { return m_studyWindows->mapDialog(); }
    QAction* clearFamilyAction() const { return m_studyWindows->clearFamilyAction(); }
    // The physical base group of the parameter dock (shown with physical units).
    PhysicalBasePanel& basePanel() const;
    // The imported measurement (File > Import measurement...), or null; measurementChanged() when
    // another is imported or it is cleared. Its values are nondimensional (converted once, on
    // import, through controller().physicalBase()). measuredData(): the import, the overlay, the
    // comparison with the recorded run and the table.
    const hs::Measurement* measurement() const;
    MeasuredData& measuredData() const { return *m_measured; }
    // Import a measurement from a file on the reading thread (what the File menu does after its
    // dialog); a file that cannot be read keeps the previous measurement and shows why.
    void importMeasurementFrom(const QString& path);
    QAction* overlayAction() const { return m_overlay; }
    // The time cursor over the whole history (replay, event steps, marks) and its timeline.
    TimeCursor& timeCursor() const { return *m_timeCursor; }
    TimelineWidget& timeline() const { return *m_timeline; }
    // The instruments between the two marks (stopwatch, values and differences).
    MarksReadout& marksReadout() const { return *m_marks; }
    // The guided lessons: session, panel (the "Lesson" dock tab), menu and report.
    LessonUi& lessons() const { return *m_lessons; }
    // The range between the two marks on the timeline (nondimensional, earlier first), when both
    // are set: what an export can take as "between two cursor marks".
    std::optional<std::pair<double, double>> markedRange() const;
    // The size the window opens at where the screen has room for it.
    static constexpr QSize preferredSize{1500, 900};

    // Load a preset by name from the preset folder and run it; false (and a message) when it
    // cannot be read.
    bool loadPreset(const QString& name);
    // The same for a scenario file (File > Open scenario...), in SI or nondimensional.
    bool openScenarioFile(const QString& path);
    // Export the history as CSV (and its scenario) to `path` on a writing thread, with a progress
    // dialog that can cancel it; what the File menu does after its dialog. Ignored while an export
    // runs. csvExportFinished() reports the outcome (also shown to the user).
    void exportCsvTo(const QString& path);
    CsvExport* runningCsvExport() const { return m_csvExport; }
    // File > Export figure... / Export animation...: slides and animations of the recorded run.
    SlideExporter& slideExporter() const { return *m_slides; }
    PresentMode& presentMode() const { return *m_present; }

signals:
    void csvExportFinished(const hsui::ExportResult& result);
    void measurementChanged();

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void buildLessons(QDockWidget& besideDock);
    void showMarks();
    void buildMenus();
    void buildDocks();
    // A dock of the window by its name (docknames.hpp) around `widget`, not yet placed.
    QDockWidget* makeDock(const QString& title, const QString& name, QWidget* widget);
    void showEvent(QShowEvent* event) override;
    void buildTimeline();
    void showCursor();
    void onFrame();
    void showReadout();
    void showError(const QString& title, const QString& message);
    // An export's outcome: in the status bar, or a failure's message box.
    void showExport(const ExportResult& result, int timeout);
    void exportCsv();
    void exportImage(bool svg, QWidget& what, const QString& name);
    void about();
    void saveSettings();

    MainWindowOptions m_options;
    DisplayUnits* m_units = nullptr;
    SimController* m_controller = nullptr;
    QUndoStack m_undo;
    ParameterDock* m_parameterDock = nullptr;
    PlotPanel* m_plots = nullptr;
    ReadoutPanel* m_readout = nullptr;
    FrictionViews* m_friction = nullptr;
    MeasuredData* m_measured = nullptr;
    ServoView* m_servo = nullptr;
    ReferenceRun* m_reference = nullptr;
    ControlBar* m_controls = nullptr;
    StatusView* m_status = nullptr;
    TimeCursor* m_timeCursor = nullptr;
    TimelineWidget* m_timeline = nullptr;
    MarksReadout* m_marks = nullptr;
    LessonUi* m_lessons = nullptr;
    FamilyOverlay* m_family = nullptr;
    StudyPanel* m_study = nullptr;
    StudyWindows* m_studyWindows = nullptr;
    ScenarioLoader* m_scenarios = nullptr;
    QAction* m_overlay = nullptr;
    CsvExport* m_csvExport = nullptr;
    SlideExporter* m_slides = nullptr;
    ScreenFit m_screenFit{*this, preferredSize};
    PresentMode* m_present = nullptr;
    double m_cursorTime = std::nan("");
};

} // namespace hsui
