// Preset scenarios are JSON files in resources/presets/, shared by the GUI, the CLI and the tests.
// The build copies them to <build>/share/hydroservo/presets and `cmake --install` to
// <prefix>/share/hydroservo/presets; a program finds them relative to its own executable
// (<exe dir>/../share/hydroservo/presets), so it works from any working directory.
#pragma once

#include "scenario.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hs {

// Directory of presets for an executable in exeDir (HYDROSERVO_PRESET_DIR overrides).
std::filesystem::path presetDirectory(const std::filesystem::path& exeDir);

struct PresetInfo {
    std::string name;        // file stem
    std::string title;       // scenario name
    std::string description; // what to look for
};

std::vector<PresetInfo> listPresets(const std::filesystem::path& dir);
// Read a scenario file (preset or user file); error text names the file.
ScenarioResult loadScenarioFile(const std::filesystem::path& file);
ScenarioResult loadPreset(const std::filesystem::path& dir, const std::string& name);

} // namespace hs
