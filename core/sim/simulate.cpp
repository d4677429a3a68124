#include "core/sim/simulate.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/dataset/actions_csv.h"
#include "core/geometry/relative_motion.h"
#include "core/motion/motion_options.h"
#include "core/motion/motion_pipeline.h"
#include "core/sim/rng.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::sim {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What a walk folder holds (WriteCommon and the two Simulate functions): with
// --overwrite only such a folder is replaced, never one holding other work.
constexpr const char* kWalkFiles[] = {"video.mp4", "groundtruth.tum", "actions.csv", "camera.json", "walk.json"};

// Why the non-empty folder `dir` is not a walk that --overwrite may replace,
// or "": it must hold the walk.json a walk writes (a folder holding only the
// user's own video.mp4 has walk files' names too) and nothing a walk does not.
std::string NotAWalk(const fs::path& dir) {
  std::vector<std::string> foreign;
  std::error_code ec;
  fs::directory_iterator entries(dir, ec);
  if (ec) return "cannot be listed (" + ec.message() + ")";
  for (; entries != fs::directory_iterator(); entries.increment(ec)) {
    if (ec) return "cannot be listed (" + ec.message() + ")";
    const std::string name = entries->path().filename().string();
    if (std::find(std::begin(kWalkFiles), std::end(kWalkFiles), name) == std::end(kWalkFiles))
      foreign.push_back(name);
  }
  if (!foreign.empty()) {
    std::string names;
    for (size_t i = 0; i < foreign.size() && i < 3; ++i) names += (i ? ", " : "") + foreign[i];
    if (foreign.size() > 3) names += ", ...";
    return "holds files a simulated walk does not write (" + names + ")";
  }
  try {
    const nlohmann::json walk = ReadJsonFile(dir / "walk.json", "sim output");
    if (walk.is_object() && walk.contains("mode")) return "";
  } catch (const std::exception&) {
  }
  return "holds no walk.json of a simulated walk";
}

// The output folder as a transaction: everything is written into a hidden
// sibling folder that replaces the target only on Commit(), and the folder it
// replaces is moved aside first and removed only once the new one is in place.
class OutputDir {
 public:
  OutputDir(fs::path target, bool overwrite) : target_(std::move(target)) {
    if (target_.empty()) throw Error("sim output", "", "no output folder given");
    // "walk/" names the folder walk: without the separator its parent is the
    // folder beside which the hidden one is made (with it, the hidden folder
    // went inside the target, and replacing the target deleted it).
    target_ = target_.lexically_normal();
    if (!target_.has_filename() && target_.has_parent_path() && target_ != target_.root_path())
      target_ = target_.parent_path();
    std::error_code ec;
    // A link to a folder (on a bigger disk, say) is followed: the walk goes
    // where it points, and the link stays (replacing it had put a real folder
    // in its place and left the earlier walk behind the link's old target).
    if (fs::is_symlink(target_, ec)) {
      const fs::path resolved = fs::canonical(target_, ec);
      if (ec) {
        std::error_code read;
        throw Error("sim output", target_.string(),
                    "is a symbolic link to " + fs::read_symlink(target_, read).string() + ", which is not there");
      }
      target_ = resolved;
    }
    // ".", "..", or a folder holding the one we run in: replacing it would
    // pull the ground from under the shell (and had deleted its files).
    const fs::path absolute = fs::weakly_canonical(fs::absolute(target_), ec);
    const fs::path here = fs::current_path(ec);
    if (absolute.filename().empty() || absolute == absolute.root_path() ||
        std::mismatch(absolute.begin(), absolute.end(), here.begin(), here.end()).first == absolute.end())
      throw Error("sim output", target_.string(),
                  "is the current folder or holds it; name a new folder for the walk (e.g. -o walk)");
    if (fs::exists(target_, ec)) {
      if (!fs::is_directory(target_, ec)) throw Error("sim output", target_.string(), "exists and is not a folder");
      if (!fs::is_empty(target_, ec) && !overwrite)
        throw Error("sim output", target_.string(), "folder exists and is not empty (use --overwrite to replace it)");
      if (const std::string why = NotAWalk(target_); !why.empty() && !fs::is_empty(target_, ec))
        throw Error("sim output", target_.string(),
                    why + "; --overwrite replaces only a walk's folder: choose a new folder");
    }
    fs::path parent = absolute.parent_path();
    EnsureWritableDirectory(parent, "sim output");
    temp_ = HiddenSibling("tmp");
    fs::create_directories(temp_, ec);
    // The folder the user named, not the hidden one made beside it.
    if (ec) throw Error("sim output", target_.string(), "cannot be made in " + parent.string() + ": " + ec.message());
  }
  ~OutputDir() {
    if (!committed_) {
      std::error_code ec;
      fs::remove_all(temp_, ec);
    }
  }
  const fs::path& temp() const { return temp_; }
  void Commit() {
    std::error_code ec;
    fs::path replaced;
    if (fs::exists(target_, ec)) {
      replaced = HiddenSibling("old");
      fs::rename(target_, replaced, ec);
      if (ec) throw Error("sim output", target_.string(), "cannot replace the folder: " + ec.message());
    }
    fs::rename(temp_, target_, ec);
    if (ec) {
      std::error_code restore;
      if (!replaced.empty()) fs::rename(replaced, target_, restore);  // the earlier walk stays
      throw Error("sim output", target_.string(),
                  "cannot move the finished output into place: " + ec.message() +
                      (restore ? "; the earlier walk is in " + replaced.string() : std::string()));
    }
    committed_ = true;
    if (!replaced.empty()) fs::remove_all(replaced, ec);
  }

