// hydroservo-cli map: a regime map over two parameters (regime_map.hpp buildMap), each point a
// run of the scenario with the two axis keys applied, on worker threads (the batch runner), the
// coarse grid refined where the class (or --metric by more than --tolerance) changes. One CSV row
// per evaluated point, in the order run: the two values under their keys, the grid coordinates i
// and j at the finest level, the level, the status, every metric, the class and the message.
//
//   hydroservo-cli map --x KEY=LO:HI[:log] --y KEY=LO:HI[:log] [--n N] [--refine LEVELS]
//                      [--metric M] [--tolerance TOL] [--threads N] [--csv OUT.csv|-]
//                      [--preset NAME | --scenario FILE] [--set KEY=VALUE]... [--set-physical KEY=VALUE]...
//                      [--duration T | --cycles N] [--output-step DT] [--overlay LINE.csv]
//
// --overlay writes the analytic lines of the map's axes (map_overlay.hpp mapOverlays): the boundary
// of steady sliding (docs/model.md 12.4, the points where its margin changes sign, for a step input
// with feedback holding the spool at K_R (r - y0)) and the frictionless limit (12.5, where the
// Hurwitz determinant of the step loop linearised at its target changes sign), one row per
// point: line, segment (a polyline's number within its line), x, y. A line that does not apply has
// no rows; when none applies the option is refused, with each line's reason.
//
// An axis end outside its parameter's range is refused before anything runs. A point refused
// (e.g. coulomb above stiction, a run too long) or failed has its status and message in its row,
// class "none" (a refused point: empty metric cells), and does not stop the map; the command then exits 3 after writing the
// whole table.
#include "cli_commands.hpp"

#include "batch.hpp"
#include "map_overlay.hpp"
#include "map_table.hpp"
#include "regime_map.hpp"
#include "parameters.hpp"
#include "text.hpp"

#include <QCommandLineParser>

#include <string>
#include <vector>

