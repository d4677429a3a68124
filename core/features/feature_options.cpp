#include "core/features/features.h"
#include "core/util/json_io.h"

namespace egonav::features {
namespace {
[[noreturn]] void Fail(const std::string& what, const std::string& field, const std::string& problem) {
  throw Error(what, "", "field '" + field + "' " + problem);
}
}  // namespace

// The fields of ExtractorOptions, listed once for both JSON directions.
constexpr auto kExtractorFields = [](auto& o, auto&& field) {
  field("type", o.type);
  field("max_keypoints", o.max_keypoints);
  field("orb_scale_factor", o.orb_scale_factor);
  field("orb_levels", o.orb_levels);
  field("orb_fast_threshold", o.orb_fast_threshold);
  field("orb_spread", o.orb_spread);
  field("sift_contrast_threshold", o.sift_contrast_threshold);
  field("sift_edge_threshold", o.sift_edge_threshold);
};

// The fields of MatcherOptions, listed once for both JSON directions.
constexpr auto kMatcherFields = [](auto& o, auto&& field) {
  field("type", o.type);
  field("ratio", o.ratio);
  field("mutual", o.mutual);
};

void ExtractorOptions::Check() const {
  const char* what = "extractor options";
  if (type.empty()) Fail(what, "type", "must name an extractor (orb, sift, superpoint)");
  if (max_keypoints == 0 || max_keypoints < -1) Fail(what, "max_keypoints", "must be > 0 or -1 (all)");
  if (!(orb_scale_factor > 1.0f)) Fail(what, "orb_scale_factor", "must be > 1");
  if (orb_levels < 1) Fail(what, "orb_levels", "must be >= 1");
  if (orb_fast_threshold < 1) Fail(what, "orb_fast_threshold", "must be >= 1");
  if (!(sift_contrast_threshold > 0)) Fail(what, "sift_contrast_threshold", "must be > 0");
  if (!(sift_edge_threshold > 0)) Fail(what, "sift_edge_threshold", "must be > 0");
  RequireFiniteFields(*this, what, kExtractorFields);  // what the bounds above leave open (+inf)
}

void MatcherOptions::Check() const {
  if (type.empty()) Fail("matcher options", "type", "must name a matcher (mnn, lightglue)");
  if (!(ratio > 0.f && ratio <= 1.f)) Fail("matcher options", "ratio", "must be in (0, 1]");
}

nlohmann::json ToJson(const ExtractorOptions& o) {
  return FieldsToJson(o, kExtractorFields);
}

nlohmann::json ToJson(const MatcherOptions& o) {
  return FieldsToJson(o, kMatcherFields);
}

ExtractorOptions ExtractorOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<ExtractorOptions>(j, "extractor options", where, kExtractorFields);
}

MatcherOptions MatcherOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<MatcherOptions>(j, "matcher options", where, kMatcherFields);
}

}  // namespace egonav::features
