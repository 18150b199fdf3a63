// hydroservo-cli: reads a preset or scenario file, applies --set overrides, runs the Simulator for
// the requested time and writes the CSV of samples and a JSON summary (analysis figures, counters,
// events, warnings, wall time). Arguments are parsed with QCommandLineParser; every output file is
// replaced atomically (hs::AtomicFile). Errors are one line on stderr and an exit code:
// 0 ok, 2 usage / parameter / scenario / output file, 3 simulation failure. A first argument
// naming a subcommand (sweep, freqresp, figures) hands the rest to that command (cli_commands.hpp).
#include "cli.hpp"

#include "analysis.hpp"
#include "cli_commands.hpp"
#include "cli_common.hpp"
#include "csv.hpp"
#include "measurement.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "scenario.hpp"
#include "simulator.hpp"

#include <QCommandLineParser>
#include <QProcess>
#include <QCoreApplication>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace hs::cli {

namespace {

using Json = nlohmann::ordered_json;

constexpr std::string_view kDefaultCsv = "hydroservo.csv";

using Rows = std::vector<std::array<std::string, 6>>;

void printAligned(std::ostream& out, const Rows& rows)
{
    std::array<std::size_t, 6> width{};
    for (const auto& row : rows)
        for (std::size_t c = 0; c < row.size(); ++c)
            width[c] = std::max(width[c], row[c].size());
    for (const auto& row : rows) {
        std::string line;
        for (std::size_t c = 0; c + 1 < row.size(); ++c)
            line += row[c] + std::string(width[c] - row[c].size() + 2, ' ');
        line += row.back();
        out << line << '\n';
    }
}

// --list-params: the parameter table in aligned columns, then the physical keys (SI, default base).
void listParams(std::ostream& out)
{
    Rows rows;
    rows.push_back({"KEY", "SYMBOL", "UNIT", "DEFAULT", "RANGE", "DESCRIPTION"});
    for (const ParamSpec& spec : parameterTable()) {
        const std::string defaultText = spec.isChoice()
                                            ? std::string(spec.choices.at(static_cast<std::size_t>(spec.defaultValue)))
                                            : formatNumber(spec.defaultValue);
        const std::string range = rangeText(spec, RangeForm::Listing);
        rows.push_back({std::string(spec.key), std::string(spec.symbol), std::string(spec.unit),
                        defaultText, range, std::string(spec.description)});
    }
    printAligned(out, rows);

    out << "\nPhysical keys, in SI (the scenario's \"physical\" section, --set-physical); defaults and the ranges "
           "of the load keys at the default base:\n";
    const PhysicalBase base;
    const Parameters defaults;
    Rows physical;
    physical.push_back({"KEY", "SYMBOL", "UNIT", "DEFAULT", "RANGE", "DESCRIPTION"});
    for (const PhysicalKey& key : physicalKeys()) {
        const PhysicalRange r = physicalRange(key, base);
        const std::string range = "[" + formatReadable(r.minimum) + ", " + formatReadable(r.maximum) + "]";
        std::string description(key.description);
        if (key.parameter)
            description += " (sets " + std::string(specOf(key.parameter).key) + ")";
        physical.push_back({std::string(key.key), std::string(key.symbol), std::string(key.unit),
                            formatReadable(physicalValue(key, base, defaults)), range, description});
    }
    printAligned(out, physical);
}

// --list-presets: name and title, aligned.
void listPresetsTo(std::ostream& out, const std::filesystem::path& dir)
{
    const std::vector<PresetInfo> presets = listPresets(dir);
    std::size_t width = 4;
    for (const auto& p : presets)
        width = std::max(width, p.name.size());
    out << "Presets in " << dir.string() << ":\n";
    for (const auto& p : presets)
        out << "  " << p.name << std::string(width - p.name.size() + 2, ' ') << p.title << '\n';
    if (presets.empty())
        out << "  (none)\n";
}

// --measured: per signal of the measurement, the points compared, RMS (nondimensional, as the
// CSV) and R^2.
Json measurementJson(const Measurement& m, const MeasurementComparison& c)
{
    Json j;
    j["source"] = m.source;
    j["rows"] = m.size();
    for (std::size_t k = 0; k < measuredCount; ++k) {
        const SignalComparison& s = c.channels[k];
        if (s.present)
            j[std::string(measuredKey(static_cast<Measured>(k)))] = {
                {"points", s.points}, {"rms", s.rms}, {"r2", s.r2}, {"range", s.range}};
    }
    return j;
}

// The same as lines a person reads: "measured y (rig.csv): 2001 points, RMS 0.0123 = 0.00615 mm, R^2 0.9987".
void printComparison(std::ostream& out, const Measurement& m, const MeasurementComparison& c, const Scales& scales)
{
    for (std::size_t k = 0; k < measuredCount; ++k) {
        const SignalComparison& s = c.channels[k];
        if (!s.present)
            continue;
        const std::string_view key = measuredKey(static_cast<Measured>(k));
        const SignalSpec& signal = *findSignal(key);
        out << "measured " << key << " (" << m.source << "): " << s.points << " points, RMS "
            << formatReadable(s.rms);
        if (signal.dim != PhysicalDim::None)
            out << " = " << formatReadable(s.rms * scales.factor(signal.dim)) << ' ' << physicalUnit(signal.dim);
        out << ", R^2 " << formatReadable(s.r2) << '\n';
    }
}

// The summary: what was run, the analysis, the counters and events, warnings, wall time, and the
// comparison with a measurement when there is one.
std::string summaryJson(const Scenario& scenario, const std::string& source, const RunOutcome& run,
                        double simulationSeconds, double totalSeconds, const Json& measured)
{
    const std::vector<Sample>& samples = run.samples;
    const Analysis a = analyse(samples, scenario.parameters);
    Json j;
    j["scenario"] = scenario.name;
    j["source"] = source;
    j["duration"] = scenario.effectiveDuration();
    j["output_step"] = run.outputStep;
    j["samples"] = samples.size();
    j["wall_time_s"] = {{"simulation", simulationSeconds}, {"total", totalSeconds}};

    Json params = Json::object();
    for (const ParamSpec& spec : parameterTable()) {
        if (spec.isChoice())
            params[std::string(spec.key)] = formatValue(scenario.parameters, spec);
        else
            params[std::string(spec.key)] = getValue(scenario.parameters, spec);
    }
    j["parameters"] = std::move(params);
    // The scales of the scenario's physical base, in SI: a nondimensional value times its scale.
    const Scales scales = computeScales(scenario.base());
    j["scales"] = {{"time_s", scales.tc},          {"length_m", scales.length},
                   {"velocity_m_per_s", scales.velocity}, {"pressure_Pa", scales.pressure},
                   {"flow_m3_per_s", scales.qmax},  {"force_N", scales.force}};

    // The analysis object from the measure table: "velocity.amplitude" nests as velocity.amplitude.
    Json analysis = Json::object();
    for (const AnalysisMeasure& m : analysisMeasures()) {
        const double value = m.read(a);
        const Json entry = m.kind == MeasureKind::Flag    ? Json(value != 0)
                           : m.kind == MeasureKind::Count ? Json(static_cast<long long>(value))
                                                          : Json(value);
        std::string pointer = "/" + std::string(m.path);
        std::replace(pointer.begin(), pointer.end(), '.', '/');
        analysis[Json::json_pointer(pointer)] = entry;
    }
    j["analysis"] = std::move(analysis);

    const Counters& c = run.counters;
    j["counters"] = {
        {"accepted_steps", c.acceptedSteps}, {"rejected_steps", c.rejectedSteps},
        {"rhs_evaluations", c.rhsEvaluations}, {"restarts", c.restarts},
        {"chatter_warnings", c.chatterWarnings}, {"samples", c.samples},
        {"total_events", c.totalEvents()},
    };
    Json events = Json::object();
    for (int k = 0; k < static_cast<int>(EventKind::Count); ++k) {
        const auto kind = static_cast<EventKind>(k);
        events[std::string(eventKindName(kind))] = c.eventCount(kind);
    }
    j["events"] = std::move(events);
    j["warnings"] = run.warnings;
    if (!measured.is_null())
        j["measurement"] = measured;
    return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// The whole program; a Failure is reported by run().
class Program {
public:
    Program(const std::filesystem::path& exeDir, std::ostream& out, std::ostream& err)
        : m_exeDir(exeDir), m_out(out), m_err(err)
    {
    }

    std::optional<Failure> execute(const QStringList& arguments);

private:
    std::optional<Failure> simulate(Output& csv, Output* summary);
    bool m_stream = false;   // the samples go straight to the CSV file

    std::filesystem::path m_exeDir;
    std::ostream& m_out;
    std::ostream& m_err;
    Clock::time_point m_start = Clock::now();
    Scenario m_scenario;
    std::string m_source;
    std::optional<Measurement> m_measured;

    // Options, declared once.
    ScenarioOptions m_scenarioOptions;
    MemoryOption m_memory;
    QCommandLineOption m_csv{QStringLiteral("csv"),
                             QStringLiteral("Write the samples as CSV to FILE, or - for stdout "
                                            "(default: ./hydroservo.csv)."),
                             QStringLiteral("FILE|-")};
    QCommandLineOption m_summary{QStringLiteral("summary"),
                                 QStringLiteral("Write a JSON summary to FILE, or - for stdout."),
                                 QStringLiteral("FILE|-")};
    QCommandLineOption m_saveScenario{
        QStringLiteral("save-scenario"),
        QStringLiteral("Save the scenario actually run (with overrides) to FILE."),
        QStringLiteral("FILE")};
    QCommandLineOption m_measuredFile{
        QStringLiteral("measured"),
        QStringLiteral("Compare the run with the measurement FILE (CSV: t and any of y, v, p1, p2; units in "
                       "brackets through the scenario's physical base): RMS and R^2 per signal, also in --summary."),
        QStringLiteral("FILE")};
    QCommandLineOption m_listPresets{QStringLiteral("list-presets"),
                                     QStringLiteral("List the presets and exit.")};
    QCommandLineOption m_listParams{QStringLiteral("list-params"),
                                    QStringLiteral("List the parameters and exit.")};
};

std::optional<Failure> Program::execute(const QStringList& arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Simulates a hydraulic servo (servovalve, double-acting cylinder, load with Coulomb "
        "friction and stiction) and writes the samples as CSV.\n"
        "Subcommands (each with its own --help): sweep, freqresp, fit, figures, animate, lesson."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption version = parser.addVersionOption();
    m_scenarioOptions.addTo(parser);
    parser.addOptions({m_csv, m_summary, m_saveScenario, m_measuredFile, m_listPresets, m_listParams});
    m_memory.addTo(parser);

    // Usage checks: parse errors, stray arguments, options given twice or together.
    if (!parser.parse(arguments))
        return Failure{kExitUsage, str(parser.errorText()) + " (see --help)"};
    if (parser.isSet(help)) {
        m_out << str(parser.helpText());
        return std::nullopt;
    }
    if (parser.isSet(version)) {
        m_out << kProgram << ' ' << str(QCoreApplication::applicationVersion()) << '\n';
        return std::nullopt;
    }
    if (!parser.positionalArguments().isEmpty())
        return Failure{kExitUsage, "unexpected argument '" + str(parser.positionalArguments().first()) +
                                       "' (see --help)"};
    if (auto f = m_scenarioOptions.checkUsage(parser))
        return f;
    if (auto f = checkSingle(parser, {&m_csv, &m_summary, &m_saveScenario, &m_measuredFile}))
        return f;

    // Listings end the program.
    if (parser.isSet(m_listParams) || parser.isSet(m_listPresets)) {
        if (parser.isSet(m_listParams))
            listParams(m_out);
        if (parser.isSet(m_listPresets))
            listPresetsTo(m_out, presetDirectory(m_exeDir));
        return std::nullopt;
    }

    if (auto f = m_scenarioOptions.load(parser, m_exeDir, m_scenario, m_source))
        return f;
    // The measurement is read before the run (its units through the scenario's base).
    if (parser.isSet(m_measuredFile)) {
        try {
            m_measured = readMeasurementFile(str(parser.value(m_measuredFile)), m_scenario.base());
        } catch (const MeasurementError& e) {
            return Failure{kExitUsage, "--measured: " + std::string(e.what())};
        }
    }

    // Outputs are opened before the run, so that a bad path fails at once.
    const std::string csvTarget =
        parser.isSet(m_csv) ? str(parser.value(m_csv)) : std::string(kDefaultCsv);
    Output csv(csvTarget, m_out);
    std::optional<Output> summary;
    if (parser.isSet(m_summary))
        summary.emplace(str(parser.value(m_summary)), m_out);
    if (csv.toStdout() && summary && summary->toStdout())
        return Failure{kExitUsage, "--csv - and --summary - cannot both use standard output"};

    // The samples are streamed to a CSV file as they come, unless the summary, a measurement or
    // standard output (nothing reaches it from a run that fails) needs them held: then what they
    // will take is checked against the memory cap first.
    MemoryCap cap;
    if (auto f = m_memory.read(parser, cap))
        return f;
    m_stream = !csv.toStdout() && !summary && !m_measured;
    if (!m_stream) {
        const double step = m_scenario.effectiveOutputStep();
        const MemoryEstimate need = runMemory(m_scenario);
        const double ratio = cap.bytes > 0 ? need.bytes / static_cast<double>(cap.bytes) : 0;
        std::string waysOut = "use a coarser --output-step (at least " + formatReadable(roundUp3(step * ratio)) +
                              "), a shorter --duration (at most " +
                              formatReadable(roundDown3(m_scenario.effectiveDuration() / std::max(ratio, 1e-300))) +
                              "), or --csv FILE without --summary and --measured (the samples are then streamed to "
                              "the file, not held); or raise the cap with " + capWaysOut();
        if (auto f = checkMemoryCap("the run", need, cap, waysOut))
            return f;
    }
    if (auto f = csv.open())
        return f;
    if (summary)
        if (auto f = summary->open())
            return f;

    if (parser.isSet(m_saveScenario)) {
        Output saved(str(parser.value(m_saveScenario)), m_out);
        if (auto f = saved.open())
            return f;
        saved.write(serializeScenario(m_scenario));
        if (auto f = saved.commit())
            return f;
    }

    if (auto f = simulate(csv, summary ? &*summary : nullptr))
        return f;
    return std::nullopt;
}

// Run, then write the CSV and the summary.
std::optional<Failure> Program::simulate(Output& csv, Output* summary)
{
    const double duration = m_scenario.effectiveDuration();
    RunOutcome run;
    const Clock::time_point simStart = Clock::now();
    std::optional<CsvWriter> streamed;
    if (m_stream)
        streamed.emplace(csv.stream());
    const std::optional<Failure> failed =
        simulateScenario(m_scenario, run, &m_err,
                         streamed ? std::function<void(const Sample&)>([&](const Sample& s) { streamed->add(s); })
                                  : std::function<void(const Sample&)>());
    const double simulationSeconds = secondsSince(simStart);
    if (failed)
        return failed;
    const std::vector<Sample>& samples = run.samples;
    const std::size_t sampleCount = streamed ? streamed->rows() : samples.size();

    std::optional<MeasurementComparison> comparison;
    Json measured;
    if (m_measured) {
        comparison = compareToMeasurement(samples, *m_measured);
        measured = measurementJson(*m_measured, *comparison);
    }

    // Both outputs are complete and synced before either replaces its file.
    if (streamed)
        streamed->finish();
    else
        writeCsvTo(csv, samples);
    if (summary)
        summary->write(summaryJson(m_scenario, m_source, run, simulationSeconds, secondsSince(m_start), measured));
    if (auto f = csv.finish())
        return f;
    if (summary)
        if (auto f = summary->finish())
            return f;
    if (auto f = InterruptScope::failure("while writing"))
        return f;
    if (auto f = csv.publish())
        return f;
    if (summary)
        if (auto f = summary->publish())
            return Failure{f->code, f->message + " (the CSV " + csv.displayName() + " was written)"};

    // Where the CSV went: on stdout unless stdout carries data.
    if (!csv.toStdout()) {
        std::ostream& notice = (summary && summary->toStdout()) ? m_err : m_out;
        notice << "CSV written to " << csv.displayName() << " (" << sampleCount << " samples, t = 0 to "
               << formatNumber(duration) << ")\n";
    }
    if (comparison) {
        std::ostream& notice = (csv.toStdout() || (summary && summary->toStdout())) ? m_err : m_out;
        printComparison(notice, *m_measured, *comparison, computeScales(m_scenario.base()));
    }
    for (const std::string& warning : run.warnings)
        m_err << kProgram << ": warning: " << warning << '\n';
    return std::nullopt;
}

} // namespace

const Subcommand* findSubcommand(const QStringList& arguments)
{
    static constexpr std::array<Subcommand, 6> commands{{
        {"sweep", sweepCommand},
        {"freqresp", freqrespCommand},
        {"fit", fitCommand},
        {"figures", figuresViaHelper},
        {"animate", animateViaHelper},
        {"lesson", lessonCommand},
    }};
    if (arguments.size() < 2)
        return nullptr;
    const std::string first = str(arguments.at(1));
    for (const Subcommand& command : commands)
        if (command.name == first)
            return &command;
    return nullptr;
}

std::optional<Failure> figuresViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                        std::ostream& out, std::ostream& err)
{
    const std::filesystem::path helper = exeDir / "hydroservo-figures";
    if (!std::filesystem::exists(helper))
        return Failure{kExitUsage, "figures: " + helper.string() + " is missing (it is built and installed beside hydroservo-cli)"};
    out.flush();
    err.flush();
    QProcess process;
    process.setProcessChannelMode(QProcess::ForwardedChannels);
    process.setInputChannelMode(QProcess::ForwardedInputChannel);
    process.start(QString::fromStdString(helper.string()), arguments.mid(1));
    if (!process.waitForStarted(-1))
        return Failure{kExitUsage, "figures: cannot start " + helper.string() + ": " + str(process.errorString())};
    process.waitForFinished(-1);
    if (process.exitStatus() != QProcess::NormalExit)
        return Failure{kExitSimulation, "figures: " + helper.string() + " crashed"};
    if (process.exitCode() != 0)
        return Failure{process.exitCode(), {}}; // the helper has printed its own message
    return std::nullopt;
}

std::optional<Failure> animateViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                        std::ostream& out, std::ostream& err)
{
    QStringList forwarded = arguments;
    forwarded.insert(1, QStringLiteral("animate"));
    return figuresViaHelper(forwarded, exeDir, out, err);
}

int run(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out,
        std::ostream& err)
{
    std::optional<Failure> failure;
    const InterruptScope interrupts;
    try {
        // A subcommand gets the arguments without its own name.
        const Subcommand* command = findSubcommand(arguments);
        if (command) {
            QStringList rest = arguments;
            rest.removeAt(1);
            failure = command->run(rest, exeDir, out, err);
        } else {
            Program program(exeDir, out, err);
            failure = program.execute(arguments);
        }
    } catch (const std::exception& e) {
        failure = Failure{kExitSimulation, std::string("internal error: ") + e.what()};
    }
    // The last of standard output is checked too (a full disk, a closed pipe, /dev/full).
    int why = out ? 0 : errno; // a write that failed before left its errno
    if (out) {
        errno = 0;
        out.flush();
        why = errno;
    }
    if (!out && !failure)
        failure = Failure{kExitUsage, "cannot write to standard output" +
                                          (why != 0 ? ": " + errorText(why) : std::string())};
    return report(failure, err);
}

} // namespace hs::cli
