// hydroservo-cli figures: renders presets headlessly to DIR/NAME.png (or .svg) with hs_render,
// looking like the GUI's four plots. Each preset is run as the plain run would run it; a preset
// with a family runs every member (in parallel, study.hpp runFamily) and draws one curve per member
// with a legend naming each member by its symbol ("M = 2", study_io.hpp memberLegend). A sine run
// shows its last periods (render/figurewindow.hpp, the window the GUI's family view shows too).
// Every file is written atomically; one line per figure is printed. Ctrl+C or SIGTERM (the
// InterruptScope of hydroservo-figures' main) stops between presets and runs and writes nothing.
//
//   hydroservo-cli figures --out DIR [--preset NAME]... [--format png|svg|pdf] [--size WxH] [--dpi N]
//                          [--views servo,v,y,p1,p2,friction,fv,phase] [--physical]
// With --views (or --physical) each figure is a slide (render/slide.hpp): the chosen views, the
// preset's name as title and its parameters as caption, the servo at the end of the window.
#include "cli_render.hpp"

#include "figurerenderer.hpp"
#include "figurewindow.hpp"
#include "slide.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "study.hpp"
#include "study_io.hpp"
#include "text.hpp"

#include <QCommandLineParser>
#include <QDir>
#include <QRegularExpression>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace hs::cli {

namespace {

// Without --dpi and --size.
constexpr double kDefaultDpi = 96;
constexpr QSize kDefaultSize{1600, 1000};

// The runs of one preset: its samples, one vector per member (one for a single run), and labels.
struct PresetRuns {
    std::vector<std::vector<Sample>> samples;
    std::vector<std::vector<Event>> events; // of a single run (a family's members keep none)
    std::vector<QString> labels;
    std::vector<std::string> warnings;
};

std::optional<Failure> runPreset(const std::string& name, const Scenario& scenario, PresetRuns& runs)
{
    if (scenario.family.empty()) {
        if (auto f = ScenarioOptions::checkRun(scenario, "preset " + name))
            return f;
        RunOutcome run;
        const std::optional<Failure> failed = simulateScenario(scenario, run, nullptr, {}, {}, true);
        runs.warnings = std::move(run.warnings);
        if (auto f = InterruptScope::failure("while running preset " + name))
            return f;
        if (failed)
            return Failure{failed->code, "preset " + name + ": " + failed->message};
        runs.samples.push_back(std::move(run.samples));
        runs.events.push_back(std::move(run.events));
        runs.labels.push_back(QString());
        return std::nullopt;
    }
    // Every member is checked by runFamily (hs::sweepMember) before anything runs.
    StudyOptions study;
    study.cancel = &InterruptScope::flag();
    SweepResult result = runFamily(scenario, study);
    if (auto f = InterruptScope::failure("while running preset " + name))
        return f;
    if (!result.error.empty())
        return Failure{kExitUsage, "preset " + name + ": " + result.error};
    const ParamSpec& spec = *findParameter(scenario.family.parameter);
    for (SweepRun& r : result.runs) {
        const std::string shown = memberLabel(spec, r.value);
        if (r.status != AdvanceStatus::Ok)
            return Failure{kExitSimulation, "preset " + name + ", " + shown + ": simulation failed: " + r.message};
        runs.samples.push_back(std::move(r.samples));
        runs.labels.push_back(QString::fromStdString(memberLegend(spec, r.value)));
        for (const std::string& w : r.warnings)
            runs.warnings.push_back(shown + ": " + w);
    }
    return std::nullopt;
}

} // namespace

