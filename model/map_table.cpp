// A regime map as a table (map_table.hpp).
#include "map_table.hpp"

#include "map_overlay.hpp"
#include "run_summary.hpp"
#include "text.hpp"

#include <charconv>

namespace hs {

std::string mapCsvHeader(const MapOptions& options)
{
    std::string text = csvTextCell(options.x.key) + ',' + csvTextCell(options.y.key) + ",i,j,level,status";
    for (const MapMetricSpec& m : mapMetricTable())
        text += ',' + std::string(m.name);
    return text + ",class,message\n";
}

std::string mapCsvRow(const MapPoint& p)
{
    std::string text = formatNumber(p.x) + ',' + formatNumber(p.y) + ',' + std::to_string(p.i) + ',' +
                       std::to_string(p.j) + ',' + std::to_string(p.level) + ',' +
                       std::string(runStatusName(p.value.status));
    // A point that never ran (refused, or cancelled before it started) has empty cells.
    const bool ran = p.value.status == RunStatus::Ok || p.value.status == RunStatus::Failed;
    for (const MapMetricSpec& m : mapMetricTable())
        text += ',' + (ran ? formatNumber(m.read(p.value.metrics)) : std::string());
    return text + ',' + std::string(regimeName(p.value.regime)) + ',' + csvTextCell(p.value.message) + '\n';
}

std::string mapCsv(const MapOptions& options, const std::vector<MapPoint>& points)
{
    std::string text = mapCsvHeader(options);
    for (const MapPoint& p : points)
        text += mapCsvRow(p);
    return text;
}

std::string overlayCsv(const MapOptions& options, const std::vector<OverlayLine>& lines)
{
    std::string text = "line,segment," + csvTextCell(options.x.key) + ',' + csvTextCell(options.y.key) + '\n';
    for (const OverlayLine& l : lines)
        for (std::size_t s = 0; s < l.segments.size(); ++s)
            for (const auto& q : l.segments[s])
                text += l.name + ',' + std::to_string(s) + ',' + formatNumber(q[0]) + ',' + formatNumber(q[1]) + '\n';
    return text;
}

namespace {

// The word after `option ` in text (up to white space), or empty.
std::string wordAfter(std::string_view text, std::string_view option)
{
    for (std::size_t at = text.find(option); at != std::string_view::npos; at = text.find(option, at + 1)) {
        const std::size_t start = at + option.size();
        if (start >= text.size() || text[start] != ' ' || (at > 0 && text[at - 1] != ' '))
            continue;
        const std::size_t from = text.find_first_not_of(' ', start);
        if (from == std::string_view::npos)
            return {};
        std::size_t to = text.find_first_of(" \t\n", from);
        std::string word(text.substr(from, to == std::string_view::npos ? std::string_view::npos : to - from));
        while (!word.empty() && (word.back() == '.' || word.back() == ',' || word.back() == ';' || word.back() == ')'))
            word.pop_back();
        return word;
    }
    return {};
}

} // namespace

std::optional<MapOptions> mapOptionsInText(std::string_view text)
{
    MapOptions o;
    if (parseMapAxis(wordAfter(text, "--x"), o.x).size() || parseMapAxis(wordAfter(text, "--y"), o.y).size())
        return std::nullopt;
    const auto whole = [&](std::string_view option, int& into) {
        const std::string w = wordAfter(text, option);
        if (w.empty())
            return true;
        int value = 0;
        const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), value);
        if (ec != std::errc() || end != w.data() + w.size())
            return false;
        into = value;
        return true;
    };
    if (!whole("--n", o.n) || !whole("--refine", o.levels))
        return std::nullopt;
    o.metric = wordAfter(text, "--metric");
    if (!checkMapOptions(o).empty())
        return std::nullopt;
    return o;
}

} // namespace hs
