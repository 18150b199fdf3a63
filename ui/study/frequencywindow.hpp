// The frequency response window: the describing-function view of the nonlinear servo. The input
// frequency is swept from / to / points (log spacing by default); each point runs to steady state
// in the background (StudyRunner, progress and Cancel), and two plots show against w the amplitude
// ratio |X1| / A of the fundamental of the velocity and of the chamber pressures, and its phase in
// degrees (negative = lag), with the linearised model's response as dashed lines. A box gives the
// linear model's eigenvalues, hydraulic natural frequency and damping ratio, and the measured
// resonance peak. The table exports as CSV. What the runs may hold (every point going to its most
// cycles, memory_budget.hpp) is checked against the memory cap before anything starts.
// With physical display units (setUnits) the frequencies are in rad/s (the form's fields too), the
// ratios per mm of spool amplitude ((mm/s)/mm for v, bar/mm for p1, p2) and the operating point in
// bar and mm; the CSV export stays nondimensional, as the CLI writes it.
#pragma once

#include "study.hpp"
#include "study/runbar.hpp"

#include <QWidget>

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace hsui {

class DisplayUnits;
class FrequencyChart;
class StudyRunner;

class FrequencyWindow : public QWidget {
    Q_OBJECT
public:
    explicit FrequencyWindow(QWidget* parent = nullptr);

    // The parameters the sweep starts from (the current ones); the input becomes a sine.
    void setBaseParameters(const hs::Parameters& p);
    const hs::Parameters& baseParameters() const { return m_base; }
    // Frequencies nondimensional (w = w_phys T_c), shown in the display units.
    void setSweep(double from, double to, int points, bool logarithmic);
    // The unit system shown (nullptr: nondimensional); the window follows its changed().
    void setUnits(const DisplayUnits* units);
    // The options of the form, or an error naming the field and the value.
    QString readOptions(hs::FrequencyResponseOptions& out) const;

    // Start the sweep; empty when it started, otherwise the message (also shown).
    QString start();
    void cancel();
    StudyRunner& runner() const { return *m_runner; }
    const hs::FrequencyResponse& result() const { return m_result; }
    FrequencyChart& amplitudeChart() const { return *m_amplitude; }
    FrequencyChart& phaseChart() const { return *m_phase; }
    QString numbersText() const;
    QString message() const;
    // The table as CSV text (one row per frequency), and written to a file atomically (hs::AtomicFile).
    std::string csvText() const;
    QString exportCsv(const QString& path) const;

signals:
    void done();

private:
    void onFinished();
    void showResult();
    void showNumbers();
    void showMessage(const QString& text, bool error);
    void setRunning(bool running);
    void showUnits();
    // Display value = nondimensional value * factor (1 without physical units).
    double frequencyFactor() const;
    double velocityRatioFactor() const;
    double pressureRatioFactor() const;
    QString frequencyAxisTitle(bool logarithmic) const;
    QString ratioAxisTitle() const;
    QString frequencyText(double omega) const;

    const DisplayUnits* m_units = nullptr;
    double m_shownFrequencyFactor = 1.0; // what the form's w fields are in
    hs::Parameters m_base;
    hs::FrequencyResponse m_result;
    bool m_resultLogarithmic = true; // the spacing the result was run with
    bool m_runLogarithmic = true;    // the spacing of the sweep running
    StudyRunner* m_runner = nullptr;
    QLineEdit* m_from = nullptr;
    QLineEdit* m_to = nullptr;
    QSpinBox* m_points = nullptr;
    QCheckBox* m_log = nullptr;
    QLabel* m_frequencyUnit = nullptr;
    RunBar m_bar; // Run, Cancel, progress, message
    QPushButton* m_close = nullptr;
    QPushButton* m_export = nullptr;
    QLabel* m_numbers = nullptr;
    FrequencyChart* m_amplitude = nullptr;
    FrequencyChart* m_phase = nullptr;
};

} // namespace hsui
