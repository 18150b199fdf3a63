// The study panel beside the plots: what the loaded scenario is and what to look for in it (the
// preset's description, wrapped, or for a custom sweep a description of the sweep), the values of
// the scenario in the display units, and the family on show: its legend in the plot colours with
// the panel's symbols, the progress of its computation (cancellable), and Clear / Export CSVs /
// Export figure, with "Whole run" beside them. The texts scroll; the buttons stay under them,
// outside the scrolled part, so that a long description never pushes them out of sight.
//
// A scenario that carries a family (the paper's Figs 7, 9, 13, 14) is computed here in the
// background (StudyRunner) as soon as it is shown; a sweep from the sweep dialog arrives finished
// through showFamily(). Either way the curves go to the FamilyOverlay of the plots and
// familyShown() tells the main window, which rewinds the live run to t = 0 and pauses it there;
// familyWindowWanted() then asks for the window of `hydroservo-cli figures` (the last
// figurePeriods periods of a sine input, render/figurewindow.hpp), or the whole run when "Whole
// run" is ticked. Export figure draws what the plots show: that window, the members with their
// lanes, the live run, in the display units (figureOnShow).
//
// The family is held once, shared (std::shared_ptr<const Family>, built on the study thread): the
// overlay draws from its samples without a copy, and Export CSVs writes them on a thread of its
// own (a busy dialog with Cancel; exported() when done), so the GUI thread neither copies nor
// writes a study. A family preset is checked against the memory cap before it is computed
// (memory_budget.hpp), and its progress shows the expected time left (cost_estimate.hpp).
#pragma once

#include "figurerenderer.hpp"
#include "sim/backgroundjob.hpp"
#include "study/family.hpp"

#include <QWidget>

#include <functional>
#include <memory>

class QCheckBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QScrollArea;

namespace hsui {

class DisplayUnits;
class FamilyOverlay;
class StudyRunner;

class StudyPanel : public QWidget {
    Q_OBJECT
public:
    StudyPanel(FamilyOverlay& overlay, const DisplayUnits& units, QWidget* parent = nullptr);
    ~StudyPanel() override;

    // A newly loaded scenario: its name and description; its family, if any, is computed and
    // shown, otherwise the family on show is cleared.
    void showScenario(const hs::Scenario& scenario);
    void showFamily(std::shared_ptr<const hsui::Family> family);
    void clearFamily();
    // Export CSVs into `folder` on a thread of its own (the busy dialog shows after 0.4 s, with
    // Cancel); exported() when done. False when an export is going on or no family is on show.
    bool exportCsvInBackground(const QString& folder);
    bool csvExportBusy() const { return m_csvJob.running(); }
    void cancelCsvExport() { m_csvJob.cancel(); }

    // The live run's samples in a window, for the exported figure (set by the main window).
    using LiveSource = std::function<std::vector<hs::Sample>(TimeWindow)>;
    void setLiveSource(LiveSource source) { m_liveSource = std::move(source); }
    // The figure Export figure writes: the family in the plots' window, the live run's samples in
    // it (kept in `live`, which the figure points into), in the display units.
    Figure figureOnShow(std::vector<hs::Sample>& live) const;
    // The window length the family asks for: the CLI figure's, or the whole run.
    double familyWindowLength() const;

    const Family& family() const;
    std::shared_ptr<const Family> sharedFamily() const { return m_family; }
    const QString& description() const;
    QLabel* descriptionLabel() const { return m_description; }
    QCheckBox* wholeRunBox() const { return m_wholeRun; }
    QWidget* buttonBar() const { return m_buttons; }
    StudyRunner& runner() const { return *m_runner; }
    QString legendText() const;
    QString valuesText() const;
    // The note under the legend (a family being computed, refused, failed runs).
    QString noteText() const;

signals:
    void familyShown(double duration);
    void familyCleared();
    // The plots' window length (nondimensional) the family on show asks for.
    void familyWindowWanted(double length);
    // An export wrote files or failed: a message for the status bar or a dialog.
    void exported(const ExportResult& result);

private:
    void onFamilyComputed();
    void showTexts();
    void showLegend();
    void exportCsvFiles();
    void exportFigure();

    FamilyOverlay& m_overlay;
    const DisplayUnits& m_units;
    StudyRunner* m_runner = nullptr;
    LiveSource m_liveSource;
    hs::Scenario m_scenario; // the scenario loaded last (its texts until a custom sweep)
    std::shared_ptr<const Family> m_family;
    Family m_pending; // a family being computed, or waiting for the runner (no runs)
    bool m_pendingRunning = false;
    QString m_pendingNote; // "Computing the family of M..."
    QString m_descriptionText;
    QScrollArea* m_scroll = nullptr;
    QLabel* m_title = nullptr;
    QLabel* m_description = nullptr;
    QLabel* m_values = nullptr;
    QLabel* m_legend = nullptr;
    QLabel* m_note = nullptr;
    QProgressBar* m_progress = nullptr;
    QPushButton* m_cancel = nullptr;
    QWidget* m_buttons = nullptr;
    QCheckBox* m_wholeRun = nullptr;
    QPushButton* m_clear = nullptr;
    QPushButton* m_exportCsv = nullptr;
    QPushButton* m_exportFigure = nullptr;
    BackgroundJob m_csvJob{ProgressRate{.perMille = true}}; // Export CSVs
};

} // namespace hsui
