// hydroservo: the interactive simulator. Starts the Qt application and shows the main window,
// with the default preset (or the last session's parameters) already running.
#include "mainwindow.hpp"

#include <QApplication>
#include <QIcon>

#include <cstdio>
#include <exception>

int main(int argc, char** argv)
{
    try {
        QApplication app(argc, argv);
        // The icon lives in the hs_ui static library's resources.
        Q_INIT_RESOURCE(hydroservo);
        QApplication::setOrganizationName(QStringLiteral("HydroServo"));
        QApplication::setApplicationName(QStringLiteral("hydroservo"));
        QApplication::setApplicationDisplayName(QStringLiteral("HydroServo"));
        QApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
        QApplication::setDesktopFileName(QStringLiteral("hydroservo"));
        QApplication::setWindowIcon(QIcon(QStringLiteral(":/icons/hydroservo.svg")));
        hsui::MainWindow window;
        window.show();
        return app.exec();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hydroservo: %s\n", e.what());
        return 1;
    }
}
