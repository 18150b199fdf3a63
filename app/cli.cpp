// hydroservo-cli: reads a preset or scenario file, applies --set overrides, runs the Simulator for
// the requested time and writes the CSV of samples and a JSON summary (analysis figures, counters,
// events, warnings, wall time). Arguments are parsed with QCommandLineParser; every output file is
// replaced atomically (hs::AtomicFile), the CSV, the summary and the saved scenario together after
// the run, and a device or a FIFO (/dev/null, /dev/stdout, a named pipe) is written directly.
// Errors are one line on stderr and an exit code: 0 ok, 2 usage / parameter / scenario / output
// file, 3 simulation failure, 130 / 143 interrupted, 141 a closed pipe. A first argument naming a
// subcommand (sweep, freqresp, figures, ...) hands the rest to that command (cli_commands.hpp);
// figures and animate run in hydroservo-figures, to which SIGINT and SIGTERM are passed on.
#include "cli.hpp"

#include "analysis.hpp"
#include "cli_commands.hpp"
#include "cli_common.hpp"
#include "csv.hpp"
#include "measurement.hpp"
#include "record_run.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "run_summary.hpp"
#include "scenario.hpp"
#include "simulator.hpp"
#include "text.hpp"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QProcess>
#include <QRegularExpression>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <csignal>
#include <sys/prctl.h>
#include <unistd.h>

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
        rows.push_back({std::string(spec.key), std::string(spec.symbol), std::string(spec.unit), defaultText, range,
                        std::string(spec.description)});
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
    const Scales scales = computeScales(base);
    out << "\nDerived at the default base: orifice coefficient B_v = " << formatReadable(scales.bv)
        << " m^2/(s sqrt(Pa)) (Q = B_v x sqrt(dp) through one land; C_d pi D sqrt(2/rho), or with rated_flow > 0 "
           "Q_N / (Z_max sqrt(dp_N / 2))), Q_max = "
        << formatReadable(scales.qmax * 6e4) << " l/min, T_c = " << formatReadable(scales.tc * 1e3)
        << " ms, rated flow at dp_N " << formatReadable(scales.ratedFlow * 6e4)
        << " l/min (flow_gain k_Q scales it: with physical units flow_gain is the "
           "valve's rated flow k_Q Q_N in l/min, fittable as rated_flow)\n";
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
        out << "  " << printableText(p.name) << std::string(width - p.name.size() + 2, ' ') << printableText(p.title)
            << '\n';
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
        out << "measured " << key << " (" << printableText(m.source) << "): " << s.points << " points, RMS "
            << formatReadable(s.rms);
        if (signal.dim != PhysicalDim::None)
            out << " = " << formatReadable(s.rms * scales.factor(signal.dim)) << ' ' << physicalUnit(signal.dim);
        out << ", R^2 " << formatReadable(s.r2) << '\n';
    }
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
    std::optional<Failure> simulate(Output& csv, Output* summary, Output* saved);
    bool m_stream = false; // the samples go straight to the CSV file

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
                                            "(default: ./%1).")
                                 .arg(helpText(kDefaultCsv)),
                             QStringLiteral("FILE|-")};
    QCommandLineOption m_summary{QStringLiteral("summary"),
                                 QStringLiteral("Write a JSON summary to FILE, or - for stdout."),
                                 QStringLiteral("FILE|-")};
    QCommandLineOption m_saveScenario{QStringLiteral("save-scenario"),
                                      QStringLiteral("Save the scenario actually run (with overrides) to FILE."),
                                      QStringLiteral("FILE")};
    QCommandLineOption m_measuredFile{
        QStringLiteral("measured"),
        QStringLiteral("Compare the run with the measurement FILE (CSV: t and any of y, v, p1, p2; units in "
                       "brackets through the scenario's physical base): RMS and R^2 per signal, also in --summary."),
        QStringLiteral("FILE")};
    QCommandLineOption m_listPresets{QStringLiteral("list-presets"), QStringLiteral("List the presets and exit.")};
    QCommandLineOption m_listParams{QStringLiteral("list-params"), QStringLiteral("List the parameters and exit.")};
};

