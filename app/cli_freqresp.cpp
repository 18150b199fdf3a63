// hydroservo-cli freqresp: the frequency response of the fundamental (study.hpp frequencyResponse:
// per input frequency a sine run to steady state, the amplitude ratio |X1| / A and the phase of
// the fundamental of v, y, p1 and p2), next to the linearised model's response of v, p1 and p2 at the same
// frequencies (linear.hpp). The CSV is a plain table, one row per frequency in increasing order
// (study_io.hpp frequencyResponseCsv: the columns, shared with the GUI's export);
// the linear natural frequency, damping ratio and eigenvalues go to the notice stream (stdout, or
// stderr when the CSV is on stdout).
//
//   hydroservo-cli freqresp --omega-from A --omega-to B --points N [--linear-spacing]
//                           [--min-cycles N] [--max-cycles N] [--tolerance X] [--csv FILE|-]
//                           [--preset NAME | --scenario FILE] [--set KEY=VALUE]...
#include "cli_commands.hpp"

#include "linear.hpp"
#include "parameters.hpp"
#include "study.hpp"
#include "study_io.hpp"

#include <QCommandLineParser>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

namespace hs::cli {

namespace {

constexpr std::string_view kDefaultCsv = "freqresp.csv";

// Six significant digits, for the notice (the CSV keeps every digit).
std::string shortNumber(double v)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
    return text;
}

// The linear model in words: operating point, natural frequency, damping, eigenvalues.
void describeLinear(const Linearisation& lin, std::ostream& notice)
{
    if (!lin.error.empty()) {
        notice << "linearised model: " << lin.error << '\n';
        return;
    }
    notice << "linearised model at p1 = " << shortNumber(lin.point.x[P1]) << ", p2 = " << shortNumber(lin.point.x[P2])
           << ", y = " << shortNumber(lin.point.x[Y]) << ", z = " << shortNumber(lin.point.spool) << ":\n";
    if (lin.oscillatory)
        notice << "  natural frequency w_n = " << shortNumber(lin.naturalFrequency)
               << ", damping ratio zeta = " << shortNumber(lin.dampingRatio) << '\n';
    else
        notice << "  no oscillatory pole pair (overdamped)\n";
    notice << "  eigenvalues:";
    for (const std::complex<double>& e : lin.eigenvalues)
        notice << ' ' << shortNumber(e.real()) << (e.imag() < 0 ? " - " : " + ") << shortNumber(std::abs(e.imag()))
               << 'j';
    notice << '\n';
    // The spool's lag (docs/model.md section 13.6): its poles, and the response is the command's.
    if (!lin.spoolPoles.empty()) {
        notice << "  spool lag poles (the response is that of the command u, H G_v):";
        for (const std::complex<double>& e : lin.spoolPoles)
            notice << ' ' << shortNumber(e.real()) << (e.imag() < 0 ? " - " : " + ") << shortNumber(std::abs(e.imag()))
                   << 'j';
        notice << '\n';
    }
    if (!lin.frictionNote.empty())
        notice << "  friction: " << lin.frictionNote << '\n';
}

} // namespace

