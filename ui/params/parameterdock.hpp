// The Parameters dock of the main window: the physical base group (shown with physical units)
// above the parameter panel, in a scroll area. Edits go panel -> editor (constraints, validation,
// undo) -> controller -> panel; a base edit goes to the controller with the parameters it
// rescales. Refusals and notes show at the field and, through message(), in the status bar.
#pragma once

#include <QObject>
#include <QString>

class QDockWidget;
class QMainWindow;
class QUndoStack;

namespace hsui {

class DisplayUnits;
class ParameterEditor;
class ParameterPanel;
class PhysicalBasePanel;
class SimController;

class ParameterDock : public QObject {
    Q_OBJECT
public:
    // Adds the dock to the window's left side.
    ParameterDock(SimController& controller, DisplayUnits& units, QUndoStack& undo, QMainWindow& window);

    ParameterPanel& panel() const { return *m_panel; }
    PhysicalBasePanel& basePanel() const { return *m_base; }
    ParameterEditor& editor() const { return *m_editor; }

signals:
    void message(const QString& text, int timeout);

private:
    void wire(SimController& controller, DisplayUnits& units);

    ParameterPanel* m_panel = nullptr;
    PhysicalBasePanel* m_base = nullptr;
    ParameterEditor* m_editor = nullptr;
};

} // namespace hsui