std::optional<Failure> figuresCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                      std::ostream& out, std::ostream& err)
{
    const Clock::time_point start = Clock::now();
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("hydroservo-cli figures: runs every preset (or the named ones) and renders the four plots "
                       "(velocity, displacement, P1, P2) to DIR/NAME.png, without a display."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption outDir(QStringLiteral("out"), QStringLiteral("Directory for the figures."),
                                    QStringLiteral("DIR"));
    const QCommandLineOption presetOption(QStringLiteral("preset"),
                                          QStringLiteral("Render only this preset; repeatable (default: all)."),
                                          QStringLiteral("NAME"));
    const QCommandLineOption formatOption(QStringLiteral("format"), QStringLiteral("png (default), svg or pdf."),
                                          QStringLiteral("png|svg|pdf"));
    const QCommandLineOption dpiOption(
        QStringLiteral("dpi"),
        QStringLiteral("Resolution written into a PNG and the page size of a PDF (default %1).")
            .arg(helpNumber(kDefaultDpi)),
        QStringLiteral("N"));
    const FigureOptions slideOptions;
    const QCommandLineOption sizeOption(QStringLiteral("size"),
                                        QStringLiteral("Figure size in pixels (default %1).")
                                            .arg(helpSize(kDefaultSize.width(), kDefaultSize.height())),
                                        QStringLiteral("WxH"));
    const QCommandLineOption cyclesOption(
        QStringLiteral("last-cycles"),
        QStringLiteral("For a sine input, show only the last N input periods, the steady state the paper's "
                       "figures show (default %1; 0 shows the whole run).")
            .arg(helpNumber(hsui::figurePeriods)),
        QStringLiteral("N"));
    parser.addOptions({outDir, presetOption, formatOption, sizeOption, cyclesOption, dpiOption, slideOptions.views,
                       slideOptions.physical});

    // Usage: parse errors, stray arguments, options given twice, format and size.
    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "figures", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f =
            checkSingle(parser, {&outDir, &formatOption, &sizeOption, &cyclesOption, &dpiOption, &slideOptions.views}))
        return f;
    double dpi = kDefaultDpi;
    if (parser.isSet(dpiOption))
        if (auto f = parsePositive("dpi", parser.value(dpiOption), hsui::maxSlideDpi, dpi))
            return f;
    const bool asSlide = parser.isSet(slideOptions.views) || parser.isSet(slideOptions.physical);
    hsui::SlideViews views;
    if (parser.isSet(slideOptions.views)) {
        std::string error;
        const std::optional<hsui::SlideViews> chosen = hsui::parseViews(parser.value(slideOptions.views), error);
        if (!chosen)
            return Failure{kExitUsage, "--views " + str(parser.value(slideOptions.views)) + ": " + error};
        views = *chosen;
    }
    double lastCycles = hsui::figurePeriods;
    if (parser.isSet(cyclesOption)) {
        bool ok = false;
        lastCycles = parser.value(cyclesOption).toDouble(&ok);
        if (!ok || !(lastCycles >= 0) || lastCycles > kMaxCycles)
            return Failure{kExitUsage, "--last-cycles " + str(parser.value(cyclesOption)) +
                                           ": expected a number of periods in [0, " + formatNumber(kMaxCycles) + "]"};
    }
    if (!parser.isSet(outDir))
        return Failure{kExitUsage, "figures: --out DIR is required"};
    hsui::FigureFormat format = hsui::FigureFormat::Png;
    if (parser.isSet(formatOption)) {
        const QString f = parser.value(formatOption);
        if (f == QLatin1String("svg"))
            format = hsui::FigureFormat::Svg;
        else if (f == QLatin1String("pdf"))
            format = hsui::FigureFormat::Pdf;
        else if (f != QLatin1String("png"))
            return Failure{kExitUsage, "--format " + str(f) + ": expected png, svg or pdf"};
    }
    QSize size = kDefaultSize;
    if (parser.isSet(sizeOption))
        if (auto f = parseSize(parser.value(sizeOption), size))
            return f;

    // The presets: the named ones (each must exist), or all of them.
    const std::filesystem::path presetDir = presetDirectory(exeDir);
    const std::vector<PresetInfo> available = listPresets(presetDir);
    std::vector<std::string> names;
    for (const QString& n : parser.values(presetOption)) {
        const std::string name = str(n);
        const bool known =
            std::any_of(available.begin(), available.end(), [&](const PresetInfo& p) { return p.name == name; });
        if (!known) {
            std::string list;
            for (const PresetInfo& p : available)
                list += (list.empty() ? "" : ", ") + p.name;
            return Failure{kExitUsage, "--preset " + name + ": no such preset in " + presetDir.string() +
                                           " (available: " + list + ")"};
        }
        names.push_back(name);
    }
    if (names.empty())
        for (const PresetInfo& p : available)
            names.push_back(p.name);
    if (names.empty())
        return Failure{kExitUsage, "figures: no presets in " + presetDir.string()};
    const QString dir = parser.value(outDir);
    if (auto f = prepareDirectory("out", dir))
        return f;

    // Each preset: load, run, draw; the files are written together at the end. Ctrl+C (or
    // SIGTERM) stops between presets and runs, and nothing is written.
    FileSet files(Streams::Direct);
    std::vector<std::string> lines;
    const char* extension = format == hsui::FigureFormat::Png   ? ".png"
                            : format == hsui::FigureFormat::Svg ? ".svg"
                                                                : ".pdf";
    for (const std::string& name : names) {
        if (auto f = InterruptScope::failure("before preset " + name))
            return f;
        const Clock::time_point figureStart = Clock::now();
        const ScenarioResult loaded = loadPreset(presetDir, name);
        if (!loaded.error.empty())
            return Failure{kExitUsage, loaded.error};
        PresetRuns runs;
        if (auto f = runPreset(name, loaded.scenario, runs))
            return f;

        hsui::Figure figure;
        figure.title = QString::fromStdString(loaded.scenario.name + " (" + name + ")");
        figure.subtitle = QString::fromStdString(loaded.scenario.description);
        // One window for all the runs: the base's last periods, ending where the longest ends.
        double runStart = std::numeric_limits<double>::infinity(), end = -runStart;
        for (const std::vector<Sample>& s : runs.samples)
            if (!s.empty()) {
                runStart = std::min(runStart, s.front().t);
                end = std::max(end, s.back().t);
            }
        if (end >= runStart)
            figure.window = hsui::figureWindow(loaded.scenario.parameters, runStart, end, lastCycles);
        for (std::size_t i = 0; i < runs.samples.size(); ++i)
            figure.curves.push_back(
                {runs.labels[i], runs.samples[i],
                 i < runs.events.size() ? std::span<const Event>(runs.events[i]) : std::span<const Event>{}});
        const QString file = QDir(dir).filePath(QString::fromStdString(name + extension));
        QByteArray bytes;
        if (asSlide) {
            // A slide: the chosen views, the preset as title, its parameters as caption.
            hsui::Slide slide;
            slide.parameters = loaded.scenario.parameters;
            hsui::setViews(slide, views);
            figure.units = slideOptions.units(parser);
            figure.panels = slide.figure.panels;
            figure.stictionLine = slide.figure.stictionLine;
            slide.title = figure.title;
            figure.title.clear();
            slide.caption = hsui::parameterCaption(loaded.scenario.parameters, loaded.scenario.parameters,
                                                   QString::fromStdString(name), figure.units);
            slide.figure = figure;
            slide.servoRun = runs.samples.front();
            slide.servoTime =
                figure.window ? figure.window->t1 : (slide.servoRun.empty() ? 0.0 : slide.servoRun.back().t);
            bytes = hsui::encodeSlide(slide, size, format, dpi);
        } else {
            bytes = hsui::encodeFigure(figure, size, format);
        }
        if (bytes.isEmpty())
            return Failure{kExitSimulation, "cannot encode the figure for " + str(file)};
        AtomicFile* output = nullptr;
        if (std::string e = files.add(str(file), output); !e.empty())
            return Failure{kExitUsage, e};
        output->write(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));

        lines.push_back(str(file) + ": " + printableText(loaded.scenario.name) + " (" +
                        std::to_string(runs.samples.size()) + (runs.samples.size() == 1 ? " run, " : " runs, ") +
                        fixed(secondsSince(figureStart), 2) + " s)");
        for (const std::string& w : runs.warnings)
            err << kProgram << ": warning: " << name << ": " << w << '\n';
    }
    // The figures replace their files together: all of them, or none.
    if (auto f = InterruptScope::failure("while drawing the figures"))
        return f;
    if (std::string e = files.commit(); !e.empty())
        return Failure{kExitUsage, e};
    for (const std::string& line : lines)
        out << line << '\n';
    out << names.size() << (names.size() == 1 ? " figure" : " figures") << " in " << fixed(secondsSince(start), 2)
        << " s\n";
    return std::nullopt;
}

} // namespace hs::cli
