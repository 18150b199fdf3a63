// hydroservo-cli sweep: one scenario run for several values of one parameter (study.hpp runSweep,
// in parallel), written as one CSV per value, DIR/<KEY>=<value>.csv, each the same bytes as the
// plain run with --set KEY=value, and a summary table DIR/summary.csv with one row per value
// (study_io.hpp: the names of the members and the summary's columns, shared with the GUI's family
// export; study.hpp: the value list and the checks of each member). Without --param the family of
// the scenario is swept.
//
// Memory and time (memory_budget.hpp, cost_estimate.hpp): the files are written together once
// every run has finished, so the runs' samples are all held until then; what they will take is
// estimated before anything runs and refused beyond the cap (--max-memory) with the ways out.
// --summary-only writes summary.csv alone and drops each run's samples once it is analysed (one
// run per worker held at a time). A sweep expected to take longer than hs::kLongRunSeconds says so
// on stderr after its first half second.
//
//   hydroservo-cli sweep [--param KEY --values V1,V2,...] --out DIR [--summary-only]
//                        [--preset NAME | --scenario FILE] [--set KEY=VALUE]...
//                        [--duration T | --cycles N] [--output-step DT] [--max-memory SIZE]
#include "cli_commands.hpp"

#include "analysis.hpp"
#include "atomic_file.hpp"
#include "cost_estimate.hpp"
#include "csv.hpp"
#include "parameters.hpp"
#include "study.hpp"
#include "study_io.hpp"

#include <QCommandLineParser>
#include <QDir>

#include <string>
#include <vector>

