#include "core/motion/motion_pipeline.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <numbers>

#include "core/geometry/rotation.h"
#include "core/motion/yaw_source.h"
#include "core/util/error.h"

namespace egonav::motion {

namespace {

// Above this median gaze-off-path angle while walking, a video looks head-worn.
// The figure carries VO's direction error (a median 10 deg per interval), more
// so on short clips. VO on simulated walks: 30 s 720p60 (2026-12-18),
// hand-held 6.0-12.3 deg (14 walks), head-worn 11.9-26.6 (10); 10 s 540p30
// (2026-12-21, seeds 1-8), hand-held 8.8-15.7 and one 26.9, head-worn
// 13.0-28.8 and one 54.7. At 14 it flagged 4 of those 8 hand-held clips, two
// of which the head-worn preset labels 16 and 20 points worse; at 17 one
// hand-held clip (which that preset labels 4 points better) and 7 of the 8
// head-worn ones.
constexpr double kHeadWornGazeOffPathDeg = 17;

// A preset that reads the camera's forward as the body's on a video whose
// camera looks far off its path.
std::optional<std::string> HeadWornWarning(double gaze_off_path_median_deg, const MotionOptions& options) {
  if (!(gaze_off_path_median_deg > kHeadWornGazeOffPathDeg) || options.forward_signal != ForwardSignal::kCosine ||
      options.cosine_gaze_tolerance_deg > 0)
    return std::nullopt;
  // One decimal: rounded to whole degrees, 14.3 would read "14", next to a
  // threshold of "above 14".
  char deg[64];
  std::snprintf(deg, sizeof deg, "%.1f deg (above %.0f)", gaze_off_path_median_deg, kHeadWornGazeOffPathDeg);
  return "the camera looks a median " + std::string(deg) +
         " off its direction of travel while walking, as a head-worn camera does; preset '" + options.name +
         "' reads the camera's forward as the body's: the head-worn preset is made for such video";
}

}  // namespace

MotionResult RunMotionPipeline(const std::vector<geometry::RelativeMotion>& motions,
                               const MotionOptions& given_options, double fps) {
  given_options.Check();
  if (!(fps > 0) || !std::isfinite(fps))
    throw Error("motion pipeline", "", "frame rate must be > 0 fps, got " + std::to_string(fps));
  const MotionOptions options = ScaledToFrameRate(given_options, fps);
  MotionResult result;
  result.warnings = options.Warnings(fps);
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  if (options.estimate_mounting) {
    result.mounting = EstimateMounting(motions);
    if (!result.mounting.estimated)
      result.warnings.push_back(
          "camera mounting could not be estimated from the trajectory (no walk on a plane and no "
          "dominant turn axis); assuming a level camera");
  } else {
    result.mounting = {options.mounting_pitch_down_deg * kDegToRad, options.mounting_roll_deg * kDegToRad,
                       false};
  }
  const Eigen::Matrix3d robot_from_cam =
      geometry::RobotFromCamera(result.mounting.pitch_down_rad, result.mounting.roll_rad);

  ProjectedSignals p =
      Project(motions, robot_from_cam, options.forward_signal, options.cosine_min_horizontal_norm,
              options.cosine_gaze_tolerance_deg);
  // Frames VO could not measure at all (failed): the smoother does not take
  // the values held through them for data, and they keep the label before
  // them (below). A 2 s failure had held one noisy yaw rate, 0.35 rad/s, and
  // the smoother had turned it into a turn nobody made.
  std::vector<bool> measured(motions.size());
  for (size_t k = 0; k < motions.size(); ++k) measured[k] = motions[k].rotation_valid;
  auto smooth = [&](const std::vector<double>& x) {
    if (options.smoother == Smoother::kKalman) return KalmanFilter(x, options.kalman_q, options.kalman_r, measured);
    if (options.smoother == Smoother::kRts) return RtsSmoother(x, options.kalman_q, options.kalman_r, measured);
    return x;
  };
  if (options.speed_gate && options.forward_signal == ForwardSignal::kCosine)
    p.v = ApplySpeedGate(p.v, motions, options.speed_gate_ramp_into_stops, options.speed_gate_pace_quantile);
  std::vector<double> v_raw = HoldInvalid(p.v, p.v_valid);
  const std::vector<double> w_camera = HoldInvalid(p.w, p.w_valid);
  std::vector<double> v_clip = Clip(v_raw, options.v_clip_min, options.v_clip_max);
  std::vector<double> v_med = MedianFilter(v_clip, options.median_window_frames, options.median_centered);
  std::vector<double> v_f = smooth(v_med);

  const size_t n = motions.size();
  const TravelHeadings path =
      TravelHeadingsOf(motions, ChainRotations(motions), robot_from_cam, options.cosine_min_horizontal_norm);
  const std::vector<double> camera_heading = CameraHeadings(motions, robot_from_cam);
  result.gaze_off_path_median_deg = MedianGazeOffPathDeg(
      motions, camera_heading, path, WalkingPaceRate(motions, options.speed_gate_pace_quantile));
  if (std::optional<std::string> w = HeadWornWarning(result.gaze_off_path_median_deg, options))
    result.warnings.push_back(*w);
  std::vector<double> w_raw = w_camera;
  std::vector<bool> translating(n, false);
  if (options.yaw_source == YawSource::kPath && n > 0) {
    std::vector<double> t_s(n);
    for (size_t k = 0; k < n; ++k) t_s[k] = motions[k].t_s;
    std::vector<int> travel_sign(n, 0);
    for (size_t k = 0; k < n; ++k) {
      travel_sign[k] = v_f[k] > options.forward_threshold ? 1 : v_f[k] < options.backward_threshold ? -1 : 0;
      translating[k] = travel_sign[k] != 0;
    }
    std::vector<bool> path_valid;
    std::vector<double> path_rate = WindowedRate(t_s, path.heading_rad, path.valid, options.path_window_s,
                                                 options.path_end_samples, &path_valid);
    std::vector<double> in_place = w_camera;
    if (options.in_place_window_s > 0) {
      std::vector<bool> net_valid;
      std::vector<double> net =
          WindowedRate(t_s, camera_heading, p.w_valid, options.in_place_window_s, 1, &net_valid);
      for (size_t k = 0; k < n; ++k)
        if (net_valid[k]) in_place[k] = net[k];
    }
    if (options.path_camera_weight > 0)
      for (size_t k = 0; k < n; ++k)
        path_rate[k] = (1 - options.path_camera_weight) * path_rate[k] + options.path_camera_weight * in_place[k];
    if (options.stop_turn_min_deg > 0)
      for (const StopTurn& stop : StopTurns(t_s, camera_heading, path, travel_sign, options.path_window_s))
        if (stop.measured && std::abs(stop.body_turn_rad) < options.stop_turn_min_deg * kDegToRad &&
            stop.camera_sweep_rad < options.stop_turn_max_sweep_deg * kDegToRad)
          std::fill(in_place.begin() + static_cast<long>(stop.begin), in_place.begin() + static_cast<long>(stop.end),
                    0.0);
    w_raw = ComposeYawRate(translating, path_rate, path_valid, in_place);
    for (size_t k = 0; k < n; ++k) translating[k] = translating[k] && path_valid[k];
  }
  std::vector<double> w_clip = Clip(w_raw, options.w_clip_min_rad_s, options.w_clip_max_rad_s);
  std::vector<double> w_med = MedianFilter(w_clip, options.median_window_frames, options.median_centered);
  std::vector<double> w_f = smooth(w_med);

  result.frames.resize(n);
  std::vector<Action> discrete(n);
  std::vector<double> turn_threshold(n);
  for (size_t k = 0; k < n; ++k) {
    FrameSignals& f = result.frames[k];
    f.v_raw = v_raw[k];
    f.w_raw = w_raw[k];
    f.w_camera = w_camera[k];
    f.translating = translating[k];
    f.v_clipped = v_clip[k];
    f.w_clipped = w_clip[k];
    f.v_median = v_med[k];
    f.w_median = w_med[k];
    f.v_filtered = v_f[k];
    f.w_filtered = w_f[k];
    f.v_valid = p.v_valid[k];
    f.w_valid = p.w_valid[k];
    f.valid = f.v_valid && f.w_valid;
    f.discrete = Discretize(v_f[k], w_f[k], options, fps);
    turn_threshold[k] = options.TurnThresholdRadPerSecond(fps, f.discrete.linear == Linear::kStop);
  }
  std::vector<Linear> linear(n);
  for (size_t k = 0; k < n; ++k) linear[k] = result.frames[k].discrete.linear;
  const std::vector<Angular> turns =
      HoldWalkingTurns(DiscretizeTurns(w_f, turn_threshold, options.turn_release_fraction), linear,
                       static_cast<int>(std::lround(options.walking_turn_hold_s * fps)));
  for (size_t k = 0; k < n; ++k) {
    result.frames[k].discrete.angular = turns[k];
    discrete[k] = result.frames[k].discrete;
  }
  std::vector<Action> labels = HoldOverUnmeasured(ModeFilter(discrete, options.min_run_frames), measured);
  for (size_t k = 0; k < n; ++k) result.frames[k].action = labels[k];
  return result;
}

}  // namespace egonav::motion
