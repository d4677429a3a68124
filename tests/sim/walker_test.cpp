// The synthetic walker: determinism, walking statistics against SPEC §7, the
// ground-truth labels of each intent, random scripts, options.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numeric>

#include <gtest/gtest.h>

#include "core/geometry/rotation.h"
#include "core/sim/simulate.h"
#include "core/sim/walker.h"
#include "core/util/error.h"

namespace egonav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * (v.size() - 1))];
}

double StdDev(const std::vector<double>& v) {
  double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}

// Frequency (Hz) of the largest DFT bin of x (mean removed) between lo and hi Hz.
double DominantFrequency(const std::vector<double>& x, double fps, double lo, double hi) {
  double m = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
  double best_f = 0, best_p = -1;
  for (double f = lo; f <= hi; f += 0.01) {
    std::complex<double> acc = 0;
    for (size_t k = 0; k < x.size(); ++k) acc += (x[k] - m) * std::polar(1.0, -2 * kPi * f * k / fps);
    if (std::norm(acc) > best_p) best_p = std::norm(acc), best_f = f;
  }
  return best_f;
}

std::string Label(const motion::Action& a) {
  std::string l = a.linear == motion::Linear::kForward ? "forward" : a.linear == motion::Linear::kBackward ? "backward" : "stop";
  std::string r = a.angular == motion::Angular::kLeft ? "left" : a.angular == motion::Angular::kRight ? "right" : "straight";
  return l + "_" + r;
}

TEST(Walker, SameSeedSamePosesOtherSeedDifferent) {
  WalkerOptions o;
  IntentScript script = RandomIntentScript(10, 3, o);
  auto a = SimulateWalker(script, o, 30, 10, 3);
  auto b = SimulateWalker(RandomIntentScript(10, 3, o), o, 30, 10, 3);
  ASSERT_EQ(a.size(), 300u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].world_from_cam.matrix(), b[k].world_from_cam.matrix()) << k;
    ASSERT_EQ(a[k].action, b[k].action);
  }
  auto c = SimulateWalker(RandomIntentScript(10, 4, o), o, 30, 10, 4);
  double diff = 0;
  for (size_t k = 0; k < a.size(); ++k)
    diff = std::max(diff, (a[k].world_from_cam.translation() - c[k].world_from_cam.translation()).norm());
  EXPECT_GT(diff, 0.3);
}

TEST(Walker, WalkingSpeedBobAndSwayMatchRealWalking) {
  WalkerOptions o;  // head style
  const double fps = 60;
  IntentScript script = {{Intent::kStop, 1.0}, {Intent::kWalk, 12.0}, {Intent::kStop, 1.0}};
  auto frames = SimulateWalker(script, o, fps, 14, 11);
  std::vector<double> z, lateral, speed;
  for (const WalkFrame& f : frames) {
    if (f.t_s < 3.0 || f.t_s > 12.5) continue;
    EXPECT_NEAR(f.v_m_s, 0.65, 1e-6);
    const Eigen::Vector3d p = f.world_from_cam.translation();
    z.push_back(p.z());
    lateral.push_back(p.y());  // body walks along +x
  }
  // Camera speed over whole strides equals the body's.
  const auto& a = frames[static_cast<size_t>(3 * fps)];
  const auto& b = frames[static_cast<size_t>(3 * fps + 8 * fps / o.step_frequency_hz)];  // 4 strides
  double v = (b.world_from_cam.translation() - a.world_from_cam.translation()).head<2>().norm() / (b.t_s - a.t_s);
  EXPECT_NEAR(v, 0.65, 0.04);
  std::printf("head bob std %.1f cm at %.2f Hz, sway std %.1f cm at %.2f Hz, speed over strides %.3f m/s\n",
              100 * StdDev(z), DominantFrequency(z, fps, 0.5, 4.0), 100 * StdDev(lateral),
              DominantFrequency(lateral, fps, 0.5, 4.0), v);
  // SPEC §7: vertical head bob about 3 cm (std), at the step frequency (~2 Hz).
  EXPECT_GT(StdDev(z), 0.022);
  EXPECT_LT(StdDev(z), 0.038);
  EXPECT_NEAR(DominantFrequency(z, fps, 0.5, 4.0), o.step_frequency_hz, 0.1);
  // Lateral sway at the stride frequency (half the step frequency), a few cm.
  EXPECT_NEAR(DominantFrequency(lateral, fps, 0.5, 4.0), o.step_frequency_hz / 2, 0.1);
  EXPECT_GT(StdDev(lateral), 0.01);
  EXPECT_LT(StdDev(lateral), 0.08);
  EXPECT_NEAR(frames.front().world_from_cam.translation().z(), 1.6, 0.02);
}

