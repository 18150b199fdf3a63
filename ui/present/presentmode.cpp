// The classroom layout of the main window (see presentmode.hpp).
#include "present/presentmode.hpp"

#include "friction/frictionviews.hpp"
#include "plot/plotpanel.hpp"
#include "servo/servoview.hpp"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QShortcut>
#include <QStatusBar>
#include <QTimer>

namespace hsui {

namespace {
constexpr Qt::Corner corners[4] = {Qt::TopLeftCorner, Qt::TopRightCorner, Qt::BottomLeftCorner, Qt::BottomRightCorner};
}

PresentMode::PresentMode(QMainWindow& window, PlotPanel& plots, FrictionViews& friction, QDockWidget& servoDock,
                         QDockWidget& frictionDock)
    : QObject(&window), m_window(window), m_plots(plots), m_friction(friction), m_servoDock(servoDock),
      m_frictionDock(frictionDock)
{
    m_action = new QAction(tr("&Present (classroom view)"), this);
    m_action->setCheckable(true);
    m_action->setShortcut(QKeySequence(Qt::Key_F5));
    m_action->setToolTip(
        tr("The animated servo large, F_d against \u00b1f_s and one time plot, large fonts (F5; Esc leaves)"));
    connect(m_action, &QAction::toggled, this, [this](bool on) { on ? enter() : leave(); });
    m_escape = new QShortcut(QKeySequence(Qt::Key_Escape), &window);
    m_escape->setEnabled(false);
    connect(m_escape, &QShortcut::activated, this, &PresentMode::leave);

    m_plotMenu = new QMenu(tr("Present &plot"), &window);
    m_plotGroup = new QActionGroup(this);
    const char* names[] = {"velocity v", "displacement y", "pressure p1", "pressure p2"};
    for (int i = 0; i < PlotPanel::plotCount; ++i) {
        QAction* a = m_plotMenu->addAction(tr(names[i]));
        a->setCheckable(true);
        a->setChecked(i == m_plot);
        m_plotGroup->addAction(a);
        connect(a, &QAction::triggered, this, [this, i] { setPlot(i); });
    }
}

void PresentMode::setPlot(int index)
{
    m_plot = std::clamp(index, 0, PlotPanel::plotCount - 1);
    m_plotGroup->actions().at(m_plot)->setChecked(true);
    if (m_active)
        m_plots.setOnlyPlot(m_plot);
}

void PresentMode::enter()
{
    if (m_active)
        return;
    m_active = true;
    m_state = m_window.saveState();
    m_font = m_window.font();
    for (int i = 0; i < 4; ++i)
        m_corners[i] = m_window.corner(corners[i]);
    for (QDockWidget* dock : m_window.findChildren<QDockWidget*>())
        if (dock != &m_servoDock && dock != &m_frictionDock)
            dock->hide();
    // The servo owns the left column over the whole height; F_d over the plot at the right.
    m_window.setCorner(Qt::TopLeftCorner, Qt::LeftDockWidgetArea);
    m_window.setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    m_window.addDockWidget(Qt::LeftDockWidgetArea, &m_servoDock);
    m_window.addDockWidget(Qt::TopDockWidgetArea, &m_frictionDock);
    m_servoDock.show();
    m_frictionDock.show();
    QFont large = m_font;
    large.setPointSizeF(m_font.pointSizeF() * fontScale);
    m_window.setFont(large);
    m_plots.setOnlyPlot(m_plot);
    m_plots.setFontScale(fontScale);
    m_friction.setPresentation(true, fontScale);
    if (auto* servo = m_servoDock.findChild<ServoView*>())
        servo->setTextScale(servoTextScale);
    m_escape->setEnabled(true);
    // The status bar's figures are for the desk, not the room (and at this size they crowd it).
    m_statusShown = m_window.statusBar()->isVisible();
    m_window.statusBar()->hide();
    // Sizes once the docks have their new places.
    QTimer::singleShot(0, this, [this] {
        if (!m_active)
            return;
        m_window.resizeDocks({&m_servoDock}, {m_window.width() / 2}, Qt::Horizontal);
        m_window.resizeDocks({&m_frictionDock}, {m_window.height() * 2 / 5}, Qt::Vertical);
    });
    const QSignalBlocker block(m_action);
    m_action->setChecked(true);
    emit changed(true);
}

void PresentMode::leave()
{
    if (!m_active)
        return;
    m_active = false;
    m_escape->setEnabled(false);
    m_window.setFont(m_font);
    m_plots.setOnlyPlot(-1);
    m_plots.setFontScale(1.0);
    m_friction.setPresentation(false, 1.0);
    if (auto* servo = m_servoDock.findChild<ServoView*>())
        servo->setTextScale(1.0);
    for (int i = 0; i < 4; ++i)
        m_window.setCorner(corners[i], static_cast<Qt::DockWidgetArea>(m_corners[i]));
    m_window.restoreState(m_state);
    m_window.statusBar()->setVisible(m_statusShown);
    const QSignalBlocker block(m_action);
    m_action->setChecked(false);
    emit changed(false);
}

} // namespace hsui
