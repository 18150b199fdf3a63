// Preset scenarios: JSON files in one directory (resources/presets in the source tree, copied to
// <build>/share/hydroservo/presets and installed to <prefix>/share/hydroservo/presets). A program
// finds them relative to its executable; HYDROSERVO_PRESET_DIR overrides.
#include "presets.hpp"

#include "atomic_file.hpp"
#include "text.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <system_error>

#include <sys/stat.h>

namespace hs {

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
    std::sort(presets.begin(), presets.end(), [](const PresetInfo& a, const PresetInfo& b) { return a.name < b.name; });
    return presets;
}

ScenarioResult loadScenarioFile(const std::filesystem::path& file)
{
    ScenarioResult result;
    const std::string name = printableText(file.string());
    // What the path is, before anything is read: a folder, a device or a FIFO is said to be one.
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0) {
        const int why = errno;
        result.error =
            name + (why == ENOENT ? std::string(": no such scenario file") : ": cannot read (" + errorText(why) + ")");
        return result;
    }
    if (S_ISDIR(st.st_mode)) {
        result.error = name + ": is a folder, not a scenario file";
        return result;
    }
    if (!S_ISREG(st.st_mode)) {
        result.error = name + ": is not a regular file (a device, FIFO or socket), not a scenario file";
        return result;
    }
    if (static_cast<std::uintmax_t>(st.st_size) > kMaxScenarioBytes) {
        result.error = name + ": is " + std::to_string(st.st_size) + " bytes; a scenario file is at most " +
                       std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)";
        return result;
    }
    // Read at most one byte past the limit, whatever the file claims its size is (/proc).
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        result.error = name + ": cannot read (" + errorText(errno) + ")";
        return result;
    }
    std::string text;
    char chunk[1 << 14];
    while (text.size() <= kMaxScenarioBytes && (in.read(chunk, sizeof chunk), in.gcount() > 0))
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (in.bad()) {
        result.error = name + ": cannot read";
        return result;
    }
    return parseScenario(text, file.string());
}

ScenarioResult loadPreset(const std::filesystem::path& dir, const std::string& name)
{
    // A preset is named by its file stem; a path is not a name.
    const bool plainName = !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
    const std::filesystem::path file = dir / (name + ".json");
    std::error_code ec;
    if (!plainName || !std::filesystem::is_regular_file(file, ec)) {
        std::string available;
        for (const PresetInfo& info : listPresets(dir))
            available += (available.empty() ? "" : ", ") + info.name;
        ScenarioResult result;
        result.error = "unknown preset '" + excerptText(name) + "' in " + printableText(dir.string()) +
                       " (available: " + (available.empty() ? std::string("none") : available) + ")";
        return result;
    }
    return loadScenarioFile(file);
}

} // namespace hs
