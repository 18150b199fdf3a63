// Pieces shared by hydroservo-cli's commands (see cli_common.hpp).
#include "cli_common.hpp"

#include "cost_estimate.hpp"
#include "csv.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "simulator.hpp"
#include "text.hpp"
#include "units.hpp"

#include <QDir>
#include <QFileInfo>

#include <charconv>
#include <cmath>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <iostream>
#include <limits>
#include <cstdio>

#include <unistd.h>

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
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v) || v <= 0 || v > hi)
        return Failure{kExitUsage,
                       "--" + std::string(option) + " " + s + ": must be a number in (0, " + formatNumber(hi) + "]"};
    out = v;
    return std::nullopt;
}

std::optional<Failure> parseNumber(std::string_view option, const QString& text, double& out)
{
    const std::string s = str(text);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v))
        return Failure{kExitUsage, "--" + std::string(option) + " " + s + ": must be a number"};
    out = v;
    return std::nullopt;
}

std::optional<Failure> parseWhole(std::string_view option, const QString& text, int& out)
{
    return parseCount(option, text, std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), out);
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

std::optional<Failure> parseSubcommand(QCommandLineParser& parser, const QStringList& arguments, std::string_view name,
                                       const QCommandLineOption& help, std::ostream& out, bool& helpShown)
{
    const std::string command(name);
    helpShown = false;
    if (!parser.parse(arguments))
        return Failure{kExitUsage, command + ": " + str(parser.errorText()) + " (see " + command + " --help)"};
    if (parser.isSet(help)) {
        out << str(parser.helpText());
        helpShown = true;
        return std::nullopt;
    }
    if (!parser.positionalArguments().isEmpty())
        return Failure{kExitUsage, command + ": unexpected argument '" + str(parser.positionalArguments().first()) +
                                       "' (see " + command + " --help)"};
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
    m_file = std::make_unique<AtomicFile>(m_target, Streams::Direct);
    if (std::string error = m_file->open(); !error.empty()) {
        // Ctrl+C while a FIFO waited for its reader.
        if (auto f = InterruptScope::failure("while opening " + m_target))
            return f;
        return Failure{kExitUsage, error};
    }
    return std::nullopt;
}

void Output::write(std::string_view data)
{
    stream().write(data.data(), static_cast<std::streamsize>(data.size()));
}

std::ostream& Output::stream()
{
    return toStdout() ? m_out : m_file->stream();
}

std::optional<Failure> Output::commit()
{
    if (auto f = finish())
        return f;
    return publish();
}

std::optional<Failure> Output::publish()
{
    if (toStdout())
        return std::nullopt;
    if (std::string error = m_file->publish(); !error.empty())
        return Failure{kExitUsage, error};
    return std::nullopt;
}

std::optional<Failure> Output::finish()
{
    if (toStdout()) {
        // A write that failed while streaming left its errno; else the flush may fail now.
        int why = m_out ? 0 : errno;
        if (m_out) {
            errno = 0;
            m_out.flush();
            why = errno;
        }
        if (!m_out)
            return Failure{kExitUsage,
                           "cannot write to standard output" + (why != 0 ? ": " + errorText(why) : std::string()),
                           why == EPIPE};
        return std::nullopt;
    }
    if (std::string error = m_file->finish(); !error.empty())
        return Failure{kExitUsage, error, m_file->error() == EPIPE};
    return std::nullopt;
}

std::optional<Failure> commitTogether(std::initializer_list<Output*> outputs, std::string_view what)
{
    for (Output* output : outputs)
        if (output)
            if (auto f = output->finish()) {
                // A write that Ctrl+C cut short is the interrupt, not an error of its own.
                if (auto interrupted = InterruptScope::failure(what))
                    return interrupted;
                return f;
            }
    if (auto f = InterruptScope::failure(what))
        return f;
    std::string replaced;
    for (Output* output : outputs) {
        if (!output)
            continue;
        if (auto f = output->publish()) {
            f->message +=
                replaced.empty() ? std::string("; no other file was replaced") : "; already replaced: " + replaced;
            return f;
        }
        if (output->replacesFile())
            replaced += (replaced.empty() ? "" : ", ") + output->displayName();
    }
    return std::nullopt;
}

