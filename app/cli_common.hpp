// Pieces shared by hydroservo-cli's commands (the plain run in cli.cpp and the subcommands sweep,
// freqresp and figures): errors as values, atomic outputs (hs::AtomicFile), the options that
// choose and adjust a scenario (--preset, --scenario, --set, --duration, --cycles, --output-step)
// and one simulated run with its failure message.
#pragma once

#include "atomic_file.hpp"
#include "cli.hpp"
#include "measurement.hpp"
#include "memory_budget.hpp"
#include "run_summary.hpp"
#include "scenario.hpp"
#include "signals.hpp"
#include "simulator.hpp"
#include "study.hpp"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>

#include <atomic>
#include <chrono>
#include <functional>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hs::cli {

inline constexpr std::string_view kProgram = "hydroservo-cli";
inline constexpr std::string_view kStdStream = "-";
inline constexpr std::string_view kDefaultPreset = "default";

using Clock = std::chrono::steady_clock;

// An error on its way to stderr: an exit code and one line of text. brokenPipe: the reader of
// standard output or of a pipe closed it (EPIPE): exit 141 (128 + SIGPIPE) without a message, as
// a program ended by SIGPIPE would, but only after every temporary was removed.
struct Failure {
    int code = kExitUsage;
    std::string message;
    bool brokenPipe = false;
};

inline std::string str(const QString& s)
{
    return s.toStdString();
}

// A default as --help shows it, formatted from its constant: "17", "0.1" (formatNumber), "1280x720".
inline QString helpNumber(double value)
{
    return QString::fromStdString(formatNumber(value));
}
inline QString helpSize(int width, int height)
{
    return QStringLiteral("%1x%2").arg(width).arg(height);
}
inline QString helpText(std::string_view text)
{
    return QString::fromUtf8(text.data(), static_cast<qsizetype>(text.size()));
}