std::optional<Failure> Program::execute(const QStringList& arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Simulates a hydraulic servo (servovalve, double-acting cylinder, load with Coulomb "
        "friction and stiction) and writes the samples as CSV.\n"
        "Subcommands (each with its own --help): sweep, batch, map, freqresp, fit, figures, animate, lesson."));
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
        return Failure{kExitUsage,
                       "unexpected argument '" + str(parser.positionalArguments().first()) + "' (see --help)"};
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
        Measurement m;
        if (auto f = readMeasured(str(parser.value(m_measuredFile)), m_scenario.base(), "--measured: ", m))
            return f;
        if (const std::string notice = unusedColumnsNotice(m); !notice.empty())
            m_err << kProgram << ": notice: " << notice << '\n';
        const RecordSpan span = recordSpan(m, m_scenario.effectiveDuration(), computeScales(m_scenario.base()));
        if (!span.error.empty())
            return Failure{kExitUsage, "--measured: " + span.error};
        if (!span.notice.empty())
            m_err << kProgram << ": notice: " << span.notice << '\n';
        m_measured = std::move(m);
    }
    // input = measured replays the record's spool command: it needs a record that has one.
    if (m_scenario.parameters.input == InputKind::Measured && (!m_measured || !m_measured->command)) {
        return Failure{kExitUsage, m_measured ? "input = measured: the record " + m_measured->source +
                                                    " has no spool command column (z, or u; nondimensional, in mm or "
                                                    "in % of the full travel)"
                                              : std::string("input = measured replays a record's spool command: give "
                                                            "--measured FILE with a column z or u")};
    }

    // Outputs are opened before the run, so that a bad path fails at once; they are written and
    // replaced together after it (simulate).
    const std::string csvTarget = parser.isSet(m_csv) ? str(parser.value(m_csv)) : std::string(kDefaultCsv);
    Output csv(csvTarget, m_out);
    std::optional<Output> summary, saved;
    if (parser.isSet(m_summary))
        summary.emplace(str(parser.value(m_summary)), m_out);
    if (parser.isSet(m_saveScenario))
        saved.emplace(str(parser.value(m_saveScenario)), m_out);
    if (csv.toStdout() && summary && summary->toStdout())
        return Failure{kExitUsage, "--csv - and --summary - cannot both use standard output"};
    // The samples are streamed to the CSV as they come (into its temporary file, committed with
    // the other outputs at the end), unless the summary, a measurement or standard output (nothing
    // reaches it from a run that fails) needs them held: then what they will take is checked
    // against the memory cap, before any output is opened (a FIFO's open waits for its reader),
    // and again once /dev/stdout and the like are known to be standard output.
    MemoryCap cap;
    if (auto f = m_memory.read(parser, cap))
        return f;
    const auto checkHeld = [&]() -> std::optional<Failure> {
        const double step = m_scenario.effectiveOutputStep();
        const MemoryEstimate need = runMemory(m_scenario);
        const double ratio = cap.bytes > 0 ? need.bytes / static_cast<double>(cap.bytes) : 0;
        std::string waysOut = "use a coarser --output-step (at least " + formatReadable(roundUp3(step * ratio)) +
                              "), a shorter --duration (at most " +
                              formatReadable(roundDown3(m_scenario.effectiveDuration() / std::max(ratio, 1e-300))) +
                              "), or --csv FILE without --summary and --measured (the samples are then streamed to "
                              "the file, not held); or raise the cap with " +
                              capWaysOut();
        return checkMemoryCap("the run", need, cap, waysOut);
    };
    m_stream = !csv.toStdout() && !summary && !m_measured;
    if (!m_stream)
        if (auto f = checkHeld())
            return f;
    for (Output* output : {&csv, summary ? &*summary : nullptr, saved ? &*saved : nullptr})
        if (output)
            if (auto f = output->open())
                return f;
    if (csv.sharesStdout() && summary && summary->sharesStdout())
        return Failure{kExitUsage, "--csv and --summary cannot both use standard output"};
    if (m_stream && csv.sharesStdout()) {
        m_stream = false;
        if (auto f = checkHeld())
            return f;
    }

    return simulate(csv, summary ? &*summary : nullptr, saved ? &*saved : nullptr);
}

