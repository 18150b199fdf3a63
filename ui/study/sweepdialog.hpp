// The parameter sweep dialog: choose a parameter of the table and its values (a list such as
// "0.5, 1, 2", or from / to / count spaced linearly or logarithmically), the duration (by default
// the loaded scenario's own: its duration or its number of input cycles), then Run. The runs are computed in the background (StudyRunner) with a
// progress bar and Cancel; a finished sweep is handed to the main window as a Family to draw.
//
// Every value is read through the parameter table (a number, or a choice name for a choice
// parameter) and checked against its range before anything runs: a refused value gives a message
// that names the key, the value and the range. So is the memory the runs will hold (every
// member's samples, memory_budget.hpp) against the cap (HYDROSERVO_MAX_MEMORY, else half of the
// memory available when the GUI started): beyond it the dialog says so, with the estimate, the cap
// and the ways out, and nothing starts. While the runs go the progress line gives the expected
// time left (cost_estimate.hpp). A cancelled sweep draws nothing: the family on show stays as it
// was, and the dialog says how many runs had finished. The finished family is handed over shared
// (std::shared_ptr<const Family>, built on the study thread): the GUI thread copies no sample.
#pragma once

#include "study/family.hpp"
#include "study/runbar.hpp"

#include <QDialog>

#include <memory>
#include <vector>

class QButtonGroup;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QRadioButton;
class QSpinBox;

namespace hsui {

class StudyRunner;

// The values of the dialog, or why there are none.
struct SweepValues {
    std::vector<double> values;
    QString error;
};

class SweepDialog : public QDialog {
    Q_OBJECT
public:
    static constexpr int maxValues = static_cast<int>(hs::kMaxSweepValues);

    explicit SweepDialog(QWidget* parent = nullptr);

    // The scenario the sweep varies (the current parameters); resets the duration to its own.
    void setBaseScenario(const hs::Scenario& base);
    // The form, for the tests and for the main window.
    bool setParameter(const QString& key);
    void setValuesText(const QString& text);
    void setRange(const QString& from, const QString& to, int count, bool logarithmic);
    void setDuration(double duration);
    double duration() const;
    QString parameter() const;
    SweepValues values() const;

    // Start the sweep; an empty string when it started, otherwise the message (also shown).
    QString start();
    void cancel();
    StudyRunner& runner() const { return *m_runner; }
    QString message() const;

signals:
    void familyReady(std::shared_ptr<const hsui::Family> family);

private:
    void onParameterChanged();
    void onFinished();
    void showMessage(const QString& text, bool error);
    void setRunning(bool running);
    void showProgress();

    hs::Scenario m_base;
    StudyRunner* m_runner = nullptr;
    QComboBox* m_parameter = nullptr;
    QRadioButton* m_listMode = nullptr;
    QRadioButton* m_rangeMode = nullptr;
    QLineEdit* m_list = nullptr;
    QLineEdit* m_from = nullptr;
    QLineEdit* m_to = nullptr;
    QSpinBox* m_count = nullptr;
    QComboBox* m_spacing = nullptr;
    QDoubleSpinBox* m_duration = nullptr;
    QLabel* m_range = nullptr;
    RunBar m_bar; // Run, Cancel, progress, message
    int m_done = 0, m_total = 0;
    QString m_estimate;
};

} // namespace hsui
