#include "core/pipeline/export_manifest.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

namespace {
constexpr int kManifestVersion = 1;

bool IsEpisodeEntry(const std::string& format, const std::string& entry) {
  const fs::path p(entry);
  if (p.is_absolute()) return false;
  std::vector<std::string> parts;
  for (const fs::path& part : p) parts.push_back(part.string());
  return parts.size() == 2 && parts[0] == format && !parts[1].empty() && parts[1] != "." && parts[1] != "..";
}
}  // namespace

std::optional<ExportManifest> ReadExportManifest(const fs::path& export_dir) {
  const fs::path path = export_dir / kExportManifestName;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  const nlohmann::json j = ReadJsonFile(path, "export manifest");
  JsonFields fields(j, "export manifest", path.string());
  const int version = fields.Required<int>("egonav_export");
  if (version != kManifestVersion)
    throw Error("export manifest", path.string(),
                "version " + std::to_string(version) + " is not the one this egonav reads (" +
                    std::to_string(kManifestVersion) + ")");
  ExportManifest manifest;
  fields.Optional("session_id", manifest.session_id);  // written since sessions have ids
  manifest.session_video = fields.Required<std::string>("session_video");
  manifest.frame_count = fields.Required<int64_t>("frame_count");
  manifest.files = fields.Required<std::map<std::string, std::vector<std::string>>>("files");
  fields.Optional("episodes", manifest.episode_of);  // written since session 19
  fields.Optional("frames", manifest.frames_of);
  fields.Optional("rates", manifest.rate_of);
  std::map<std::string, std::vector<std::string>> writing;  // of an export that did not finish
  fields.Optional("writing", writing);
  for (const auto* listing : {&manifest.files, &writing})
    for (const auto& [format, entries] : *listing)
      for (const std::string& entry : entries)
        if (!IsEpisodeEntry(format, entry))
          throw Error("export manifest", path.string(),
                      "entry '" + entry + "' of '" + format + "' is not " + format +
                          "/<episode file>; not a manifest egonav wrote, so nothing in the folder is touched");
  // What is there is listed, what is not is forgotten: an interrupted
  // export's finished formats become the folder's, the rest never was.
  for (const auto& [format, entries] : writing)
    for (const std::string& entry : entries) {
      std::vector<std::string>& listed = manifest.files[format];
      if (std::find(listed.begin(), listed.end(), entry) == listed.end()) listed.push_back(entry);
    }
  for (auto& [format, entries] : manifest.files) {
    std::erase_if(entries, [&](const std::string& entry) {
      if (std::error_code e; fs::exists(export_dir / entry, e)) return false;
      manifest.episode_of.erase(entry);
      manifest.frames_of.erase(entry);
      manifest.rate_of.erase(entry);
      return true;
    });
    std::sort(entries.begin(), entries.end());
  }
  std::erase_if(manifest.files, [](const auto& format_entries) { return format_entries.second.empty(); });
  return manifest;
}

bool SameSession(const ExportManifest& manifest, const std::string& session_id, const std::string& session_video,
                 int64_t frame_count) {
  if (!manifest.session_id.empty() && !session_id.empty()) return manifest.session_id == session_id;
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(manifest.session_video, ec);
  const fs::path b = fs::weakly_canonical(session_video, ec);
  if (!ec && a == b) return true;
  return fs::path(manifest.session_video).filename() == fs::path(session_video).filename() &&
         manifest.frame_count == frame_count;
}

void WriteExportManifest(const fs::path& export_dir, const ExportManifest& manifest) {
  nlohmann::json j = {{"egonav_export", kManifestVersion},
                      {"session_video", manifest.session_video},
                      {"frame_count", manifest.frame_count},
                      {"files", manifest.files},
                      {"episodes", manifest.episode_of},
                      {"frames", manifest.frames_of},
                      {"rates", manifest.rate_of}};
  if (!manifest.session_id.empty()) j["session_id"] = manifest.session_id;
  if (!manifest.writing.empty()) j["writing"] = manifest.writing;
  WriteJsonFile(export_dir / kExportManifestName, j);
}

}  // namespace egonav::pipeline
