// The Study menu and its windows (see studywindows.hpp).
#include "study/studywindows.hpp"

#include "controls/controlbar.hpp"
#include "io/slideexport.hpp"
#include "measured/measureddata.hpp"
#include "params/parametereditor.hpp"
#include "plot/familyoverlay.hpp"
#include "sim/simcontroller.hpp"
#include "study/fitdialog.hpp"
#include "study/frequencywindow.hpp"
#include "study/mapdialog.hpp"
#include "study/maprunner.hpp"
#include "study/studypanel.hpp"
#include "study/studyrunner.hpp"
#include "study/sweepdialog.hpp"
#include "timeline/timecursor.hpp"

#include <QAction>
#include <QMainWindow>
#include <QMenuBar>

#include <limits>

namespace hsui {

// A sweep or a map dialog brought forward; when it is not running, from the current scenario.
template <class Dialog> void StudyWindows::showIdle(Dialog& dialog)
{
    if (!dialog.runner().busy())
        dialog.setBaseScenario(m_parts.controller.studyScenario());
    dialog.show();
    dialog.raise();
}

StudyWindows::StudyWindows(const StudyParts& parts, QMainWindow& window)
    : QObject(&window), m_parts(parts), m_window(window)
{
    // Sweeps and frequency responses start from the current parameters.
    QMenu* study = window.menuBar()->addMenu(tr("S&tudy"));
    study->addAction(tr("Parameter &sweep..."), this, [this] { showIdle(sweepDialog()); });
    study->addAction(tr("Fit to &measurement..."), this, [this] {
        FitDialog& dialog = fitDialog();
        if (!dialog.running())
            dialog.refresh();
        dialog.show();
        dialog.raise();
    });
    study->addAction(tr("Regime &map..."), this, [this] { showIdle(mapDialog()); });
    study->addAction(tr("&Frequency response..."), this, [this] {
        FrequencyWindow& response = frequencyWindow();
        response.setBaseParameters(m_parts.controller.parameters());
        response.show();
        response.raise();
    });
    m_clearFamily = study->addAction(tr("&Clear family"), &m_parts.panel, &StudyPanel::clearFamily);
    m_clearFamily->setEnabled(false);
    wireFamily();
}

void StudyWindows::wireFamily()
{
    // A family on show: the live run goes back to t = 0 and waits there; the window (its end held
    // at the family's end by the plots) takes the length the family asks for: the CLI figure's
    // last periods, or the whole run. Run draws the current parameters over it.
    SimController& controller = m_parts.controller;
    connect(&m_parts.panel, &StudyPanel::familyShown, this, [this, &controller] {
        m_clearFamily->setEnabled(true);
        // A scripted seek (--seek) waiting meanwhile goes on from t = 0 with the family on show.
        const bool seeking = m_parts.cursor.seekPending();
        controller.setRunning(false);
        controller.reset();
        // The model thread itself stops at the family's end (the frame's check alone let a run at
        // max speed overshoot by a batch).
        if (m_parts.family.duration() > 0)
            controller.setStopTime(m_parts.family.duration());
        if (seeking)
            controller.setRunning(true);
    });
    connect(&m_parts.panel, &StudyPanel::familyWindowWanted, this, [this](double length) {
        if (length > 0)
            m_parts.controls.setWindowLength(length);
        emit frameWanted();
    });
    // Export figure takes the live run's samples in the window it shows.
    m_parts.panel.setLiveSource(
        [&controller](TimeWindow window) { return samplesBetween(controller.history(), window); });
    connect(&m_parts.panel, &StudyPanel::familyCleared, this, [this, &controller] {
        m_clearFamily->setEnabled(false);
        controller.setStopTime(std::numeric_limits<double>::infinity());
        emit frameWanted();
    });
}

bool StudyWindows::applyAndRun(const hs::Parameters& p, const QString& what)
{
    if (!m_parts.editor.applySet(p, what))
        return false;
    m_parts.controls.resetAction()->trigger();
    m_parts.controller.setRunning(true);
    emit message(tr("%1 applied; the run starts again from t = 0.").arg(what), 10000);
    return true;
}

SweepDialog& StudyWindows::sweepDialog()
{
    if (!m_sweep) {
        m_sweep = new SweepDialog(&m_window);
        m_sweep->setBaseScenario(m_parts.controller.studyScenario());
        connect(m_sweep, &SweepDialog::familyReady, &m_parts.panel, &StudyPanel::showFamily);
    }
    return *m_sweep;
}

FitDialog& StudyWindows::fitDialog()
{
    if (!m_fit) {
        // The imported measurement and the current scenario; Apply sets the fitted values (one undo
        // step) and runs again from t = 0, so that the plots compare the fitted run with the record.
        m_fit = new FitDialog(
            [this] { return m_parts.measured.shared(); }, [this] { return m_parts.controller.studyScenario(); },
            [this](const hs::Parameters& p, const QString& what) { return applyAndRun(p, what); }, &m_window);
    }
    return *m_fit;
}

MapDialog& StudyWindows::mapDialog()
{
    if (!m_map) {
        m_map = new MapDialog(m_parts.units, &m_window);
        m_map->setBaseScenario(m_parts.controller.studyScenario());
        // A clicked point: its parameters as one undo step, run again from t = 0.
        connect(m_map, &MapDialog::pointChosen, this,
                [this](const hs::Scenario& scenario, const QString& what) { applyAndRun(scenario.parameters, what); });
    }
    return *m_map;
}

FrequencyWindow& StudyWindows::frequencyWindow()
{
    if (!m_frequency) {
        m_frequency = new FrequencyWindow(&m_window);
        m_frequency->setBaseParameters(m_parts.controller.parameters());
        m_frequency->setUnits(&m_parts.units);
    }
    return *m_frequency;
}

} // namespace hsui
