#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/util/json_io.h"
#include "core/vo/visual_odometry.h"

namespace egonav::vo {

const char* ToString(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kLowParallax: return "low_parallax";
    case FrameStatus::kPureRotation: return "pure_rotation";
    case FrameStatus::kStationary: return "stationary";
    case FrameStatus::kFailed: return "failed";
  }
  return "failed";
}

FrameStatus FrameStatusFromString(const std::string& name) {
  for (FrameStatus s : {FrameStatus::kOk, FrameStatus::kLowParallax, FrameStatus::kPureRotation,
                        FrameStatus::kStationary, FrameStatus::kFailed})
    if (name == ToString(s)) return s;
  throw Error("vo", "", "unknown frame status '" + name + "'");
}

// The fields of VoOptions, listed once for both JSON directions.
constexpr auto kVoFields = [](auto& o, auto&& field) {
  field("process_width_px", o.process_width_px);
  field("ransac_method", o.ransac_method);
  field("ransac_threshold_px", o.ransac_threshold_px);
  field("ransac_confidence", o.ransac_confidence);
  field("refine_essential", o.refine_essential);
  field("track_refine", o.track_refine);
  field("track_refine_window_px", o.track_refine_window_px);
  field("track_refine_max_shift_px", o.track_refine_max_shift_px);
  field("recover_pose_distance", o.recover_pose_distance);
  field("min_parallax_px", o.min_parallax_px);
  field("max_keyframe_gap_s", o.max_keyframe_gap_s);
  field("static_parallax_px", o.static_parallax_px);
  field("static_parallax_tail_px", o.static_parallax_tail_px);
  field("static_parallax_tail_max_rotation_deg", o.static_parallax_tail_max_rotation_deg);
  field("pure_rotation_min_deg", o.pure_rotation_min_deg);
  field("speed_proxy_min_angle_deg", o.speed_proxy_min_angle_deg);
  field("speed_chain", o.speed_chain);
  field("speed_chain_structure_min_angle_deg", o.speed_chain_structure_min_angle_deg);
  field("speed_chain_min_points", o.speed_chain_min_points);
  field("speed_chain_threshold_px", o.speed_chain_threshold_px);
  field("speed_chain_rate_sigma", o.speed_chain_rate_sigma);
  field("speed_chain_slow_rate_sigma", o.speed_chain_slow_rate_sigma);
  field("speed_chain_link_sigma_gain", o.speed_chain_link_sigma_gain);
  field("speed_chain_min_link_sigma", o.speed_chain_min_link_sigma);
  field("speed_floor", o.speed_floor);
  field("speed_floor_sigma", o.speed_floor_sigma);
  field("speed_floor_min_points", o.speed_floor_min_points);
  field("min_matches", o.min_matches);
  field("min_inliers", o.min_inliers);
  field("rotation_threshold_px", o.rotation_threshold_px);
  field("min_sign_support", o.min_sign_support);
  field("sign_prior_support", o.sign_prior_support);
  field("frame_stride", o.frame_stride);
};

void VoOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw Error("vo options", "", "field '" + field + "' " + problem);
  };
  // The parallax thresholds are in pixels, so narrow frames measure few
  // directions: on the demo walk (5 s) 'ok' frames are 79 % at 640 px, 40 % at
  // 320, 20 % at 240 and none at 200 or 160. Below 160 a whole video would
  // fail, minutes later, as "no camera motion".
  if (process_width_px != 0 && (process_width_px < 160 || process_width_px > 7680))
    fail("process_width_px", "must be 0 (the video's own width) or in [160, 7680] pixels, got " +
                                 std::to_string(process_width_px));
  if (ransac_method != "ransac" && ransac_method != "magsac")
    fail("ransac_method", "must be \"ransac\" or \"magsac\", got \"" + ransac_method + "\"");
  if (!(ransac_threshold_px > 0) || !std::isfinite(ransac_threshold_px))
    fail("ransac_threshold_px", "must be a finite number > 0 pixels");
  if (!(ransac_confidence > 0 && ransac_confidence < 1)) fail("ransac_confidence", "must be in (0, 1)");
  if (track_refine_window_px < 5 || track_refine_window_px > 63 || track_refine_window_px % 2 == 0)
    fail("track_refine_window_px", "must be an odd number of pixels in [5, 63], got " +
                                       std::to_string(track_refine_window_px));
  if (!(track_refine_max_shift_px > 0)) fail("track_refine_max_shift_px", "must be > 0 pixels");
  if (!(recover_pose_distance > 0)) fail("recover_pose_distance", "must be > 0");
  if (!(min_parallax_px > 0)) fail("min_parallax_px", "must be > 0 pixels");
  if (!(max_keyframe_gap_s > 0)) fail("max_keyframe_gap_s", "must be > 0 seconds");
  if (!(static_parallax_px >= 0 && static_parallax_px <= min_parallax_px))
    fail("static_parallax_px", "must be in [0, min_parallax_px] pixels");
  if (!(static_parallax_tail_px >= 0)) fail("static_parallax_tail_px", "must be >= 0 pixels (0 = off)");
  if (!(static_parallax_tail_max_rotation_deg >= 0 && static_parallax_tail_max_rotation_deg <= 180))
    fail("static_parallax_tail_max_rotation_deg", "must be in [0, 180] degrees");
  if (!(pure_rotation_min_deg >= 0)) fail("pure_rotation_min_deg", "must be >= 0 degrees");
  if (!(speed_proxy_min_angle_deg >= 0 && speed_proxy_min_angle_deg < 90))
    fail("speed_proxy_min_angle_deg", "must be in [0, 90) degrees");
  if (!(speed_chain_structure_min_angle_deg >= 0 && speed_chain_structure_min_angle_deg < 90))
    fail("speed_chain_structure_min_angle_deg", "must be in [0, 90) degrees");
  if (speed_chain_min_points < 6) fail("speed_chain_min_points", "must be >= 6 (the fit has 6 unknowns)");
  if (!(speed_chain_threshold_px > 0)) fail("speed_chain_threshold_px", "must be > 0 pixels");
  if (!(speed_chain_rate_sigma > 0)) fail("speed_chain_rate_sigma", "must be > 0 (log units)");
  if (!(speed_chain_slow_rate_sigma > 0)) fail("speed_chain_slow_rate_sigma", "must be > 0 (log units)");
  if (!(speed_chain_link_sigma_gain > 0)) fail("speed_chain_link_sigma_gain", "must be > 0");
  if (!(speed_chain_min_link_sigma > 0)) fail("speed_chain_min_link_sigma", "must be > 0 (log units)");
  if (!(speed_floor_sigma > 0)) fail("speed_floor_sigma", "must be > 0 (log units)");
  if (speed_floor_min_points < 3) fail("speed_floor_min_points", "must be >= 3 (a plane)");
  if (min_matches < 5) fail("min_matches", "must be >= 5 (the essential matrix needs 5)");
  if (min_inliers < 5) fail("min_inliers", "must be >= 5");
  if (!(rotation_threshold_px > 0)) fail("rotation_threshold_px", "must be > 0 pixels");
  if (!(min_sign_support >= 0.5 && min_sign_support <= 1)) fail("min_sign_support", "must be in [0.5, 1]");
  if (!(sign_prior_support >= min_sign_support && sign_prior_support <= 1))
    fail("sign_prior_support", "must be in [min_sign_support, 1]");
  if (frame_stride < 0) fail("frame_stride", "must be >= 0 (1 measures every frame, 0 = auto from the frame rate)");
  RequireFiniteFields(*this, "vo options", kVoFields);  // what the bounds above leave open (+inf)
}

int AutoFrameStride(double fps) {
  constexpr double kMeasuredRateHz = 30;
  if (!(fps > 0) || !std::isfinite(fps)) return 1;
  return std::max(1, static_cast<int>(std::floor(fps / kMeasuredRateHz + 0.25)));
}

VoOptions WithResolvedFrameStride(VoOptions options, double fps) {
  if (options.frame_stride == 0) options.frame_stride = AutoFrameStride(fps);
  // Between measurements rotation is interpolated: beyond a quarter second a
  // turn or a stop falls between two measurements and is invented, not measured.
  constexpr double kMaxMeasurementGapS = 0.25;
  if (fps > 0 && options.frame_stride / fps > kMaxMeasurementGapS + 1e-9) {
    char problem[200];
    std::snprintf(problem, sizeof problem,
                  "field 'frame_stride' must measure at least every %.2f s (at most %d frames at %.4g fps); "
                  "%d frames is %.2f s",
                  kMaxMeasurementGapS, std::max(1, static_cast<int>(kMaxMeasurementGapS * fps + 1e-9)), fps,
                  options.frame_stride, options.frame_stride / fps);
    throw Error("vo options", "", problem);
  }
  return options;
}

nlohmann::json ToJson(const VoOptions& o) {
  return FieldsToJson(o, kVoFields);
}

VoOptions VoOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<VoOptions>(j, "vo options", where, kVoFields);
}

}  // namespace egonav::vo
