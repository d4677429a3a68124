#include "core/features/features.h"
#include "core/util/json_io.h"

namespace egonav::features {
namespace {
[[noreturn]] void Fail(const std::string& what, const std::string& field, const std::string& problem) {
  throw Error(what, "", "field '" + field + "' " + problem);
}
}  // namespace

void ExtractorOptions::Check() const {
  const char* what = "extractor options";
  if (type.empty()) Fail(what, "type", "must name an extractor (orb, sift, superpoint)");
  if (max_keypoints == 0 || max_keypoints < -1) Fail(what, "max_keypoints", "must be > 0 or -1 (all)");
  if (!(orb_scale_factor > 1.0f)) Fail(what, "orb_scale_factor", "must be > 1");
  if (orb_levels < 1) Fail(what, "orb_levels", "must be >= 1");
  if (orb_fast_threshold < 1) Fail(what, "orb_fast_threshold", "must be >= 1");
  if (!(sift_contrast_threshold > 0)) Fail(what, "sift_contrast_threshold", "must be > 0");
  if (!(sift_edge_threshold > 0)) Fail(what, "sift_edge_threshold", "must be > 0");
}

void MatcherOptions::Check() const {
  if (type.empty()) Fail("matcher options", "type", "must name a matcher (mnn, lightglue)");
  if (!(ratio > 0.f && ratio <= 1.f)) Fail("matcher options", "ratio", "must be in (0, 1]");
}

nlohmann::json ToJson(const ExtractorOptions& o) {
  return {{"type", o.type},
          {"max_keypoints", o.max_keypoints},
          {"orb_scale_factor", o.orb_scale_factor},
          {"orb_levels", o.orb_levels},
          {"orb_fast_threshold", o.orb_fast_threshold},
          {"orb_spread", o.orb_spread},
          {"sift_contrast_threshold", o.sift_contrast_threshold},
          {"sift_edge_threshold", o.sift_edge_threshold}};
}

nlohmann::json ToJson(const MatcherOptions& o) {
  return {{"type", o.type}, {"ratio", o.ratio}, {"mutual", o.mutual}};
}

ExtractorOptions ExtractorOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  JsonFields f(j, "extractor options", where);
  ExtractorOptions o;
  f.Optional("type", o.type);
  f.Optional("max_keypoints", o.max_keypoints);
  f.Optional("orb_scale_factor", o.orb_scale_factor);
  f.Optional("orb_levels", o.orb_levels);
  f.Optional("orb_fast_threshold", o.orb_fast_threshold);
  f.Optional("orb_spread", o.orb_spread);
  f.Optional("sift_contrast_threshold", o.sift_contrast_threshold);
  f.Optional("sift_edge_threshold", o.sift_edge_threshold);
  f.RejectUnknown();
  o.Check();
  return o;
}

MatcherOptions MatcherOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  JsonFields f(j, "matcher options", where);
  MatcherOptions o;
  f.Optional("type", o.type);
  f.Optional("ratio", o.ratio);
  f.Optional("mutual", o.mutual);
  f.RejectUnknown();
  o.Check();
  return o;
}

}  // namespace egonav::features