inline double secondsSince(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// A number with a fixed count of decimals, for messages ("0.53").
std::string fixed(double value, int decimals);

// A number from option text, in (0, hi], read locale-independently.
std::optional<Failure> parsePositive(std::string_view option, const QString& text, double hi, double& out);
// A finite number, or a whole number, from option text (read locale-independently), for an option
// whose limits the model checks (e.g. hs::checkFrequencyLimits).
std::optional<Failure> parseNumber(std::string_view option, const QString& text, double& out);
std::optional<Failure> parseWhole(std::string_view option, const QString& text, int& out);
// A whole number from option text, in [lo, hi].
std::optional<Failure> parseCount(std::string_view option, const QString& text, int lo, int hi, int& out);

// Parse a subcommand's arguments: a parse error or a stray argument is a Failure naming the
// subcommand ("sweep: ... (see sweep --help)"); --help prints the help and sets helpShown.
std::optional<Failure> parseSubcommand(QCommandLineParser& parser, const QStringList& arguments, std::string_view name,
                                       const QCommandLineOption& help, std::ostream& out, bool& helpShown);

// Reject an option given more than once.
std::optional<Failure> checkSingle(const QCommandLineParser& parser,
                                   std::initializer_list<const QCommandLineOption*> options);

// One output: standard output ("-"), a file replaced atomically on commit() (hs::AtomicFile), or a
// stream written directly (a device such as /dev/null, a FIFO, /dev/stdout: hs::Streams::Direct).
// Data written to a file before a failed commit never reach it; an existing file stays as it was.
class Output {
public:
    Output(std::string target, std::ostream& out) : m_target(std::move(target)), m_out(out) {}

    bool toStdout() const { return m_target == kStdStream; }
    // "-", or (after open) a target that is the same file as standard output (/dev/stdout): the
    // command's notices then go to stderr.
    bool sharesStdout() const { return toStdout() || (m_file && m_file->sharesStandardOutput()); }
    // A regular file, replaced by publish() (not "-", not a stream).
    bool replacesFile() const { return m_file && !m_file->direct(); }
    std::string displayName() const;
    std::optional<Failure> open();
    void write(std::string_view data);
    // Where to stream the data (standard output, or the temporary file).
    std::ostream& stream();
    std::optional<Failure> commit();
    // The two halves of commit(): complete and sync the data, then replace the target.
    std::optional<Failure> finish();
    std::optional<Failure> publish();

private:
    std::string m_target;
    std::ostream& m_out;
    std::unique_ptr<AtomicFile> m_file;
};

// Outputs of one command committed together (null ones skipped), in order: every one finished
// (complete and synced) before any replaces its file, so that a failure (a full disk, Ctrl+C,
// named by `what`) leaves every file as it was; a rename that fails after others says which files
// were already replaced.
std::optional<Failure> commitTogether(std::initializer_list<Output*> outputs, std::string_view what);

// The samples as CSV (csv.hpp), into an opened Output.
void writeCsvTo(Output& output, std::span<const Sample> samples);

// A whole file written atomically: open, write, commit.
std::optional<Failure> writeFile(const std::string& target, std::string_view data, std::ostream& out);

// An output directory: created if missing, and refused with a message when it cannot be written.
std::optional<Failure> prepareDirectory(std::string_view option, const QString& dir);

// The options that choose a scenario and adjust it, declared once for every command.
class ScenarioOptions {
public:
    // Without the run length (--duration, --cycles, --output-step), for a command that decides it.
    explicit ScenarioOptions(bool withRunLength = true) : m_withRunLength(withRunLength) {}

    void addTo(QCommandLineParser& parser) const;
    // Options given twice, or together when they exclude each other.
    std::optional<Failure> checkUsage(const QCommandLineParser& parser) const;
    // The starting scenario (file, named preset, or the default preset), then --set, then
    // --duration / --cycles / --output-step, then the checks of the whole run.
    std::optional<Failure> load(const QCommandLineParser& parser, const std::filesystem::path& exeDir,
                                Scenario& scenario, std::string& source) const;
    // The run-level checks alone (duration, sample count), e.g. for each member of a family.
    static std::optional<Failure> checkRun(const Scenario& scenario, const std::string& source);

    QCommandLineOption preset{QStringLiteral("preset"),
                              QStringLiteral("Start from the preset NAME (default: default)."), QStringLiteral("NAME")};
    QCommandLineOption scenarioFile{QStringLiteral("scenario"),
                                    QStringLiteral("Start from the scenario file FILE (JSON)."),
                                    QStringLiteral("FILE")};
    QCommandLineOption set{QStringLiteral("set"),
                           QStringLiteral("Override a parameter (see --list-params); repeatable."),
                           QStringLiteral("KEY=VALUE")};
    QCommandLineOption setPhysical{
        QStringLiteral("set-physical"),
        QStringLiteral("Set a physical value in SI (see --list-params): a base constant (the load in SI stays), "
                       "or a load, valve or leakage quantity; after --set; repeatable."),
        QStringLiteral("KEY=VALUE")};
    QCommandLineOption duration{QStringLiteral("duration"), QStringLiteral("Simulated time T (nondimensional)."),
                                QStringLiteral("T")};
    QCommandLineOption cycles{QStringLiteral("cycles"), QStringLiteral("Simulate N periods of the input sine."),
                              QStringLiteral("N")};
    QCommandLineOption outputStep{
        QStringLiteral("output-step"),
        QStringLiteral("Time between output samples (default: 1/200 period, or 0.05 for step)."), QStringLiteral("DT")};

private:
    bool m_withRunLength = true;
};

// --max-memory SIZE, declared once for the commands that hold runs in memory (the plain run, sweep,
// freqresp, fit): the cap of memory_budget.hpp, else HYDROSERVO_MAX_MEMORY, else half of the
// memory available at start.
class MemoryOption {
public:
    void addTo(QCommandLineParser& parser) const { parser.addOption(option); }
    // The cap in force, or a usage failure for a bad SIZE (of the option or of the variable).
    std::optional<Failure> read(const QCommandLineParser& parser, MemoryCap& cap) const;

    QCommandLineOption option{
        QStringLiteral("max-memory"),
        QStringLiteral("Refuse a run or study that would hold more than SIZE in memory (bytes, or with K, M, G or T: "
                       "8G; 0: no cap). Default: $HYDROSERVO_MAX_MEMORY, else half of the memory available at start."),
        QStringLiteral("SIZE")};
};

// --threads N of the commands that run on the batch runner's workers (batch, map).
class ThreadsOption {
public:
    void addTo(QCommandLineParser& parser) const { parser.addOption(option); }
    // The workers to use: N in [1, 1024], or one per core without the option (hs::studyWorkers);
    // a usage failure for a bad N.
    std::optional<Failure> read(const QCommandLineParser& parser, unsigned& workers) const;

    QCommandLineOption option{QStringLiteral("threads"), QStringLiteral("Worker threads (default: one per core)."),
                              QStringLiteral("N")};
};

// A usage failure when the estimate is over the cap (hs::checkMemory's message), else nothing.
std::optional<Failure> checkMemoryCap(const std::string& what, const MemoryEstimate& estimate, const MemoryCap& cap,
                                      const std::string& waysOut);

// Ctrl+C (SIGINT) or SIGTERM while the scope is alive sets a flag instead of ending the process:
// the simulator stops between steps, nothing is committed (so no output is half-written), and the
// command exits 128 + the signal's number. A second signal ends the process at once; while a
// child named by setChild runs (hydroservo-figures), it kills the child's process group (its
// ffmpeg too) instead, so that nothing goes on writing, and the waiter removes what it left
// (a third signal ends the process at once). SIGPIPE is ignored meanwhile (a closed pipe is an EPIPE that the
// writer reports after removing its temporaries), and a write blocked on a stream gives up once
// the flag is set (hs::setStreamCancel). The previous handlers come back at the end of the scope.
class InterruptScope {
public:
    InterruptScope();
    ~InterruptScope();
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;
    static const std::atomic<bool>& flag();
    // The signal received (SIGINT or SIGTERM), or 0.
    static int signalNumber();
    // The running child whose process group a second signal kills (0: none).
    static void setChild(long processGroup);
    // Whether a second signal killed that child.
    static bool childKilled();
    // The Failure to report when interrupted, or nothing.
    static std::optional<Failure> failure(std::string_view what);
};

// The last of standard output flushed and checked (a full disk, a closed pipe, /dev/full): the
// Failure when it could not take the data.
std::optional<Failure> checkStandardOutput(std::ostream& out);

// A progress bar on stderr, drawn only when stderr is a terminal: the simulated time against the
// whole run, the share done, the elapsed time and an estimate of what is left (at most 10 redraws
// a second; erased at the end).
class ProgressBar {
public:
    // label: what is counted, before "x of total" ("t = " by default: simulated time).
    ProgressBar(std::ostream& err, double total, std::string label = "t = ");
    ~ProgressBar();
    void update(double t);
    void finish();

private:
    std::ostream& m_err;
    double m_total;
    std::string m_label;
    bool m_enabled;
    bool m_drawn = false;
    Clock::time_point m_start = Clock::now();
    Clock::time_point m_lastDraw{};
};

// Run one scenario (hs::runScenario) with Ctrl+C, and with the progress bar on *progress when
// given (slices of a thousandth of the run, and redrawn as the run goes, every 256 steps; the
// samples are the same bits as one run). With *progress, a run expected to take longer than
// hs::kLongRunSeconds says so there once, after its first half second (cost_estimate.hpp): a
// warning with the estimate and "Ctrl+C to stop". With a sink the samples go there as they come
// (RunOutcome::samples stays empty). A failure names the time and state; an interrupt is reported
// as InterruptScope::failure.
// `command`: input = measured's spool command (RunOptions::command). recordEvents: keep the
// run's events in RunOutcome::events (the figures' exact stuck shading).
std::optional<Failure> simulateScenario(const Scenario& scenario, RunOutcome& outcome, std::ostream* progress = nullptr,
                                        const std::function<void(const Sample&)>& sink = {},
                                        std::shared_ptr<const CommandTrace> command = {}, bool recordEvents = false);

// Read the measurement FILE (--measured) through the scenario's base: a refusal is a usage
// Failure ("PREFIX FILE: line N: reason"); Ctrl+C or SIGTERM during the read (a FIFO, a large
// file) ends it at once, reported as InterruptScope::failure.
std::optional<Failure> readMeasured(const std::string& file, const PhysicalBase& base, std::string_view prefix,
                                    Measurement& out);

// The message for a failed run, naming the last good time and state.

// Report a Failure as run() does: one line on err, the exit code returned.
int report(const std::optional<Failure>& failure, std::ostream& err);

} // namespace hs::cli
