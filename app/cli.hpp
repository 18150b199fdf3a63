// hydroservo-cli: the headless program. Everything but QCoreApplication lives here, so that the
// logic can be tested and main stays a few lines. It links QtCore only: the figures subcommand,
// which draws, runs the sibling executable hydroservo-figures (Qt Gui, offscreen).
//
//   hydroservo-cli [--preset NAME | --scenario FILE] [--set KEY=VALUE]... [--duration T | --cycles N]
//                  [--output-step DT] [--csv FILE|-] [--summary FILE|-] [--save-scenario FILE]
//                  [--list-presets] [--list-params]
//   hydroservo-cli sweep | freqresp | figures ...   (cli_commands.hpp)
#pragma once

#include <QStringList>

#include <filesystem>
#include <ostream>

namespace hs::cli {

// Exit codes.
constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;         // usage, parameter, scenario or output-file error
constexpr int kExitSimulation = 3;    // the integrator failed
constexpr int kExitInterrupted = 130; // Ctrl+C (SIGINT; 143 for SIGTERM): nothing was written
constexpr int kExitBrokenPipe = 141;  // 128 + SIGPIPE: the reader of a pipe closed it

// Run the program on its arguments (arguments[0] is the program name). Normal output goes to out,
// error messages (one line each, prefixed "hydroservo-cli: ") to err. exeDir locates the presets.
int run(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out, std::ostream& err);

} // namespace hs::cli
