// The options of a slide-ready export (render/slide.hpp, render/animation.hpp), one dialog for both
// File > Export figure... and File > Export animation...: the title, the caption (prefilled with
// the parameters that differ from the preset), the views (servo, v, y, p1, p2, friction, fv, phase), the
// range (the window shown, the last N input cycles, or from t0 to t1 in the units on show), the
// size in pixels or in cm at a DPI, and the format: PNG, SVG or PDF for a figure; a PNG sequence,
// MP4 or GIF, the frame rate and the speed for an animation (MP4 and GIF offered only when ffmpeg
// is installed; otherwise the dialog says so plainly). A bad value is named in the dialog, which
// stays open until it is fixed.
#pragma once

#include "animation.hpp"
#include "slide.hpp"

#include <QDialog>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QRadioButton;

namespace hsui {

class DisplayUnits;

// What the dialog chose (times nondimensional).
struct SlideChoice {
    QString title, caption;
    SlideViews views;
    SlideRange range;
    QSize size{1600, 1000};
    double dpi = 96;
    FigureFormat format = FigureFormat::Png;                  // a figure
    AnimationFormat animation = AnimationFormat::PngSequence; // an animation
    double fps = 30, speed = 1;
};

class SlideDialog : public QDialog {
    Q_OBJECT
public:
    enum class Kind { Figure, Animation };
    SlideDialog(Kind kind, const DisplayUnits& units, QWidget* parent = nullptr);

    // The texts the export starts from (the scenario's name, the parameter caption).
    void setDefaults(const QString& title, const QString& caption);
    // Prefill the range "from t0 to t1" (nondimensional) and select it: the cursor marks' hook.
    void setRange(double t0, double t1);
    // The speed for an animation of `length` time units in 10 s of video, unless the user set one.
    void suggestSpeed(double length);

    SlideChoice choice() const;
    // Empty when the choice is valid, else what is wrong and what is right.
    QString problem() const;

    void accept() override;

    // Remember the choices of an accepted dialog (QSettings, one group per kind: the views, the
    // range kind and cycles, the size and its unit, the DPI, the format, the frame rate and speed)
    // and start the next dialog of the kind from them. Off by default (tests, scripted use); the
    // main window turns it on with its settings. The title, the caption and a from-to range are
    // the run's, not remembered.
    void setRemember(bool on);

private:
    QString settingsGroup() const;
    void restore();
    void store() const;

    void updateEnabled();

    Kind m_kind;
    bool m_remember = false;
    const DisplayUnits& m_units;
    QLineEdit* m_title = nullptr;
    QPlainTextEdit* m_caption = nullptr;
    std::vector<QCheckBox*> m_views;
    QRadioButton* m_window = nullptr;
    QRadioButton* m_cycles = nullptr;
    QRadioButton* m_between = nullptr;
    QDoubleSpinBox* m_cycleCount = nullptr;
    QDoubleSpinBox* m_from = nullptr;
    QDoubleSpinBox* m_to = nullptr;
    QDoubleSpinBox* m_width = nullptr;
    QDoubleSpinBox* m_height = nullptr;
    QComboBox* m_sizeUnit = nullptr;
    QDoubleSpinBox* m_dpi = nullptr;
    QComboBox* m_format = nullptr;
    QDoubleSpinBox* m_fps = nullptr;
    QDoubleSpinBox* m_speed = nullptr;
    QLabel* m_ffmpegNote = nullptr;
    QLabel* m_problem = nullptr;
    bool m_speedTouched = false;
};

} // namespace hsui
