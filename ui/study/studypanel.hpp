// The study panel beside the plots: what the loaded scenario is and what to look for in it (the
// preset's description, wrapped), and the family on show: its legend in the plot colours, the
// progress of its computation (cancellable), and Clear / Export CSVs / Export figure.
//
// A scenario that carries a family (the paper's Figs 7, 9, 13, 14) is computed here in the
// background (StudyRunner) as soon as it is shown; a sweep from the sweep dialog arrives finished
// through showFamily(). Either way the curves go to the FamilyOverlay of the plots and
// familyShown() tells the main window, which rewinds the live run to t = 0 and pauses it there,
// so that the time axis holds still over the family and Run draws the current parameters over it.
#pragma once

#include "study/family.hpp"

#include <QWidget>

class QLabel;
class QProgressBar;
class QPushButton;

namespace hsui {

class FamilyOverlay;
class StudyRunner;

class StudyPanel : public QWidget {
    Q_OBJECT
public:
    StudyPanel(FamilyOverlay& overlay, QWidget* parent = nullptr);

    // A newly loaded scenario: its name and description; its family, if any, is computed and
    // shown, otherwise the family on show is cleared.
    void showScenario(const hs::Scenario& scenario);
    void showFamily(Family family);
    void clearFamily();

    const Family& family() const { return m_family; }
    const QString& description() const;
    QLabel* descriptionLabel() const { return m_description; }
    StudyRunner& runner() const { return *m_runner; }
    QString legendText() const;

signals:
    void familyShown(double duration);
    void familyCleared();
    // An export wrote files or failed: a message for the status bar or a dialog.
    void exported(const ExportResult& result);

private:
    void onFamilyComputed();
    void showLegend();
    void exportCsvFiles();
    void exportFigure();

    FamilyOverlay& m_overlay;
    StudyRunner* m_runner = nullptr;
    Family m_family;
    Family m_pending;           // a family being computed, or waiting for the runner
    bool m_pendingRunning = false;
    QString m_descriptionText;
    QLabel* m_title = nullptr;
    QLabel* m_description = nullptr;
    QLabel* m_legend = nullptr;
    QLabel* m_note = nullptr;
    QProgressBar* m_progress = nullptr;
    QPushButton* m_cancel = nullptr;
    QPushButton* m_clear = nullptr;
    QPushButton* m_exportCsv = nullptr;
    QPushButton* m_exportFigure = nullptr;
};

} // namespace hsui
