// The parameter panel, generated from hs::parameterTable(): one group box per spec.group, and for
// each parameter its symbol, a slider (logarithmic where spec.scale says so), a spin box for the
// exact value and its unit, with a tooltip giving the description and the range. Choice
// parameters (the input kind) get a combo box. Nothing here names a parameter.
//
// Values are shown in the DisplayUnits' system; edits are reported nondimensional, with a drag id
// that stays the same for all the moves of one slider drag (one undo step). A typed value is
// checked at its field before it is sent (the table's range in the shown units, hs::validate's
// rules); a refused one stays in the field, marked, with the message (see ValueSpinBox).
#pragma once

#include "parameters.hpp"

#include <QWidget>

#include <cstdint>
#include <vector>

class QComboBox;
class QGridLayout;
class QLabel;
class QSlider;

namespace hsui {

class DisplayUnits;
class ValueSpinBox;

class ParameterPanel : public QWidget {
    Q_OBJECT
public:
    static constexpr int sliderSteps = 1000;

    explicit ParameterPanel(const DisplayUnits& units, QWidget* parent = nullptr);

    // Show a parameter set (no edit signals are emitted).
    void setValues(const hs::Parameters& p);
    // Slider access for tests and for the latency measurement: index into parameterTable().
    QSlider* slider(int specIndex) const;
    ValueSpinBox* spinBox(int specIndex) const;
    QLabel* unitLabel(int specIndex) const;

    // Slider position <-> nondimensional value, linear or logarithmic as the table says.
    static double sliderToValue(const hs::ParamSpec& spec, int position);
    static int valueToSlider(const hs::ParamSpec& spec, double value);

    // The message at a parameter's field: refused (marked red) or a note (balloon only); both
    // also go out through refused() / announced() for the status bar.
    void showProblem(int specIndex, const QString& message);
    void announce(int specIndex, const QString& message);

signals:
    // specIndex into hs::parameterTable(), the new nondimensional value, the drag id: a slider
    // move or choice (edited) or a typed value (typed).
    void edited(int specIndex, double value, std::uint64_t dragId);
    void typed(int specIndex, double value, std::uint64_t editId);
    void refused(const QString& message);
    void announced(const QString& message);

private:
    struct Row {
        QLabel* symbol = nullptr;
        QSlider* slider = nullptr;
        ValueSpinBox* spin = nullptr;
        QLabel* unit = nullptr;
        QComboBox* choice = nullptr;
        bool dragging = false;
    };
    void buildRow(int index, const hs::ParamSpec& spec, QGridLayout* grid, int gridRow);
    void refreshUnits();
    void showValue(int index, double value);
    QString problemWith(int index, const QString& text) const;

    const DisplayUnits& m_units;
    std::vector<Row> m_rows;
    hs::Parameters m_shown;
    std::uint64_t m_nextDragId = 1;
    std::uint64_t m_currentDragId = 0;
};

} // namespace hsui
