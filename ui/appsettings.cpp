// QSettings-backed memory of the GUI (see appsettings.hpp).
#include "appsettings.hpp"

#include <QDir>
#include <QSettings>

namespace hsui {

std::optional<hs::Scenario> AppSettings::lastScenario()
{
    const QString text = QSettings().value(QStringLiteral("run/scenario")).toString();
    if (text.isEmpty())
        return std::nullopt;
    const hs::ScenarioResult result = hs::parseScenario(text.toStdString(), "settings");
    if (!result.error.empty())
        return std::nullopt;
    return result.scenario;
}

void AppSettings::setLastScenario(const hs::Scenario& scenario)
{
    QSettings().setValue(QStringLiteral("run/scenario"), QString::fromStdString(hs::serializeScenario(scenario)));
}

QString AppSettings::exportFolder()
{
    return QSettings().value(QStringLiteral("export/folder"), QDir::homePath()).toString();
}

void AppSettings::setExportFolder(const QString& folder)
{
    QSettings().setValue(QStringLiteral("export/folder"), folder);
}

QByteArray AppSettings::geometry()
{
    return QSettings().value(QStringLiteral("window/geometry")).toByteArray();
}

QByteArray AppSettings::windowState()
{
    return QSettings().value(QStringLiteral("window/state")).toByteArray();
}

void AppSettings::setWindowLayout(const QByteArray& geometry, const QByteArray& state)
{
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), geometry);
    settings.setValue(QStringLiteral("window/state"), state);
}

ViewSettings AppSettings::view()
{
    QSettings settings;
    ViewSettings v;
    v.speed = settings.value(QStringLiteral("view/speed"), v.speed).toDouble();
    v.windowLength = settings.value(QStringLiteral("view/window"), v.windowLength).toDouble();
    v.physicalUnits = settings.value(QStringLiteral("view/physical"), v.physicalUnits).toBool();
    return v;
}

void AppSettings::setView(const ViewSettings& view)
{
    QSettings settings;
    settings.setValue(QStringLiteral("view/speed"), view.speed);
    settings.setValue(QStringLiteral("view/window"), view.windowLength);
    settings.setValue(QStringLiteral("view/physical"), view.physicalUnits);
}

} // namespace hsui