// Run, then write the CSV, the summary and the scenario, all or none.
std::optional<Failure> Program::simulate(Output& csv, Output* summary, Output* saved)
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
                                  : std::function<void(const Sample&)>(),
                         m_measured ? m_measured->command : nullptr);
    const double simulationSeconds = secondsSince(simStart);
    if (failed)
        return failed;
    const std::vector<Sample>& samples = run.samples;
    const std::size_t sampleCount = streamed ? streamed->rows() : samples.size();

    std::optional<MeasurementComparison> comparison;
    Json measured;
    if (m_measured) {
        // At the record's own times: a second run sampled there (record_run.hpp).
        RunOptions atRecord;
        atRecord.recordEvents = false;
        atRecord.cancel = &InterruptScope::flag();
        const RecordRun recordRun = runAtRecordTimes(m_scenario, *m_measured, atRecord);
        if (auto f = InterruptScope::failure("during the comparison with the measurement"))
            return f;
        comparison = recordRun.outcome.ok() ? recordRun.comparison : compareToMeasurement(samples, *m_measured);
        measured = measurementJson(*m_measured, *comparison);
    }

    // Every output complete and synced before any replaces its file.
    if (streamed)
        streamed->finish();
    else
        writeCsvTo(csv, samples);
    if (summary)
        summary->write(summaryJson(m_scenario, m_source, run, samples, simulationSeconds, secondsSince(m_start),
                                   measured.is_null() ? std::string() : measured.dump()));
    if (saved)
        saved->write(serializeScenario(m_scenario));
    if (auto f = commitTogether({&csv, summary, saved}, "while writing"))
        return f;

    // Where the CSV went: on stdout unless stdout carries data.
    const bool stdoutCarriesData =
        csv.sharesStdout() || (summary && summary->sharesStdout()) || (saved && saved->sharesStdout());
    std::ostream& notice = stdoutCarriesData ? m_err : m_out;
    if (!csv.sharesStdout())
        notice << "CSV written to " << csv.displayName() << " (" << sampleCount << " samples, t = 0 to "
               << formatNumber(duration) << ")\n";
    if (comparison)
        printComparison(notice, *m_measured, *comparison, computeScales(m_scenario.base()));
    for (const std::string& warning : run.warnings)
        m_err << kProgram << ": warning: " << warning << '\n';
    return std::nullopt;
}

} // namespace

