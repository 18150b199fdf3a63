// Presets and scenario files into the main window: a scenario is set up as a preset is (the
// lessons' steps too): parameters and a fresh undo history, the study panel's family, the default
// window, running or not. A file that cannot be read changes nothing and says why (failed()).
#pragma once

#include <QObject>
#include <QString>

#include <filesystem>

class QMenu;
class QUndoStack;

namespace hs {
struct Scenario;
struct ScenarioResult;
} // namespace hs

namespace hsui {

class ControlBar;
class SimController;
class SlideExporter;
class StudyPanel;

// The presets beside the program (hs::presetDirectory of the executable's folder).
std::filesystem::path presetFolder();

// What a scenario is loaded into.
struct ScenarioTargets {
    SimController& controller;
    StudyPanel& study;
    ControlBar& controls;
    QUndoStack& undo;
    SlideExporter& slides;
};

class ScenarioLoader : public QObject {
    Q_OBJECT
public:
    ScenarioLoader(const ScenarioTargets& targets, QObject* parent);
    // A preset by name from the preset folder; false when it cannot be read.
    bool openPreset(const QString& name, bool run);
    // A scenario file (File > Open scenario...), in SI or nondimensional; it runs.
    bool openFile(const QString& path);
    void setUp(const hs::Scenario& scenario, bool run);
    // One entry per preset file in `menu` (its tooltip says what to look for); each opens and runs it.
    void fillPresetMenu(QMenu& menu);

signals:
    void failed(const QString& title, const QString& message);
    // The scenario's description, for the status bar.
    void message(const QString& text, int timeout);

private:
    // A scenario read from a preset (its name) or a file (empty name), started.
    bool start(const hs::ScenarioResult& result, const QString& what, bool run, const QString& preset);

    ScenarioTargets m_targets;
};

} // namespace hsui