void writeCsvTo(Output& output, std::span<const Sample> samples)
{
    writeCsv(output.stream(), samples);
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
    parser.addOptions({preset, scenarioFile, set, setPhysical});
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

std::optional<Failure> ScenarioOptions::load(const QCommandLineParser& parser, const std::filesystem::path& exeDir,
                                             Scenario& scenario, std::string& source) const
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
    // --set-physical, in SI, each one edit of the scenario's base or load, the whole set checked
    // once after all of them (units.hpp setPhysicalAll).
    std::vector<PhysicalValue> physical;
    std::vector<std::string> physicalTexts;
    for (const QString& assignment : parser.values(setPhysical)) {
        const std::string text = str(assignment);
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0)
            return Failure{kExitUsage, "--set-physical " + text + ": expected KEY=VALUE"};
        const PhysicalKey* key = findPhysicalKey(std::string_view(text).substr(0, eq));
        if (!key) {
            std::string known;
            for (const PhysicalKey& k : physicalKeys())
                known += (known.empty() ? "" : ", ") + std::string(k.key);
            return Failure{kExitUsage, "--set-physical " + text + ": unknown physical key (known: " + known + ")"};
        }
        double value = 0;
        const std::string number = text.substr(eq + 1);
        const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
        if (number.empty() || ec != std::errc() || ptr != number.data() + number.size())
            return Failure{kExitUsage, "--set-physical " + text + ": expected a number in " + std::string(key->unit)};
        physical.push_back({key, value});
        physicalTexts.push_back(text);
    }
    if (!physical.empty()) {
        PhysicalBase base = scenario.base();
        const PhysicalKey* failed = nullptr;
        if (std::string error = setPhysicalAll(physical, base, p, &failed); !error.empty()) {
            std::string which;
            for (std::size_t i = 0; i < physical.size(); ++i)
                if (!failed || physical[i].key == failed)
                    which += (which.empty() ? "" : " ") + physicalTexts[i];
            return Failure{kExitUsage, "--set-physical " + which + ": " + error};
        }
        scenario.physical = base;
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
    if (std::string error = checkRunLength(scenario); !error.empty())
        return Failure{kExitUsage, source + ": " + error};
    return std::nullopt;
}

// --- memory ---

std::optional<Failure> ThreadsOption::read(const QCommandLineParser& parser, unsigned& workers) const
{
    int count = 0;
    if (parser.isSet(option)) {
        if (auto f = parseWhole("threads", parser.value(option), count))
            return f;
        if (count < 1 || count > 1024)
            return Failure{kExitUsage,
                           "--threads " + str(parser.value(option)) + ": expected a whole number in [1, 1024]"};
    }
    workers = static_cast<unsigned>(studyWorkers(static_cast<unsigned>(count)));
    return std::nullopt;
}

std::optional<Failure> MemoryOption::read(const QCommandLineParser& parser, MemoryCap& cap) const
{
    if (auto f = checkSingle(parser, {&option}))
        return f;
    cap = memoryCap(parser.isSet(option) ? str(parser.value(option)) : std::string(), "--max-memory");
    if (!cap.error.empty())
        return Failure{kExitUsage, cap.error};
    return std::nullopt;
}

std::optional<Failure> checkMemoryCap(const std::string& what, const MemoryEstimate& estimate, const MemoryCap& cap,
                                      const std::string& waysOut)
{
    if (std::string e = checkMemory(what, estimate, cap, waysOut); !e.empty())
        return Failure{kExitUsage, e};
    return std::nullopt;
}

// --- runs ---

// --- interrupts and progress ---

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
std::atomic<pid_t> g_childGroup{0};
struct sigaction g_previousInt {
}, g_previousTerm{}, g_previousPipe{};
static_assert(std::atomic<pid_t>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

std::atomic<bool> g_childKilled{false};

// The first signal asks the command to stop. A second one kills the process group of the child
// being waited for, whose waiter then cleans up at once; with no child (or at a third signal) it
// ends the process at once.
extern "C" void onInterrupt(int signo)
{
    if (g_interrupted.load()) {
        if (const pid_t group = g_childGroup.load(); group > 0 && !g_childKilled.load()) {
            ::kill(-group, SIGKILL);
            g_childKilled.store(true);
            return;
        }
        ::signal(signo, SIG_DFL);
        ::raise(signo);
        return;
    }
    g_signal.store(signo);
    g_interrupted.store(true);
}

} // namespace

InterruptScope::InterruptScope()
{
    g_interrupted.store(false);
    g_signal.store(0);
    g_childGroup.store(0);
    g_childKilled.store(false);
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &g_previousInt);
    ::sigaction(SIGTERM, &action, &g_previousTerm);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGPIPE, &ignore, &g_previousPipe);
    setStreamCancel(&g_interrupted);
}

InterruptScope::~InterruptScope()
{
    setStreamCancel(nullptr);
    ::sigaction(SIGINT, &g_previousInt, nullptr);
    ::sigaction(SIGTERM, &g_previousTerm, nullptr);
    ::sigaction(SIGPIPE, &g_previousPipe, nullptr);
}

const std::atomic<bool>& InterruptScope::flag()
{
    return g_interrupted;
}

int InterruptScope::signalNumber()
{
    return g_signal.load();
}

void InterruptScope::setChild(long processGroup)
{
    g_childKilled.store(false);
    g_childGroup.store(static_cast<pid_t>(processGroup));
}

bool InterruptScope::childKilled()
{
    return g_childKilled.load();
}

