#include "core/pipeline/assets.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "core/util/error.h"
#include "core/util/json_io.h"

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
  // $EGONAV_ASSETS adds presets of one's own; the bundled ones stay reachable.
  const fs::path bundled = fs::path(EGONAV_ASSETS_DIR) / "presets" / (name_or_path + ".json");
  if (!fs::exists(named) && fs::exists(bundled)) named = bundled;
  if (!fs::exists(named)) {
    std::string names;
    for (const std::string& n : BundledPresetNames()) names += (names.empty() ? "" : ", ") + n;
    throw Error("preset", name_or_path,
                "no such preset (" + (names.empty() ? std::string("none") : names) + " are in " +
                    (AssetsDir() / "presets").string() + "; set EGONAV_ASSETS or give a path)");
  }
  return named;
}

namespace {
constexpr size_t kMaxBaseDepth = 8;

// `chain`: the files read so far, the one given first.
motion::MotionOptions LoadPresetAt(const std::string& name_or_path, std::vector<fs::path>& chain) {
  const fs::path path = ResolvePresetPath(name_or_path);
  nlohmann::json j = ReadJsonFile(path, "motion preset");
  if (!j.is_object() || !j.contains("base")) {
    motion::RequireEveryPresetField(j, path.string());
    return motion::MotionOptionsFromJson(j, path.string());
  }
  auto fail = [&](const std::string& problem) { throw Error("motion preset", path.string(), problem); };
  if (!j["base"].is_string() || j["base"].get<std::string>().empty())
    fail("field 'base' must name a preset (bundled, or a JSON file)");
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  std::string names;
  for (const fs::path& p : chain) names += p.filename().string() + " -> ";
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end())
    fail("presets name each other as 'base' in a cycle: " + names + path.filename().string());
  if (chain.size() >= kMaxBaseDepth)
    fail("more than " + std::to_string(kMaxBaseDepth) + " presets deep through 'base': " + names + "...");
  chain.push_back(canonical);
  std::string base = j["base"].get<std::string>();
  j.erase("base");
  std::string changed;
  for (const auto& [key, value] : j.items()) changed += (changed.empty() ? "" : ", ") + key;
  const std::string base_path =
      NamesPresetFile(base) && fs::path(base).is_relative() ? (path.parent_path() / base).string() : base;
  motion::MotionOptions start;
  try {
    start = LoadPresetAt(base_path, chain);
  } catch (const Error& e) {
    fail("base '" + base + "': " + e.what());
  }
  // The summary names this file, not its base; the base's notes measured the base.
  start.name = path.stem().string();
  start.notes = "preset '" + base + "' with " + (changed.empty() ? "nothing" : changed) + " changed";
  return motion::MotionOptionsFromJson(j, path.string(), start);
}
}  // namespace

motion::MotionOptions LoadPreset(const std::string& name_or_path) {
  std::vector<fs::path> chain;
  return LoadPresetAt(name_or_path, chain);
}

std::vector<std::string> BundledPresetNames() {
  std::vector<std::string> names;
  for (const fs::path& dir : {AssetsDir() / "presets", fs::path(EGONAV_ASSETS_DIR) / "presets"}) {
    std::error_code ec;  // no presets folder: none
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

}  // namespace egonav::pipeline
