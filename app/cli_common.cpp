// Pieces shared by hydroservo-cli's commands (see cli_common.hpp).
#include "cli_common.hpp"

#include "csv.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "simulator.hpp"

#include <QDir>
#include <QFileInfo>

#include <charconv>
#include <cmath>
#include <cstdio>

namespace hs::cli {

std::string fixed(double value, int decimals)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

std::optional<Failure> parsePositive(std::string_view option, const QString& text, double hi, double& out)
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

std::optional<Failure> parseCount(std::string_view option, const QString& text, int lo, int hi, int& out)
{
    const std::string s = str(text);
    int v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || v < lo || v > hi)
        return Failure{kExitUsage, "--" + std::string(option) + " " + s + ": must be a whole number in [" +
                                       std::to_string(lo) + ", " + std::to_string(hi) + "]"};
    out = v;
    return std::nullopt;
}

std::optional<Failure> checkSingle(const QCommandLineParser& parser,
                                   std::initializer_list<const QCommandLineOption*> options)
{
    for (const QCommandLineOption* option : options)
        if (parser.values(*option).size() > 1)
            return Failure{kExitUsage, "--" + str(option->names().first()) + " given more than once"};
    return std::nullopt;
}

// --- Output ---

std::string Output::displayName() const
{
    return toStdout() ? std::string("standard output")
                      : str(QFileInfo(QString::fromStdString(m_target)).absoluteFilePath());
}

std::optional<Failure> Output::open()
{
    if (toStdout())
        return std::nullopt;
    m_file = std::make_unique<QSaveFile>(QString::fromStdString(m_target));
    if (!m_file->open(QIODevice::WriteOnly))
        return Failure{kExitUsage, "cannot write " + m_target + ": " + str(m_file->errorString())};
    return std::nullopt;
}

void Output::write(std::string_view data)
{
    if (toStdout())
        m_out.write(data.data(), static_cast<std::streamsize>(data.size()));
    else if (m_file->write(data.data(), static_cast<qint64>(data.size())) != static_cast<qint64>(data.size()))
        m_writeFailed = true;
}

std::optional<Failure> Output::commit()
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

std::streamsize OutputBuffer::xsputn(const char* data, std::streamsize count)
{
    m_output.write(std::string_view(data, static_cast<std::size_t>(count)));
    return count;
}

OutputBuffer::int_type OutputBuffer::overflow(int_type c)
{
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
        const char ch = traits_type::to_char_type(c);
        m_output.write(std::string_view(&ch, 1));
    }
    return traits_type::not_eof(c);
}

void writeCsvTo(Output& output, std::span<const Sample> samples)
{
    OutputBuffer buffer(output);
    std::ostream stream(&buffer);
    writeCsv(stream, samples);
}

std::optional<Failure> writeFile(const std::string& target, std::string_view data, std::ostream& out)
{
    Output output(target, out);
    if (auto f = output.open())
        return f;
    output.write(data);
    return output.commit();
}

std::optional<Failure> prepareDirectory(std::string_view option, const QString& dir)
{
    const std::string shown = "--" + std::string(option) + " " + str(dir);
    if (dir.isEmpty())
        return Failure{kExitUsage, "--" + std::string(option) + ": expected a directory"};
    const QFileInfo info(dir);
    if (info.exists() && !info.isDir())
        return Failure{kExitUsage, shown + ": exists and is not a directory"};
    if (!info.exists() && !QDir().mkpath(dir))
        return Failure{kExitUsage, shown + ": cannot create the directory"};
    if (!QFileInfo(dir).isWritable())
        return Failure{kExitUsage, shown + ": the directory is not writable"};
    return std::nullopt;
}

// --- ScenarioOptions ---

void ScenarioOptions::addTo(QCommandLineParser& parser) const
{
    parser.addOptions({preset, scenarioFile, set});
    if (m_withRunLength)
        parser.addOptions({duration, cycles, outputStep});
}

std::optional<Failure> ScenarioOptions::checkUsage(const QCommandLineParser& parser) const
{
    if (auto f = checkSingle(parser, {&preset, &scenarioFile}))
        return f;
    if (parser.isSet(preset) && parser.isSet(scenarioFile))
        return Failure{kExitUsage, "--preset and --scenario exclude each other"};
    if (!m_withRunLength)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&duration, &cycles, &outputStep}))
        return f;
    if (parser.isSet(duration) && parser.isSet(cycles))
        return Failure{kExitUsage, "--duration and --cycles exclude each other"};
    return std::nullopt;
}

