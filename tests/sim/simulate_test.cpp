// The written output: video decodes to the right frames, the TUM file, the
// actions CSV and camera.json read back to what was simulated; the folder is
// never half-written; the TUM-trajectory mode places the floor and the room.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "core/dataset/actions_csv.h"
#include "core/geometry/camera.h"
#include "core/geometry/tum.h"
#include "core/sim/simulate.h"
#include "core/util/error.h"
#include "core/util/atomic_file.h"
#include "core/util/json_io.h"
#include "tests/test_support.h"

namespace egonav::sim {
namespace {

namespace fs = std::filesystem;

SimOptions QuickOptions() {
  SimOptions o;
  o.duration_s = 2.0;
  o.fps = 30;
  o.width = 192;
  o.height = 108;
  o.scene.texels_per_m = 40;
  o.video.preset = "ultrafast";
  o.video.crf = 18;
  o.script = {{Intent::kStop, 0.5}, {Intent::kWalk, 1.0}, {Intent::kTurnLeft, 0.5}};
  return o;
}

TEST(SimulateWalk, WritesFilesThatReadBack) {
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  const fs::path out = tmp / "walk";
  std::vector<std::string> stages;
  Progress progress{[&](std::string_view stage, int64_t, int64_t) { stages.emplace_back(stage); }, nullptr};
  SimResult r = SimulateWalk(o, out, progress);
  ASSERT_EQ(r.poses.size(), 60u);
  ASSERT_EQ(r.actions.size(), 60u);
  EXPECT_NE(std::find(stages.begin(), stages.end(), "render"), stages.end());

  // Video: H.264 that decodes to 60 frames of 192x108 matching the renderer.
  cv::VideoCapture cap((out / "video.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 192);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), 108);
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 30.0, 1e-3);
  WalkPlan plan = PlanWalk(o);
  int decoded = 0;
  cv::Mat frame;
  while (cap.read(frame)) {
    if (decoded == 0 || decoded == 45) {
      cv::Mat rendered;
      RenderFrame(plan.scene, o.Camera(), plan.frames[decoded].world_from_cam, rendered, o.render);
      EXPECT_LT(cv::norm(frame, rendered, cv::NORM_L1) / frame.total() / 3, 6.0) << "frame " << decoded;
    }
    ++decoded;
  }
  EXPECT_EQ(decoded, 60);

  // Trajectory: what was simulated, to the file's precision.
  auto tum = geometry::ReadTum(out / "groundtruth.tum");
  ASSERT_EQ(tum.size(), 60u);
  for (size_t k = 0; k < tum.size(); ++k) {
    EXPECT_NEAR(tum[k].t_s, k / 30.0, 1e-6);
    EXPECT_LT((tum[k].world_from_cam.translation() - r.poses[k].world_from_cam.translation()).norm(), 1e-6);
    EXPECT_LT((tum[k].world_from_cam.rotation() - r.poses[k].world_from_cam.rotation()).norm(), 1e-6);
    EXPECT_LT((tum[k].world_from_cam.translation() - plan.frames[k].world_from_cam.translation()).norm(), 1e-6);
  }

  // Actions: ground truth with the robot's commands.
  auto rows = dataset::ReadActionsCsv(out / "actions.csv");
  ASSERT_EQ(rows.size(), 60u);
  int forward = 0, left = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].frame, static_cast<int64_t>(k));
    EXPECT_EQ(rows[k].action, r.actions[k]);
    EXPECT_EQ(rows[k].action, plan.frames[k].action);
    EXPECT_EQ(rows[k].source, "ground_truth");
    EXPECT_DOUBLE_EQ(rows[k].linear_m_s, 0.2 * static_cast<int>(rows[k].action.linear));
    EXPECT_DOUBLE_EQ(rows[k].angular_rad_s, 0.4 * static_cast<int>(rows[k].action.angular));
    forward += rows[k].action.linear == motion::Linear::kForward;
    left += rows[k].action.angular == motion::Angular::kLeft;
  }
  EXPECT_GT(forward, 15);
  EXPECT_GT(left, 5);

