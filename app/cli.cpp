// hydroservo-cli: reads a preset or scenario file, applies --set overrides, runs the Simulator for
// the requested time and writes the CSV of samples and a JSON summary (analysis figures, counters,
// events, warnings, wall time). Arguments are parsed with QCommandLineParser; every output file is
// replaced atomically with QSaveFile. Errors are one line on stderr and an exit code:
// 0 ok, 2 usage / parameter / scenario / output file, 3 simulation failure.
#include "cli.hpp"

#include "analysis.hpp"
#include "csv.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "scenario.hpp"
#include "simulator.hpp"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>
#include <QSaveFile>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <streambuf>
#include <string>
#include <vector>

namespace hs::cli {

namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kProgram = "hydroservo-cli";
constexpr std::string_view kStdStream = "-";
constexpr std::string_view kDefaultPreset = "default";
constexpr std::string_view kDefaultCsv = "hydroservo.csv";

// Limits of the run, the same as those of a scenario file (scenario.cpp), and a cap on the
// number of samples held in memory.
constexpr double kMaxSamples = 5e6;

// An error on its way to stderr: an exit code and one line of text.
struct Failure {
    int code = kExitUsage;
    std::string message;
};

std::string str(const QString& s)
{
    return s.toStdString();
}

double secondsSince(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// A number from option text, in (lo, hi], read locale-independently.
std::optional<Failure> parsePositive(std::string_view option, const QString& text, double hi,
                                     double& out)
{
    const std::string s = str(text);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v) || v <= 0 ||
        v > hi)
        return Failure{kExitUsage, "--" + std::string(option) + " " + s + ": must be a number in (0, " +
                                       formatNumber(hi) + "]"};
    out = v;
    return std::nullopt;
}

// One output: standard output ("-") or a file replaced atomically on commit(). Data written
// before a failed commit never reaches the target; an existing file stays as it was.
class Output {
public:
    Output(std::string target, std::ostream& out) : m_target(std::move(target)), m_out(out) {}

    bool toStdout() const { return m_target == kStdStream; }
    std::string displayName() const
    {
        return toStdout() ? std::string("standard output")
                          : str(QFileInfo(QString::fromStdString(m_target)).absoluteFilePath());
    }

    std::optional<Failure> open()
    {
        if (toStdout())
            return std::nullopt;
        m_file = std::make_unique<QSaveFile>(QString::fromStdString(m_target));
        if (!m_file->open(QIODevice::WriteOnly))
            return Failure{kExitUsage, "cannot write " + m_target + ": " + str(m_file->errorString())};
        return std::nullopt;
    }

    void write(std::string_view data)
    {
        if (toStdout())
            m_out.write(data.data(), static_cast<std::streamsize>(data.size()));
        else if (m_file->write(data.data(), static_cast<qint64>(data.size())) !=
                 static_cast<qint64>(data.size()))
            m_writeFailed = true;
    }

    std::optional<Failure> commit()
    {
        if (toStdout()) {
            m_out.flush();
            if (!m_out)
                return Failure{kExitUsage, "cannot write to standard output"};
            return std::nullopt;
        }
        if (m_writeFailed) {
            const std::string why = str(m_file->errorString());
            m_file->cancelWriting();
            m_file->commit();
            return Failure{kExitUsage, "cannot write " + m_target + ": " + why};
        }
        if (!m_file->commit())
            return Failure{kExitUsage, "cannot write " + m_target + ": " + str(m_file->errorString())};
        return std::nullopt;
    }

private:
    std::string m_target;
    std::ostream& m_out;
    std::unique_ptr<QSaveFile> m_file;
    bool m_writeFailed = false;
};

// A std::streambuf that hands every write to an Output, so that writeCsv can fill a QSaveFile.
class OutputBuffer : public std::streambuf {
public:
    explicit OutputBuffer(Output& output) : m_output(output) {}

protected:
    std::streamsize xsputn(const char* data, std::streamsize count) override
    {
        m_output.write(std::string_view(data, static_cast<std::size_t>(count)));
        return count;
    }
    int_type overflow(int_type c) override
    {
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            const char ch = traits_type::to_char_type(c);
            m_output.write(std::string_view(&ch, 1));
        }
        return traits_type::not_eof(c);
    }