const Subcommand* findSubcommand(const QStringList& arguments)
{
    static constexpr std::array<Subcommand, 8> commands{{
        {"sweep", sweepCommand},
        {"batch", batchCommand},
        {"map", mapCommand},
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

namespace {

// The value of --out in a helper's arguments ("--out X" or "--out=X"), or empty.
QString outArgument(const QStringList& arguments)
{
    for (qsizetype i = 0; i < arguments.size(); ++i) {
        if (arguments[i] == QLatin1String("--out") && i + 1 < arguments.size())
            return arguments[i + 1];
        if (arguments[i].startsWith(QLatin1String("--out=")))
            return arguments[i].mid(6);
    }
    return {};
}

// What a helper that did not exit by itself (a crash, SIGKILL) left beside its outputs: the
// temporary files of hs::AtomicFile (.NAME.PID-N.tmp) and the temporary folders of an animation
// (.NAME.partial-PID-XXXXXX) in the --out folder and in the folder that holds --out. Returns how
// many were removed.
int removeHelperTemporaries(const QStringList& arguments, qint64 pid)
{
    const QString out = outArgument(arguments);
    if (out.isEmpty())
        return 0;
    const QString id = QString::number(pid);
    const QRegularExpression file(QStringLiteral("^\\..+\\.%1-\\d+\\.tmp$").arg(id));
    const QRegularExpression folder(QStringLiteral("^\\..+\\.partial-%1-[A-Za-z0-9]+$").arg(id));
    int removed = 0;
    const QFileInfo info(out);
    for (const QString& place : {info.absoluteFilePath(), info.absolutePath()}) {
        QDir dir(place);
        if (!QFileInfo(place).isDir())
            continue;
        for (const QFileInfo& entry :
             dir.entryInfoList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot | QDir::System)) {
            if (entry.isDir() && !entry.isSymLink() && folder.match(entry.fileName()).hasMatch())
                removed += QDir(entry.absoluteFilePath()).removeRecursively() ? 1 : 0;
            else if (!entry.isDir() && file.match(entry.fileName()).hasMatch())
                removed += QFile::remove(entry.absoluteFilePath()) ? 1 : 0;
        }
    }
    return removed;
}

} // namespace

// hydroservo-figures runs in a process group of its own: a terminal's Ctrl+C reaches this program
// alone, which forwards it (and SIGTERM) to the helper once and waits for it to clean up and exit
// 130 or 143; a second signal kills the helper's group (its ffmpeg too). Should the helper die
// without cleaning up (killed, crashed), the temporaries it left are removed here.
std::optional<Failure> figuresViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                        std::ostream& out, std::ostream& err)
{
    const std::filesystem::path helper = exeDir / "hydroservo-figures";
    const std::string name =
        arguments.size() > 1 && (arguments[1] == QLatin1String("animate") || arguments[1] == QLatin1String("map"))
            ? str(arguments[1])
            : "figures";
    if (!std::filesystem::exists(helper))
        return Failure{kExitUsage,
                       name + ": " + helper.string() + " is missing (it is built and installed beside hydroservo-cli)"};
    out.flush();
    err.flush();
    QProcess process;
    process.setProcessChannelMode(QProcess::ForwardedChannels);
    process.setInputChannelMode(QProcess::ForwardedInputChannel);
    const pid_t parent = ::getpid();
    process.setChildProcessModifier([parent] {
        ::setpgid(0, 0);
        // A background group may write to the terminal even with `stty tostop`.
        ::signal(SIGTTOU, SIG_IGN);
        // SIGPIPE as a program normally starts (this program ignores it meanwhile).
        ::signal(SIGPIPE, SIG_DFL);
        // Told to stop (SIGTERM: it cleans up) should this program die without forwarding.
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent)
            ::_exit(kExitSimulation);
    });
    process.start(QString::fromStdString(helper.string()), arguments.mid(1));
    if (!process.waitForStarted(-1))
        return Failure{kExitUsage, name + ": cannot start " + helper.string() + ": " + str(process.errorString())};
    const qint64 pid = process.processId();
    InterruptScope::setChild(static_cast<long>(pid));
    bool forwarded = false;
    while (!process.waitForFinished(50) && process.state() != QProcess::NotRunning)
        if (!forwarded && InterruptScope::flag().load()) {
            ::kill(static_cast<pid_t>(pid), InterruptScope::signalNumber());
            forwarded = true;
        }
    const bool killed = InterruptScope::childKilled();
    InterruptScope::setChild(0);
    if (process.exitStatus() != QProcess::NormalExit || killed) {
        const int removed = removeHelperTemporaries(arguments, pid);
        const std::string cleaned =
            std::string(killed ? " (a second signal killed it" : "") +
            (removed > 0 ? (killed ? "; " : " (") + std::string("the temporaries it left were removed)")
                         : (killed ? ")" : ""));
        if (auto f = InterruptScope::failure("while " + helper.filename().string() + " ran"))
            return Failure{f->code, name + ": " + f->message + cleaned};
        return Failure{kExitSimulation, name + ": " + helper.string() + " crashed" + cleaned};
    }
    if (process.exitCode() != 0) {
        removeHelperTemporaries(arguments, pid);
        return Failure{process.exitCode(), {}}; // the helper has printed its own message
    }
    return std::nullopt;
}

std::optional<Failure> animateViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                        std::ostream& out, std::ostream& err)
{
    QStringList forwarded = arguments;
    forwarded.insert(1, QStringLiteral("animate"));
    return figuresViaHelper(forwarded, exeDir, out, err);
}

std::optional<Failure> mapViaHelper(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err)
{
    QStringList forwarded = arguments;
    forwarded.insert(1, QStringLiteral("map"));
    return figuresViaHelper(forwarded, exeDir, out, err);
}

std::optional<Failure> mapCommand(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out,
                                  std::ostream& err)
{
    return mapCommandWith(arguments, exeDir, out, err, nullptr, &mapViaHelper);
}

int run(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out, std::ostream& err)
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
    if (auto f = checkStandardOutput(out); f && !failure)
        failure = f;
    return report(failure, err);
}

} // namespace hs::cli
