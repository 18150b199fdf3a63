// hydroservo-cli fit: the parameters named by --fit, identified from a measured record (fit.hpp:
// CRS2 over the bounds, then BOBYQA; standard errors and correlations from the Jacobian at the
// optimum). The start is the scenario (--preset / --scenario / --set); the bounds default to the
// table's ranges; every signal the measurement holds is matched with weight 1 / its range unless
// --weight says otherwise. The result goes to stdout as a table (value, std error, start, bounds,
// then the correlation matrix and the warnings), the JSON summary (--summary, the keys
// fit.parameters.KEY.{value,std_error,initial,bounds}, fit.cost, fit.evaluations, fit.converged,
// ...) and optionally the fitted run as CSV (--csv) and the fitted scenario (--save-scenario); every
// file is written atomically, all of them or none.
//
//   hydroservo-cli fit --measured FILE [--measured FILE]... --fit KEY[,KEY...] [--bounds KEY=LO:HI]...
//                      [--weight SIGNAL=W]... [--global crs2|direct-l|none] [--local bobyqa|sbplx|none]
//                      [--max-evaluations N] [--max-time S] [--summary FILE|-] [--csv FILE|-]
//                      [--save-scenario FILE] [--profile] [--preset NAME | --scenario FILE] [--set KEY=VALUE]...
#include "cli_commands.hpp"

#include "fit.hpp"
#include "fit_profile.hpp"
#include "fit_units.hpp"
#include "measurement.hpp"
#include "parameters.hpp"
#include "run_summary.hpp"

#include <QCommandLineParser>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace hs::cli {

namespace {

std::string shown(double v)
{
    if (!std::isfinite(v))
        return "-";
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

std::string pad(std::string s, std::size_t width)
{
    if (s.size() < width)
        s += std::string(width - s.size(), ' ');
    return s;
}

// One side of a profile interval: its value, "unbounded" or "-" (not completed).
std::string profileSide(double v, bool unbounded)
{
    return unbounded ? "unbounded" : shown(v);
}

// A stage's names (the default first, none last): "crs2 (default), direct-l or none" for the help,
// "crs2, direct-l, none" for a refusal.
std::string stageChoices(const std::vector<std::string_view>& names, bool help)
{
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) {
        text += i == 0 ? "" : !help ? ", " : i + 1 == names.size() ? " or " : ", ";
        text += names[i];
        text += help && i == 0 ? " (default)" : "";
    }
    return text;
}

// The result as a person reads it, in `units`.
void writeTable(const FitResult& r, const FitUnits& units, std::ostream& out)
{
    const bool profiled = !r.parameters.empty() && r.parameters.front().profile.done;
    out << pad("KEY", 18) << pad("VALUE", 14) << pad("STD ERROR", 14) << pad("CORRECTED", 14)
        << (profiled ? pad("PROFILE LOWER", 15) + pad("PROFILE UPPER", 15) : std::string()) << pad("START", 14)
        << pad("UNIT", 12) << "BOUNDS\n";
    for (const FitParameter& p : parametersInUnits(r, units))
        out << pad(p.key, 18) << pad(shown(p.value), 14) << pad(shown(p.stdError), 14)
            << pad(shown(p.stdErrorCorrected), 14)
            << (profiled ? pad(profileSide(p.profile.lower, p.profile.lowerUnbounded), 15) +
                               pad(profileSide(p.profile.upper, p.profile.upperUnbounded), 15)
                         : std::string())
            << pad(shown(p.initial), 14) << pad(units.unit(fitKeySpec(p.key)), 12) << '[' << shown(p.bounds.lo) << ", "
            << shown(p.bounds.hi) << ']' << (p.logScale ? " log" : "") << (p.atBound ? "  ON A BOUND" : "") << '\n';
    if (profiled)
        out << "profile: " << fixed(100 * r.parameters.front().profile.level, 0)
            << " % profile-likelihood intervals (the others fitted again at each point; chi-square threshold "
            << shown(r.parameters.front().profile.threshold) << ", residuals' AR(1) effective sample size)\n";
    if (r.parameters.size() > 1) {
        out << "correlation:\n" << pad("", 18);
        for (const FitParameter& p : r.parameters)
            out << pad(p.key, 10);
        out << '\n';
        for (std::size_t i = 0; i < r.parameters.size(); ++i) {
            out << pad(r.parameters[i].key, 18);
            for (double c : r.correlation[i])
                out << pad(std::isfinite(c) ? fixed(c, 3) : "-", 10);
            out << '\n';
        }
    }
    // The signals matched, with their weights and how close the fitted run comes (at the record's
    // times); with several records, per record.
    for (std::size_t ri = 0; ri < std::max<std::size_t>(r.records.size(), 1); ++ri) {
        const bool several = r.records.size() > 1;
        const auto& weights = several ? r.records[ri].weights : r.weights;
        const MeasurementComparison& comparison = several ? r.records[ri].comparison : r.comparison;
        if (several)
            out << "record " << ri + 1 << " " << r.records[ri].source << ":\n";
        for (std::size_t k = 0; k < measuredCount; ++k) {
            if (weights[k] <= 0)
                continue;
            const SignalComparison& c = comparison.channels[k];
            out << (several ? "  " : "") << "signal " << pad(std::string(measuredKey(static_cast<Measured>(k))), 4)
                << " weight " << shown(weights[k]) << ", " << c.points << " points, RMS " << shown(c.rms) << ", R^2 "
                << shown(c.r2) << '\n';
        }
    }
    out << "cost " << shown(r.cost) << " (start " << shown(r.initialCost) << "), " << r.evaluations << " evaluations, "
        << fixed(r.seconds, 2) << " s, " << (r.converged ? "converged" : "NOT converged") << ": " << r.message << '\n';
}

} // namespace

