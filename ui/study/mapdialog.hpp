// Study > Regime map: a map of the current scenario over two parameters (docs/model.md 12).
// Choose the two parameters of the table, their ranges (in the units on show) and linear or log
// spacing, the coarse grid, the refinement levels and the colour (the class, or a metric); Run
// computes the map off the GUI thread (MapRunner) and draws it as it fills in, with progress and
// Cancel. Hovering a cell rings its point and says its values and metrics; a click loads that
// point's parameters into the main window as one undo step and runs it (pointChosen()). Export
// writes the picture (PNG, SVG) or the table (CSV, the columns of hydroservo-cli map). The line
// under the form gives the same map as a command.
//
// A scenario whose description carries a `hydroservo-cli map` command (the map presets) fills the
// form with that command's axes and grid; any other scenario gets stiction against the drive
// frequency (a sine) or the feedback gain against stiction (a step).
#pragma once

#include "map_overlay.hpp"
#include "regime_map.hpp"
#include "scenario.hpp"
#include "study/runbar.hpp"

#include <QDialog>

#include <array>
#include <string>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace hsui {

class DisplayUnits;
class MapRunner;
class MapView;
struct MapFigure;

class MapDialog : public QDialog {
    Q_OBJECT
public:
    explicit MapDialog(const DisplayUnits& units, QWidget* parent = nullptr);
    ~MapDialog() override;

    // The scenario the map varies (the current parameters). The form is filled (see the header)
    // the first time and for another scenario; for the same one with other parameters it stays.
    void setBaseScenario(const hs::Scenario& base);
    const hs::Scenario& baseScenario() const { return m_base; }

    // The form, for the tests and the main window. Axis 0 is x, 1 is y; lo and hi are
    // nondimensional (shown in the units on show).
    bool setAxis(int which, const hs::MapAxis& axis);
    void setGrid(int n, int levels);
    bool setColour(const QString& metric); // empty: by class
    // The options of the form, or empty with the reason in error (the CLI's wording).
    std::optional<hs::MapOptions> options(QString& error) const;
    // `hydroservo-cli map ...` for the form.
    QString commandLine() const;

    // Start the map; empty when it started, else the message (also shown).
    QString start();
    void cancel();
    MapRunner& runner() const { return *m_runner; }
    MapView& view() const { return *m_view; }
    QString message() const;
    // Export to a file by its suffix: .png or .svg (the picture at 1200 x 900), .csv (the table);
    // empty on success, else the message (also shown). Nothing is written over a short file.
    QString exportTo(const QString& path);
    // Load a point of the map (its index in runner().points()) as pointChosen() does on a click.
    void choosePoint(int index);

signals:
    // A point's scenario (the base with the two values) and its name for the undo step.
    void pointChosen(const hs::Scenario& scenario, const QString& what);

private:
    struct AxisRow {
        QComboBox* key = nullptr;
        QLineEdit* lo = nullptr;
        QLineEdit* hi = nullptr;
        QLabel* unit = nullptr;
        QCheckBox* log = nullptr;
        double shownFactor = 1; // the factor the fields were written with
    };
    void buildForm();
    void fillAxisFields(AxisRow& row, double lo, double hi);
    void onUnitsChanged();
    void onKeyChanged(int which);
    void onPoints();
    void onFinished();
    void onHover(int index);
    void setRunning(bool running);
    void showMessage(const QString& text, bool error);
    void updateCommand();
    MapFigure figure() const;
    void exportWithDialog(const QString& filter, const QString& suffix);

    const DisplayUnits& m_units;
    hs::Scenario m_base;
    MapRunner* m_runner = nullptr;
    MapView* m_view = nullptr;
    std::array<AxisRow, 2> m_axes;
    QSpinBox* m_n = nullptr;
    QSpinBox* m_levels = nullptr;
    QComboBox* m_colour = nullptr;
    RunBar m_bar; // Run, Cancel, progress, message
    QPushButton* m_export = nullptr;
    QLabel* m_hover = nullptr;
    QLineEdit* m_command = nullptr;
    bool m_messageIsError = false;
    bool m_formFilled = false;
};

} // namespace hsui
