// Run controls toolbar (see controlbar.hpp).
#include "controls/controlbar.hpp"

#include "units/displayunits.hpp"
#include "params/valuespinbox.hpp"
#include "parameters.hpp"

#include <QAction>
#include <QLabel>
#include <QLocale>
#include <QSignalBlocker>
#include <QSlider>
#include <QStyle>

#include <cmath>

namespace hsui {

namespace {
constexpr int speedSteps = 600; // log slider: 100 steps per decade
}

ControlBar::ControlBar(DisplayUnits& units, QWidget* parent) : QToolBar(tr("Controls"), parent), m_units(units)
{
    setObjectName(QStringLiteral("controls"));
    m_run = addAction(style()->standardIcon(QStyle::SP_MediaPlay), tr("Run"));
    m_run->setCheckable(true);
    m_run->setShortcut(QKeySequence(Qt::Key_Space));
    m_run->setToolTip(tr("Run or pause the simulation (Space)"));
    m_step = addAction(style()->standardIcon(QStyle::SP_MediaSkipForward), tr("Step"));
    m_step->setShortcut(QKeySequence(Qt::Key_Period));
    m_step->setToolTip(tr("Pause and advance by one output step (.)"));
    m_reset = addAction(style()->standardIcon(QStyle::SP_MediaSkipBackward), tr("Reset"));
    m_reset->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    m_reset->setToolTip(tr("Restart from t = 0 with the current parameters (Ctrl+R)"));
    addSeparator();

    // Speed: a logarithmic slider over six decades of real time, and "max".
    addWidget(new QLabel(tr(" Speed "), this));
    m_speed = new QSlider(Qt::Horizontal, this);
    m_speed->setRange(0, speedSteps);
    m_speed->setFixedWidth(160);
    m_speed->setToolTip(tr("Simulated time per wall time: 0.001x (slow motion) to 1000x real time"));
    addWidget(m_speed);
    m_speedLabel = new QLabel(this);
    m_speedLabel->setMinimumWidth(70);
    addWidget(m_speedLabel);
    m_max = addAction(tr("Max"));
    m_max->setCheckable(true);
    m_max->setToolTip(tr("Run as fast as the machine goes"));
    connect(m_max, &QAction::toggled, this, [this](bool on) { m_speed->setEnabled(!on); });
    connect(m_speed, &QSlider::valueChanged, this, [this] {
        showSpeed();
        emit speedChanged(speed());
    });
    addSeparator();

    // Window length, shown in the current time unit.
    addWidget(new QLabel(tr(" Window "), this));
    m_windowBox = new ValueSpinBox(this);
    m_windowBox->setToolTip(tr("Length of the scrolling time window"));
    m_windowBox->setMinimumWidth(110);
    addWidget(m_windowBox);
    m_windowUnit = new QLabel(this);
    addWidget(m_windowUnit);
    m_windowBox->setCheck([this](const QString& text) {
        bool ok = false;
        const double shown = QLocale::c().toDouble(text, &ok);
        const double f = m_units.timeFactor();
        if (ok && shown >= minWindowLength * f && shown <= maxWindowLength * f)
            return QString();
        const QString range = QString::fromStdString(
            hs::rangeText(minWindowLength * f, maxWindowLength * f, m_units.timeUnit().toStdString()));
        return tr("Window = %1 not changed: the window length must be in %2, got %1").arg(text, range);
    });
    connect(m_windowBox, &ValueSpinBox::refused, this, &ControlBar::refused);
    connect(m_windowBox, &QDoubleSpinBox::valueChanged, this, [this](double display) {
        m_window = display / m_units.timeFactor();
        emit windowLengthChanged(m_window);
    });
    addSeparator();

    m_physical = addAction(tr("Physical units"));
    m_physical->setCheckable(true);
    m_physical->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_U));
    m_physical->setToolTip(tr("Show parameters and plots in physical units (Ctrl+U)"));
    connect(m_physical, &QAction::toggled, &m_units, &DisplayUnits::setPhysical);
    connect(&m_units, &DisplayUnits::changed, this, &ControlBar::showWindow);

    setSpeed(0.02);
    showWindow();
}

double ControlBar::speed() const
{
    return minSpeed * std::pow(maxSpeedFactor / minSpeed, m_speed->value() / static_cast<double>(speedSteps));
}

void ControlBar::setSpeed(double realTimeFactor)
{
    const double x = std::log(realTimeFactor / minSpeed) / std::log(maxSpeedFactor / minSpeed);
    m_speed->setValue(static_cast<int>(std::lround(std::clamp(x, 0.0, 1.0) * speedSteps)));
    showSpeed();
}

void ControlBar::showSpeed()
{
    m_speedLabel->setText(formatSpeed(speed()));
}

void ControlBar::setWindowLength(double length)
{
    m_window = length;
    showWindow();
    emit windowLengthChanged(m_window);
}

void ControlBar::showWindow()
{
    const double f = m_units.timeFactor();
    const QSignalBlocker block(m_windowBox);
    m_windowBox->setRange(minWindowLength * f, maxWindowLength * f);
    m_windowBox->setValue(m_window * f);
    m_windowUnit->setText(QLatin1Char(' ') + m_units.timeUnit() + QLatin1Char(' '));
}

void ControlBar::setRunning(bool running)
{
    const QSignalBlocker block(m_run);
    m_run->setChecked(running);
    m_run->setText(running ? tr("Pause") : tr("Run"));
    m_run->setIcon(style()->standardIcon(running ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
}

} // namespace hsui
