// Entry point of hydroservo-cli: a QCoreApplication for the arguments and the executable's
// directory, or, for a subcommand that draws (figures), a QGuiApplication on the "offscreen"
// platform so that fonts work without a display; the program itself is hs::cli::run (cli.cpp).
#include "cli.hpp"

#include <QCoreApplication>
#include <QGuiApplication>

#include <cstdlib>
#include <iostream>
#include <memory>

int main(int argc, char** argv)
{
    std::unique_ptr<QCoreApplication> app;
    if (hs::cli::needsGuiApplication(argc, argv)) {
        // Headless drawing: the offscreen platform unless the caller chose one.
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
            qputenv("QT_QPA_PLATFORM", "offscreen");
        app = std::make_unique<QGuiApplication>(argc, argv);
    } else {
        app = std::make_unique<QCoreApplication>(argc, argv);
    }
    QCoreApplication::setApplicationName(QStringLiteral("hydroservo-cli"));
    QCoreApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
    std::ios::sync_with_stdio(false);
    return hs::cli::run(QCoreApplication::arguments(),
                        QCoreApplication::applicationDirPath().toStdString(), std::cout, std::cerr);
}
