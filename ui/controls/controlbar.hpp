// The run controls: run/pause (Space), single step, reset, the speed (from 0.001 times real time,
// slow enough to follow one stick phase, up to 1000 times, or as fast as the machine goes), the
// length of the scrolling time window, and the unit switch. Speeds are in physical real time:
// 1x means one simulated second (t T_c) per wall second. A typed window length outside its range
// is refused at the field (ValueSpinBox), and Enter returns the focus to the plots.
#pragma once

#include <QToolBar>

class QAction;
class QLabel;
class QSlider;

namespace hsui {

class DisplayUnits;
class ValueSpinBox;

class ControlBar : public QToolBar {
    Q_OBJECT
public:
    static constexpr double minSpeed = 1e-3;
    static constexpr double maxSpeedFactor = 1e3;
    // The time window, nondimensional: what a preset without a family shows, and the range.
    static constexpr double defaultWindowLength = 100.0;
    static constexpr double minWindowLength = 1.0;
    static constexpr double maxWindowLength = 1e6;

    explicit ControlBar(DisplayUnits& units, QWidget* parent = nullptr);

    QAction* runAction() const { return m_run; }
    QAction* stepAction() const { return m_step; }
    QAction* resetAction() const { return m_reset; }
    QAction* maxSpeedAction() const { return m_max; }
    QAction* physicalUnitsAction() const { return m_physical; }

    double speed() const;
    void setSpeed(double realTimeFactor);
    double windowLength() const { return m_window; } // nondimensional
    void setWindowLength(double length);
    void setRunning(bool running);

signals:
    void speedChanged(double realTimeFactor);
    void windowLengthChanged(double length);
    // A typed window length was refused (the message names the range).
    void refused(const QString& message);

private:
    void showSpeed();
    void showWindow();

    DisplayUnits& m_units;
    QAction* m_run = nullptr;
    QAction* m_step = nullptr;
    QAction* m_reset = nullptr;
    QAction* m_max = nullptr;
    QAction* m_physical = nullptr;
    QSlider* m_speed = nullptr;
    QLabel* m_speedLabel = nullptr;
    ValueSpinBox* m_windowBox = nullptr;
    QLabel* m_windowUnit = nullptr;
    double m_window = defaultWindowLength;
};

} // namespace hsui
