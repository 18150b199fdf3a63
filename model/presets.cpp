// Preset scenarios: JSON files in one directory (resources/presets in the source tree, copied to
// <build>/share/hydroservo/presets and installed to <prefix>/share/hydroservo/presets). A program
// finds them relative to its executable; HYDROSERVO_PRESET_DIR overrides.
#include "presets.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <system_error>

namespace hs {

namespace {

// A scenario file larger than this is not a scenario.
constexpr std::uintmax_t kMaxScenarioBytes = 16u << 20;

} // namespace

std::filesystem::path presetDirectory(const std::filesystem::path& exeDir)
{
    if (const char* overridden = std::getenv("HYDROSERVO_PRESET_DIR"); overridden && *overridden)
        return std::filesystem::path(overridden);
    return (exeDir / ".." / "share" / "hydroservo" / "presets").lexically_normal();
}

std::vector<PresetInfo> listPresets(const std::filesystem::path& dir)
{
    std::vector<PresetInfo> presets;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::filesystem::path& file = it->path();
        if (file.extension() != ".json" || !it->is_regular_file(ec))
            continue;
        // A broken preset is listed with its error rather than silently left out.
        const ScenarioResult loaded = loadScenarioFile(file);
        PresetInfo info;
        info.name = file.stem().string();
        if (loaded.error.empty()) {
            info.title = loaded.scenario.name;
            info.description = loaded.scenario.description;
        } else {
            info.title = "(invalid)";
            info.description = loaded.error;
        }
        presets.push_back(std::move(info));
    }
    std::sort(presets.begin(), presets.end(),
              [](const PresetInfo& a, const PresetInfo& b) { return a.name < b.name; });
    return presets;
}

ScenarioResult loadScenarioFile(const std::filesystem::path& file)
{
    ScenarioResult result;
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
        result.error = name + ": no such scenario file";
        return result;
    }
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    if (ec || size > kMaxScenarioBytes) {
        result.error = name + ": cannot read (" + (ec ? ec.message() : "larger than 16 MiB") + ")";
        return result;
    }
    std::ifstream in(file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) {
        result.error = name + ": cannot read";
        return result;
    }
    return parseScenario(text, name);
}

ScenarioResult loadPreset(const std::filesystem::path& dir, const std::string& name)
{
    // A preset is named by its file stem; a path is not a name.
    const bool plainName = !name.empty() && name.find('/') == std::string::npos && name != "." &&
                           name != "..";
    const std::filesystem::path file = dir / (name + ".json");
    std::error_code ec;
    if (!plainName || !std::filesystem::is_regular_file(file, ec)) {
        std::string available;
        for (const PresetInfo& info : listPresets(dir))
            available += (available.empty() ? "" : ", ") + info.name;
        ScenarioResult result;
        result.error = "unknown preset '" + name + "' in " + dir.string() + " (available: " +
                       (available.empty() ? std::string("none") : available) + ")";
        return result;
    }
    return loadScenarioFile(file);
}

} // namespace hs
