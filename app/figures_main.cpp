// Entry point of hydroservo-figures, which `hydroservo-cli figures` runs: a QGuiApplication on the
// "offscreen" platform (fonts without a display), then the figures command (cli_figures.cpp).
#include "cli_commands.hpp"

#include <QGuiApplication>

#include <iostream>

int main(int argc, char** argv)
{
    // Headless drawing: the offscreen platform unless the caller chose one.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("hydroservo-cli"));
    QCoreApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
    std::ios::sync_with_stdio(false);
    std::optional<hs::cli::Failure> failure;
    try {
        failure = hs::cli::figuresCommand(QCoreApplication::arguments(),
                                          QCoreApplication::applicationDirPath().toStdString(), std::cout, std::cerr);
    } catch (const std::exception& e) {
        failure = hs::cli::Failure{hs::cli::kExitSimulation, std::string("internal error: ") + e.what()};
    }
    std::cout.flush();
    return hs::cli::report(failure, std::cerr);
}
