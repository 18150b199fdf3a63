// The subcommands of hydroservo-cli, chosen by the first argument:
//
//   hydroservo-cli sweep    --param KEY --values V1,V2,... --out DIR [scenario options]
//   hydroservo-cli batch    --overrides ROWS.csv [--threads N] [--csv FILE|-] [scenario options]
//   hydroservo-cli map      --x KEY=LO:HI[:log] --y KEY=LO:HI[:log] [--n N] [--refine L] [--csv FILE|-] ...
//   hydroservo-cli freqresp --omega-from A --omega-to B --points N [--csv FILE|-] [scenario options]
//   hydroservo-cli fit      --measured FILE --fit KEY[,KEY...] [--bounds KEY=LO:HI]... [--summary FILE|-]
//   hydroservo-cli figures  --out DIR [--preset NAME]... [--format png|svg|pdf] [--size WxH] [--views LIST] ...
//   hydroservo-cli animate  --out DIR|FILE.mp4|FILE.gif [--from T0 --to T1] [--fps N] [--speed S] ...
//   hydroservo-cli lesson   --list | --verify FILE|NAME... | --verify --all
//
// Each gets the arguments without its own name (arguments[0] stays the program name) and returns
// a Failure, reported by run() like those of the plain run.
#pragma once

#include "cli_common.hpp"

#include "map_overlay.hpp"
#include "regime_map.hpp"
#include "scenario.hpp"

#include <QStringList>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace hs::cli {

using CommandFunction = std::optional<Failure> (*)(const QStringList& arguments, const std::filesystem::path& exeDir,
                                                   std::ostream& out, std::ostream& err);

struct Subcommand {
    std::string_view name;
    CommandFunction run;
};

std::optional<Failure> sweepCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err);
std::optional<Failure> batchCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err);
std::optional<Failure> mapCommand(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out,
                                  std::ostream& err);

// What `map --png` draws. hydroservo-cli has no Qt Gui: its map command (mapCommand) hands a map
// with --png to hydroservo-figures (mapViaHelper), whose map command runs the same code with an
// encoder (cli_mapfigure.cpp encodeMapPng).
struct MapPicture {
    const MapOptions& options;
    const MapResult& map;
    const std::vector<OverlayLine>& overlays;
    const Scenario& base;
    std::string metric; // colour by this metric (empty: by class)
    bool physical = false;
    std::string title;
    int width = 1200, height = 900;
};
// The PNG's bytes, or nullopt with the reason in error.
using MapEncoder = std::optional<std::string> (*)(const MapPicture& picture, std::string& error);
std::optional<Failure> mapCommandWith(const QStringList& arguments, const std::filesystem::path& exeDir,
                                      std::ostream& out, std::ostream& err, MapEncoder encoder,
                                      CommandFunction forward);
std::optional<Failure> mapViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err);
std::optional<std::string> encodeMapPng(const MapPicture& picture, std::string& error);
std::optional<Failure> freqrespCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                       std::ostream& out, std::ostream& err);
std::optional<Failure> lessonCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                     std::ostream& out, std::ostream& err);
std::optional<Failure> fitCommand(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out,
                                  std::ostream& err);
// Drawing needs Qt Gui, whose start-up would cost every other command of hydroservo-cli about
// 15 ms: figuresCommand lives in hydroservo-figures (figures_main.cpp), and the CLI's figures
// subcommand runs that executable from its own directory with the same arguments.
std::optional<Failure> figuresCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                      std::ostream& out, std::ostream& err);
// hydroservo-cli animate (cli_animate.cpp), in hydroservo-figures too: `hydroservo-figures animate ...`.
std::optional<Failure> animateCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                      std::ostream& out, std::ostream& err);
// Run hydroservo-figures with the arguments (for animate, with "animate" first).
std::optional<Failure> figuresViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                        std::ostream& out, std::ostream& err);
std::optional<Failure> animateViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                        std::ostream& out, std::ostream& err);

// The subcommand named by arguments[1], or null for the plain run.
const Subcommand* findSubcommand(const QStringList& arguments);

} // namespace hs::cli
