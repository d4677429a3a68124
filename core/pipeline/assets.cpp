#include "core/pipeline/assets.h"

#include <algorithm>
#include <cstdlib>

#include "core/util/error.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

fs::path AssetsDir() {
  if (const char* env = std::getenv("EGONAV_ASSETS")) return env;
  return EGONAV_ASSETS_DIR;
}

bool NamesPresetFile(const std::string& name_or_path) {
  const fs::path as_path(name_or_path);
  return as_path.has_extension() || as_path.has_parent_path();
}

fs::path ResolvePresetPath(const std::string& name_or_path) {
  fs::path as_path(name_or_path);
  if (NamesPresetFile(name_or_path)) {
    if (!fs::exists(as_path)) throw Error("preset", name_or_path, "file does not exist");
    return as_path;
  }
  fs::path named = AssetsDir() / "presets" / (name_or_path + ".json");
  if (!fs::exists(named)) {
    std::string names;
    for (const std::string& n : BundledPresetNames()) names += (names.empty() ? "" : ", ") + n;
    throw Error("preset", name_or_path,
                "no such preset (" + (names.empty() ? std::string("none") : names) + " are in " +
                    (AssetsDir() / "presets").string() + "; set EGONAV_ASSETS or give a path)");
  }
  return named;
}

motion::MotionOptions LoadPreset(const std::string& name_or_path) {
  return motion::LoadMotionPreset(ResolvePresetPath(name_or_path).string());
}

std::vector<std::string> BundledPresetNames() {
  std::vector<std::string> names;
  std::error_code ec;  // no presets folder: none
  for (const auto& entry : fs::directory_iterator(AssetsDir() / "presets", ec))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace egonav::pipeline
