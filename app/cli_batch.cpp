// hydroservo-cli batch: one scenario run once per row of an override CSV (batch.hpp runBatch, on
// a pool of worker threads), written as one summary row per override row, in the input order:
// the override cells as given, then the columns of run_summary.hpp (status, message, time,
// duration, output step, samples, every analysis measure of --summary, the counters, the events of
// each kind, the warnings). A row refused (a bad value, a run too long) or failed (a work cap, a
// failed step) has its status and message in its row and does not stop the batch; the command
// then exits 3 after writing the whole table, with a count on stderr.
//
//   hydroservo-cli batch --overrides ROWS.csv|- [--threads N] [--csv OUT.csv|-]
//                        [--preset NAME | --scenario FILE] [--set KEY=VALUE]... [--set-physical KEY=VALUE]...
//                        [--duration T | --cycles N] [--output-step DT] [--max-memory SIZE]
//
// The summaries only are kept: each worker analyses its run and drops its samples, so a batch
// holds one run per worker (the memory cap is checked against that before anything runs).
#include "cli_commands.hpp"

#include "batch.hpp"
#include "cost_estimate.hpp"
#include "memory_budget.hpp"
#include "parameters.hpp"
#include "text.hpp"

#include <QCommandLineParser>

#include <string>
#include <vector>

namespace hs::cli {

namespace {

constexpr std::string_view kDefaultCsv = "batch.csv";

} // namespace

std::optional<Failure> batchCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err)
{
    const Clock::time_point start = Clock::now();
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("hydroservo-cli batch: runs the scenario once per row of an override CSV (on worker threads) "
                       "and writes one summary row per run, in the input order. The CSV's header names the keys: "
                       "parameters, physical keys in SI (see --list-params), duration, cycles, output_step."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption overrides(
        QStringLiteral("overrides"),
        QStringLiteral("The override CSV (a header of keys, a row per run), or - for stdin."),
        QStringLiteral("ROWS.csv|-"));
    const QCommandLineOption csvOption(
        QStringLiteral("csv"),
        QStringLiteral("Write the summary table to FILE, or - for stdout (default: ./%1).").arg(helpText(kDefaultCsv)),
        QStringLiteral("FILE|-"));
    const ScenarioOptions scenarioOptions;
    const MemoryOption memory;
    const ThreadsOption threadsOption;
    parser.addOptions({overrides, csvOption});
    threadsOption.addTo(parser);
    scenarioOptions.addTo(parser);
    memory.addTo(parser);

    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "batch", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&overrides, &threadsOption.option, &csvOption}))
        return f;
    if (auto f = scenarioOptions.checkUsage(parser))
        return f;
    if (!parser.isSet(overrides))
        return Failure{kExitUsage, "batch: --overrides ROWS.csv is required (a header of keys, then a row per run)"};
    unsigned workers = 1;
    if (auto f = threadsOption.read(parser, workers))
        return f;

    Scenario base;
    std::string source;
    if (auto f = scenarioOptions.load(parser, exeDir, base, source))
        return f;

    const OverrideRead read = readOverrideFile(str(parser.value(overrides)));
    if (!read.error.empty())
        return Failure{kExitUsage, "--overrides " + read.error};
    const OverrideCases cases = applyOverrides(base, read.table);
    if (!cases.error.empty())
        return Failure{kExitUsage, "--overrides " + printableText(str(parser.value(overrides))) + ": " + cases.error};
    if (cases.cases.empty())
        return Failure{kExitUsage, "--overrides " + printableText(str(parser.value(overrides))) +
                                       ": no rows after the header (one row per run)"};

    MemoryCap cap;
    if (auto f = memory.read(parser, cap))
        return f;
    const MemoryEstimate need = batchMemory(cases.cases, false, workers);
    if (auto f = checkMemoryCap("batch: the runs going at once", need, cap,
                                "use a coarser output_step or fewer --threads; or raise the cap with " + capWaysOut()))
        return f;

    // The output is opened before the runs, so that a bad path fails at once.
    Output csv(parser.isSet(csvOption) ? str(parser.value(csvOption)) : std::string(kDefaultCsv), out);
    if (auto f = csv.open())
        return f;

    BatchOptions options;
    options.threads = workers;
    options.cancel = &InterruptScope::flag();
    std::optional<ProgressBar> bar;
    if (cases.cases.size() > 1) {
        bar.emplace(err, static_cast<double>(cases.cases.size()), "runs ");
        options.progress = [&](std::size_t done, std::size_t) { bar->update(static_cast<double>(done)); };
    }
    const BatchResult result = runBatch(cases.cases, options);
    if (bar)
        bar->finish();
    if (auto f = InterruptScope::failure("during the batch"))
        return f;

    // The table: the override keys, then the summary columns; a row per override row.
    std::string text;
    for (const std::string& key : read.table.keys)
        text += csvTextCell(key) + ',';
    const std::vector<RunColumn>& columns = runColumns();
    for (std::size_t c = 0; c < columns.size(); ++c)
        text += (c ? "," : "") + columns[c].name;
    text += '\n';
    std::size_t refused = 0, failed = 0;
    std::string firstProblem;
    for (std::size_t r = 0; r < result.runs.size(); ++r) {
        for (const std::string& cell : read.table.rows[r])
            text += csvTextCell(cell) + ',';
        const RunSummary& s = result.runs[r].summary;
        const std::vector<RunCell> cells = runRow(s);
        for (std::size_t c = 0; c < columns.size(); ++c)
            text += (c ? "," : "") + runCellText(columns[c], cells[c]);
        text += '\n';
        refused += s.status == RunStatus::Refused ? 1 : 0;
        failed += s.status == RunStatus::Failed ? 1 : 0;
        if (s.status != RunStatus::Ok && firstProblem.empty())
            firstProblem = s.message;
    }
    csv.write(text);
    if (auto f = commitTogether({&csv}, "while writing"))
        return f;

    std::ostream& notice = csv.sharesStdout() ? err : out;
    if (!csv.sharesStdout())
        notice << "CSV written to " << csv.displayName() << " (" << result.runs.size() << " runs on " << workers
               << (workers == 1 ? " thread, " : " threads, ") << fixed(secondsSince(start), 2) << " s)\n";
    if (refused + failed > 0)
        return Failure{kExitSimulation, "batch: " + std::to_string(refused) + " row(s) refused and " +
                                            std::to_string(failed) + " run(s) failed of " +
                                            std::to_string(result.runs.size()) +
                                            " (see the status and message "
                                            "columns); the first: " +
                                            firstProblem};
    return std::nullopt;
}

} // namespace hs::cli
