// Locating the data files egonav ships (assets/presets/*.json).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/motion/motion_options.h"

namespace egonav::pipeline {

// $EGONAV_ASSETS, else the source tree's assets/ (set at build time).
std::filesystem::path AssetsDir();

// A preset given as a file path, or by name ("default", "paper") from
// assets/presets/. Throws Error naming what was looked for.
std::filesystem::path ResolvePresetPath(const std::string& name_or_path);
// Whether ResolvePresetPath reads `name_or_path` as a file path (it has an
// extension or a folder) rather than a bundled name.
bool NamesPresetFile(const std::string& name_or_path);
// Reads a preset. A preset file names every field of motion::MotionOptions,
// or names a preset it starts from, "base": "default" (a bundled name, or a
// file relative to this one), and only the fields it changes. A file that
// lacks fields and names no base is an Error listing them: the struct's own
// defaults are the behaviour before each field existed, not a good labeller.
motion::MotionOptions LoadPreset(const std::string& name_or_path);
// The names LoadPreset takes for the presets in assets/presets/, sorted.
std::vector<std::string> BundledPresetNames();

}  // namespace egonav::pipeline
