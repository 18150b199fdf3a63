// The text outputs of the studies (see study_io.hpp).
#include "study_io.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

namespace hs {

namespace {

// Every digit, -0 written as 0; a non-finite value as an empty cell.
std::string cell(double v)
{
    return std::isfinite(v) ? formatNumber(v == 0.0 ? 0.0 : v) : std::string();
}

std::string number(double v)
{
    return formatNumber(v);
}
std::string whole(int v)
{
    return std::to_string(v);
}

constexpr std::array<SummaryColumn, 13> kSummaryColumns{{
    {"stuck_fraction", [](const Analysis& a) { return number(a.stuckFraction); }},
    {"v_amplitude", [](const Analysis& a) { return number(a.velocity.amplitude); }},
    {"v_phase", [](const Analysis& a) { return number(a.velocity.phase); }},
    {"y_amplitude", [](const Analysis& a) { return number(a.displacement.amplitude); }},
    {"peak_p1", [](const Analysis& a) { return number(a.peakP1); }},
    {"min_p1", [](const Analysis& a) { return number(a.minP1); }},
    {"peak_p2", [](const Analysis& a) { return number(a.peakP2); }},
    {"min_p2", [](const Analysis& a) { return number(a.minP2); }},
    {"stick_phases", [](const Analysis& a) { return whole(a.stickPhases); }},
    {"breakaways", [](const Analysis& a) { return whole(a.breakaways); }},
    {"cavitation_time", [](const Analysis& a) { return number(a.cavitationTime); }},
    {"end_stop_contacts", [](const Analysis& a) { return whole(a.endStopContacts); }},
    {"steady", [](const Analysis& a) { return std::string(a.steady.reached ? "1" : "0"); }},
}};

// The outputs of a frequency response row, measured and linear.
constexpr std::array<std::pair<std::string_view, Gain ResponsePoint::*>, 4> kMeasured{{
    {"v", &ResponsePoint::velocity},
    {"y", &ResponsePoint::displacement},
    {"p1", &ResponsePoint::pressure1},
    {"p2", &ResponsePoint::pressure2},
}};
constexpr std::array<std::pair<std::string_view, Gain ResponsePoint::*>, 3> kLinear{{
    {"v", &ResponsePoint::velocity},
    {"p1", &ResponsePoint::pressure1},
    {"p2", &ResponsePoint::pressure2},
}};

} // namespace

std::string memberLabel(const ParamSpec& spec, double value)
{
    return std::string(spec.key) + " = " + memberValueText(spec, value);
}

std::string memberLegend(const ParamSpec& spec, double value, double factor, std::string_view unit)
{
    const std::string head = std::string(spec.symbol) + " = ";
    const std::string tail = unit.empty() || unit == "-" || spec.isChoice() ? "" : " " + std::string(unit);
    if (spec.isChoice() || factor == 1.0)
        return head + memberValueText(spec, value) + tail;
    // A converted value: 6 significant digits, locale-independent (to_chars).
    std::array<char, 32> text{};
    const auto [end, ec] =
        std::to_chars(text.data(), text.data() + text.size(), value * factor, std::chars_format::general, 6);
    return head + (ec == std::errc() ? std::string(text.data(), end) : formatNumber(value * factor)) + tail;
}

std::string memberFileStem(const ParamSpec& spec, double value)
{
    return std::string(spec.key) + "=" + memberValueText(spec, value);
}

std::string memberFileName(const ParamSpec& spec, double value)
{
    return memberFileStem(spec, value) + ".csv";
}

std::span<const SummaryColumn> summaryColumns()
{
    return kSummaryColumns;
}

std::string sweepSummaryHeader(std::string_view key)
{
    std::string header(key);
    for (const SummaryColumn& c : kSummaryColumns)
        header += "," + std::string(c.name);
    return header + "\n";
}

std::string sweepSummaryRow(std::string_view valueText, const Analysis& analysis)
{
    std::string row(valueText);
    for (const SummaryColumn& c : kSummaryColumns)
        row += "," + c.cell(analysis);
    return row + "\n";
}

std::string sweepSummaryCsv(const SweepResult& sweep)
{
    std::string text = sweepSummaryHeader(sweep.key);
    const ParamSpec* spec = findParameter(sweep.key);
    for (const SweepRun& run : sweep.runs)
        if (spec && run.status == AdvanceStatus::Ok)
            text += sweepSummaryRow(memberValueText(*spec, run.value), run.analysis);
    return text;
}

std::string frequencyResponseCsv(const FrequencyResponse& response)
{
    std::string text = "omega,cycles,steady";
    for (const auto& output : kMeasured)
        text += "," + std::string(output.first) + "_ratio," + std::string(output.first) + "_phase";
    for (const auto& output : kLinear)
        text += ",linear_" + std::string(output.first) + "_ratio,linear_" + std::string(output.first) + "_phase";
    text += "\n";
    for (const FrequencyPoint& pt : response.points) {
        std::string row = cell(pt.omega) + "," + std::to_string(pt.cycles) + "," + (pt.steady ? "1" : "0");
        for (const auto& output : kMeasured)
            row += "," + cell((pt.response.*output.second).amplitude) + "," + cell((pt.response.*output.second).phase);
        const ResponsePoint* linear =
            pt.index < response.linearPoints.size() ? &response.linearPoints[pt.index] : nullptr;
        for (const auto& output : kLinear) {
            const Gain g = linear ? linear->*output.second : Gain{NAN, NAN};
            const bool finite = std::isfinite(g.amplitude) && std::isfinite(g.phase);
            row += "," + (finite ? cell(g.amplitude) : std::string()) + "," + (finite ? cell(g.phase) : std::string());
        }
        text += row + "\n";
    }
    return text;
}

} // namespace hs
