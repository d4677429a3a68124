#include "core/pipeline/assets.h"

#include <algorithm>
#include <cstdlib>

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
constexpr int kMaxBaseDepth = 4;

// Fields every preset without a base names: all of ToJson's but the
// descriptive ones and v_unit (which follows from forward_signal).
void RequireEveryField(const nlohmann::json& j, const fs::path& path) {
  std::string missing;
  int count = 0;
  const nlohmann::json fields = motion::ToJson(motion::MotionOptions{});
  for (const auto& [key, value] : fields.items()) {
    if (key == "name" || key == "notes" || key == "v_unit" || j.contains(key)) continue;
    if (count++ < 5) missing += (count > 1 ? ", " : "") + key;
  }
  if (count > 5) missing += " and " + std::to_string(count - 5) + " more";
  if (count > 0)
    throw Error("motion preset", path.string(),
                "lacks " + std::to_string(count) + " field" + (count > 1 ? "s" : "") + " (" + missing +
                    "); name them, or take them from a preset with \"base\": \"default\"");
}

motion::MotionOptions LoadPresetAt(const std::string& name_or_path, int depth) {
  const fs::path path = ResolvePresetPath(name_or_path);
  nlohmann::json j = ReadJsonFile(path, "motion preset");
  if (!j.is_object() || !j.contains("base")) {
    if (j.is_object()) RequireEveryField(j, path);
    return motion::MotionOptionsFromJson(j, path.string());
  }
  if (!j["base"].is_string())
    throw Error("motion preset", path.string(), "field 'base' must name a preset (bundled, or a JSON file)");
  if (depth >= kMaxBaseDepth)
    throw Error("motion preset", path.string(),
                "presets name each other as 'base' more than " + std::to_string(kMaxBaseDepth) + " deep (a cycle?)");
  std::string base = j["base"].get<std::string>();
  j.erase("base");
  if (NamesPresetFile(base) && fs::path(base).is_relative()) base = (path.parent_path() / base).string();
  motion::MotionOptions start = LoadPresetAt(base, depth + 1);
  if (!j.contains("name")) start.name = path.stem().string();  // the summary names this file, not its base
  return motion::MotionOptionsFromJson(j, path.string(), start);
}
}  // namespace

motion::MotionOptions LoadPreset(const std::string& name_or_path) { return LoadPresetAt(name_or_path, 0); }

std::vector<std::string> BundledPresetNames() {
  std::vector<std::string> names;
  std::error_code ec;  // no presets folder: none
  for (const auto& entry : fs::directory_iterator(AssetsDir() / "presets", ec))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace egonav::pipeline
