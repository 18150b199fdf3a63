// The main window's size and place on the screen: the preferred size where it fits (all of a small
// screen, 1280x720, otherwise), the servo's column wide enough for its tab titles, and a geometry
// saved on another screen moved into this one, the window manager's frame included.
#pragma once

#include <QRect>
#include <QSize>

class QMainWindow;

namespace hsui {

class ScreenFit {
public:
    ScreenFit(QMainWindow& window, QSize preferred) : m_window(window), m_preferred(preferred) {}
    // The preferred size, or what the screen has room for; the window manager places the window.
    void fit();
    // Shrink and move the window (a saved geometry) so that its whole frame lies on the screen.
    void keepOnScreen();
    // From the window's showEvent: once framed, a size fit() chose is kept on the screen.
    void shown();

private:
    QRect availableArea() const;

    QMainWindow& m_window;
    QSize m_preferred;
    bool m_framed = false;
    QSize m_fittedSize; // the size fit gave the window (empty: none)
};

} // namespace hsui