// Angle between the camera's forward axis and its direction of motion, both
// horizontal, over the frames where the body walks.
std::vector<double> GazeOffPathDeg(const std::vector<WalkFrame>& frames, const WalkerOptions& o) {
  std::vector<double> out;
  for (size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].v_m_s < 0.8 * o.walk_speed_m_s) continue;
    Eigen::Vector3d motion = frames[k].world_from_cam.translation() - frames[k - 1].world_from_cam.translation();
    Eigen::Vector3d fwd = frames[k].world_from_cam.rotation().col(2);
    motion.z() = 0;
    fwd.z() = 0;
    out.push_back(geometry::AngleBetween(motion, fwd) * 180 / kPi);
  }
  return out;
}

TEST(Walker, HeadGazeWandersOffThePathLikeSpec7HandheldLess) {
  WalkerOptions head;
  std::vector<double> all;
  for (uint64_t seed : {1, 2, 3, 4}) {
    auto frames = SimulateWalker(RandomIntentScript(60, seed, head), head, 60, 60, seed);
    auto off = GazeOffPathDeg(frames, head);
    all.insert(all.end(), off.begin(), off.end());
  }
  ASSERT_GT(all.size(), 2000u);
  std::printf("head gaze off path: median %.1f deg, p90 %.1f deg over %zu walking frames\n", Percentile(all, 0.5),
              Percentile(all, 0.9), all.size());
  // SPEC §7 (Aria, head-worn): median 25 deg, 90th percentile 51 deg.
  EXPECT_NEAR(Percentile(all, 0.5), 25.0, 6.0);
  EXPECT_NEAR(Percentile(all, 0.9), 51.0, 10.0);

  WalkerOptions phone;
  phone.style = CameraStyle::kHandheld;
  std::vector<double> hand;
  for (uint64_t seed : {1, 2}) {
    auto frames = SimulateWalker(RandomIntentScript(60, seed, phone), phone, 60, 60, seed);
    auto off = GazeOffPathDeg(frames, phone);
    hand.insert(hand.end(), off.begin(), off.end());
  }
  std::printf("handheld gaze off path: median %.1f deg, p90 %.1f deg\n", Percentile(hand, 0.5), Percentile(hand, 0.9));
  EXPECT_LT(Percentile(hand, 0.5), 12.0);
  EXPECT_GT(Percentile(hand, 0.5), 2.0);
}

TEST(Walker, HandheldIsLowerAndPitchedDown) {
  WalkerOptions o;
  o.style = CameraStyle::kHandheld;
  auto frames = SimulateWalker({{Intent::kStop, 2.0}}, o, 30, 2, 5);
  for (const WalkFrame& f : frames) {
    EXPECT_NEAR(f.world_from_cam.translation().z(), 1.3, 0.02);
    // Optical z axis points down by the mean handheld pitch (12 deg) within the wander.
    double pitch_down = std::asin(-f.world_from_cam.rotation().col(2).z()) * 180 / kPi;
    EXPECT_NEAR(pitch_down, 12.0, 5.0);
  }
}

// A chest mount has no gaze of its own: standing, it faces where the body
// faces; walking, it only swings with the torso's counter-rotation, at the
// stride frequency; it does not look into turns before the body makes them.
TEST(Walker, ChestMountTurnsOnlyWithTheTorso) {
  WalkerOptions o;
  o.style = CameraStyle::kChest;
  const double fps = 60;
  IntentScript script = {{Intent::kStop, 2.0}, {Intent::kWalk, 10.0}, {Intent::kStop, 1.0}, {Intent::kTurnLeft, 3.0}};
  auto frames = SimulateWalker(script, o, fps, ScriptDuration(script), 4);
  std::vector<double> walking_offset_deg;
  for (const WalkFrame& f : frames) {
    const double offset_deg = f.gaze_yaw_offset_rad * 180 / kPi;
    const double pitch_down_deg = std::asin(-f.world_from_cam.rotation().col(2).z()) * 180 / kPi;
    if (f.t_s < 1.9) {  // standing: level with the body, 1.27 m up, pitched down 10 deg
      EXPECT_NEAR(offset_deg, 0.0, 0.5) << f.t_s;
      EXPECT_NEAR(f.world_from_cam.translation().z(), 1.27, 0.01) << f.t_s;
      EXPECT_NEAR(pitch_down_deg, 10.0, 0.5) << f.t_s;
    }
    if (f.t_s > 4 && f.t_s < 11) walking_offset_deg.push_back(offset_deg);
    EXPECT_LT(std::abs(offset_deg), 4.0) << f.t_s;  // never more than the torso's swing
  }
  std::printf("chest yaw swing while walking: std %.1f deg at %.2f Hz\n", StdDev(walking_offset_deg),
              DominantFrequency(walking_offset_deg, fps, 0.3, 4.0));
  EXPECT_GT(StdDev(walking_offset_deg), 1.0);
  EXPECT_NEAR(DominantFrequency(walking_offset_deg, fps, 0.3, 4.0), o.step_frequency_hz / 2, 0.1);
  // Into the turn on the spot: the camera's yaw stays with the body's.
  const double turn_start_s = 13.0;
  for (const WalkFrame& f : frames)
    if (f.t_s > turn_start_s - 0.5 && f.t_s < turn_start_s + 0.3)
      EXPECT_LT(std::abs(f.gaze_yaw_offset_rad) * 180 / kPi, 1.5) << f.t_s;
}