std::optional<Failure> fitCommand(const QStringList& arguments, const std::filesystem::path& exeDir, std::ostream& out,
                                  std::ostream& err)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "hydroservo-cli fit: identifies the parameters named by --fit from a measured record (CSV: t and any "
        "of y, v, p1, p2; units in brackets, e.g. t[s], y[mm], p1[bar]), starting from the scenario. "
        "Prints the fitted values with standard errors and correlations."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption measured(
        QStringLiteral("measured"),
        QStringLiteral("The measurement (CSV). Repeatable: several records fitted with one parameter set, each with "
                       "its own command and nuisance keys (time_offset@N, y_offset@N, y_initial@N, ...)."),
        QStringLiteral("FILE"));
    const QCommandLineOption fitKeys(
        QStringLiteral("fit"),
        QStringLiteral("The parameters to fit, comma-separated (numeric keys of "
                       "--list-params), e.g. coulomb,stiction,viscous; rated_flow (the "
                       "valve's rated flow in l/min, another name of flow_gain); and per record "
                       "time_offset (the record's lag behind the model, s), y_offset (the "
                       "position sensor's offset), y_initial, p1_initial, p2_initial: KEY "
                       "for every record, KEY@N for the N-th --measured only."),
        QStringLiteral("KEY[,KEY...]"));
    const QCommandLineOption bounds(QStringLiteral("bounds"),
                                    QStringLiteral("Bounds of a fitted key (default: start / 10 to start x 10, log "
                                                   "scale, clipped to the table's range; time_offset +-10 % of the "
                                                   "record's span, y_offset +-10 % of its y range); repeatable."),
                                    QStringLiteral("KEY=LO:HI"));
    const QCommandLineOption weight(QStringLiteral("weight"),
                                    QStringLiteral("Weight of a signal (y, v, p1, p2; default 1 / its range, 0: not "
                                                   "matched); repeatable."),
                                    QStringLiteral("SIGNAL=W"));
    const QCommandLineOption global(
        QStringLiteral("global"), QString::fromStdString("Global stage: " + stageChoices(fitGlobalNames(), true) + "."),
        QStringLiteral("ALG"));
    const QCommandLineOption local(QStringLiteral("local"),
                                   QString::fromStdString("Local stage: " + stageChoices(fitLocalNames(), true) + "."),
                                   QStringLiteral("ALG"));
    const QCommandLineOption maxEvaluations(
        QStringLiteral("max-evaluations"),
        QStringLiteral("Runs of both stages at most (default %1).").arg(FitOptions{}.maxEvaluations),
        QStringLiteral("N"));
    const QCommandLineOption maxTime(
        QStringLiteral("max-time"),
        QStringLiteral("Wall time of the whole fit at most, in s (default %1): the search, the run at the best point "
                       "and the Jacobian all stop at it.")
            .arg(FitOptions{}.maxSeconds),
        QStringLiteral("S"));
    const QCommandLineOption summaryOption(QStringLiteral("summary"),
                                           QStringLiteral("Write the JSON summary to FILE, or - for stdout."),
                                           QStringLiteral("FILE|-"));
    const QCommandLineOption csvOption(QStringLiteral("csv"),
                                       QStringLiteral("Write the fitted run as CSV to FILE, or - for stdout."),
                                       QStringLiteral("FILE|-"));
    const QCommandLineOption saveScenario(QStringLiteral("save-scenario"),
                                          QStringLiteral("Save the start scenario with the fitted values to FILE."),
                                          QStringLiteral("FILE"));
    const QCommandLineOption unitsOption(
        QStringLiteral("units"),
        QStringLiteral("Units of --bounds and of every value reported: physical (N, kg, N s/m, mm, bar, ... at the "
                       "scenario's physical base; the default when the scenario has a physical section or "
                       "--set-physical is given) or nondimensional (the default otherwise)."),
        QStringLiteral("physical|nondimensional"));
    const ScenarioOptions scenarioOptions(false);
    const MemoryOption memory;
    const QCommandLineOption profileOption(
        QStringLiteral("profile"),
        QStringLiteral("After the fit, a 95 % profile-likelihood interval per parameter (each held on a grid about its "
                       "value while the others are fitted again, until the cost rises by the chi-square threshold; "
                       "the sides in parallel): columns PROFILE LOWER / UPPER ('unbounded' when the cost does not "
                       "rise enough within the bounds), fit.parameters.KEY.profile in the summary. The time limit "
                       "--max-time holds for it again."));
    parser.addOptions({measured, fitKeys, bounds, weight, global, local, maxEvaluations, maxTime, summaryOption,
                       csvOption, saveScenario, unitsOption, profileOption});
    scenarioOptions.addTo(parser);
    memory.addTo(parser);

    // Usage.
    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "fit", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&fitKeys, &global, &local, &maxEvaluations, &maxTime, &summaryOption, &csvOption,
                                      &saveScenario, &unitsOption}))
        return f;
    if (auto f = scenarioOptions.checkUsage(parser))
        return f;
    if (!parser.isSet(measured))
        return Failure{kExitUsage, "fit: --measured FILE is required (a CSV with t and any of y, v, p1, p2)"};
    if (!parser.isSet(fitKeys))
        return Failure{kExitUsage, "fit: --fit KEY[,KEY...] is required (numeric keys of --list-params)"};

    FitProblem problem;
    std::string source;
    if (auto f = scenarioOptions.load(parser, exeDir, problem.start, source))
        return f;
    for (const QString& key : parser.value(fitKeys).split(','))
        problem.keys.push_back(str(key.trimmed()));
    bool physical = problem.start.physical.has_value();
    if (parser.isSet(unitsOption)) {
        const QString u = parser.value(unitsOption);
        if (u != QStringLiteral("physical") && u != QStringLiteral("nondimensional"))
            return Failure{kExitUsage, "--units " + str(u) + ": one of physical, nondimensional"};
        physical = u == QStringLiteral("physical");
    }
    const FitUnits units = fitUnits(problem.start, physical);
    for (const QString& text : parser.values(bounds)) {
        const BoundsText b = parseBoundsText(str(text));
        if (!b.error.empty())
            return Failure{kExitUsage, "--bounds " + b.error};
        FitBounds nondimensional = b.bounds;
        if (const ParamSpec* spec = parseFitKey(b.key).spec; spec && !spec->isChoice())
            if (std::string e = boundsFromUnits(*spec, b.bounds, units, nondimensional); !e.empty())
                return Failure{kExitUsage, "--" + e};
        problem.bounds.emplace_back(b.key, nondimensional);
    }
    for (const QString& text : parser.values(weight)) {
        const qsizetype eq = text.indexOf('=');
        const std::optional<Measured> signal = findMeasured(str(text.left(eq)));
        double w = 0;
        if (eq <= 0 || !signal)
            return Failure{kExitUsage, "--weight " + str(text) + ": expected SIGNAL=W with SIGNAL one of y, v, p1, p2"};
        if (auto f = parseNumber("weight", text.mid(eq + 1), w))
            return f;
        problem.weights[static_cast<std::size_t>(*signal)] = w;
    }
    if (parser.isSet(global)) {
        const auto g = findFitGlobal(str(parser.value(global)));
        if (!g)
            return Failure{kExitUsage, "--global " + str(parser.value(global)) + ": one of " +
                                           stageChoices(fitGlobalNames(), false)};
        problem.options.global = *g;
    }
    if (parser.isSet(local)) {
        const auto l = findFitLocal(str(parser.value(local)));
        if (!l)
            return Failure{kExitUsage,
                           "--local " + str(parser.value(local)) + ": one of " + stageChoices(fitLocalNames(), false)};
        problem.options.local = *l;
    }
    if (parser.isSet(maxEvaluations))
        if (auto f = parseCount("max-evaluations", parser.value(maxEvaluations), 1, kMaxFitEvaluations,
                                problem.options.maxEvaluations))
            return f;
    if (parser.isSet(maxTime))
        if (auto f = parsePositive("max-time", parser.value(maxTime), 86400, problem.options.maxSeconds))
            return f;

    // The measurement (units through the physical base), then the whole problem, before any run.
    const QStringList records = parser.values(measured);
    for (qsizetype i = 0; i < records.size(); ++i) {
        Measurement& m = i == 0 ? problem.measurement : problem.moreMeasurements.emplace_back();
        if (auto f = readMeasured(str(records[i]), problem.start.base(), "--measured ", m))
            return f;
        if (const std::string notice = unusedColumnsNotice(m); !notice.empty())
            err << kProgram << ": notice: " << notice << '\n';
    }
    if (std::string e = checkFitProblem(problem); !e.empty())
        return Failure{kExitUsage, "fit: " + e};
    MemoryCap cap;
    if (auto f = memory.read(parser, cap))
        return f;
    if (auto f = checkMemoryCap("fit: the runs", fitMemory(problem), cap,
                                "use a shorter measurement or a coarser one (the run's output step follows its "
                                "spacing); or raise the cap with " +
                                    capWaysOut()))
        return f;

    // Outputs opened before the search, so that a bad path fails at once.
    std::optional<Output> summary, csv, saved;
    if (parser.isSet(summaryOption))
        summary.emplace(str(parser.value(summaryOption)), out);
    if (parser.isSet(csvOption))
        csv.emplace(str(parser.value(csvOption)), out);
    if (parser.isSet(saveScenario))
        saved.emplace(str(parser.value(saveScenario)), out);
    if (summary && csv && summary->toStdout() && csv->toStdout())
        return Failure{kExitUsage, "--csv - and --summary - cannot both use standard output"};
    for (std::optional<Output>* o : {&summary, &csv, &saved})
        if (*o)
            if (auto f = (*o)->open())
                return f;

    // The search, with a progress bar of evaluations against the budget.
    ProgressBar bar(err, problem.options.maxEvaluations, "evaluations ");
    FitResult result = fitToMeasurement(problem, [&](int evaluations, double) {
        bar.update(evaluations);
        return !InterruptScope::flag().load();
    });
    bar.finish();
    if (auto f = InterruptScope::failure("during the fit"))
        return f;
    if (parser.isSet(profileOption) && result.ok() && !result.run.empty()) {
        ProfileOptions po;
        po.maxSeconds = problem.options.maxSeconds;
        po.threads = problem.options.threads;
        ProgressBar profileBar(err, 2 * static_cast<int>(result.parameters.size()) * (po.maxSteps + 2),
                               "profile points ");
        const ProfileOutcome outcome = profileFit(problem, result, po, [&](int done, int) {
            profileBar.update(done);
            return !InterruptScope::flag().load();
        });
        profileBar.finish();
        if (auto f = InterruptScope::failure("during the profiles"))
            return f;
        if (!outcome.ok())
            err << kProgram << ": warning: no profiles: " << outcome.error << " [profile_incomplete]\n";
        if (!outcome.lowestValues.empty()) {
            // The fit ended in a local minimum: the way to fit again from the profiles' lowest point.
            std::string sets;
            for (std::size_t j = 0; j < result.parameters.size(); ++j)
                sets += " --set " + result.parameters[j].key + "=" + formatNumber(outcome.lowestValues[j]);
            err << kProgram << ": notice: the profiles found the cost " << shown(outcome.lowestCost)
                << " below the fit's " << shown(result.cost)
                << "; fit again from there (nondimensional values):" << sets << " --global none\n";
        } else if (outcome.timedOut)
            result.warnings.push_back({"time_limit", "the time limit of " + formatReadable(po.maxSeconds) +
                                                         " s ran out during the profiles (some sides are incomplete)"});
    }
    if (!result.ok())
        return Failure{kExitUsage, "fit: " + result.error};
    if (result.run.empty() && result.timedOut && result.evaluations <= 1)
        return Failure{kExitSimulation, "fit: the time limit of " + formatReadable(problem.options.maxSeconds) +
                                            " s ran out during the first run, before any evaluation finished (one run "
                                            "takes longer): raise --max-time"};
    if (result.run.empty())
        return Failure{kExitSimulation, "fit: the run at the best point failed: " + result.message};

    // The outputs: all complete and synced, then all replaced.
    if (summary)
        summary->write(fitSummaryJson(problem, result, source, &units));
    if (csv && units.physical)
        csv->write(physicalCsv(result.run, units.scales));
    else if (csv)
        writeCsvTo(*csv, result.run);
    if (saved)
        saved->write(serializeScenario(result.fitted));
    if (auto f = commitTogether({summary ? &*summary : nullptr, csv ? &*csv : nullptr, saved ? &*saved : nullptr},
                                "while writing"))
        return f;
    std::ostream& notice =
        (summary && summary->sharesStdout()) || (csv && csv->sharesStdout()) || (saved && saved->sharesStdout()) ? err
                                                                                                                 : out;
    writeTable(result, units, notice);
    for (const FitWarning& w : result.warnings)
        err << kProgram << ": warning: " << w.message << " [" << w.kind << "]\n";
    return std::nullopt;
}

} // namespace hs::cli
