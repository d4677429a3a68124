#include "core/motion/motion_pipeline.h"

#include <cmath>
#include <numbers>

#include "core/geometry/rotation.h"
#include "core/util/error.h"

namespace egonav::motion {

MotionResult RunMotionPipeline(const std::vector<geometry::RelativeMotion>& motions,
                               const MotionOptions& options, double fps) {
  options.Check();
  if (!(fps > 0) || !std::isfinite(fps))
    throw Error("motion pipeline", "", "frame rate must be > 0 fps, got " + std::to_string(fps));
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
      Project(motions, robot_from_cam, options.forward_signal, options.cosine_min_horizontal_norm);
  std::vector<double> v_raw = HoldInvalid(p.v, p.v_valid);
  std::vector<double> w_raw = HoldInvalid(p.w, p.w_valid);
  std::vector<double> v_clip = Clip(v_raw, options.v_clip_min, options.v_clip_max);
  std::vector<double> w_clip = Clip(w_raw, options.w_clip_min_rad_s, options.w_clip_max_rad_s);
  std::vector<double> v_med = MedianFilter(v_clip, options.median_window_frames, options.median_centered);
  std::vector<double> w_med = MedianFilter(w_clip, options.median_window_frames, options.median_centered);
  std::vector<double> v_f = v_med, w_f = w_med;
  if (options.smoother == Smoother::kKalman) {
    v_f = KalmanFilter(v_med, options.kalman_q, options.kalman_r);
    w_f = KalmanFilter(w_med, options.kalman_q, options.kalman_r);
  } else if (options.smoother == Smoother::kRts) {
    v_f = RtsSmoother(v_med, options.kalman_q, options.kalman_r);
    w_f = RtsSmoother(w_med, options.kalman_q, options.kalman_r);
  }

  const size_t n = motions.size();
  result.frames.resize(n);
  std::vector<Action> discrete(n);
  for (size_t k = 0; k < n; ++k) {
    FrameSignals& f = result.frames[k];
    f.v_raw = v_raw[k];
    f.w_raw = w_raw[k];
    f.v_clipped = v_clip[k];
    f.w_clipped = w_clip[k];
    f.v_median = v_med[k];
    f.w_median = w_med[k];
    f.v_filtered = v_f[k];
    f.w_filtered = w_f[k];
    f.v_valid = p.v_valid[k];
    f.w_valid = p.w_valid[k];
    f.valid = f.v_valid && f.w_valid;
    f.discrete = discrete[k] = Discretize(v_f[k], w_f[k], options, fps);
  }
  std::vector<Action> labels = ModeFilter(discrete, options.min_run_frames);
  for (size_t k = 0; k < n; ++k) result.frames[k].action = labels[k];
  return result;
}

}  // namespace egonav::motion