TEST(Walker, IntentsGiveTheirLabels) {
  WalkerOptions o;
  IntentScript script = {{Intent::kStop, 2}, {Intent::kWalk, 3},      {Intent::kStop, 2},
                         {Intent::kTurnLeft, 2}, {Intent::kTurnRight, 2}, {Intent::kVeerLeft, 3},
                         {Intent::kVeerRight, 3}, {Intent::kStop, 2},    {Intent::kStepBack, 2},
                         {Intent::kStop, 2}};
  const double fps = 60;
  auto frames = SimulateWalker(script, o, fps, ScriptDuration(script), 9);
  const char* expected[] = {"stop_straight",  "forward_straight", "stop_straight", "stop_left",     "stop_right",
                            "forward_left",   "forward_right",    "stop_straight", "backward_straight", "stop_straight"};
  double start = 0;
  for (size_t i = 0; i < script.size(); ++i) {
    // The second half of each segment: the body has settled on its intent.
    const double mid = start + 0.75 * script[i].duration_s;
    EXPECT_EQ(Label(frames[static_cast<size_t>(mid * fps)].action), expected[i]) << "segment " << i;
    start += script[i].duration_s;
  }
  // At transitions the label flips exactly where the commanded body velocity
  // crosses half its nominal value.
  for (size_t k = 1; k < frames.size(); ++k) {
    bool fwd = frames[k].action.linear == motion::Linear::kForward;
    EXPECT_EQ(fwd, frames[k].v_m_s > 0.5 * o.walk_speed_m_s) << k;
    bool back = frames[k].action.linear == motion::Linear::kBackward;
    EXPECT_EQ(back, frames[k].v_m_s < -0.5 * o.step_back_speed_m_s) << k;
  }
  // Transitions are smooth: acceleration within the limit.
  for (size_t k = 1; k < frames.size(); ++k)
    ASSERT_LE(std::abs(frames[k].v_m_s - frames[k - 1].v_m_s) * fps, o.max_linear_accel_m_s2 + 1e-6);
  // The body turned left in place: 0.8 rad/s for 2 s less the ramp-up, the
  // heading being the integral of the yaw rate.
  const size_t k0 = static_cast<size_t>(7 * fps), k1 = static_cast<size_t>(9 * fps);
  double integral = 0;
  for (size_t k = k0 + 1; k <= k1; ++k) integral += frames[k].w_rad_s / fps;
  const double turned = std::remainder(frames[k1].body_yaw_rad - frames[k0].body_yaw_rad, 2 * kPi);
  EXPECT_NEAR(turned, integral, 0.01);
  EXPECT_GT(turned, 1.3);
  EXPECT_LT(turned, 1.6);
  EXPECT_NEAR(std::hypot(frames[k1].body_x_m - frames[k0].body_x_m, frames[k1].body_y_m - frames[k0].body_y_m), 0.0, 1e-3);
}

TEST(Walker, RandomScriptsContainStopsTurnsAndABackwardStep) {
  WalkerOptions o;
  for (double duration : {8.0, 20.0, 60.0})
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      IntentScript s = RandomIntentScript(duration, seed, o);
      EXPECT_GE(ScriptDuration(s), duration);
      auto has = [&](std::initializer_list<Intent> any) {
        double t = 0;
        for (const IntentSegment& seg : s) {
          if (t < duration - 0.6 && std::find(any.begin(), any.end(), seg.intent) != any.end()) return true;
          t += seg.duration_s;
        }
        return false;
      };
      EXPECT_TRUE(has({Intent::kStop})) << duration << " " << seed;
      EXPECT_TRUE(has({Intent::kTurnLeft, Intent::kTurnRight})) << duration << " " << seed;
      EXPECT_TRUE(has({Intent::kStepBack})) << duration << " " << seed;
      EXPECT_TRUE(has({Intent::kWalk, Intent::kVeerLeft, Intent::kVeerRight})) << duration << " " << seed;
      // Compact: the walk stays within a few metres of the start.
      auto frames = SimulateWalker(s, o, 10, duration, seed);
      double far = 0;
      for (const WalkFrame& f : frames) far = std::max(far, std::hypot(f.body_x_m, f.body_y_m));
      EXPECT_LT(far, 4.5) << duration << " " << seed;
    }
}