 private:
  // ".walk.tmp-123456789" beside the target.
  fs::path HiddenSibling(const char* kind) const {
    Rng rng(static_cast<uint64_t>(::getpid()) ^ static_cast<uint64_t>(Clock::now().time_since_epoch().count()));
    const fs::path absolute = fs::absolute(target_);
    std::string name = ".";  // appended piece by piece: GCC 12 warns (-Wrestrict) on "." + string
    name += absolute.filename().string();
    name += ".";
    name += kind;
    name += "-";
    name += std::to_string(rng.Next() % 1000000000);
    return absolute.parent_path() / name;
  }

  fs::path target_, temp_;
  bool committed_ = false;
};

// `source`: "ground_truth" (the walker's commands) or
// dataset::kLabelsFromExactPoses (a trajectory's labels, from the motion pipeline).
void WriteActions(const fs::path& path, const std::vector<motion::Action>& actions, double fps,
                  const SimOptions& o, const std::string& source) {
  std::vector<dataset::ActionRow> rows;
  rows.reserve(actions.size());
  for (size_t k = 0; k < actions.size(); ++k) {
    dataset::ActionRow row;
    row.frame = static_cast<int64_t>(k);
    row.t_s = static_cast<double>(k) / fps;
    row.action = actions[k];
    motion::BaseCommand cmd = motion::ToBaseCommand(actions[k], o.robot_forward_speed_m_s, o.robot_turn_rate_rad_s);
    row.linear_m_s = cmd.linear_m_s;
    row.angular_rad_s = cmd.angular_rad_s;
    row.source = source;
    rows.push_back(row);
  }
  dataset::WriteActionsCsv(path, rows);
}

// Renders `poses` (world_from_cam in the scene frame) into out/video.mp4.
double RenderVideo(const Scene& scene, const geometry::CameraIntrinsics& camera,
                   const std::vector<Eigen::Isometry3d>& scene_from_cam, const SimOptions& o,
                   const fs::path& video_path, const Progress& progress) {
  video::Mp4Writer writer(video_path, camera.width, camera.height, o.fps, o.video);
  cv::Mat frame;
  double render_s = 0;
  const int64_t n = static_cast<int64_t>(scene_from_cam.size());
  for (int64_t k = 0; k < n; ++k) {
    progress.Update("render", k, n);
    auto start = Clock::now();
    RenderFrame(scene, camera, scene_from_cam[k], frame, o.render);
    render_s += SecondsSince(start);
    writer.Write(frame);
  }
  progress.Update("encode", n, n);
  writer.Close();
  return render_s;
}

void WriteCommon(const fs::path& dir, const SimResult& r, const nlohmann::json& walk_json) {
  WriteJsonFile(dir / "camera.json", geometry::CameraToJson(r.camera));
  WriteJsonFile(dir / "walk.json", walk_json);
}

}  // namespace

void SimOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) { throw Error("sim options", field, problem); };
  if (!(duration_s > 0 && duration_s <= 3600)) fail("duration_s", "must be in (0, 3600] seconds");
  if (!(fps >= 1 && fps <= 480)) fail("fps", "must be between 1 and 480 frames per second");
  if (std::lround(duration_s * fps) < 2) {  // the walker's frame count: no step to walk, nothing for VO to measure
    char shortest[96];
    std::snprintf(shortest, sizeof shortest, "must last at least two frames (%.3g s at %g fps)", 2 / fps, fps);
    fail("duration_s", shortest);
  }
  // The value is named: one flag (--size WxH) sets both.
  if (width < 16 || width > 8192 || width % 2)
    fail("width", "must be an even number of pixels in [16, 8192], not " + std::to_string(width));
  if (height < 16 || height > 8192 || height % 2)
    fail("height", "must be an even number of pixels in [16, 8192], not " + std::to_string(height));
  if (!(hfov_deg >= 10 && hfov_deg <= 150))
    fail("hfov_deg", "must be between 10 and 150 degrees (a pinhole render wider than that is mostly stretched edges)");
  for (size_t i = 0; i < script.size(); ++i)
    if (!(script[i].duration_s > 0) || !std::isfinite(script[i].duration_s))
      fail("script[" + std::to_string(i) + "].duration_s", "must be a positive number of seconds");
  walker.Check();
  scene.Check();
  render.Check();
  video.Check();
  if (!(robot_forward_speed_m_s > 0 && robot_forward_speed_m_s <= 5))
    fail("robot_forward_speed_m_s", "must be in (0, 5] m/s");
  if (!(robot_turn_rate_rad_s > 0 && robot_turn_rate_rad_s <= 10)) fail("robot_turn_rate_rad_s", "must be in (0, 10] rad/s");
}

