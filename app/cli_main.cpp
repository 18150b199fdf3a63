// Entry point of hydroservo-cli: a QCoreApplication for the arguments and the executable's
// directory; the program itself is hs::cli::run (cli.cpp).
#include "cli.hpp"

#include <QCoreApplication>

#include <iostream>

int main(int argc, char** argv)
{
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("hydroservo-cli"));
    QCoreApplication::setApplicationVersion(QStringLiteral(HYDROSERVO_VERSION));
    std::ios::sync_with_stdio(false);
    return hs::cli::run(QCoreApplication::arguments(), QCoreApplication::applicationDirPath().toStdString(), std::cout,
                        std::cerr);
}
