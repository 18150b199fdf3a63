// The main window on the screen (see screenfit.hpp).
#include "screenfit.hpp"

#include "docknames.hpp"

#include <QDockWidget>
#include <QGuiApplication>
#include <QMainWindow>
#include <QScreen>
#include <QStyle>
#include <QTabBar>
#include <QTimer>

#include <algorithm>

namespace hsui {

QRect ScreenFit::availableArea() const
{
    const QScreen* screen = m_window.screen() ? m_window.screen() : QGuiApplication::primaryScreen();
    return screen ? screen->availableGeometry() : QRect(0, 0, m_preferred.width(), m_preferred.height());
}

void ScreenFit::fit()
{
    // The preferred size where it fits; on a smaller screen (1280x720, 1366x768) all of the screen.
    // The frame (title bar, borders) is the window manager's and not known before the window is
    // shown: leave room for a usual one here; the first show corrects it (shown).
    const QRect area = availableArea();
    const int title = m_window.style()->pixelMetric(QStyle::PM_TitleBarHeight);
    const QSize decoration(8, std::max(title, 24) + 12);
    const QSize size = m_preferred.boundedTo(area.size() - decoration);
    m_window.resize(size); // the window manager places it
    m_fittedSize = size;
    // The right column (the animated servo's tab) a fifth of the width, 256 px at 1280x720, once
    // the docks are laid out at this size.
    QTimer::singleShot(0, &m_window, [this, width = size.width() / 5, most = size.width() / 3] {
        auto* servo = m_window.findChild<QDockWidget*>(docks::servo);
        if (!servo)
            return;
        m_window.resizeDocks({servo}, {width}, Qt::Horizontal);
        // Wider where the tabs under it need it (up to a third), so that no tab title is cut to "Cu...".
        int tabs = 0;
        for (QTabBar* bar : m_window.findChildren<QTabBar*>()) {
            bar->setElideMode(Qt::ElideNone);
            if (bar->isVisible())
                tabs = std::max(tabs, bar->sizeHint().width());
        }
        if (tabs + 8 > width)
            m_window.resizeDocks({servo}, {std::min(tabs + 8, most)}, Qt::Horizontal);
    });
}

void ScreenFit::keepOnScreen()
{
    // A geometry saved on a larger (or another) screen: shrink and move it into this one.
    const QRect area = availableArea();
    if (m_window.isMaximized() || m_window.isFullScreen() || area.contains(m_window.frameGeometry()))
        return;
    // The client size that puts the whole frame, title bar and status bar included, inside.
    const QSize margins = m_window.frameGeometry().size() - m_window.size();
    const QSize size = m_window.size().boundedTo(area.size() - margins);
    m_window.resize(size);
    const QSize frame = size + margins;
    const QPoint topLeft(
        std::clamp(m_window.x(), area.left(), std::max(area.left(), area.right() - frame.width() + 1)),
        std::clamp(m_window.y(), area.top(), std::max(area.top(), area.bottom() - frame.height() + 1)));
    m_window.move(topLeft);
}

void ScreenFit::shown()
{
    // Once the window manager has framed the window (its extents come after the map), the whole
    // frame must lie on the screen: at 1280x720 a title bar pushed the status bar off it.
    // (Only the size fit chose: a size set by the caller, a test's, is left alone.)
    if (!m_framed) {
        m_framed = true;
        for (int ms : {0, 150, 500})
            QTimer::singleShot(ms, &m_window, [this] {
                if (m_window.size() == m_fittedSize)
                    keepOnScreen();
                m_fittedSize = m_window.size();
            });
    }
}

} // namespace hsui