std::optional<Failure> freqrespCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                       std::ostream& out, std::ostream& err)
{
    const Clock::time_point start = Clock::now();
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("hydroservo-cli freqresp: frequency response of the fundamental. For each input frequency "
                       "the sine run goes to steady state; the CSV gives the amplitude ratio (to the spool "
                       "amplitude A) and phase (radians, negative = lag) of v, y, p1, p2, and the linearised "
                       "model's response of v, p1 and p2."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption from(QStringLiteral("omega-from"), QStringLiteral("Lowest input frequency."),
                                  QStringLiteral("A"));
    const QCommandLineOption to(QStringLiteral("omega-to"), QStringLiteral("Highest input frequency."),
                                QStringLiteral("B"));
    const FrequencyResponseOptions defaults; // the model's, as the GUI's and Python's
    const QCommandLineOption points(QStringLiteral("points"),
                                    QStringLiteral("Number of frequencies (default %1).").arg(defaults.points),
                                    QStringLiteral("N"));
    const QCommandLineOption linearSpacing(QStringLiteral("linear-spacing"),
                                           QStringLiteral("Space the frequencies evenly (default: logarithmically)."));
    const QCommandLineOption minCycles(
        QStringLiteral("min-cycles"),
        QStringLiteral("Fewest input periods per frequency (default %1).").arg(defaults.minCycles),
        QStringLiteral("N"));
    const QCommandLineOption maxCycles(
        QStringLiteral("max-cycles"),
        QStringLiteral("Most input periods per frequency (default %1).").arg(defaults.maxCycles), QStringLiteral("N"));
    const QCommandLineOption tolerance(
        QStringLiteral("tolerance"), QStringLiteral("Steady when the cycle-to-cycle change is below X (default 1e-3)."),
        QStringLiteral("X"));
    const QCommandLineOption csvOption(
        QStringLiteral("csv"), QStringLiteral("Write the table to FILE, or - for stdout (default: ./freqresp.csv)."),
        QStringLiteral("FILE|-"));
    const ScenarioOptions scenarioOptions(false);
    const MemoryOption memory;
    parser.addOptions({from, to, points, linearSpacing, minCycles, maxCycles, tolerance, csvOption});
    scenarioOptions.addTo(parser);
    memory.addTo(parser);

    // Usage: parse errors, stray arguments, options given twice, the frequency range.
    bool helpShown = false;
    if (auto f = parseSubcommand(parser, arguments, "freqresp", help, out, helpShown))
        return f;
    if (helpShown)
        return std::nullopt;
    if (auto f = checkSingle(parser, {&from, &to, &points, &minCycles, &maxCycles, &tolerance, &csvOption}))
        return f;
    if (auto f = scenarioOptions.checkUsage(parser))
        return f;
    if (!parser.isSet(from) || !parser.isSet(to))
        return Failure{kExitUsage, "freqresp: --omega-from A and --omega-to B are required"};

    // The numbers of the options; their limits are the model's (hs::checkFrequencyLimits).
    FrequencyResponseOptions fr;
    if (auto f = parseNumber("omega-from", parser.value(from), fr.omegaFrom))
        return f;
    if (auto f = parseNumber("omega-to", parser.value(to), fr.omegaTo))
        return f;
    if (parser.isSet(points))
        if (auto f = parseWhole("points", parser.value(points), fr.points))
            return f;
    fr.logarithmic = !parser.isSet(linearSpacing);
    if (parser.isSet(minCycles))
        if (auto f = parseWhole("min-cycles", parser.value(minCycles), fr.minCycles))
            return f;
    if (parser.isSet(maxCycles))
        if (auto f = parseWhole("max-cycles", parser.value(maxCycles), fr.maxCycles))
            return f;
    if (parser.isSet(tolerance))
        if (auto f = parseNumber("tolerance", parser.value(tolerance), fr.steadyTolerance))
            return f;
    if (std::string e = checkFrequencyLimits(fr); !e.empty())
        return Failure{kExitUsage, "--" + e};

    Scenario base;
    std::string source;
    if (auto f = scenarioOptions.load(parser, exeDir, base, source))
        return f;

    // What the runs may hold (every point running to max-cycles at worst) against the memory cap.
    MemoryCap cap;
    if (auto f = memory.read(parser, cap))
        return f;
    const std::size_t workers = studyWorkers();
    const MemoryEstimate need = frequencyResponseMemory(fr, workers);
    if (cap.bytes > 0 && need.bytes > static_cast<double>(cap.bytes)) {
        const double ratio = need.bytes / static_cast<double>(cap.bytes);
        const int cycles = static_cast<int>(std::floor(fr.maxCycles / ratio));
        std::string ways = "raise the cap with " + capWaysOut();
        if (cycles >= fr.minCycles)
            ways = "use a lower --max-cycles (at most " + std::to_string(cycles) + ") or " + ways;
        if (auto f = checkMemoryCap("freqresp: the runs", need, cap, ways))
            return f;
    }

    // The output is opened before the runs, so that a bad path fails at once.
    Output csv(parser.isSet(csvOption) ? str(parser.value(csvOption)) : std::string(kDefaultCsv), out);
    if (auto f = csv.open())
        return f;

    StudyOptions study;
    study.cancel = &InterruptScope::flag();
    const FrequencyResponse result = frequencyResponse(base.parameters, fr, study);
    if (auto f = InterruptScope::failure("during the frequency response"))
        return f;
    if (!result.error.empty())
        return Failure{kExitUsage, "freqresp: " + result.error};
    for (const FrequencyPoint& pt : result.points)
        if (pt.status != AdvanceStatus::Ok)
            return Failure{kExitSimulation,
                           "freqresp at omega = " + formatNumber(pt.omega) + ": simulation failed: " + pt.message};

    // The table, one row per frequency (study_io.hpp, the same bytes as the GUI's export).
    csv.write(frequencyResponseCsv(result));
    if (auto f = commitTogether({&csv}, "while writing"))
        return f;

    std::ostream& notice = csv.sharesStdout() ? err : out;
    std::size_t unsteady = 0;
    for (const FrequencyPoint& pt : result.points)
        unsteady += pt.steady ? 0 : 1;
    if (!csv.sharesStdout())
        notice << "CSV written to " << csv.displayName() << " (" << result.points.size() << " frequencies from "
               << formatNumber(fr.omegaFrom) << " to " << formatNumber(fr.omegaTo) << ", "
               << fixed(secondsSince(start), 2) << " s)\n";
    if (unsteady > 0)
        err << kProgram << ": warning: " << unsteady << " of " << result.points.size()
            << " frequencies did not reach steady state within " << fr.maxCycles << " cycles (steady = 0)\n";
    describeLinear(result.linear, notice);
    return std::nullopt;
}

} // namespace hs::cli
