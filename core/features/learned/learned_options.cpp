#include <cstdlib>

#include "core/features/learned/learned_features.h"
#include "core/util/json_io.h"

namespace egonav::features {
namespace {
[[noreturn]] void Fail(const std::string& what, const std::string& field, const std::string& problem) {
  throw Error(what, "", "field '" + field + "' " + problem);
}
}  // namespace

std::filesystem::path DefaultWeightsDir() {
  if (const char* env = std::getenv("EGONAV_WEIGHTS"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "egonav" / "weights";
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home && *home ? home : ".") / ".local" / "share" / "egonav" / "weights";
}

void SuperPointOptions::Check() const {
  const char* what = "SuperPoint options";
  if (nms_radius_px < 0) Fail(what, "nms_radius_px", "must be >= 0");
  if (!(keypoint_threshold > 0.f && keypoint_threshold < 1.f)) Fail(what, "keypoint_threshold", "must be in (0, 1)");
  if (max_keypoints == 0 || max_keypoints < -1) Fail(what, "max_keypoints", "must be > 0 or -1 (all)");
  if (remove_borders_px < 0) Fail(what, "remove_borders_px", "must be >= 0");
  const bool native = resize_width_px == -1 && resize_height_px == -1;
  const bool fixed = resize_width_px >= 8 && resize_height_px >= 8;
  if (!native && !fixed)
    Fail(what, "resize_width_px", "and resize_height_px must both be -1 (native) or both >= 8");
  if (torch_threads < 0) Fail(what, "torch_threads", "must be >= 0");
}

std::filesystem::path SuperPointOptions::ResolvedWeightsPath() const {
  return weights_path.empty() ? DefaultWeightsDir() / "superpoint_v1.pth" : std::filesystem::path(weights_path);
}

void LightGlueOptions::Check() const {
  const char* what = "LightGlue options";
  if (!(filter_threshold >= 0.f && filter_threshold < 1.f)) Fail(what, "filter_threshold", "must be in [0, 1)");
  if (!(depth_confidence == -1.f || (depth_confidence > 0.f && depth_confidence <= 1.f)))
    Fail(what, "depth_confidence", "must be in (0, 1] or -1 (off)");
  if (!(width_confidence == -1.f || (width_confidence > 0.f && width_confidence <= 1.f)))
    Fail(what, "width_confidence", "must be in (0, 1] or -1 (off)");
  if (torch_threads < 0) Fail(what, "torch_threads", "must be >= 0");
}

std::filesystem::path LightGlueOptions::ResolvedWeightsPath() const {
  return weights_path.empty() ? DefaultWeightsDir() / "superpoint_lightglue.pth"
                              : std::filesystem::path(weights_path);
}

// The fields of SuperPointOptions, listed once for both JSON directions.
constexpr auto kSuperPointFields = [](auto& o, auto&& field) {
  field("weights_path", o.weights_path);
  field("nms_radius_px", o.nms_radius_px);
  field("keypoint_threshold", o.keypoint_threshold);
  field("max_keypoints", o.max_keypoints);
  field("remove_borders_px", o.remove_borders_px);
  field("resize_width_px", o.resize_width_px);
  field("resize_height_px", o.resize_height_px);
  field("torch_threads", o.torch_threads);
  field("channels_last", o.channels_last);
  field("onednn_layout", o.onednn_layout);
  field("winograd", o.winograd);
};

nlohmann::json ToJson(const SuperPointOptions& o) {
  return FieldsToJson(o, kSuperPointFields);
}

// The fields of LightGlueOptions, listed once for both JSON directions.
constexpr auto kLightGlueFields = [](auto& o, auto&& field) {
  field("weights_path", o.weights_path);
  field("filter_threshold", o.filter_threshold);
  field("depth_confidence", o.depth_confidence);
  field("width_confidence", o.width_confidence);
  field("adaptive", o.adaptive);
  field("torch_threads", o.torch_threads);
};

nlohmann::json ToJson(const LightGlueOptions& o) {
  return FieldsToJson(o, kLightGlueFields);
}

SuperPointOptions SuperPointOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<SuperPointOptions>(j, "SuperPoint options", where, kSuperPointFields);
}

LightGlueOptions LightGlueOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<LightGlueOptions>(j, "LightGlue options", where, kLightGlueFields);
}

std::unique_ptr<FeatureExtractor> CreateSuperPoint(const SuperPointOptions& options) {
  return std::make_unique<SuperPoint>(options);
}

std::unique_ptr<FeatureMatcher> CreateLightGlue(const LightGlueOptions& options) {
  return std::make_unique<LightGlue>(options);
}

}  // namespace egonav::features
