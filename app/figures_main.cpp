// Entry point of hydroservo-figures, which `hydroservo-cli figures` runs: a QGuiApplication on the
// "offscreen" platform (fonts without a display), then the figures command (cli_figures.cpp), with
// "animate" first the animate command (cli_animate.cpp), with "map" first the map command with its
// picture (cli_map.cpp, cli_mapfigure.cpp).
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
    // Ctrl+C or SIGTERM (forwarded by hydroservo-cli, which puts this program in a process group
    // of its own) stops the command, which removes its temporaries and exits 130 or 143.
    const hs::cli::InterruptScope interrupts;
    try {
        // `hydroservo-figures animate ...` is the animate command, `hydroservo-figures map ...` the map
        // command with its picture (hydroservo-cli map --png), anything else the figures command.
        QStringList arguments = QCoreApplication::arguments();
        const QString first = arguments.size() > 1 ? arguments.at(1) : QString();
        const bool animate = first == QLatin1String("animate"), map = first == QLatin1String("map");
        if (animate || map)
            arguments.removeAt(1);
        const std::filesystem::path exeDir = QCoreApplication::applicationDirPath().toStdString();
        failure =
            animate ? hs::cli::animateCommand(arguments, exeDir, std::cout, std::cerr)
            : map   ? hs::cli::mapCommandWith(arguments, exeDir, std::cout, std::cerr, &hs::cli::encodeMapPng, nullptr)
                    : hs::cli::figuresCommand(arguments, exeDir, std::cout, std::cerr);
    } catch (const std::exception& e) {
        failure = hs::cli::Failure{hs::cli::kExitSimulation, std::string("internal error: ") + e.what()};
    }
    if (auto f = hs::cli::checkStandardOutput(std::cout); f && !failure)
        failure = f;
    return hs::cli::report(failure, std::cerr);
}