geometry::CameraIntrinsics SimOptions::Camera() const { return geometry::CameraFromLongSideFov(width, height, hfov_deg); }

nlohmann::json ToJson(const SimOptions& o) {
  return {{"duration_s", o.duration_s},
          {"fps", o.fps},
          {"width", o.width},
          {"height", o.height},
          {"hfov_deg", o.hfov_deg},
          {"seed", o.seed},
          {"script", ScriptToJson(o.script)},
          {"walker", ToJson(o.walker)},
          {"scene", ToJson(o.scene)},
          {"render", {{"threads", o.render.threads}, {"supersampling", o.render.supersampling}}},
          {"video", ToJson(o.video)},
          {"robot_forward_speed_m_s", o.robot_forward_speed_m_s},
          {"robot_turn_rate_rad_s", o.robot_turn_rate_rad_s},
          {"motion_preset_path", o.motion_preset_path},
          {"overwrite", o.overwrite}};
}

SimOptions SimOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  SimOptions o;
  JsonFields f(j, "sim options", where);
  f.Optional("duration_s", o.duration_s);
  f.Optional("fps", o.fps);
  f.Optional("width", o.width);
  f.Optional("height", o.height);
  f.Optional("hfov_deg", o.hfov_deg);
  f.Optional("seed", o.seed);
  if (f.Has("script")) o.script = ScriptFromJson(f.Array("script"), where);
  if (f.Has("walker")) o.walker = WalkerOptionsFromJson(f.Object("walker"), where);
  if (f.Has("scene")) o.scene = SceneOptionsFromJson(f.Object("scene"), where);
  if (f.Has("render")) {
    JsonFields r(f.Object("render"), "sim options", where, "render.");
    r.Optional("threads", o.render.threads);
    r.Optional("supersampling", o.render.supersampling);
    r.RejectUnknown();
  }
  if (f.Has("video")) o.video = video::VideoEncodeOptionsFromJson(f.Object("video"), where);
  f.Optional("robot_forward_speed_m_s", o.robot_forward_speed_m_s);
  f.Optional("robot_turn_rate_rad_s", o.robot_turn_rate_rad_s);
  f.Optional("motion_preset_path", o.motion_preset_path);
  f.Optional("overwrite", o.overwrite);
  f.RejectUnknown();
  return o;
}

WalkPlan PlanWalk(const SimOptions& o) {
  o.Check();
  WalkPlan plan;
  plan.script = o.script.empty() ? RandomIntentScript(o.duration_s, o.seed, o.walker) : o.script;
  plan.frames = SimulateWalker(plan.script, o.walker, o.fps, o.duration_s, o.seed);
  std::vector<Eigen::Vector3d> path;
  path.reserve(2 * plan.frames.size());
  for (const WalkFrame& f : plan.frames) {
    path.push_back(f.world_from_cam.translation());
    path.emplace_back(f.body_x_m, f.body_y_m, 0.0);
  }
  plan.scene = BuildRoomScene(path, o.scene, o.render.threads);
  return plan;
}

SimResult SimulateWalk(const SimOptions& o, const fs::path& out_dir, const Progress& progress) {
  const auto start = Clock::now();
  o.Check();
  OutputDir out(out_dir, o.overwrite);
  progress.Update("scene", 0, 1);
  WalkPlan plan = PlanWalk(o);
  progress.Update("scene", 1, 1);

  SimResult r;
  r.out_dir = out_dir;
  r.camera = o.Camera();
  r.script = plan.script;
  std::vector<Eigen::Isometry3d> cams;
  for (const WalkFrame& f : plan.frames) {
    r.poses.push_back({f.t_s, f.world_from_cam});
    r.actions.push_back(f.action);
    cams.push_back(f.world_from_cam);
  }
  r.render_s = RenderVideo(plan.scene, r.camera, cams, o, out.temp() / "video.mp4", progress);
  geometry::WriteTum(out.temp() / "groundtruth.tum", r.poses,
                     "egonav sim walk: T_world_cam, camera optical frame (x right, y down, z forward), z-up world, "
                     "floor at z = 0");
  WriteActions(out.temp() / "actions.csv", r.actions, o.fps, o, "ground_truth");
  nlohmann::json walk = {{"mode", "walk"},
                         {"options", ToJson(o)},
                         {"script", ScriptToJson(plan.script)},
                         {"frames", plan.frames.size()},
                         {"scene", plan.scene.Describe()},
                         {"label_rule",
                          "per frame from the body's commanded velocity after the acceleration limits: forward if v > "
                          "0.5 walk_speed_m_s, backward if v < -0.5 step_back_speed_m_s, left/right if |w| > 0.5 "
                          "veer_rate_rad_s"}};
  WriteCommon(out.temp(), r, walk);
  out.Commit();
  r.total_s = SecondsSince(start);
  return r;
}