std::optional<Failure> checkStandardOutput(std::ostream& out)
{
    int why = out ? 0 : errno; // a write that failed before left its errno
    if (out) {
        errno = 0;
        out.flush();
        why = errno;
    }
    if (out)
        return std::nullopt;
    return Failure{kExitUsage, "cannot write to standard output" + (why != 0 ? ": " + errorText(why) : std::string()),
                   why == EPIPE};
}

std::optional<Failure> InterruptScope::failure(std::string_view what)
{
    if (!g_interrupted.load())
        return std::nullopt;
    const int signo = g_signal.load();
    return Failure{signo == SIGTERM ? 128 + SIGTERM : kExitInterrupted,
                   std::string("interrupted (") + (signo == SIGTERM ? "SIGTERM" : "Ctrl+C") + ") " + std::string(what) +
                       "; no output was written"};
}

ProgressBar::ProgressBar(std::ostream& err, double total, std::string label)
    : m_err(err), m_total(total), m_label(std::move(label)),
      m_enabled(&err == &std::cerr && ::isatty(STDERR_FILENO) == 1)
{
}

ProgressBar::~ProgressBar()
{
    finish();
}

void ProgressBar::update(double t)
{
    if (!m_enabled || !(m_total > 0))
        return;
    const Clock::time_point now = Clock::now();
    if (m_drawn && now - m_lastDraw < std::chrono::milliseconds(100))
        return;
    m_lastDraw = now;
    const double share = std::clamp(t / m_total, 0.0, 1.0);
    const double elapsed = secondsSince(m_start);
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(share * kWidth);
    std::string line = "\r[" + std::string(static_cast<std::size_t>(filled), '#') +
                       std::string(static_cast<std::size_t>(kWidth - filled), ' ') + "] " + fixed(100 * share, 1) +
                       " %  " + m_label + formatNumber(std::round(t * 1000) / 1000) + " of " + formatNumber(m_total) +
                       ", " + fixed(elapsed, 1) + " s";
    if (share > 0.01 && elapsed > 0.5)
        line += ", about " + fixed(elapsed * (1 - share) / share, 0) + " s left";
    line += "   ";
    m_err << line << std::flush;
    m_drawn = true;
}

void ProgressBar::finish()
{
    if (m_drawn)
        m_err << "\r\033[K" << std::flush;
    m_drawn = false;
}

std::optional<Failure> simulateScenario(const Scenario& scenario, RunOutcome& outcome, std::ostream* progress,
                                        const std::function<void(const Sample&)>& sink,
                                        std::shared_ptr<const CommandTrace> command, bool recordEvents)
{
    RunOptions options;
    options.command = std::move(command);
    options.recordEvents = recordEvents;
    options.cancel = &InterruptScope::flag();
    options.sink = sink;
    std::optional<ProgressBar> bar;
    const double length = scenario.effectiveDuration();
    CostWatch cost(length);
    const Clock::time_point start = Clock::now();
    if (progress) {
        bar.emplace(*progress, length);
        options.slice = std::max(length / 1000.0, scenario.effectiveOutputStep());
        options.progress = [&](double t) { bar->update(t); };
        options.watch = [&](double t, std::uint64_t attempts) {
            bar->update(std::min(t, length));
            if (cost.decided())
                return;
            if (const std::optional<CostEstimate> e = cost.observe(secondsSince(start), t, attempts)) {
                bar->finish();
                *progress << kProgram << ": warning: " << costWarning("this run", *e) << std::endl;
            }
        };
    }
    outcome = runScenario(scenario, options);
    if (bar)
        bar->finish();
    if (auto f = InterruptScope::failure("at t = " + formatNumber(outcome.time)))
        return f;
    if (!outcome.ok())
        return Failure{kExitSimulation,
                       simulationFailureMessage(outcome.message, outcome.time, outcome.state, outcome.motion)};
    return std::nullopt;
}

std::optional<Failure> readMeasured(const std::string& file, const PhysicalBase& base, std::string_view prefix,
                                    Measurement& out)
{
    MeasurementReadOptions options;
    options.cancel = &InterruptScope::flag();
    try {
        out = readMeasurementFile(file, base, options);
    } catch (const MeasurementError& e) {
        if (auto f = InterruptScope::failure("while reading the measurement"))
            return f;
        return Failure{kExitUsage, std::string(prefix) + e.what()};
    }
    return std::nullopt;
}

int report(const std::optional<Failure>& failure, std::ostream& err)
{
    if (!failure)
        return kExitOk;
    if (failure->brokenPipe)
        return kExitBrokenPipe;
    // An empty message: already reported (by hydroservo-figures, for the figures subcommand).
    if (!failure->message.empty())
        err << kProgram << ": " << printableText(failure->message) << std::endl; // file content escaped
    return failure->code;
}

} // namespace hs::cli