std::optional<Failure> ScenarioOptions::load(const QCommandLineParser& parser,
                                             const std::filesystem::path& exeDir, Scenario& scenario,
                                             std::string& source) const
{
    // The starting scenario: a file, a named preset, or the default preset.
    ScenarioResult loaded;
    if (parser.isSet(scenarioFile)) {
        source = str(parser.value(scenarioFile));
        loaded = loadScenarioFile(source);
    } else {
        const std::string name = parser.isSet(preset) ? str(parser.value(preset)) : std::string(kDefaultPreset);
        source = "preset " + name;
        loaded = loadPreset(presetDirectory(exeDir), name);
    }
    if (!loaded.error.empty())
        return Failure{kExitUsage, loaded.error};
    scenario = std::move(loaded.scenario);

    // --set, each checked against the table, then the whole set.
    Parameters& p = scenario.parameters;
    for (const QString& assignment : parser.values(set)) {
        const std::string text = str(assignment);
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0)
            return Failure{kExitUsage, "--set " + text + ": expected KEY=VALUE"};
        const std::string error =
            setFromText(p, std::string_view(text).substr(0, eq), std::string_view(text).substr(eq + 1));
        if (!error.empty())
            return Failure{kExitUsage, "--set " + text + ": " + error};
    }
    if (const auto problems = validate(p); !problems.empty()) {
        std::string joined;
        for (const auto& problem : problems)
            joined += (joined.empty() ? "" : "; ") + problem;
        return Failure{kExitUsage, (parser.isSet(set) ? "after --set: " : source + ": ") + joined};
    }

    // The length of the run and the output step.
    if (!m_withRunLength)
        return std::nullopt;
    if (parser.isSet(duration)) {
        if (auto f = parsePositive("duration", parser.value(duration), kMaxDuration, scenario.duration))
            return f;
        scenario.cycles = 0;
    }
    if (parser.isSet(cycles)) {
        if (auto f = parsePositive("cycles", parser.value(cycles), kMaxCycles, scenario.cycles))
            return f;
        scenario.duration = 0;
    }
    if (parser.isSet(outputStep))
        if (auto f = parsePositive("output-step", parser.value(outputStep), kMaxOutputStep, scenario.outputStep))
            return f;
    return checkRun(scenario, source);
}

std::optional<Failure> ScenarioOptions::checkRun(const Scenario& scenario, const std::string& source)
{
    const double length = scenario.effectiveDuration();
    const double step = scenario.effectiveOutputStep();
    if (!(length > 0))
        return Failure{kExitUsage, source + ": no duration (give --duration T or --cycles N)"};
    if (!(step > 0) || length / step > kMaxSamples)
        return Failure{kExitUsage, "duration " + formatNumber(length) + " / output step " + formatNumber(step) +
                                       " gives more than " + formatNumber(kMaxSamples) +
                                       " samples; raise --output-step"};
    return std::nullopt;
}

// --- runs ---

std::string simulationFailureMessage(const std::string& what, double t, const StateVector& x, Motion motion)
{
    return "simulation failed: " + what + " (last good state at t = " + formatNumber(t) + ": p1 = " +
           formatNumber(x[P1]) + ", p2 = " + formatNumber(x[P2]) + ", y = " + formatNumber(x[Y]) +
           ", v = " + formatNumber(x[V]) + ", " + std::string(motionName(motion)) + ")";
}

std::optional<Failure> simulateScenario(const Scenario& scenario, std::vector<Sample>& samples,
                                        std::vector<std::string>* warnings)
{
    SimulatorOptions options;
    options.outputStep = scenario.effectiveOutputStep();
    options.recordEvents = false;
    Simulator sim(scenario.parameters, options);
    const double length = scenario.effectiveDuration();
    samples.clear();
    samples.reserve(static_cast<std::size_t>(length / options.outputStep) + 2);
    const AdvanceResult result = sim.runTo(length, samples);
    if (warnings)
        *warnings = sim.warnings();
    if (result.status != AdvanceStatus::Ok)
        return Failure{kExitSimulation,
                       simulationFailureMessage(result.message, sim.time(), sim.state(), sim.mode().motion)};
    return std::nullopt;
}

int report(const std::optional<Failure>& failure, std::ostream& err)
{
    if (!failure)
        return kExitOk;
    // An empty message: already reported (by hydroservo-figures, for the figures subcommand).
    if (!failure->message.empty())
        err << kProgram << ": " << failure->message << std::endl;
    return failure->code;
}

} // namespace hs::cli
