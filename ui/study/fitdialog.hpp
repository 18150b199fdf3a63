// Study > Fit to measurement...: the parameters that bring the run closest to the imported
// measurement (hs::fitToMeasurement, model/fit.hpp), chosen, bounded and weighted here; the search
// runs on a thread of its own with progress and Cancel; the result shows the fitted values with
// their standard errors, the correlations and the warnings, and the fitted run drawn over the
// measured points per signal with its residuals below (FitPlot, fitplot.hpp: zoom by rubber band
// and wheel, one time window for all), in SI when View > Physical units is on. Profile intervals
// (fit_profile.hpp) run on the same BackgroundJob with progress and Cancel; Export report... writes the
// values, intervals, warnings and plots as HTML or PDF (fitreport.hpp). Apply sets the fitted
// values as one undo step and starts the live run again from t = 0, so that the plots and the
// Measured tab compare it with the record.
#pragma once

#include "fit.hpp"
#include "fit_profile.hpp"
#include "fit_units.hpp"
#include "measurement.hpp"
#include "sim/backgroundjob.hpp"
#include "study/fitplot.hpp"

#include <QDialog>
#include <QWidget>

#include <functional>
#include <memory>
#include <optional>

class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QCheckBox;
class QListWidget;
class QTabWidget;

namespace hsui {

class DisplayUnits;

class FitDialog : public QDialog {
    Q_OBJECT
public:
    // The measurement and the start scenario are asked for when the dialog opens and when Run is
    // pressed; apply sets a parameter set (one undo step) and returns false when it was refused.
    using MeasurementSource = std::function<std::shared_ptr<const hs::Measurement>()>;
    using ScenarioSource = std::function<hs::Scenario()>;
    using Apply = std::function<bool(const hs::Parameters&, const QString& what)>;
    FitDialog(MeasurementSource measurement, ScenarioSource scenario, Apply apply, QWidget* parent = nullptr);
    ~FitDialog() override;

    // Take the measurement and the scenario as they are now (called when the dialog is shown).
    void refresh();
    // The units the dialog shows and reads (the main window's; found among the parent's children
    // when not set): physical units show starts, bounds, values and errors in N, kg, mm, ...
    void setUnits(const DisplayUnits* units);
    const hs::FitUnits& fitUnits() const { return m_fitUnits; }
    // Tick a parameter to fit (tests, and the defaults: coulomb and stiction).
    void setFitted(std::string_view key, bool on);
    // The problem as the dialog describes it, or the message naming what is wrong.
    std::optional<hs::FitProblem> problem(QString& error) const;

    void run();
    void cancel();
    bool running() const { return m_job.running(); }
    const std::optional<hs::FitResult>& result() const { return m_result; }
    bool applyResult();
    // The profile-likelihood intervals of the result (fitdialog_profile.cpp), on the fit's job.
    void runProfiles();
    // After profiles that found a lower cost than the fit (a local minimum): a local fit from
    // that point, within the same bounds (fitAgainButton enabled only then).
    void fitAgainFromProfiles();
    QPushButton* fitAgainButton() const { return m_fitAgain; }
    bool profiling() const { return running() && m_profiling; }
    // The report (HTML or PDF by the suffix; fitreport.hpp): empty on success, else why not.
    QString exportReport(const QString& path);

    QPushButton* profileButton() const { return m_profileButton; }
    QPushButton* reportButton() const { return m_reportButton; }
    QPushButton* resetZoomButton() const { return m_resetZoom; }
    QListWidget* warningList() const { return m_warnings; }
    QTabWidget* resultTabs() const { return m_tabs; }
    FitPlot* residualPlot(hs::Measured signal) const { return m_residualPlots[static_cast<std::size_t>(signal)]; }

    QPushButton* runButton() const { return m_run; }
    QPushButton* applyButton() const { return m_applyButton; }
    QTableWidget* resultTable() const { return m_results; }
    QTableWidget* parameterTable() const { return m_parameters; }
    QLabel* messageLabel() const { return m_message; }
    FitPlot* plot(hs::Measured signal) const { return m_plots[static_cast<std::size_t>(signal)]; }
    QSpinBox* evaluationsBox() const { return m_evaluations; }

signals:
    void finished(bool ok);
    void profilesFinished(bool ok);

private:
    void buildParameterTable();
    void finish(hs::FitResult result);
    void finishProfiles(hs::FitResult result, const hs::ProfileOutcome& outcome, bool cancelPressed);
    void showResult();
    void showPlots();
    void showRunning(int maximum); // the controls of a fit or profiles that starts (up to maximum steps)
    void showProgress(int evaluations, double bestCost);
    void startFit(hs::FitProblem problem);
    void exportReportChosen();

    MeasurementSource m_measurementSource;
    ScenarioSource m_scenarioSource;
    Apply m_apply;
    const DisplayUnits* m_units = nullptr;
    hs::FitUnits m_fitUnits;
    std::shared_ptr<const hs::Measurement> m_measurement;
    hs::Scenario m_start;
    std::vector<hs::Sample> m_startRun;

    QLabel* m_source = nullptr;
    QTableWidget* m_parameters = nullptr;
    std::array<QCheckBox*, hs::measuredCount> m_match{};
    std::array<QLineEdit*, hs::measuredCount> m_weight{};
    QComboBox* m_global = nullptr;
    QComboBox* m_local = nullptr;
    QSpinBox* m_evaluations = nullptr;
    QSpinBox* m_seconds = nullptr;
    QPushButton* m_run = nullptr;
    QPushButton* m_cancel = nullptr;
    QPushButton* m_applyButton = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_status = nullptr;
    QTableWidget* m_results = nullptr;
    QTableWidget* m_correlation = nullptr;
    QLabel* m_message = nullptr;
    std::array<FitPlot*, hs::measuredCount> m_plots{};
    std::array<FitPlot*, hs::measuredCount> m_residualPlots{};
    QPushButton* m_profileButton = nullptr;
    QPushButton* m_reportButton = nullptr;
    QPushButton* m_resetZoom = nullptr;
    QListWidget* m_warnings = nullptr;
    QTabWidget* m_tabs = nullptr;
    std::optional<hs::FitProblem> m_problem; // of the result, for its profiles
    bool m_profiling = false;
    QPushButton* m_fitAgain = nullptr;
    std::vector<double> m_restart; // the profiles' lowest point (ProfileOutcome::lowestValues)

    std::optional<hs::FitResult> m_result;
    // The fit and the profiles; progress every 100 ms at most.
    BackgroundJob m_job{ProgressRate{.interval = std::chrono::milliseconds(100)}};
};

} // namespace hsui
