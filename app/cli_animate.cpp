// hydroservo-cli animate: runs one scenario headlessly and renders a time range of it frame by
// frame (render/animation.hpp: the animated servo and the chosen plots side by side, the cursor
// moving) to a numbered PNG sequence, or to MP4 or GIF through ffmpeg when it is installed.
// Progress on stderr (a terminal only); Ctrl+C or SIGTERM (the InterruptScope of hydroservo-figures'
// main) stops between frames and writes nothing.
//
//   hydroservo-cli animate --out DIR|FILE.mp4|FILE.gif [--from T0] [--to T1] [--last-cycles N]
//                          [--fps N] [--speed S] [--size WxH] [--views servo,v,y,p1,p2,friction,fv,phase]
//                          [--title TEXT] [--caption TEXT] [--physical] [scenario options]
#include "cli_render.hpp"

#include "animation.hpp"
#include "figurewindow.hpp"
#include "slide.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "units.hpp"

#include <QCommandLineParser>

#include <cmath>
#include <string>

namespace hs::cli {

FigureOptions::FigureOptions()
    : views(QStringLiteral("views"),
            QStringLiteral("What to draw: a comma-separated list of servo, v, y, p1, p2, friction (F_f and F_d against "
                           "time), fv (F_f against v) and phase (v against y)."),
            QStringLiteral("LIST")),
      title(QStringLiteral("title"), QStringLiteral("Title over the page (default: the scenario's name)."),
            QStringLiteral("TEXT")),
      caption(QStringLiteral("caption"),
              QStringLiteral("Caption under the page (default: the parameters that differ from the preset)."),
              QStringLiteral("TEXT")),
      physical(QStringLiteral("physical"), QStringLiteral("Axes and labels in physical units (mm, bar, N, s).")),
      from(QStringLiteral("from"), QStringLiteral("Start of the time range (nondimensional)."), QStringLiteral("T0")),
      to(QStringLiteral("to"), QStringLiteral("End of the time range (nondimensional)."), QStringLiteral("T1"))
{
}

hsui::FigureUnits FigureOptions::units(const QCommandLineParser& parser) const
{
    if (!parser.isSet(physical))
        return {};
    const Scales scales = computeScales(PhysicalBase{});
    hsui::FigureUnits u;
    u.factorOf = [scales](PhysicalDim dim) { return scales.factor(dim); };
    u.unitOf = [](PhysicalDim dim) {
        return dim == PhysicalDim::None ? QString() : QString::fromUtf8(physicalUnit(dim).data());
    };
    return u;
}

std::optional<Failure> FigureOptions::range(const QCommandLineParser& parser, double start, double end,
                                            hsui::TimeWindow fallback, hsui::TimeWindow& window) const
{
    if (!parser.isSet(from) && !parser.isSet(to)) {
        window = fallback;
        return std::nullopt;
    }
    hsui::SlideRange range;
    range.kind = hsui::RangeKind::Between;
    range.from = start;
    range.to = end;
    if (parser.isSet(from))
        if (auto f = parseNumber("from", parser.value(from), range.from))
            return f;
    if (parser.isSet(to))
        if (auto f = parseNumber("to", parser.value(to), range.to))
            return f;
    std::string error;
    const std::optional<hsui::TimeWindow> w = hsui::slideRange(range, {}, start, end, fallback, error);
    if (!w)
        return Failure{kExitUsage, "--from/--to: " + error};
    window = *w;
    return std::nullopt;
}

std::optional<Failure> parseSize(const QString& text, QSize& size)
{
    std::string error;
    const QStringList parts = text.split(QLatin1Char('x'));
    bool okW = false, okH = false;
    const double w = parts.size() == 2 ? parts[0].toDouble(&okW) : 0;
    const double h = parts.size() == 2 ? parts[1].toDouble(&okH) : 0;
    if (!okW || !okH)
        return Failure{kExitUsage, "--size " + str(text) + ": expected WIDTHxHEIGHT in pixels, e.g. 1280x720"};
    const std::optional<QSize> pixels = hsui::pixelsOf(w, h, false, 96, error);
    if (!pixels)
        return Failure{kExitUsage, "--size " + str(text) + ": " + error};
    size = *pixels;
    return std::nullopt;
}

std::optional<Failure> animateCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                      std::ostream& out, std::ostream& err)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "hydroservo-cli animate: runs the scenario and renders a time range frame by frame (the animated servo and "
        "the chosen plots, the cursor moving) to a numbered PNG sequence DIR/frame_00000.png ..., or to FILE.mp4 "
        "or FILE.gif through ffmpeg (apt-get install ffmpeg), without a display."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption outOption(QStringLiteral("out"),
                                       QStringLiteral("A folder for the PNG frames, or a .mp4 or .gif file."),
                                       QStringLiteral("DIR|FILE.mp4|FILE.gif"));
    const QCommandLineOption fpsOption(
        QStringLiteral("fps"),
        QStringLiteral("Frames per second (default %1).").arg(helpNumber(hsui::AnimationRequest{}.fps)),
        QStringLiteral("N"));
    const QCommandLineOption speedOption(
        QStringLiteral("speed"),
        QStringLiteral("Simulated time (nondimensional) per second of video (default: the range in 10 s)."),
        QStringLiteral("S"));
    const QCommandLineOption sizeOption(
        QStringLiteral("size"),
        QStringLiteral("Frame size in pixels (default %1).")
            .arg(helpSize(hsui::AnimationRequest{}.size.width(), hsui::AnimationRequest{}.size.height())),
        QStringLiteral("WxH"));
    const QCommandLineOption cyclesOption(
        QStringLiteral("last-cycles"),
        QStringLiteral("Without --from/--to: the last N input periods of a sine run (default %1; 0: the whole run).")
            .arg(helpNumber(hsui::figurePeriods)),
        QStringLiteral("N"));
    const FigureOptions figure;
    const ScenarioOptions scenarioOptions;
    parser.addOptions({outOption, fpsOption, speedOption, sizeOption, cyclesOption, figure.views, figure.title,
                       figure.caption, figure.physical, figure.from, figure.to});
    scenarioOptions.addTo(parser);

    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "animate", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&outOption, &fpsOption, &speedOption, &sizeOption, &cyclesOption, &figure.views,
                                      &figure.title, &figure.caption, &figure.from, &figure.to}))
        return f;
    if (auto f = scenarioOptions.checkUsage(parser))
        return f;
    if (!parser.isSet(outOption) || parser.value(outOption).isEmpty())
        return Failure{kExitUsage, "animate: --out DIR|FILE.mp4|FILE.gif is required"};

    hsui::AnimationRequest request;
    request.target = parser.value(outOption);
    request.streams = Streams::Direct; // a video into a FIFO or a device is copied there whole
    request.format = hsui::animationFormatOf(request.target);
    if (request.format != hsui::AnimationFormat::PngSequence && hsui::ffmpegPath().isEmpty())
        return Failure{kExitUsage, "animate --out " + str(request.target) + ": " + hsui::ffmpegMissingMessage};
    if (parser.isSet(fpsOption))
        if (auto f = parsePositive("fps", parser.value(fpsOption), hsui::maxAnimationFps, request.fps))
            return f;
    if (parser.isSet(sizeOption))
        if (auto f = parseSize(parser.value(sizeOption), request.size))
            return f;
    double lastCycles = hsui::figurePeriods;
    if (parser.isSet(cyclesOption)) {
        bool ok = false;
        lastCycles = parser.value(cyclesOption).toDouble(&ok);
        if (!ok || !(lastCycles >= 0) || lastCycles > kMaxCycles)
            return Failure{kExitUsage, "--last-cycles " + str(parser.value(cyclesOption)) +
                                           ": expected a number of periods in [0, " + formatNumber(kMaxCycles) + "]"};
    }
    hsui::SlideViews views;
    views.servo = true;
    if (parser.isSet(figure.views)) {
        std::string error;
        const std::optional<hsui::SlideViews> chosen = hsui::parseViews(parser.value(figure.views), error);
        if (!chosen)
            return Failure{kExitUsage, "--views " + str(parser.value(figure.views)) + ": " + error};
        views = *chosen;
    }

    // The scenario; a --to beyond its end makes the run that long.
    Scenario scenario;
    std::string source;
    if (auto f = scenarioOptions.load(parser, exeDir, scenario, source))
        return f;
    if (!scenario.family.empty())
        err << kProgram << ": note: animate draws one run; the family of " << source << " ("
            << scenario.family.parameter << ") is not drawn\n";
    if (parser.isSet(figure.to)) {
        double to = 0;
        if (auto f = parseNumber("to", parser.value(figure.to), to))
            return f;
        if (to > scenario.effectiveDuration() && to <= kMaxDuration) {
            scenario.duration = to;
            scenario.cycles = 0;
            if (auto f = ScenarioOptions::checkRun(scenario, source))
                return f;
        }
    }
    // The preset the caption compares with: the named (or default) preset, none for a file.
    Parameters reference;
    QString presetName;
    if (!parser.isSet(scenarioOptions.scenarioFile)) {
        presetName = parser.isSet(scenarioOptions.preset) ? parser.value(scenarioOptions.preset)
                                                          : QString::fromUtf8(kDefaultPreset.data());
        reference = loadPreset(presetDirectory(exeDir), str(presetName)).scenario.parameters;
    }

    RunOutcome run;
    if (auto f = simulateScenario(scenario, run, &err, {}, {}, true))
        return f;
    for (const std::string& w : run.warnings)
        err << kProgram << ": warning: " << w << '\n';
    if (run.samples.empty())
        return Failure{kExitSimulation, "animate: the run produced no samples"};
    const double start = run.samples.front().t, end = run.samples.back().t;
    hsui::TimeWindow window;
    if (auto f =
            figure.range(parser, start, end, hsui::figureWindow(scenario.parameters, start, end, lastCycles), window))
        return f;

    hsui::Slide& slide = request.slide;
    slide.parameters = scenario.parameters;
    hsui::setViews(slide, views);
    slide.figure.units = figure.units(parser);
    slide.figure.window = window;
    slide.figure.curves.push_back({QString(), run.samples, run.events});
    slide.servoRun = run.samples;
    slide.cursor = true;
    slide.title = parser.isSet(figure.title) ? parser.value(figure.title) : QString::fromStdString(scenario.name);
    slide.caption = parser.isSet(figure.caption)
                        ? parser.value(figure.caption)
                        : hsui::parameterCaption(scenario.parameters, reference, presetName, slide.figure.units);
    request.speed = window.length() / 10.0;
    if (parser.isSet(speedOption))
        if (auto f = parsePositive("speed", parser.value(speedOption), kMaxDuration, request.speed))
            return f;

    std::string error;
    const std::optional<int> frames = hsui::animationFrames(request, error);
    if (!frames)
        return Failure{kExitUsage, "animate: " + error};
    ProgressBar bar(err, *frames);
    const hsui::AnimationResult result = hsui::exportAnimation(
        request, [&bar](int done, int) { bar.update(done); }, &InterruptScope::flag());
    bar.finish();
    if (auto f = InterruptScope::failure("while rendering the animation"))
        return f;
    if (!result.ok)
        return Failure{kExitUsage, "animate: " + result.message};
    out << result.message << " in " << fixed(result.seconds, 2) << " s (t = " << formatReadable(window.t0) << " to "
        << formatReadable(window.t1) << ", speed " << formatReadable(request.speed) << " per second of video)\n";
    return std::nullopt;
}

} // namespace hs::cli