  auto cam = geometry::LoadCameraJson(out / "camera.json");
  EXPECT_EQ(cam.width, 192);
  EXPECT_NEAR(cam.fx, o.Camera().fx, 1e-9);
  nlohmann::json walk = ReadJsonFile(out / "walk.json", "walk");
  EXPECT_EQ(walk["mode"], "walk");
  EXPECT_EQ(ScriptFromJson(walk["script"], "walk.json").size(), 3u);
  EXPECT_EQ(walk["scene"]["goals"].size(), 3u);
  SimOptions back = SimOptionsFromJson(walk["options"], "walk.json");
  EXPECT_EQ(ToJson(back), ToJson(o));
  // Nothing else, and no temporary folder left beside it.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(out)) ++entries, (void)e;
  EXPECT_EQ(entries, 5);
  for (const auto& e : fs::directory_iterator(tmp.path())) EXPECT_EQ(e.path().filename(), "walk");
}

TEST(SimulateWalk, RefusesNonEmptyFolderUnlessOverwrite) {
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  o.duration_s = 0.5;
  const fs::path out = tmp / "walk";
  fs::create_directories(out);
  WriteFileAtomic(out / "keep.txt", "precious");
  EXPECT_THROW(SimulateWalk(o, out, {}), Error);
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
  // --overwrite replaces a walk, never a folder holding other work (it had
  // deleted a processed session and the user's notes beside it).
  o.overwrite = true;
  EXPECT_EQ(testing::ErrorOf([&] { SimulateWalk(o, out, {}); }),
            "sim output: " + out.string() +
                ": holds files a simulated walk does not write (keep.txt); --overwrite replaces only a walk's folder: "
                "choose a new folder");
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
  // A folder holding only the user's own video.mp4 is not a walk either.
  fs::remove(out / "keep.txt");
  WriteFileAtomic(out / "video.mp4", "the user's own recording");
  EXPECT_NE(testing::ErrorOf([&] { SimulateWalk(o, out, {}); }).find("holds no walk.json of a simulated walk"),
            std::string::npos);
  EXPECT_EQ(ReadFileBytes(out / "video.mp4", "video"), "the user's own recording");
  fs::remove(out / "video.mp4");
  SimulateWalk(o, out, {});
  WriteFileAtomic(out / "walk.json", R"({"mode": "walk", "marker": 1})");  // a walk's folder, marked
  SimulateWalk(o, out, {});  // a walk over a walk
  EXPECT_EQ(ReadJsonFile(out / "walk.json", "walk").count("marker"), 0u) << "the walk was replaced";
  EXPECT_TRUE(fs::exists(out / "video.mp4"));
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1) << "nothing left beside it";
}

TEST(SimulateWalk, NeverReplacesTheFolderItRunsIn) {
  // "-o . --overwrite" had emptied the current folder, then failed.
  testing::TempDir tmp;
  fs::create_directories(tmp / "inner");
  WriteFileAtomic(tmp / "video.mp4", "a walk's name, but the folder we stand in");
  const fs::path cwd = fs::current_path();
  fs::current_path(tmp / "inner");
  SimOptions o = QuickOptions();
  o.duration_s = 0.5;
  o.overwrite = true;
  const std::string here = testing::ErrorOf([&] { SimulateWalk(o, ".", {}); });
  const std::string above = testing::ErrorOf([&] { SimulateWalk(o, "..", {}); });
  fs::current_path(cwd);
  EXPECT_NE(here.find("is the current folder or holds it"), std::string::npos) << here;
  EXPECT_NE(above.find("is the current folder or holds it"), std::string::npos) << above;
  EXPECT_TRUE(fs::exists(tmp / "video.mp4"));
  EXPECT_TRUE(fs::exists(tmp / "inner"));
}

TEST(SimulateWalk, AFolderWithATrailingSlashIsThatFolder) {
  // The README's own "sim walk -o walk/": the hidden folder had been made
  // inside the target, deleted with it, and the finished render lost.
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  o.duration_s = 0.5;
  SimulateWalk(o, (tmp / "walk").string() + "/", {});
  EXPECT_TRUE(fs::exists(tmp / "walk" / "video.mp4"));
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1) << "no hidden folder left";
  o.overwrite = true;
  SimulateWalk(o, (tmp / "walk").string() + "//", {});
  EXPECT_TRUE(fs::exists(tmp / "walk" / "video.mp4"));
}

