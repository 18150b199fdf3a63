// A regime map as a table (map_table.hpp).
#include "map_table.hpp"

#include "map_overlay.hpp"
#include "run_summary.hpp"
#include "text.hpp"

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

} // namespace hs