private:
    Output& m_output;
};

void writeCsvTo(Output& output, const std::vector<Sample>& samples)
{
    OutputBuffer buffer(output);
    std::ostream stream(&buffer);
    writeCsv(stream, samples);
}

// --list-params: the parameter table in aligned columns.
void listParams(std::ostream& out)
{
    std::vector<std::array<std::string, 6>> rows;
    rows.push_back({"KEY", "SYMBOL", "UNIT", "DEFAULT", "RANGE", "DESCRIPTION"});
    for (const ParamSpec& spec : parameterTable()) {
        std::string defaultText, range;
        if (spec.isChoice()) {
            defaultText = spec.choices.at(static_cast<std::size_t>(spec.defaultValue));
            for (const auto& choice : spec.choices)
                range += (range.empty() ? "" : "|") + std::string(choice);
        } else {
            defaultText = formatNumber(spec.defaultValue);
            range = "[" + formatNumber(spec.minimum) + ", " + formatNumber(spec.maximum) + "]";
        }
        rows.push_back({std::string(spec.key), std::string(spec.symbol), std::string(spec.unit),
                        defaultText, range, std::string(spec.description)});
    }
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

Json fundamentalJson(const Fundamental& f)
{
    return Json{{"a1", f.a1}, {"b1", f.b1}, {"amplitude", f.amplitude}, {"phase", f.phase}};
}

// The summary: what was run, the analysis, the counters and events, warnings, wall time.
std::string summaryJson(const Scenario& scenario, const std::string& source, const Simulator& sim,
                        const std::vector<Sample>& samples, double simulationSeconds,
                        double totalSeconds)
{
    const Analysis a = analyse(samples, scenario.parameters);
    Json j;
    j["scenario"] = scenario.name;
    j["source"] = source;
    j["duration"] = scenario.effectiveDuration();
    j["output_step"] = sim.outputStep();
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

    j["analysis"] = {
        {"window_from", a.windowFrom},
        {"window_to", a.windowTo},
        {"omega", a.omega},
        {"whole_cycles", a.wholeCycles},
        {"velocity", fundamentalJson(a.velocity)},
        {"displacement", fundamentalJson(a.displacement)},
        {"pressure1", fundamentalJson(a.pressure1)},
        {"pressure2", fundamentalJson(a.pressure2)},
        {"peak_p1", a.peakP1},
        {"peak_p2", a.peakP2},
        {"min_p1", a.minP1},
        {"min_p2", a.minP2},
        {"peak_velocity", a.peakVelocity},
        {"min_velocity", a.minVelocity},
        {"peak_displacement", a.peakDisplacement},
        {"min_displacement", a.minDisplacement},
        {"stuck_fraction", a.stuckFraction},
        {"stick_phases", a.stickPhases},
        {"breakaways", a.breakaways},
        {"cavitation_time", a.cavitationTime},
        {"end_stop_contacts", a.endStopContacts},
        {"steady_state",
         {{"reached", a.steady.reached},
          {"after_cycles", a.steady.afterCycles},
          {"last_change", a.steady.lastChange}}},
    };

    const Counters& c = sim.counters();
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
    j["warnings"] = sim.warnings();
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
    std::optional<Failure> loadScenario(const QCommandLineParser& parser);
    std::optional<Failure> applyOverrides(const QCommandLineParser& parser);
    std::optional<Failure> simulate(Output& csv, Output* summary);

    std::filesystem::path m_exeDir;
    std::ostream& m_out;
    std::ostream& m_err;
    Clock::time_point m_start = Clock::now();
    Scenario m_scenario;
    std::string m_source;

    // Options, declared once.
    QCommandLineOption m_preset{QStringLiteral("preset"),
                                QStringLiteral("Start from the preset NAME (default: default)."),
                                QStringLiteral("NAME")};
    QCommandLineOption m_scenarioFile{QStringLiteral("scenario"),
                                      QStringLiteral("Start from the scenario file FILE (JSON)."),
                                      QStringLiteral("FILE")};
    QCommandLineOption m_set{QStringLiteral("set"),
                             QStringLiteral("Override a parameter (see --list-params); repeatable."),
                             QStringLiteral("KEY=VALUE")};
    QCommandLineOption m_duration{QStringLiteral("duration"),
                                  QStringLiteral("Simulated time T (nondimensional)."),
                                  QStringLiteral("T")};
    QCommandLineOption m_cycles{QStringLiteral("cycles"),
                                QStringLiteral("Simulate N periods of the input sine."),
                                QStringLiteral("N")};
    QCommandLineOption m_outputStep{
        QStringLiteral("output-step"),
        QStringLiteral("Time between output samples (default: 1/200 period, or 0.05 for step)."),
        QStringLiteral("DT")};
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
        "friction and stiction) and writes the samples as CSV."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption version = parser.addVersionOption();
    parser.addOptions({m_preset, m_scenarioFile, m_set, m_duration, m_cycles, m_outputStep, m_csv,
                       m_summary, m_saveScenario, m_listPresets, m_listParams});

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
    for (const auto* option : {&m_preset, &m_scenarioFile, &m_duration, &m_cycles, &m_outputStep,
                               &m_csv, &m_summary, &m_saveScenario}) {
        if (parser.values(*option).size() > 1)
            return Failure{kExitUsage, "--" + str(option->names().first()) + " given more than once"};
    }
    if (parser.isSet(m_preset) && parser.isSet(m_scenarioFile))
        return Failure{kExitUsage, "--preset and --scenario exclude each other"};
    if (parser.isSet(m_duration) && parser.isSet(m_cycles))
        return Failure{kExitUsage, "--duration and --cycles exclude each other"};

    // Listings end the program.
    if (parser.isSet(m_listParams) || parser.isSet(m_listPresets)) {
        if (parser.isSet(m_listParams))
            listParams(m_out);
        if (parser.isSet(m_listPresets))
            listPresetsTo(m_out, presetDirectory(m_exeDir));
        return std::nullopt;
    }

    if (auto f = loadScenario(parser))
        return f;
    if (auto f = applyOverrides(parser))
        return f;

    // Outputs are opened before the run, so that a bad path fails at once.
    const std::string csvTarget =
        parser.isSet(m_csv) ? str(parser.value(m_csv)) : std::string(kDefaultCsv);
    Output csv(csvTarget, m_out);
    std::optional<Output> summary;
    if (parser.isSet(m_summary))
        summary.emplace(str(parser.value(m_summary)), m_out);
    if (csv.toStdout() && summary && summary->toStdout())
        return Failure{kExitUsage, "--csv - and --summary - cannot both use standard output"};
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

// The starting scenario: a file, a named preset, or the default preset.
std::optional<Failure> Program::loadScenario(const QCommandLineParser& parser)
{
    ScenarioResult loaded;
    if (parser.isSet(m_scenarioFile)) {
        m_source = str(parser.value(m_scenarioFile));
        loaded = loadScenarioFile(m_source);
    } else {
        const std::string name =
            parser.isSet(m_preset) ? str(parser.value(m_preset)) : std::string(kDefaultPreset);
        m_source = "preset " + name;
        loaded = loadPreset(presetDirectory(m_exeDir), name);
    }
    if (!loaded.error.empty())
        return Failure{kExitUsage, loaded.error};
    m_scenario = std::move(loaded.scenario);
    return std::nullopt;
}

// --set, then --duration / --cycles / --output-step, then the checks of the whole run.
std::optional<Failure> Program::applyOverrides(const QCommandLineParser& parser)
{
    Parameters& p = m_scenario.parameters;
    for (const QString& assignment : parser.values(m_set)) {
        const std::string text = str(assignment);
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0)
            return Failure{kExitUsage, "--set " + text + ": expected KEY=VALUE"};
        const std::string error = setFromText(p, std::string_view(text).substr(0, eq),
                                              std::string_view(text).substr(eq + 1));
        if (!error.empty())
            return Failure{kExitUsage, "--set " + text + ": " + error};
    }
    if (const auto problems = validate(p); !problems.empty()) {
        std::string joined;
        for (const auto& problem : problems)
            joined += (joined.empty() ? "" : "; ") + problem;
        return Failure{kExitUsage, (parser.isSet(m_set) ? "after --set: " : m_source + ": ") + joined};
    }

    if (parser.isSet(m_duration)) {
        if (auto f = parsePositive("duration", parser.value(m_duration), kMaxDuration, m_scenario.duration))
            return f;
        m_scenario.cycles = 0;
    }
    if (parser.isSet(m_cycles)) {
        if (auto f = parsePositive("cycles", parser.value(m_cycles), kMaxCycles, m_scenario.cycles))
            return f;
        m_scenario.duration = 0;
    }
    if (parser.isSet(m_outputStep))
        if (auto f = parsePositive("output-step", parser.value(m_outputStep), kMaxOutputStep,
                                   m_scenario.outputStep))
            return f;

    const double duration = m_scenario.effectiveDuration();
    const double step = m_scenario.effectiveOutputStep();
    if (!(duration > 0))
        return Failure{kExitUsage, m_source + ": no duration (give --duration T or --cycles N)"};
    if (!(step > 0) || duration / step > kMaxSamples)
        return Failure{kExitUsage, "duration " + formatNumber(duration) + " / output step " +
                                       formatNumber(step) + " gives more than " +
                                       formatNumber(kMaxSamples) + " samples; raise --output-step"};
    return std::nullopt;
}

// Run, then write the CSV and the summary.
std::optional<Failure> Program::simulate(Output& csv, Output* summary)
{
    SimulatorOptions options;
    options.outputStep = m_scenario.effectiveOutputStep();
    options.recordEvents = false;
    Simulator sim(m_scenario.parameters, options);

    const double duration = m_scenario.effectiveDuration();
    std::vector<Sample> samples;
    samples.reserve(static_cast<std::size_t>(duration / options.outputStep) + 2);
    const Clock::time_point simStart = Clock::now();
    const AdvanceResult result = sim.runTo(duration, samples);
    const double simulationSeconds = secondsSince(simStart);
    if (result.status != AdvanceStatus::Ok) {
        const StateVector x = sim.state();
        return Failure{kExitSimulation,
                       "simulation failed: " + result.message + " (last good state at t = " +
                           formatNumber(sim.time()) + ": p1 = " + formatNumber(x[P1]) + ", p2 = " +
                           formatNumber(x[P2]) + ", y = " + formatNumber(x[Y]) + ", v = " +
                           formatNumber(x[V]) + ", " + std::string(motionName(sim.mode().motion)) +
                           ")"};
    }

    writeCsvTo(csv, samples);
    if (auto f = csv.commit())
        return f;
    if (summary) {
        summary->write(summaryJson(m_scenario, m_source, sim, samples, simulationSeconds,
                                   secondsSince(m_start)));
        if (auto f = summary->commit())
            return f;
    }

    // Where the CSV went: on stdout unless stdout carries data.
    if (!csv.toStdout()) {
        std::ostream& notice = (summary && summary->toStdout()) ? m_err : m_out;
        notice << "CSV written to " << csv.displayName() << " (" << samples.size() << " samples, t = 0 to "
               << formatNumber(duration) << ")\n";
    }
    for (const std::string& warning : sim.warnings())
        m_err << kProgram << ": warning: " << warning << '\n';
    return std::nullopt;
}

} // namespace

int run(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out,
        std::ostream& err)
{
    std::optional<Failure> failure;
    try {
        Program program(exeDir, out, err);
        failure = program.execute(arguments);
    } catch (const std::exception& e) {
        failure = Failure{kExitSimulation, std::string("internal error: ") + e.what()};
    }
    out.flush();
    if (!failure)
        return kExitOk;
    err << kProgram << ": " << failure->message << std::endl;
    return failure->code;
}

} // namespace hs::cli
