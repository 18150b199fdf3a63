// "Pin reference" and "Clear reference": a teacher pins the current run, changes one parameter,
// resets and compares. Pinning copies the controller's history (a snapshot on the GUI thread; the
// model thread never sees it) into the ReferenceOverlay of the plots, and remembers the parameters
// of the pinned run; the legend names the parameters in which the reference differs from the
// current ones ("f_c = 0.18"), updated whenever either side changes. A reset of the live run keeps
// the reference.
#pragma once

#include "parameters.hpp"

#include <QObject>
#include <QString>

class QAction;

namespace hsui {

class DisplayUnits;
class PlotPanel;
class ReferenceOverlay;
class SimController;

class ReferenceRun : public QObject {
    Q_OBJECT
public:
    ReferenceRun(const SimController& controller, PlotPanel& plots, const DisplayUnits& units,
                 QObject* parent = nullptr);

    QAction* pinAction() const { return m_pin; }
    QAction* clearAction() const { return m_clear; }
    ReferenceOverlay& overlay() const { return *m_overlay; }

    void pin();
    void clear();
    bool pinned() const;
    // The legend label: the reference's values of the parameters that differ from now.
    QString label() const;

signals:
    void changed();

private:
    void relabel();

    const SimController& m_controller;
    const DisplayUnits& m_units;
    ReferenceOverlay* m_overlay = nullptr;
    QAction* m_pin = nullptr;
    QAction* m_clear = nullptr;
    hs::Parameters m_parameters;
};

} // namespace hsui
