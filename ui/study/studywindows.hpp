// The Study menu of the main window and the windows it opens (parameter sweep, fit to a
// measurement, regime map, frequency response; each made on first use), with the family they
// draw over the live run: a family on show resets the run and stops it at the family's end.
#pragma once

#include <QObject>
#include <QString>

class QAction;
class QMainWindow;

namespace hs {
struct Parameters;
}

namespace hsui {

class ControlBar;
class DisplayUnits;
class FamilyOverlay;
class FitDialog;
class FrequencyWindow;
class MapDialog;
class MeasuredData;
class ParameterEditor;
class SimController;
class StudyPanel;
class SweepDialog;
class TimeCursor;

// What the study windows start from and act on.
struct StudyParts {
    SimController& controller;
    DisplayUnits& units;
    StudyPanel& panel;
    FamilyOverlay& family;
    ControlBar& controls;
    TimeCursor& cursor;
    MeasuredData& measured;
    ParameterEditor& editor;
};

class StudyWindows : public QObject {
    Q_OBJECT
public:
    // Adds the Study menu to the window's menu bar; the windows are the window's children.
    StudyWindows(const StudyParts& parts, QMainWindow& window);

    SweepDialog& sweepDialog();
    FitDialog& fitDialog();
    MapDialog& mapDialog();
    FrequencyWindow& frequencyWindow();
    QAction* clearFamilyAction() const { return m_clearFamily; }

signals:
    void message(const QString& text, int timeout);
    // The views are to be drawn again (MainWindow::onFrame).
    void frameWanted();

private:
    void wireFamily();
    template <class Dialog> void showIdle(Dialog& dialog);
    // A fitted or chosen parameter set as one undo step, run again from t = 0.
    bool applyAndRun(const hs::Parameters& p, const QString& what);

    StudyParts m_parts;
    QMainWindow& m_window;
    SweepDialog* m_sweep = nullptr;
    FrequencyWindow* m_frequency = nullptr;
    FitDialog* m_fit = nullptr;
    MapDialog* m_map = nullptr;
    QAction* m_clearFamily = nullptr;
};

} // namespace hsui
