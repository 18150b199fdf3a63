// The Parameters dock (see parameterdock.hpp).
#include "params/parameterdock.hpp"

#include "docknames.hpp"
#include "params/parametereditor.hpp"
#include "params/parameterpanel.hpp"
#include "params/physicalbasepanel.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QDockWidget>
#include <QMainWindow>
#include <QScrollArea>
#include <QVBoxLayout>

namespace hsui {

ParameterDock::ParameterDock(SimController& controller, DisplayUnits& units, QUndoStack& undo, QMainWindow& window)
    : QObject(&window)
{
    m_panel = new ParameterPanel(units, &window);
    m_base = new PhysicalBasePanel(&window);
    auto* parameterColumn = new QWidget(&window);
    auto* column = new QVBoxLayout(parameterColumn);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(m_base);
    column->addWidget(m_panel);
    auto* scroll = new QScrollArea(&window);
    scroll->setWidget(parameterColumn);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setMinimumWidth(m_panel->sizeHint().width() + 24);
    auto* dock = new QDockWidget(tr("Parameters"), &window);
    dock->setObjectName(docks::parameters);
    dock->setWidget(scroll);
    window.addDockWidget(Qt::LeftDockWidgetArea, dock);

    m_editor = new ParameterEditor([&controller]() -> const hs::Parameters& { return controller.parameters(); },
                                   [&controller](const hs::Parameters& p) { controller.setParameters(p); }, undo, this);
    wire(controller, units);
}

void ParameterDock::wire(SimController& controller, DisplayUnits& units)
{
    // Refusals and notes show at the field and in the status bar.
    connect(m_panel, &ParameterPanel::edited, m_editor, &ParameterEditor::edit);
    connect(m_panel, &ParameterPanel::typed, m_editor, &ParameterEditor::editTyped);
    connect(m_editor, &ParameterEditor::rejected, this, [this, &controller](int specIndex, const QString& text) {
        m_panel->setValues(controller.parameters());
        if (specIndex >= 0)
            m_panel->showProblem(specIndex, text);
        else
            emit message(text, 15000);
    });
    connect(m_editor, &ParameterEditor::followed, m_panel, &ParameterPanel::announce);
    const auto toStatusBar = [this](const QString& text) { emit message(text, 10000); };
    connect(m_panel, &ParameterPanel::refused, this, toStatusBar);
    connect(m_panel, &ParameterPanel::announced, this, toStatusBar);
    connect(&controller, &SimController::parametersChanged, m_panel, &ParameterPanel::setValues);

    // The physical base: the scenario's (SimController) is the one the units, the base group and
    // an imported measurement use; a base edit goes back to it with the parameters it rescales.
    const auto showBase = [this, &controller] { m_base->setState(controller.physicalBase(), controller.parameters()); };
    connect(&controller, &SimController::baseChanged, this, showBase);
    connect(&controller, &SimController::parametersChanged, this, showBase);
    connect(m_base, &PhysicalBasePanel::edited, this, [this, &controller](const hs::PhysicalKey* key, double value) {
        hs::PhysicalBase base = controller.physicalBase();
        hs::Parameters p = controller.parameters();
        if (const std::string error = hs::setPhysical(*key, value, base, p); !error.empty()) {
            emit message(QString::fromStdString(error), 10000);
            return;
        }
        controller.setPhysical(base, p);
    });
    connect(m_base, &PhysicalBasePanel::refused, this, toStatusBar);
    const auto showBaseGroup = [this, &units] { m_base->setVisible(units.physical()); };
    connect(&units, &DisplayUnits::changed, this, showBaseGroup);
    showBaseGroup();
}

} // namespace hsui