int FramesSpanning(double span_s, double fps) {
  constexpr double kReachedFrames = 1e-3;
  return static_cast<int>(std::floor(span_s * fps + kReachedFrames)) + 1;
}

SimResult SimulateAlongTrajectory(const fs::path& tum_path, const SimOptions& o, const fs::path& out_dir,
                                  const Progress& progress) {
  const auto start = Clock::now();
  o.Check();
  const std::vector<geometry::TimedPose> input = geometry::ReadTum(tum_path);
  if (input.size() < 2) throw Error("trajectory", tum_path.string(), "needs at least two poses");
  const double t0 = input.front().t_s, span = input.back().t_s - t0;
  if (!(span > 0)) throw Error("trajectory", tum_path.string(), "all poses have the same timestamp");
  const motion::MotionOptions preset =
      o.motion_preset ? *o.motion_preset : motion::LoadMotionPreset(o.motion_preset_path);
  OutputDir out(out_dir, o.overwrite);

  SimResult r;
  r.out_dir = out_dir;
  r.camera = o.Camera();
  const int n = FramesSpanning(span, o.fps);
  for (int k = 0; k < n; ++k) {
    std::optional<Eigen::Isometry3d> pose = geometry::InterpolatePose(input, t0 + k / o.fps);
    if (!pose) pose = input.back().world_from_cam;
    r.poses.push_back({k / o.fps, *pose});
  }
  // Scene frame: the world shifted so that the floor, camera_height_m below
  // the first pose, is at z = 0.
  const double floor_z = input.front().world_from_cam.translation().z() - o.walker.camera_height_m;
  Eigen::Isometry3d scene_from_world = Eigen::Isometry3d::Identity();
  scene_from_world.translation() = Eigen::Vector3d(0, 0, -floor_z);
  std::vector<Eigen::Isometry3d> cams;
  std::vector<Eigen::Vector3d> path;
  for (size_t k = 0; k < r.poses.size(); ++k) {
    Eigen::Isometry3d c = scene_from_world * r.poses[k].world_from_cam;
    if (c.translation().z() < 0.1)
      throw Error("trajectory", tum_path.string(),
                  "pose at t = " + std::to_string(input.front().t_s + r.poses[k].t_s) +
                      " s is below the floor placed camera_height_m under the first pose");
    cams.push_back(c);
    path.push_back(c.translation());
    path.emplace_back(c.translation().x(), c.translation().y(), 0.0);
  }
  progress.Update("scene", 0, 1);
  Scene scene = BuildRoomScene(path, o.scene, o.render.threads);
  progress.Update("scene", 1, 1);

  motion::MotionResult labels =
      motion::RunMotionPipeline(geometry::RelativeMotionsFromPoses(r.poses), preset, o.fps);
  if (labels.frames.size() != r.poses.size())
    throw Error("trajectory", tum_path.string(), "motion pipeline returned a different number of frames");
  for (const motion::FrameSignals& f : labels.frames) r.actions.push_back(f.action);

  r.render_s = RenderVideo(scene, r.camera, cams, o, out.temp() / "video.mp4", progress);
  geometry::WriteTum(out.temp() / "groundtruth.tum", r.poses,
                     "egonav sim along " + tum_path.filename().string() +
                         ": T_world_cam in the input's world frame, resampled at " + std::to_string(o.fps) +
                         " fps, timestamps from 0");
  WriteActions(out.temp() / "actions.csv", r.actions, o.fps, o, std::string(dataset::kLabelsFromExactPoses));
  nlohmann::json walk = {{"mode", "trajectory"},
                         {"options", ToJson(o)},
                         {"source_trajectory", fs::absolute(tum_path).string()},
                         {"source_t0_s", t0},
                         {"floor_z_m", floor_z},
                         {"frames", r.poses.size()},
                         {"motion_preset", motion::ToJson(preset)},
                         {"motion_warnings", labels.warnings},
                         {"scene_from_world_z_offset_m", -floor_z},
                         {"scene", scene.Describe()}};
  WriteCommon(out.temp(), r, walk);
  out.Commit();
  r.total_s = SecondsSince(start);
  return r;
}

}  // namespace egonav::sim