namespace hs::cli {

namespace {

constexpr std::string_view kDefaultCsv = "map.csv";
constexpr int kPngWidth = 1200, kPngHeight = 900; // --png without --size

} // namespace

std::optional<Failure> mapCommandWith(const QStringList& arguments, const std::filesystem::path& exeDir,
                                      std::ostream& out, std::ostream& err, MapEncoder encoder, CommandFunction forward)
{
    const Clock::time_point start = Clock::now();
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "hydroservo-cli map: a regime map of the scenario over two parameters (parameters or physical.KEY "
        "in SI, see --list-params): an N x N grid, refined where the regime class changes, one CSV row "
        "per point run (the two values, i, j, level, status, the metrics, the class)."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption xOption(QStringLiteral("x"), QStringLiteral("The x axis: KEY=LO:HI, or KEY=LO:HI:log."),
                                     QStringLiteral("KEY=LO:HI[:log]"));
    const QCommandLineOption yOption(QStringLiteral("y"), QStringLiteral("The y axis: KEY=LO:HI, or KEY=LO:HI:log."),
                                     QStringLiteral("KEY=LO:HI[:log]"));
    const QCommandLineOption nOption(QStringLiteral("n"),
                                     QStringLiteral("Coarse points per axis (default %1).").arg(MapOptions{}.n),
                                     QStringLiteral("N"));
    const QCommandLineOption refine(QStringLiteral("refine"),
                                    QStringLiteral("Refinement levels: each halves the cells where the class "
                                                   "changes (default %1).")
                                        .arg(MapOptions{}.levels),
                                    QStringLiteral("LEVELS"));
    const QCommandLineOption metric(QStringLiteral("metric"),
                                    QStringLiteral("Refine also where this metric differs by more than --tolerance."),
                                    QStringLiteral("M"));
    const QCommandLineOption tolerance(
        QStringLiteral("tolerance"),
        QStringLiteral("The metric's tolerance for --metric (default %1).").arg(helpNumber(MapOptions{}.tolerance)),
        QStringLiteral("TOL"));
    const QCommandLineOption csvOption(
        QStringLiteral("csv"),
        QStringLiteral("Write the points to FILE, or - for stdout (default: ./%1).").arg(helpText(kDefaultCsv)),
        QStringLiteral("FILE|-"));
    const QCommandLineOption overlay(
        QStringLiteral("overlay"),
        QStringLiteral("Write the analytic lines over the map's axes to FILE (docs/model.md 12.4, 12.5): the "
                       "boundary of steady sliding (a step input with feedback holding the spool, critical valve, "
                       "no leakage) and the frictionless limit (the step loop's linearised stability at its target)."),
        QStringLiteral("FILE"));
    const QCommandLineOption pngOption(
        QStringLiteral("png"),
        QStringLiteral("Draw the map to FILE (PNG), or - for stdout: the cells coloured by class (or by --metric), a "
                       "legend or colour bar, the axes in the chosen units, and the analytic lines that apply."),
        QStringLiteral("FILE|-"));
    const QCommandLineOption sizeOption(
        QStringLiteral("size"),
        QStringLiteral("The PNG's size in pixels (default %1).").arg(helpSize(kPngWidth, kPngHeight)),
        QStringLiteral("WxH"));
    const QCommandLineOption physical(
        QStringLiteral("physical"), QStringLiteral("The PNG's axes in physical units (the scenario's physical base)."));
    const ScenarioOptions scenarioOptions;
    const ThreadsOption threadsOption;
    parser.addOptions(
        {xOption, yOption, nOption, refine, metric, tolerance, csvOption, overlay, pngOption, sizeOption, physical});
    threadsOption.addTo(parser);
    scenarioOptions.addTo(parser);

    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "map", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&xOption, &yOption, &nOption, &refine, &metric, &tolerance, &threadsOption.option,
                                      &csvOption, &overlay, &pngOption, &sizeOption}))
        return f;
    if (auto f = scenarioOptions.checkUsage(parser))
        return f;

    MapOptions options;
    for (const auto& [option, name, axis] :
         {std::tuple{&xOption, "--x", &options.x}, std::tuple{&yOption, "--y", &options.y}}) {
        if (!parser.isSet(*option))
            return Failure{kExitUsage,
                           std::string("map: ") + name + " KEY=LO:HI[:log] is required (e.g. " + name +
                               (std::string_view(name) == "--x" ? " stiction=0.18:0.5" : " omega=0.05:1:log") + ")"};
        if (std::string e = parseMapAxis(str(parser.value(*option)), *axis); !e.empty())
            return Failure{kExitUsage, std::string(name) + " " + printableText(str(parser.value(*option))) + ": " + e};
    }
    if (parser.isSet(nOption))
        if (auto f = parseCount("n", parser.value(nOption), 2, 1025, options.n))
            return f;
    if (parser.isSet(refine))
        if (auto f = parseCount("refine", parser.value(refine), 0, 12, options.levels))
            return f;
    if (parser.isSet(metric))
        options.metric = str(parser.value(metric));
    if (parser.isSet(tolerance)) {
        if (!parser.isSet(metric))
            return Failure{kExitUsage, "--tolerance applies to --metric: give --metric M too"};
        if (auto f = parseNumber("tolerance", parser.value(tolerance), options.tolerance))
            return f;
    }
    if (std::string e = checkMapOptions(options); !e.empty())
        return Failure{kExitUsage, e};
    unsigned workers = 1;
    if (auto f = threadsOption.read(parser, workers))
        return f;

    int width = kPngWidth, height = kPngHeight;
    if (parser.isSet(sizeOption) || parser.isSet(physical)) {
        if (!parser.isSet(pngOption))
            return Failure{kExitUsage, std::string(parser.isSet(sizeOption) ? "--size" : "--physical") +
                                           " applies to the picture: give --png FILE too"};
    }
    if (parser.isSet(sizeOption)) {
        const QStringList parts = parser.value(sizeOption).split(QLatin1Char('x'));
        bool okW = false, okH = false;
        if (parts.size() == 2) {
            width = parts[0].toInt(&okW);
            height = parts[1].toInt(&okH);
        }
        if (!okW || !okH || width < 320 || height < 240 || width > 8000 || height > 8000)
            return Failure{kExitUsage,
                           "--size " + printableText(str(parser.value(sizeOption))) +
                               ": expected WIDTHxHEIGHT in whole pixels from 320x240 to 8000x8000, e.g. 1200x900"};
    }
    const bool csvToStdout = !parser.isSet(csvOption) ? false : parser.value(csvOption) == QLatin1String("-");
    if (parser.isSet(pngOption) && parser.value(pngOption) == QLatin1String("-") && csvToStdout)
        return Failure{kExitUsage, "--csv - and --png -: only one of them can go to standard output"};
    // Drawing needs Qt Gui: hydroservo-cli runs the whole command in hydroservo-figures instead.
    if (parser.isSet(pngOption) && !encoder)
        return forward(arguments, exeDir, out, err);

    Scenario base;
    std::string source;
    if (auto f = scenarioOptions.load(parser, exeDir, base, source))
        return f;

    Output csv(parser.isSet(csvOption) ? str(parser.value(csvOption)) : std::string(kDefaultCsv), out);
    if (auto f = csv.open())
        return f;
    std::optional<Output> line;
    std::vector<OverlayLine> overlays;
    if (parser.isSet(pngOption))
        overlays = mapOverlays(base, options); // drawn when they apply
    std::optional<Output> png;
    if (parser.isSet(pngOption)) {
        png.emplace(str(parser.value(pngOption)), out);
        if (auto f = png->open())
            return f;
    }
    if (parser.isSet(overlay)) {
        if (overlays.empty())
            overlays = mapOverlays(base, options);
        std::string whys;
        bool any = false;
        for (const OverlayLine& l : overlays) {
            any = any || l.why.empty();
            whys += (whys.empty() ? "" : "; ") + l.name + ": " + l.why;
        }
        if (!any)
            return Failure{kExitUsage, "--overlay: no analytic line applies to this map (" + whys + ")"};
        line.emplace(str(parser.value(overlay)), out);
        if (auto f = line->open())
            return f;
    }

    BatchOptions batch;
    batch.threads = workers;
    batch.cancel = &InterruptScope::flag();
    const MapResult map = buildMap(options, scenarioEvaluator(base, options, batch), {}, batch.cancel);
    if (auto f = InterruptScope::failure("during the map"))
        return f;

    std::size_t problems = 0;
    std::string firstProblem;
    for (const MapPoint& p : map.points)
        if (p.value.status != RunStatus::Ok && problems++ == 0)
            firstProblem = p.value.message;
    csv.write(mapCsv(options, map.points));
    std::size_t linePoints = 0;
    if (line) {
        for (const OverlayLine& l : overlays)
            for (const auto& segment : l.segments)
                linePoints += segment.size();
        line->write(overlayCsv(options, overlays));
    }
    if (png) {
        std::string why;
        const std::string title = base.name.empty()                     ? std::string("Regime map")
                                  : base.name.starts_with("Regime map") ? base.name
                                                                        : "Regime map: " + base.name;
        const std::optional<std::string> bytes = encoder(
            MapPicture{options, map, overlays, base, options.metric, parser.isSet(physical), title, width, height},
            why);
        if (!bytes)
            return Failure{kExitSimulation, "--png: " + why};
        png->write(*bytes);
    }
    if (auto f = commitTogether({&csv, line ? &*line : nullptr, png ? &*png : nullptr}, "while writing"))
        return f;

    const int finest = finestPoints(options);
    std::ostream& notice = csv.sharesStdout() || (png && png->sharesStdout()) ? err : out;
    notice << "map: " << map.points.size() << " runs of the " << finest << " x " << finest << " finest grid ("
           << fixed(100.0 * double(map.points.size()) / (double(finest) * finest), 1) << " %), " << batch.threads
           << (batch.threads == 1 ? " thread, " : " threads, ") << fixed(secondsSince(start), 2) << " s";
    if (!csv.sharesStdout())
        notice << "; CSV written to " << csv.displayName();
    if (line)
        notice << "; the overlay's " << linePoints << " points written to " << line->displayName();
    if (png)
        notice << "; the picture written to " << png->displayName();
    notice << '\n';
    if (problems > 0)
        return Failure{kExitSimulation, "map: " + std::to_string(problems) + " point(s) refused or failed of " +
                                            std::to_string(map.points.size()) +
                                            " (see the status and message columns); the first: " + firstProblem};
    return std::nullopt;
}

} // namespace hs::cli