// A link to a folder is followed: the walk is written where it points, and
// the link stays a link (it had been replaced by a real folder).
TEST(SimulateWalk, ALinkedFolderIsWrittenThroughItsLink) {
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  o.duration_s = 0.5;
  fs::create_directories(tmp / "big_disk");
  fs::create_directory_symlink(tmp / "big_disk" / "walk", tmp / "walk");
  EXPECT_NE(testing::ErrorOf([&] { SimulateWalk(o, tmp / "walk", {}); })
                .find("walk: is a symbolic link to " + (tmp / "big_disk" / "walk").string() + ", which is not there"),
            std::string::npos);
  fs::create_directories(tmp / "big_disk" / "walk");
  SimulateWalk(o, tmp / "walk", {});
  o.overwrite = true;
  SimulateWalk(o, tmp / "walk", {});
  EXPECT_TRUE(fs::is_symlink(tmp / "walk"));
  EXPECT_TRUE(fs::exists(tmp / "big_disk" / "walk" / "video.mp4"));
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp / "big_disk"), fs::directory_iterator()), 1)
      << "no hidden folder left beside the walk";
}

TEST(SimulateWalk, CancellationLeavesNothingBehind) {
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  std::atomic<bool> cancel{false};
  Progress progress{[&](std::string_view stage, int64_t done, int64_t) {
                      if (stage == "render" && done == 10) cancel = true;
                    },
                    &cancel};
  EXPECT_THROW(SimulateWalk(o, tmp / "walk", progress), Cancelled);
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(SimulateWalk, SameSeedSameVideoFrames) {
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  o.script.clear();  // random script from the seed
  o.duration_s = 1.0;
  o.seed = 5;
  SimulateWalk(o, tmp / "a", {});
  SimulateWalk(o, tmp / "b", {});
  o.seed = 6;
  SimulateWalk(o, tmp / "c", {});
  EXPECT_EQ(ReadFileBytes(tmp / "a" / "groundtruth.tum", "t"), ReadFileBytes(tmp / "b" / "groundtruth.tum", "t"));
  EXPECT_NE(ReadFileBytes(tmp / "a" / "groundtruth.tum", "t"), ReadFileBytes(tmp / "c" / "groundtruth.tum", "t"));
  cv::VideoCapture a((tmp / "a" / "video.mp4").string(), cv::CAP_FFMPEG), b((tmp / "b" / "video.mp4").string(), cv::CAP_FFMPEG);
  cv::Mat fa, fb;
  int n = 0;
  while (a.read(fa) && b.read(fb)) {
    ASSERT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0) << n;
    ++n;
  }
  EXPECT_EQ(n, 30);
}

// A trajectory in a world whose origin is 5 m below... not on the floor: the
// camera walks 2 m along +y at z = 5, turns 90 deg left in place, walks on.
fs::path WriteTrajectory(const fs::path& path) {
  std::vector<geometry::TimedPose> poses;
  const double fps = 100;
  Eigen::Matrix3d level;  // optical axes for a camera looking along +y (world z up)
  level.col(0) = Eigen::Vector3d(1, 0, 0);   // right = +x
  level.col(1) = Eigen::Vector3d(0, 0, -1);  // down
  level.col(2) = Eigen::Vector3d(0, 1, 0);   // forward = +y
  Eigen::Vector3d pos(10.0, -3.0, 5.0);
  double yaw = 0;  // about world z, from +y towards -x (left)
  for (int k = 0; k <= 6 * fps; ++k) {
    double t = k / fps;
    double v = (t < 3.0 || t > 4.6) ? 0.65 : 0.0;
    double w = (t >= 3.2 && t < 4.4) ? 1.3 : 0.0;
    Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    geometry::TimedPose p;
    p.t_s = 100.0 + t;  // timestamps need not start at 0
    p.world_from_cam.linear() = Rz * level;
    p.world_from_cam.translation() = pos;
    poses.push_back(p);
    pos += Rz * Eigen::Vector3d(0, v / fps, 0);
    yaw += w / fps;
  }
  geometry::WriteTum(path, poses);
  return path;
}

