// A regime map as a table (docs/model.md 12): the CSV that hydroservo-cli map writes, the GUI
// exports and the Python module's DataFrame mirrors. One row per evaluated point, in the order run:
// the two axis values under their keys, i and j at the finest level, the level, the run status,
// every metric of mapMetricTable() (empty for a point that never ran), the class and the message.
#pragma once

#include "map_overlay.hpp"
#include "regime_map.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// The header row (with its newline).
std::string mapCsvHeader(const MapOptions& options);
// One point's row (with its newline); numbers print so that they read back to the same double.
std::string mapCsvRow(const MapPoint& point);
// The whole table.
std::string mapCsv(const MapOptions& options, const std::vector<MapPoint>& points);

// The overlay lines as a table: line,segment,x,y (x and y under the axes' keys).
std::string overlayCsv(const MapOptions& options, const std::vector<OverlayLine>& lines);

// The map options of a `hydroservo-cli map` command written in a text (a map preset's description
// names the command that draws it): --x, --y, --n, --refine and --metric, each as the CLI reads it.
// Nullopt unless both axes are there and the options pass checkMapOptions.
std::optional<MapOptions> mapOptionsInText(std::string_view text);

} // namespace hs