TEST(Walker, ScriptJsonRoundTripAndErrors) {
  IntentScript s = {{Intent::kWalk, 1.5}, {Intent::kVeerRight, 2.0}, {Intent::kStepBack, 0.5}};
  IntentScript back = ScriptFromJson(ScriptToJson(s), "test");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].intent, Intent::kVeerRight);
  EXPECT_EQ(back[2].duration_s, 0.5);
  EXPECT_THROW(ScriptFromJson(nlohmann::json::parse(R"([{"intent": "jump", "duration_s": 1}])"), "x"), Error);
  EXPECT_THROW(ScriptFromJson(nlohmann::json::parse(R"([{"intent": "walk", "duration_s": -1}])"), "x"), Error);
  EXPECT_THROW(ScriptFromJson(nlohmann::json::parse(R"([{"intent": "walk"}])"), "x"), Error);
}

TEST(SimOptions, BadOptionsAreRejected) {
  auto rejects = [](auto mutate) {
    SimOptions o;
    mutate(o);
    EXPECT_THROW(o.Check(), Error);
  };
  rejects([](SimOptions& o) { o.width = 641; });
  rejects([](SimOptions& o) { o.height = 0; });
  rejects([](SimOptions& o) { o.fps = 0; });
  rejects([](SimOptions& o) { o.duration_s = -1; });
  rejects([](SimOptions& o) { o.hfov_deg = 200; });
  rejects([](SimOptions& o) { o.walker.walk_speed_m_s = -0.5; });
  rejects([](SimOptions& o) { o.walker.camera_height_m = 0; });
  rejects([](SimOptions& o) {
    o.walker.style = CameraStyle::kChest;
    o.walker.chest_below_eyes_m = 1.5;  // 0.1 m above the floor
  });
  rejects([](SimOptions& o) { o.walker.chest_pitch_down_deg = 70; });
  rejects([](SimOptions& o) { o.scene.room_margin_m = 0.5; });
  rejects([](SimOptions& o) { o.scene.texels_per_m = 0; });
  rejects([](SimOptions& o) { o.render.threads = 0; });
  rejects([](SimOptions& o) { o.video.crf = 60; });
  rejects([](SimOptions& o) { o.video.preset = "fastest"; });
  rejects([](SimOptions& o) { o.video.keyframe_interval_s = 0; });
  rejects([](SimOptions& o) { o.script = {{Intent::kWalk, 0.0}}; });
  SimOptions ok;
  EXPECT_NO_THROW(ok.Check());
  ok.walker.camera_height_m = 0.45;  // a robot-height trajectory: no phone's offset applies to a head camera
  EXPECT_NO_THROW(ok.Check());
}

TEST(SimOptions, JsonRoundTripAndUnknownFields) {
  SimOptions o;
  o.duration_s = 7;
  o.seed = 42;
  o.walker.style = CameraStyle::kChest;
  o.walker.chest_pitch_down_deg = 15;
  o.scene.texture_seed = 9;
  o.scene.orange = false;
  o.script = {{Intent::kWalk, 2.0}};
  o.video.crf = 23;
  o.video.keyframe_interval_s = 0.5;
  nlohmann::json j = ToJson(o);
  SimOptions back = SimOptionsFromJson(j, "test.json");
  EXPECT_EQ(ToJson(back), j);
  EXPECT_DOUBLE_EQ(back.video.keyframe_interval_s, 0.5);
  EXPECT_DOUBLE_EQ(SimOptions{}.video.keyframe_interval_s, 1.0);  // phone-like default
  EXPECT_EQ(back.walker.style, CameraStyle::kChest);
  EXPECT_DOUBLE_EQ(back.walker.chest_pitch_down_deg, 15);
  EXPECT_FALSE(back.scene.orange);
  j["walker"]["walk_sped_m_s"] = 1.0;
  EXPECT_THROW(SimOptionsFromJson(j, "test.json"), Error);
  nlohmann::json bad = {{"widht", 640}};
  EXPECT_THROW(SimOptionsFromJson(bad, "test.json"), Error);
}

}  // namespace
}  // namespace egonav::sim