TEST(SimulateAlongTrajectory, FloorBelowFirstPoseRoomAroundPathActionsFromPipeline) {
  testing::TempDir tmp;
  fs::path tum = WriteTrajectory(tmp / "in.tum");
  SimOptions o = QuickOptions();
  o.motion_preset_path = (testing::SourceDir() / "assets" / "presets" / "default.json").string();
  SimResult r = SimulateAlongTrajectory(tum, o, tmp / "out", {});
  // 6 s at 30 fps, timestamps from 0, poses in the input's world frame.
  ASSERT_EQ(r.poses.size(), 181u);
  EXPECT_NEAR(r.poses.back().t_s, 6.0, 1e-9);
  EXPECT_NEAR(r.poses.front().world_from_cam.translation().z(), 5.0, 1e-9);
  nlohmann::json walk = ReadJsonFile(tmp / "out" / "walk.json", "walk");
  EXPECT_EQ(walk["mode"], "trajectory");
  EXPECT_NEAR(walk["floor_z_m"].get<double>(), 5.0 - 1.6, 1e-9);
  // The room (scene frame: floor at z = 0) contains the path with the margin.
  auto lo = walk["scene"]["room_min_m"].get<std::vector<double>>();
  auto hi = walk["scene"]["room_max_m"].get<std::vector<double>>();
  EXPECT_NEAR(lo[2], 0.0, 1e-6);
  for (const auto& p : r.poses) {
    Eigen::Vector3d c = p.world_from_cam.translation();
    EXPECT_GE(c.x() - lo[0], o.scene.room_margin_m - 1e-3);
    EXPECT_GE(hi[0] - c.x(), o.scene.room_margin_m - 1e-3);
    EXPECT_GE(c.y() - lo[1], o.scene.room_margin_m - 1e-3);
    EXPECT_GE(hi[1] - c.y(), o.scene.room_margin_m - 1e-3);
    EXPECT_NEAR(c.z() - 3.4, 1.6, 1e-6);
  }
  // The renderer sees the floor 1.6 m below the camera: rays straight down.
  auto tum_out = geometry::ReadTum(tmp / "out" / "groundtruth.tum");
  ASSERT_EQ(tum_out.size(), 181u);
  // Actions: what the motion pipeline makes of the exact poses.
  auto rows = dataset::ReadActionsCsv(tmp / "out" / "actions.csv");
  ASSERT_EQ(rows.size(), 181u);
  // Marked as a preset's labels, not a walker's commands (they had said "ground_truth").
  EXPECT_EQ(rows.front().source, dataset::kLabelsFromExactPoses);
  auto count = [&](double t0, double t1, auto pred) {
    int n = 0, total = 0;
    for (const auto& row : rows)
      if (row.t_s >= t0 && row.t_s < t1) n += pred(row.action), ++total;
    return static_cast<double>(n) / total;
  };
  EXPECT_GT(count(0.5, 2.5, [](motion::Action a) { return a.linear == motion::Linear::kForward; }), 0.9);
  EXPECT_GT(count(3.5, 4.2, [](motion::Action a) { return a.angular == motion::Angular::kLeft; }), 0.9);
  cv::VideoCapture cap((tmp / "out" / "video.mp4").string(), cv::CAP_FFMPEG);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 181);
}

// A trajectory's last pose, its time kept to the microsecond, is a frame:
// egonav's own 240-pose groundtruth.tum at 60 fps had given 239 frames.
TEST(SimulateAlongTrajectory, TheLastPoseRoundedToTheMicrosecondIsAFrame) {
  EXPECT_EQ(FramesSpanning(3.983333, 60), 240);  // 239 / 60 = 3.9833333...
  EXPECT_EQ(FramesSpanning(3.983334, 60), 240);
  EXPECT_EQ(FramesSpanning(6.0, 30), 181);
  EXPECT_EQ(FramesSpanning(6.02, 30), 181) << "half a frame past the last is not another";
}

TEST(SimulateAlongTrajectory, BadInputNamesTheFile) {
  testing::TempDir tmp;
  SimOptions o = QuickOptions();
  o.motion_preset_path = (testing::SourceDir() / "assets" / "presets" / "default.json").string();
  WriteFileAtomic(tmp / "one.tum", "0 0 0 0 0 0 0 1\n");
  try {
    SimulateAlongTrajectory(tmp / "one.tum", o, tmp / "out", {});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("one.tum"), std::string::npos);
  }
  // A trajectory dropping 2 m goes through the floor placed 1.6 m under its start.
  WriteFileAtomic(tmp / "down.tum", "0 0 0 0 0 0 0 1\n1 0 0 -2 0 0 0 1\n");
  EXPECT_THROW(SimulateAlongTrajectory(tmp / "down.tum", o, tmp / "out2", {}), Error);
  EXPECT_FALSE(fs::exists(tmp / "out2"));
}

}  // namespace
}  // namespace egonav::sim
