// View > Present (F5): the main window laid out for a projector, and back (Esc or F5 again).
//   - the animated servo large at the left (half the width), the driving force F_d against +-f_s
//     above one chosen time plot at the right (View > Present plot: v, y, p1 or p2), the timeline
//     under the plot, the control bar (run, step, events) on top; every other dock hidden;
//   - the status bar hidden; the window's fonts, and the plots' tick labels and titles, at fontScale times their size,
//     so that they read from the back of a room at 1280x720.
// Leaving restores the docks, their places and sizes (QMainWindow::saveState), the corners and the
// fonts exactly as they were.
#pragma once

#include <QByteArray>
#include <QFont>
#include <QObject>

class QAction;
class QActionGroup;
class QDockWidget;
class QMainWindow;
class QMenu;
class QShortcut;

namespace hsui {

class FrictionViews;
class PlotPanel;

class PresentMode : public QObject {
    Q_OBJECT
public:
    static constexpr double fontScale = 1.6;
    // The servo's labels: its canvas is drawn about twice as large as in its tab (half the window
    // instead of a side column), and 1.25 times larger text on top of that is what its fixed layout
    // holds without labels running into each other (1.6 overlaps p1 and p2 at 1280x720).
    static constexpr double servoTextScale = 1.25;

    PresentMode(QMainWindow& window, PlotPanel& plots, FrictionViews& friction, QDockWidget& servoDock,
                QDockWidget& frictionDock);

    QAction* action() const { return m_action; } // checkable, F5
    // The plot shown beside the servo: an index of the plotted keys (v, y, p1, p2).
    QMenu* plotMenu() const { return m_plotMenu; }
    void setPlot(int index);
    int plot() const { return m_plot; }

    bool active() const { return m_active; }
    void enter();
    void leave();

signals:
    void changed(bool active);

private:
    QMainWindow& m_window;
    PlotPanel& m_plots;
    FrictionViews& m_friction;
    QDockWidget& m_servoDock;
    QDockWidget& m_frictionDock;
    QAction* m_action = nullptr;
    QMenu* m_plotMenu = nullptr;
    QActionGroup* m_plotGroup = nullptr;
    QShortcut* m_escape = nullptr;
    bool m_active = false;
    int m_plot = 0;
    // What enter() changed, for leave().
    QByteArray m_state;
    QFont m_font;
    int m_corners[4] = {};
    bool m_statusShown = true;
};

} // namespace hsui
