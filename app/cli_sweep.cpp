// hydroservo-cli sweep: one scenario run for several values of one parameter (study.hpp runSweep,
// in parallel), written as one CSV per value, DIR/<KEY>=<value>.csv, each the same bytes as the
// plain run with --set KEY=value, and a summary table DIR/summary.csv with one row per value
// (stuck fraction, fundamental of v, amplitude of y, extreme pressures, stick phases, cavitation
// time, end-stop contacts, steady state). Without --param the family of the scenario is swept.
//
//   hydroservo-cli sweep [--param KEY --values V1,V2,...] --out DIR
//                        [--preset NAME | --scenario FILE] [--set KEY=VALUE]...
//                        [--duration T | --cycles N] [--output-step DT]
#include "cli_commands.hpp"

#include "analysis.hpp"
#include "atomic_file.hpp"
#include "csv.hpp"
#include "parameters.hpp"
#include "study.hpp"

#include <QCommandLineParser>
#include <QDir>

#include <string>
#include <vector>

namespace hs::cli {

namespace {

// The values of --values, each read through the parameter table (a number, or a choice name).
std::optional<Failure> parseValues(const ParamSpec& spec, const QString& text, std::vector<double>& values)
{
    const std::string all = str(text);
    const QStringList items = text.split(QLatin1Char(','));
    for (const QString& item : items) {
        const std::string one = str(item.trimmed());
        if (one.empty())
            return Failure{kExitUsage, "--values " + all + ": an empty value (expected V1,V2,...)"};
        const ParseResult parsed = parseValue(spec, one);
        if (!parsed.error.empty())
            return Failure{kExitUsage, "--values " + all + ": " + parsed.error};
        if (std::string e = checkRange(spec, parsed.value); !e.empty())
            return Failure{kExitUsage, "--values " + all + ": " + e};
        values.push_back(parsed.value);
    }
    return std::nullopt;
}

// One row of the summary table.
std::string summaryRow(const std::string& valueText, const Analysis& a)
{
    const std::vector<std::string> cells = {
        valueText,
        formatNumber(a.stuckFraction),
        formatNumber(a.velocity.amplitude),
        formatNumber(a.velocity.phase),
        formatNumber(a.displacement.amplitude),
        formatNumber(a.peakP1),
        formatNumber(a.minP1),
        formatNumber(a.peakP2),
        formatNumber(a.minP2),
        std::to_string(a.stickPhases),
        std::to_string(a.breakaways),
        formatNumber(a.cavitationTime),
        std::to_string(a.endStopContacts),
        a.steady.reached ? "1" : "0",
    };
    std::string row;
    for (const std::string& cell : cells)
        row += (row.empty() ? "" : ",") + cell;
    return row + "\n";
}

std::string summaryHeader(std::string_view key)
{
    return std::string(key) +
           ",stuck_fraction,v_amplitude,v_phase,y_amplitude,peak_p1,min_p1,peak_p2,min_p2,stick_phases,"
           "breakaways,cavitation_time,end_stop_contacts,steady\n";
}

} // namespace

std::optional<Failure> sweepCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                    std::ostream& out, std::ostream& err)
{
    const Clock::time_point start = Clock::now();
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "hydroservo-cli sweep: runs the scenario once per value of one parameter (in parallel) and "
        "writes DIR/KEY=VALUE.csv per value and DIR/summary.csv. Without --param, sweeps the "
        "scenario's family."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption param(QStringLiteral("param"),
                                   QStringLiteral("The parameter to vary (see --list-params)."),
                                   QStringLiteral("KEY"));
    const QCommandLineOption valuesOption(QStringLiteral("values"),
                                          QStringLiteral("Its values, comma-separated."),
                                          QStringLiteral("V1,V2,..."));
    const QCommandLineOption outDir(QStringLiteral("out"), QStringLiteral("Directory for the CSV files."),
                                    QStringLiteral("DIR"));
    const ScenarioOptions scenarioOptions;
    parser.addOptions({param, valuesOption, outDir});
    scenarioOptions.addTo(parser);

    // Usage: parse errors, stray arguments, options given twice, a parameter without values.
    if (!parser.parse(arguments))
        return Failure{kExitUsage, "sweep: " + str(parser.errorText()) + " (see sweep --help)"};
    if (parser.isSet(help)) {
        out << str(parser.helpText());
        return std::nullopt;
    }
    if (!parser.positionalArguments().isEmpty())
        return Failure{kExitUsage, "sweep: unexpected argument '" + str(parser.positionalArguments().first()) +
                                       "' (see sweep --help)"};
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
        if (auto f = parseValues(*spec, parser.value(valuesOption), values))
            return f;
    } else if (!base.family.empty()) {
        key = base.family.parameter;
        values = base.family.values;
    } else {
        return Failure{kExitUsage, "sweep: " + source +
                                       " has no family; give --param KEY --values V1,V2,..."};
    }
    const ParamSpec& spec = *findParameter(key);

    // Every member is checked (parameters and run length) before anything runs.
    std::vector<std::string> valueTexts;
    for (double v : values) {
        Scenario member = base;
        member.family = {};
        setValue(member.parameters, spec, v);
        const std::string shown = key + "=" + formatValue(member.parameters, spec);
        if (const auto problems = validate(member.parameters); !problems.empty())
            return Failure{kExitUsage, "sweep " + shown + ": " + problems.front()};
        if (auto f = ScenarioOptions::checkRun(member, "sweep " + shown))
            return f;
        valueTexts.push_back(formatValue(member.parameters, spec));
    }
    const QString dir = parser.value(outDir);
    if (auto f = prepareDirectory("out", dir))
        return f;

    // The runs, in parallel; their files and the summary, each written atomically.
    StudyOptions study;
    study.cancel = &InterruptScope::flag();
    const SweepResult result = runSweep(base, key, values, study);
    if (auto f = InterruptScope::failure("during the sweep"))
        return f;
    if (!result.error.empty())
        return Failure{kExitUsage, "sweep: " + result.error};
    // The files are written as one set: all of them, or none changed.
    std::string summary = summaryHeader(key);
    std::optional<Failure> failed;
    FileSet files;
    std::vector<std::string> lines;
    for (const SweepRun& r : result.runs) {
        const std::string shown = key + "=" + valueTexts[r.index];
        if (r.status != AdvanceStatus::Ok) {
            if (!failed)
                failed = Failure{kExitSimulation, "sweep " + shown + ": simulation failed: " + r.message};
            continue;
        }
        const std::string file = str(QDir(dir).filePath(QString::fromStdString(shown + ".csv")));
        AtomicFile* csv = nullptr;
        if (std::string e = files.add(file, csv); !e.empty())
            return Failure{kExitUsage, e};
        writeCsv(csv->stream(), r.samples);
        summary += summaryRow(valueTexts[r.index], r.analysis);
        lines.push_back(file + " (" + std::to_string(r.samples.size()) + " samples, stuck " +
                        fixed(100.0 * r.analysis.stuckFraction, 1) + " %)");
        for (const std::string& warning : r.warnings)
            err << kProgram << ": warning: " << shown << ": " << warning << '\n';
    }
    const std::string summaryFile = str(QDir(dir).filePath(QStringLiteral("summary.csv")));
    AtomicFile* summaryOut = nullptr;
    if (std::string e = files.add(summaryFile, summaryOut); !e.empty())
        return Failure{kExitUsage, e};
    summaryOut->write(summary);
    if (auto f = InterruptScope::failure("while writing"))
        return f;
    if (std::string e = files.commit(); !e.empty())
        return Failure{kExitUsage, e};
    for (const std::string& line : lines)
        out << line << '\n';
    out << summaryFile << " (" << result.runs.size() << " runs of " << key << ", "
        << fixed(secondsSince(start), 2) << " s)\n";
    return failed;
}

} // namespace hs::cli