namespace hs::cli {

std::optional<Failure> sweepCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err)
{
    const Clock::time_point start = Clock::now();
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("hydroservo-cli sweep: runs the scenario once per value of one parameter (in parallel) and "
                       "writes DIR/KEY=VALUE.csv per value and DIR/summary.csv. Without --param, sweeps the "
                       "scenario's family."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption param(QStringLiteral("param"),
                                   QStringLiteral("The parameter to vary (see --list-params)."), QStringLiteral("KEY"));
    const QCommandLineOption valuesOption(QStringLiteral("values"), QStringLiteral("Its values, comma-separated."),
                                          QStringLiteral("V1,V2,..."));
    const QCommandLineOption outDir(QStringLiteral("out"), QStringLiteral("Directory for the CSV files."),
                                    QStringLiteral("DIR"));
    const QCommandLineOption summaryOnly(
        QStringLiteral("summary-only"),
        QStringLiteral("Write DIR/summary.csv alone: each run's samples are dropped once analysed, so that a long "
                       "sweep holds one run per worker in memory instead of all of them."));
    const ScenarioOptions scenarioOptions;
    const MemoryOption memory;
    parser.addOptions({param, valuesOption, outDir, summaryOnly});
    scenarioOptions.addTo(parser);
    memory.addTo(parser);

    // Usage: parse errors, stray arguments, options given twice, a parameter without values.
    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "sweep", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&param, &valuesOption, &outDir}))
        return f;
    if (auto f = scenarioOptions.checkUsage(parser))
        return f;
    if (!parser.isSet(outDir))
        return Failure{kExitUsage, "sweep: --out DIR is required"};
    if (parser.isSet(param) != parser.isSet(valuesOption))
        return Failure{kExitUsage, "sweep: --param KEY and --values V1,V2,... go together"};

    Scenario base;
    std::string source;
    if (auto f = scenarioOptions.load(parser, exeDir, base, source))
        return f;

    // The swept parameter and its values: the options, or the scenario's family.
    std::string key;
    std::vector<double> values;
    if (parser.isSet(param)) {
        key = str(parser.value(param));
        const ParamSpec* spec = findParameter(key);
        if (!spec)
            return Failure{kExitUsage, "--param " + key + ": unknown parameter (see --list-params)"};
        const ValueList list = parseValueList(*spec, str(parser.value(valuesOption)));
        if (!list.error.empty())
            return Failure{kExitUsage, "--values " + str(parser.value(valuesOption)) + ": " + list.error};
        values = list.values;
    } else if (!base.family.empty()) {
        key = base.family.parameter;
        values = base.family.values;
    } else {
        return Failure{kExitUsage, "sweep: " + source + " has no family; give --param KEY --values V1,V2,..."};
    }
    const ParamSpec& spec = *findParameter(key);

    // Every member is checked (parameters and run length) before anything runs, then what the
    // runs will hold against the memory cap.
    for (double v : values)
        if (const SweepMember member = sweepMember(base, spec, v); !member.error.empty())
            return Failure{kExitUsage, "sweep " + memberFileStem(spec, v) + ": " + member.problem};
    MemoryCap cap;
    if (auto f = memory.read(parser, cap))
        return f;
    const bool keepSamples = !parser.isSet(summaryOnly);
    const std::size_t workers = studyWorkers();
    const MemoryEstimate need = sweepMemory(base, spec, values, keepSamples ? 0 : workers);
    if (!checkMemory("", need, cap, "").empty()) {
        const SweepLimits limits = sweepLimits(base, spec, values, cap, workers);
        std::vector<std::string> ways;
        if (limits.outputStep > 0)
            ways.push_back("a coarser --output-step (at least " + formatReadable(limits.outputStep) + ")");
        if (limits.values > 0 && limits.values < values.size())
            ways.push_back("fewer values (at most " + std::to_string(limits.values) + ")");
        if (limits.duration > 0)
            ways.push_back("a shorter --duration (at most " + formatReadable(limits.duration) + ")");
        if (keepSamples)
            ways.push_back("--summary-only (summary.csv alone, about " + formatBytes(limits.summaryOnly.bytes) + ": " +
                           limits.summaryOnly.detail + ")");
        std::string text;
        for (std::size_t i = 0; i < ways.size(); ++i)
            text += (i == 0 ? "use " : i + 1 == ways.size() ? " or " : ", ") + ways[i];
        text += std::string(text.empty() ? "" : "; or ") + "raise the cap with " + capWaysOut();
        if (auto f = checkMemoryCap("sweep: the " + std::to_string(values.size()) + " runs", need, cap, text))
            return f;
    }
    const QString dir = parser.value(outDir);
    if (auto f = prepareDirectory("out", dir))
        return f;

    // The runs, in parallel; their files and the summary, each written atomically. A long sweep
    // says so once, from the first half second of all its runs together.
    StudyOptions study;
    study.cancel = &InterruptScope::flag();
    study.keepSamples = keepSamples;
    std::optional<CostWatch> cost;
    const Clock::time_point runStart = Clock::now();
    study.tick = [&](const StudyMeter& m) {
        if (!cost)
            cost.emplace(m.total);
        if (cost->decided())
            return;
        if (const std::optional<CostEstimate> e = cost->observe(secondsSince(runStart), m.done, m.steps))
            err << kProgram
                << ": warning: " << costWarning("this sweep of " + std::to_string(values.size()) + " runs", *e)
                << std::endl;
    };
    const SweepResult result = runSweep(base, key, values, study);
    if (auto f = InterruptScope::failure("during the sweep"))
        return f;
    if (!result.error.empty())
        return Failure{kExitUsage, "sweep: " + result.error};
    // The files are written as one set: all of them, or none changed.
    std::optional<Failure> failed;
    FileSet files(Streams::Direct);
    std::vector<std::string> lines;
    for (const SweepRun& r : result.runs) {
        const std::string shown = memberFileStem(spec, r.value);
        if (r.status != AdvanceStatus::Ok) {
            if (!failed)
                failed = Failure{kExitSimulation, "sweep " + shown + ": simulation failed: " + r.message};
            continue;
        }
        if (keepSamples) {
            const std::string file = str(QDir(dir).filePath(QString::fromStdString(memberFileName(spec, r.value))));
            AtomicFile* csv = nullptr;
            if (std::string e = files.add(file, csv); !e.empty())
                return Failure{kExitUsage, e};
            writeCsv(csv->stream(), r.samples);
            lines.push_back(file + " (" + std::to_string(r.samples.size()) + " samples, stuck " +
                            fixed(100.0 * r.analysis.stuckFraction, 1) + " %)");
        }
        for (const std::string& warning : r.warnings)
            err << kProgram << ": warning: " << shown << ": " << warning << '\n';
    }
    const std::string summaryFile = str(QDir(dir).filePath(QStringLiteral("summary.csv")));
    AtomicFile* summaryOut = nullptr;
    if (std::string e = files.add(summaryFile, summaryOut); !e.empty())
        return Failure{kExitUsage, e};
    summaryOut->write(sweepSummaryCsv(result));
    if (auto f = InterruptScope::failure("while writing"))
        return f;
    if (std::string e = files.commit(); !e.empty())
        return Failure{kExitUsage, e};
    for (const std::string& line : lines)
        out << line << '\n';
    out << summaryFile << " (" << result.runs.size() << " runs of " << key << ", " << fixed(secondsSince(start), 2)
        << " s)\n";
    return failed;
}

} // namespace hs::cli
