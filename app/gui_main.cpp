// hydroservo: the interactive simulator. Starts the Qt application and shows the main window,
// with the default preset (or the last session's parameters) already running.
#include "mainwindow.hpp"

#include <QApplication>

#include <cstdio>
#include <exception>

int main(int argc, char** argv)
{
    try {
        QApplication app(argc, argv);
        QApplication::setOrganizationName(QStringLiteral("HydroServo"));
        QApplication::setApplicationName(QStringLiteral("hydroservo"));
        QApplication::setApplicationDisplayName(QStringLiteral("HydroServo"));
        QApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
        QApplication::setDesktopFileName(QStringLiteral("hydroservo"));
        hsui::MainWindow window;
        window.show();
        return app.exec();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hydroservo: %s\n", e.what());
        return 1;
    }
}
