// The simulator's front door: synthetic walks (ground truth for egonav and the
// default input of `make demo`) and renderings along a given trajectory.
//
// Output folder (written to a temporary sibling and renamed into place when
// complete, so it is never half-written; an existing non-empty folder is
// refused unless options.overwrite):
//   video.mp4         H.264 (libx264, yuv420p), width x height at fps, frame k at t = k / fps
//   groundtruth.tum   T_world_cam per frame, camera optical frame (x right, y down,
//                     z forward), z-up world; timestamps k / fps
//   actions.csv       per-frame ground-truth actions (dataset::WriteActionsCsv,
//                     source "ground_truth", robot commands 0.2 m/s / 0.4 rad/s);
//                     along a given trajectory, what the motion preset makes of
//                     the exact poses, source dataset::kLabelsFromExactPoses
//   camera.json       intrinsics (geometry::CameraToJson)
//   walk.json         {"mode", "options", "script", "scene", "frames", ...}
//
//   SimOptions options;             // 20 s, 60 fps, 1920x1080, head style
//   options.seed = 7;
//   std::atomic<bool> cancel{false};
//   SimResult r = SimulateWalk(options, "out/walk7", Progress{StderrProgressLine(), &cancel});
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/camera.h"
#include "core/geometry/tum.h"
#include "core/motion/action.h"
#include "core/motion/motion_options.h"
#include "core/sim/intent.h"
#include "core/sim/renderer.h"
#include "core/sim/scene.h"
#include "core/video/video_writer.h"
#include "core/sim/walker.h"
#include "core/util/progress.h"

namespace egonav::sim {

struct SimOptions {
  double duration_s = 20.0;  // length of a synthetic walk, seconds (trajectory mode: the trajectory's)
  double fps = 60.0;         // frames per second of the video and the poses
  int width = 1920;          // image width, pixels (even)
  int height = 1080;         // image height, pixels (even)
  // Field of view across the picture's long side, degrees (a phone's; a
  // portrait render's vertical one, as egonav process assumes without calibration).
  double hfov_deg = geometry::kPhoneMainCameraHfovDeg;
  uint64_t seed = 1;         // the walk: intent script (when none is given) and camera motion
  // A given intent script (replaces the random one); empty = random from `seed`.
  IntentScript script;
  WalkerOptions walker;      // style, heights (camera_height_m: head, and trajectory floor), speeds
  SceneOptions scene;        // room, furniture, textures (texture_seed)
  RenderOptions render;      // threads, supersampling
  video::VideoEncodeOptions video;  // crf, preset, keyframe interval
  double robot_forward_speed_m_s = 0.2;  // command written for "forward" in actions.csv
  double robot_turn_rate_rad_s = 0.4;    // command written for "left" in actions.csv
  // Trajectory mode: motion preset that labels the exact poses: `motion_preset`
  // when set (the CLI reads it with pipeline::LoadPreset, which takes bundled
  // names and "base"), else the complete preset file at motion_preset_path.
  std::string motion_preset_path = "assets/presets/default.json";
  std::optional<motion::MotionOptions> motion_preset;
  bool overwrite = false;    // replace an existing non-empty output folder

  void Check() const;  // throws Error naming the field
  geometry::CameraIntrinsics Camera() const;  // CameraFromLongSideFov(width, height, hfov_deg)
};

nlohmann::json ToJson(const SimOptions& options);
// Absent fields keep their defaults; unknown fields are errors.
SimOptions SimOptionsFromJson(const nlohmann::json& j, const std::string& where);

struct SimResult {
  std::filesystem::path out_dir;
  geometry::CameraIntrinsics camera;
  std::vector<geometry::TimedPose> poses;  // as written to groundtruth.tum
  std::vector<motion::Action> actions;     // as written to actions.csv
  IntentScript script;                     // walk mode: the script used
  double render_s = 0;                     // wall time spent rendering
  double total_s = 0;                      // wall time of the whole call
};

// A walk planned but not rendered: script, per-frame body and camera, and the
// room built around it. Tests and benchmarks use these pieces directly.
struct WalkPlan {
  IntentScript script;
  std::vector<WalkFrame> frames;
  Scene scene;
};
WalkPlan PlanWalk(const SimOptions& options);

SimResult SimulateWalk(const SimOptions& options, const std::filesystem::path& out_dir, const Progress& progress);

// Renders along a TUM trajectory (T_world_cam, optical frame, z-up world whose
// origin need not be on the floor): the floor lies walker.camera_height_m below
// the FIRST pose, the room contains the whole path with the scene margin. Poses
// are resampled at `fps` over the trajectory's time span (timestamps in the
// output start at 0; positions stay in the input's world frame). Actions:
// motion::RunMotionPipeline on the exact poses with the preset at
// options.motion_preset_path. options.duration_s is ignored.
SimResult SimulateAlongTrajectory(const std::filesystem::path& tum_path, const SimOptions& options,
                                  const std::filesystem::path& out_dir, const Progress& progress);

// The frames at `fps` from 0 to `span_s` both included, where an end within a
// thousandth of a frame counts as reached: TUM files keep microseconds, so a
// trajectory's last pose (egonav's own groundtruth.tum too) lies a fraction
// of a microsecond before or after its frame time.
int FramesSpanning(double span_s, double fps);

}  // namespace egonav::sim
