#include "core/pipeline/export_manifest.h"

#include <nlohmann/json.hpp>

#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

namespace {
constexpr int kManifestVersion = 1;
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
  manifest.session_video = fields.Required<std::string>("session_video");
  manifest.files = fields.Required<std::map<std::string, std::vector<std::string>>>("files");
  return manifest;
}

void WriteExportManifest(const fs::path& export_dir, const ExportManifest& manifest) {
  WriteJsonFile(export_dir / kExportManifestName, {{"egonav_export", kManifestVersion},
                                                   {"session_video", manifest.session_video},
                                                   {"files", manifest.files}});
}

}  // namespace egonav::pipeline
