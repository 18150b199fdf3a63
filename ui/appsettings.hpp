// What the GUI remembers between sessions (QSettings): the window geometry and dock layout, the
// last scenario (parameters as scenario JSON, read back strictly), the export folder, the speed,
// the window length and the unit system.
#pragma once

#include "scenario.hpp"

#include <QByteArray>
#include <QString>

#include <optional>

namespace hsui {

struct ViewSettings {
    double speed = 0.02;
    double windowLength = 100.0;
    bool physicalUnits = false;
};

class AppSettings {
public:
    static std::optional<hs::Scenario> lastScenario();
    static void setLastScenario(const hs::Scenario& scenario);
    // The stored export folder as it is; which folder to offer or remember is the rule of
    // io/exportdialog.hpp (exportStartFolder, rememberExportFolder), which every export uses.
    static QString exportFolder();
    static void setExportFolder(const QString& folder);
    static QByteArray geometry();
    static QByteArray windowState();
    static void setWindowLayout(const QByteArray& geometry, const QByteArray& state);
    static ViewSettings view();
    static void setView(const ViewSettings& view);
};

} // namespace hsui
