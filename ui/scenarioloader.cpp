// Presets and scenario files into the main window (see scenarioloader.hpp).
#include "scenarioloader.hpp"

#include "controls/controlbar.hpp"
#include "io/slideexport.hpp"
#include "presets.hpp"
#include "sim/simcontroller.hpp"
#include "study/studypanel.hpp"

#include <QAction>
#include <QCoreApplication>
#include <QMenu>
#include <QUndoStack>

namespace hsui {

std::filesystem::path presetFolder()
{
    return hs::presetDirectory(QCoreApplication::applicationDirPath().toStdString());
}

ScenarioLoader::ScenarioLoader(const ScenarioTargets& targets, QObject* parent) : QObject(parent), m_targets(targets) {}

bool ScenarioLoader::openPreset(const QString& name, bool run)
{
    hs::ScenarioResult result;
    try {
        result = hs::loadPreset(presetFolder(), name.toStdString());
    } catch (const std::exception& e) {
        result.error = e.what();
    }
    return start(result, tr("Preset"), run, name);
}

bool ScenarioLoader::openFile(const QString& path)
{
    return start(hs::loadScenarioFile(path.toStdString()), tr("Scenario"), true, QString());
}

bool ScenarioLoader::start(const hs::ScenarioResult& result, const QString& what, bool run, const QString& preset)
{
    if (!result.error.empty()) {
        emit failed(what, QString::fromStdString(result.error));
        return false;
    }
    setUp(result.scenario, run);
    // The caption of an exported slide lists what differs from this preset (a scenario file: none).
    m_targets.slides.setPreset(preset, result.scenario.parameters);
    emit message(QString::fromStdString(result.scenario.description), 15000);
    return true;
}

void ScenarioLoader::fillPresetMenu(QMenu& menu)
{
    menu.setToolTipsVisible(true);
    std::vector<hs::PresetInfo> infos;
    try {
        infos = hs::listPresets(presetFolder());
    } catch (const std::exception& e) {
        emit message(tr("No presets: %1").arg(QString::fromUtf8(e.what())), 10000);
    }
    for (const hs::PresetInfo& info : infos) {
        const QString name = QString::fromStdString(info.name);
        QAction* action = menu.addAction(QStringLiteral("%1 - %2").arg(name, QString::fromStdString(info.title)), this,
                                         [this, name] { openPreset(name, true); });
        action->setToolTip(QString::fromStdString(info.description));
    }
}

void ScenarioLoader::setUp(const hs::Scenario& scenario, bool run)
{
    // A preset sets every view state it shows: the default window and running, no family; a
    // family preset then spans its family and waits at t = 0 once the family is drawn.
    m_targets.undo.clear();
    m_targets.controller.loadScenario(scenario);
    m_targets.study.showScenario(scenario);
    m_targets.controls.setWindowLength(ControlBar::defaultWindowLength);
    m_targets.controller.setRunning(run);
}

} // namespace hsui
