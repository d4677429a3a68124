#include "core/motion/yaw_source.h"
#include "core/util/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/geometry/relative_motion.h"
#include "core/geometry/rotation.h"
#include "core/motion/label_eval.h"
#include "core/motion/motion_pipeline.h"
#include "tests/test_support.h"

namespace egonav::motion {
namespace {
using geometry::RelativeMotion;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(YawSource, ChainRotationsMultipliesAndHoldsUnmeasuredSteps) {
  std::vector<RelativeMotion> m(4);
  const Eigen::Matrix3d a = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d b = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (auto& x : m) x.dt_s = 0.1;
  m[1].prev_R_curr = a;
  m[1].rotation_valid = true;
  m[2].prev_R_curr = b;  // not measured: held
  m[3].prev_R_curr = b;
  m[3].rotation_valid = true;
  std::vector<Eigen::Matrix3d> r = ChainRotations(m);
  EXPECT_TRUE(r[0].isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(r[1].isApprox(a));
  EXPECT_TRUE(r[2].isApprox(a));
  EXPECT_TRUE(r[3].isApprox(a * b));
}

// A level camera (robot_from_cam = RobotFromOpticalLevel) walking along world
// +x while looking 30 deg to the left: the camera heading is 30 deg, the
// travel heading 0; the direction in the camera frame points 30 deg right.
TEST(YawSource, TravelHeadingIgnoresWhereTheCameraLooks) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  std::vector<RelativeMotion> m(3);
  std::vector<Eigen::Matrix3d> world_R_cam(3, B.transpose() * Rz(30 * kDeg) * B);
  world_R_cam[0] = Eigen::Matrix3d::Identity();  // the first camera defines the world
  for (size_t k = 1; k < 3; ++k) {
    m[k].dt_s = 0.1;
    m[k].translation_valid = true;
    // +x of the robot-level world, in the previous camera frame.
    m[k].direction_in_prev = (B * world_R_cam[k - 1]).transpose() * Eigen::Vector3d(1, 0, 0);
  }
  TravelHeadings h = TravelHeadingsOf(m, world_R_cam, B, 0.5);
  EXPECT_FALSE(h.valid[0]);
  EXPECT_TRUE(h.valid[1] && h.valid[2]);
  EXPECT_NEAR(h.heading_rad[1], 0, 1e-12);
  EXPECT_NEAR(h.heading_rad[2], 0, 1e-12);
  // Stationary steps and mostly vertical directions have no heading.
  m[2].stationary = true;
  EXPECT_FALSE(TravelHeadingsOf(m, world_R_cam, B, 0.5).valid[2]);
  m[2].stationary = false;
  m[2].direction_in_prev = (B * world_R_cam[1]).transpose() * Eigen::Vector3d(0.3, 0, 0.95).normalized();
  EXPECT_FALSE(TravelHeadingsOf(m, world_R_cam, B, 0.5).valid[2]);
}

TEST(YawSource, TravelHeadingUnwrapsAcrossPi) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  std::vector<RelativeMotion> m(4);
  std::vector<Eigen::Matrix3d> world_R_cam(4, Eigen::Matrix3d::Identity());
  const double headings[] = {0, 170 * kDeg, 179 * kDeg, -172 * kDeg};  // the last is +188 deg
  for (size_t k = 1; k < 4; ++k) {
    m[k].dt_s = 0.1;
    m[k].translation_valid = true;
    m[k].direction_in_prev = B.transpose() * Eigen::Vector3d(std::cos(headings[k]), std::sin(headings[k]), 0);
  }
  TravelHeadings h = TravelHeadingsOf(m, world_R_cam, B, 0.5);
  EXPECT_NEAR(h.heading_rad[2], 179 * kDeg, 1e-9);
  EXPECT_NEAR(h.heading_rad[3], 188 * kDeg, 1e-9);
}

TEST(YawSource, CameraHeadingsSumTheYaw) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  std::vector<RelativeMotion> m(3);
  for (size_t k = 1; k < 3; ++k) {
    m[k].dt_s = 0.1;
    m[k].rotation_valid = true;
    m[k].prev_R_curr = B.transpose() * Rz(0.05 * static_cast<double>(k)) * B;
  }
  std::vector<double> h = CameraHeadings(m, B);
  EXPECT_NEAR(h[1], 0.05, 1e-12);
  EXPECT_NEAR(h[2], 0.15, 1e-12);
}

TEST(YawSource, WindowedRateOfARampAndOfASwayOfTheWindowsPeriod) {
  std::vector<double> t, ramp, sway;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(k * 0.01);
    ramp.push_back(0.4 * k * 0.01);
    sway.push_back(0.2 * std::sin(2 * kPi * k * 0.01 / 0.5));  // period 0.5 s
  }
  std::vector<bool> valid(t.size(), true), ok;
  std::vector<double> r = WindowedRate(t, ramp, valid, 0.5, 3, &ok);
  EXPECT_TRUE(ok[50]);
  EXPECT_NEAR(r[50], 0.4, 1e-9);
  // Near the ends the window is cut: still the ramp's slope while it spans half the window.
  EXPECT_TRUE(ok[0]);
  EXPECT_NEAR(r[0], 0.4, 1e-9);
  // One full period inside the window: the oscillation cancels.
  r = WindowedRate(t, sway, valid, 0.5, 1, &ok);
  for (int k = 25; k <= 75; ++k) EXPECT_NEAR(r[static_cast<size_t>(k)], 0, 1e-9) << k;
  // Too few valid samples in the window.
  std::vector<bool> sparse(t.size(), false);
  sparse[10] = true;
  r = WindowedRate(t, ramp, sparse, 0.5, 1, &ok);
  EXPECT_FALSE(ok[10]);
  EXPECT_EQ(r[10], 0);
  EXPECT_THROW(WindowedRate(t, ramp, valid, 0, 1, &ok), Error);
}

TEST(YawSource, ComposeTakesThePathWhileTranslating) {
  std::vector<double> w = ComposeYawRate({true, true, false}, {1, 2, 3}, {true, false, true}, {7, 8, 9});
  EXPECT_EQ(w, (std::vector<double>{1, 8, 9}));
}

// Body on the floor with a hand-held camera 0.3 m ahead of it, looking
// around: the gaze offset oscillates by `gaze_deg` with period 2.4 s at all
// times, walking or standing, about `gaze_offset_deg`. Returns exact relative
// motions.
struct BodyPhase {
  double duration_s, speed_m_s, yaw_rate_rad_s;
  Action label;
};
std::vector<RelativeMotion> GazeWalk(const std::vector<BodyPhase>& phases, double gaze_deg, double fps,
                                     std::vector<Action>* labels, double gaze_offset_deg = 0) {
  const Eigen::Matrix3d cam_from_robot = geometry::RobotFromCamera(0.2, 0).transpose();
  std::vector<geometry::TimedPose> poses;
  double x = 0, y = 0, yaw = 0, t = 0;
  for (const BodyPhase& p : phases)
    for (int i = 0; i < static_cast<int>(std::lround(p.duration_s * fps)); ++i, t += 1 / fps) {
      yaw += p.yaw_rate_rad_s / fps;
      x += p.speed_m_s * std::cos(yaw) / fps;
      y += p.speed_m_s * std::sin(yaw) / fps;
      const double gaze = gaze_offset_deg * kDeg + gaze_deg * kDeg * std::sin(2 * kPi * t / 2.4);
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Rz(yaw + gaze) * cam_from_robot.transpose();
      pose.translation() = Eigen::Vector3d(x, y, 1.3) + Rz(yaw) * Eigen::Vector3d(0.3, 0, 0);
      poses.push_back({t, pose});
      labels->push_back(p.label);
    }
  return geometry::RelativeMotionsFromPoses(poses);
}

MotionOptions DefaultPreset() {
  return LoadMotionPreset((egonav::testing::SourceDir() / "assets" / "presets" / "default.json").string());
}

TEST(YawSource, GazeWanderWhileWalkingStraightAndStandingIsNoTurn) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight};
  std::vector<Action> truth;
  auto motions = GazeWalk({{2, 0, 0, stop}, {6, 0.65, 0, fwd}, {3, 0, 0, stop}, {4, 0.65, 0, fwd}, {2, 0, 0, stop}},
                          10, 60, &truth);
  MotionOptions camera = DefaultPreset();
  camera.yaw_source = YawSource::kCamera;
  MotionResult by_camera = RunMotionPipeline(motions, camera, 60);
  MotionResult by_path = RunMotionPipeline(motions, DefaultPreset(), 60);
  int camera_turns = 0;
  for (size_t k = 0; k < motions.size(); ++k) {
    camera_turns += by_camera.frames[k].action.angular != Angular::kStraight;
    EXPECT_EQ(by_path.frames[k].action.angular, Angular::kStraight) << "frame " << k;
  }
  // +-10 deg over 2.4 s peaks at 0.46 rad/s: the camera's yaw calls it turning.
  EXPECT_GT(camera_turns, 200);
}

TEST(YawSource, RealTurnsStillTurn) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight};
  const Action veer_left{Linear::kForward, Angular::kLeft}, spin_right{Linear::kStop, Angular::kRight};
  std::vector<Action> truth;
  auto motions = GazeWalk({{1.5, 0, 0, stop},
                           {3, 0.65, 0, fwd},
                           {2, 0.65, 0.4, veer_left},
                           {2, 0.65, 0, fwd},
                           {1.5, 0, 0, stop},
                           {2, 0, -0.8, spin_right},
                           {1.5, 0, 0, stop}},
                          8, 60, &truth);
  MotionResult r = RunMotionPipeline(motions, DefaultPreset(), 60);
  std::vector<Action> predicted;
  for (const FrameSignals& f : r.frames) predicted.push_back(f.action);
  LabelEvaluation e = EvaluateLabels(predicted, truth);
  EXPECT_GE(e.accuracy, 0.9);
  EXPECT_EQ(e.missed_turn_onsets, 0);
  ASSERT_TRUE(e.onset_latency_max_frames.has_value());
  EXPECT_LE(std::abs(*e.onset_latency_max_frames), 12);
  // The middle of the veer and of the spin.
  EXPECT_EQ(predicted[static_cast<size_t>(5.5 * 60)], veer_left);
  EXPECT_EQ(predicted[static_cast<size_t>(11 * 60)], spin_right);
}

}  // namespace
}  // namespace egonav::motion

namespace egonav::motion {
namespace {

// path_camera_weight mixes the camera's windowed rotation rate into the path
// rate while translating, linearly; standing frames keep the camera's rate.
TEST(YawSource, PathCameraWeightMixesLinearlyWhileTranslating) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight}, veer{Linear::kForward, Angular::kLeft};
  std::vector<Action> truth;
  auto motions = GazeWalk({{1, 0, 0, stop}, {2, 0.65, 0, fwd}, {2, 0.65, 0.4, veer}, {1, 0, 0, stop}}, 8, 60, &truth);
  auto w_raw = [&](double weight) {
    MotionOptions o = DefaultPreset();
    o.path_camera_weight = weight;
    MotionResult r = RunMotionPipeline(motions, o, 60);
    std::vector<double> w;
    for (const FrameSignals& f : r.frames) w.push_back(f.w_raw);
    return std::make_pair(w, r);
  };
  auto [path, by_path] = w_raw(0);
  auto [camera, by_camera] = w_raw(1);
  auto [mixed, by_mixed] = w_raw(0.25);
  int translating = 0;
  for (size_t k = 0; k < motions.size(); ++k) {
    if (!by_path.frames[k].translating) {
      EXPECT_DOUBLE_EQ(mixed[k], path[k]) << "frame " << k;  // standing: the camera's rate either way
      continue;
    }
    ++translating;
    EXPECT_NEAR(mixed[k], 0.75 * path[k] + 0.25 * camera[k], 1e-12) << "frame " << k;
  }
  EXPECT_GT(translating, 180);
  MotionOptions bad = DefaultPreset();
  bad.path_camera_weight = 1.5;
  EXPECT_THROW(bad.Check(), Error);
}

}  // namespace
}  // namespace egonav::motion

namespace egonav::motion {
namespace {

MotionOptions HeadWornPreset() {
  return LoadMotionPreset((egonav::testing::SourceDir() / "assets" / "presets" / "head-worn.json").string());
}

// The median angle between where the camera looks and where it goes, while
// walking (a backward step counts as its mirror), and the warning that the
// default preset is the wrong one for a camera looking far off its path.
TEST(YawSource, GazeOffThePathIsMeasuredAndAHeadWornLookIsFlagged) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight}, back{Linear::kBackward, Angular::kStraight};
  std::vector<Action> truth;
  auto walk = [&](double offset_deg) {
    return GazeWalk({{1, 0, 0, stop}, {5, 0.65, 0, fwd}, {1, 0, 0, stop}, {2, -0.3, 0, back}, {1, 0, 0, stop}}, 4, 60,
                    &truth, offset_deg);
  };
  auto mentions_head_worn = [](const MotionResult& r) {
    return std::any_of(r.warnings.begin(), r.warnings.end(),
                       [](const std::string& w) { return w.find("head-worn preset") != std::string::npos; });
  };
  const MotionResult phone = RunMotionPipeline(walk(5), DefaultPreset(), 60);
  const MotionResult head = RunMotionPipeline(walk(30), DefaultPreset(), 60);
  EXPECT_NEAR(phone.gaze_off_path_median_deg, 5, 1.5);
  EXPECT_NEAR(head.gaze_off_path_median_deg, 30, 1.5);
  EXPECT_FALSE(mentions_head_worn(phone));
  EXPECT_TRUE(mentions_head_worn(head)) << ::testing::PrintToString(head.warnings);
  // The warning gives the angle to a tenth of a degree beside the threshold,
  // so that 17.3 does not read "17 deg" next to "above 17".
  char expected[32];
  std::snprintf(expected, sizeof expected, "%.1f deg (above 17)", head.gaze_off_path_median_deg);
  EXPECT_NE(::testing::PrintToString(head.warnings).find(expected), std::string::npos)
      << expected << " in " << ::testing::PrintToString(head.warnings);
  EXPECT_FALSE(mentions_head_worn(RunMotionPipeline(walk(30), HeadWornPreset(), 60)));
  // Standing only: nothing to measure.
  truth.clear();
  EXPECT_TRUE(std::isnan(RunMotionPipeline(GazeWalk({{4, 0, 0, stop}}, 20, 60, &truth), DefaultPreset(), 60)
                             .gaze_off_path_median_deg));
}

// Walking straight on while looking 70 deg to the side: the plain cosine
// (0.34) says stop; the head-worn preset's 60 deg tolerance says forward.
TEST(YawSource, GazeToleranceKeepsAWalkLookingFarAsideForward) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight};
  std::vector<Action> truth;
  auto motions = GazeWalk({{1, 0, 0, stop}, {6, 0.65, 0, fwd}, {1, 0, 0, stop}}, 4, 60, &truth, 70);
  auto forward_share = [&](const MotionOptions& o) {
    MotionResult r = RunMotionPipeline(motions, o, 60);
    int walking = 0, forward = 0;
    for (size_t k = 0; k < motions.size(); ++k)
      if (truth[k] == fwd) {
        ++walking;
        forward += r.frames[k].action.linear == Linear::kForward;
      }
    return static_cast<double>(forward) / walking;
  };
  EXPECT_LT(forward_share(DefaultPreset()), 0.1);
  EXPECT_GT(forward_share(HeadWornPreset()), 0.9);
}

}  // namespace
}  // namespace egonav::motion

namespace egonav::motion {
namespace {

// The body's turn across a stop is the camera's turn less the change of
// where it looked relative to the travel (+ pi while stepping back), each
// offset a mean over the neighbouring run only, within the window; stops
// without travel on both sides are not reported.
TEST(YawSource, StopTurnsTakeTheGazeOffsetsOut) {
  //                          0  1  2  3  4  5  6  7  8  9  10  11 12 13 14 15
  const std::vector<int> sign = {0, 0, 1, 1, 1, 1, 1, 0, 0, 0, -1, -1, 1, 1, 1, 0};
  const size_t n = sign.size();
  std::vector<double> t(n);
  for (size_t k = 0; k < n; ++k) t[k] = 0.1 * static_cast<double>(k);
  // Step k's gaze offset is camera[k - 1] against its travel heading.
  std::vector<double> camera = {-1.0, -1.0, -1.0, 0.3, 0.3, 0.3, 0.3, 1.2, -0.4, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8};
  TravelHeadings path{std::vector<double>(n, 0.0), std::vector<bool>(n, false)};
  // Forward, travel heading 0: looking 0.3 left next to the stop (steps 4-6),
  // 1.0 right further back (steps 2-3, beyond the 0.25 s window).
  for (size_t k = 2; k <= 6; ++k) path.valid[k] = true;
  // Backward (steps 10-11): the body faces 1.0, its travel heading carried
  // on by a turn (1.0 + pi); the camera looks 0.2 right of the body.
  for (size_t k = 10; k <= 11; ++k) {
    path.valid[k] = true;
    path.heading_rad[k] = 1.0 + kPi;
  }
  // Then forward again, inside the window but another run: not used.
  for (size_t k = 12; k <= 14; ++k) {
    path.valid[k] = true;
    path.heading_rad[k] = 5.0;
  }
  const std::vector<StopTurn> stops = StopTurns(t, camera, path, sign, 0.25);
  ASSERT_EQ(stops.size(), 1u);  // the first and last stops have travel on one side
  EXPECT_EQ(stops[0].begin, 7u);
  EXPECT_EQ(stops[0].end, 10u);
  ASSERT_TRUE(stops[0].measured);
  // Camera 0.3 -> 0.8 (+0.5); gaze offset +0.3 -> -0.2 (-0.5): the body turned 1.0.
  EXPECT_NEAR(stops[0].body_turn_rad, 1.0, 1e-12);
  EXPECT_NEAR(stops[0].camera_sweep_rad, 1.6, 1e-12);  // -0.4 .. 1.2 over frames 6-10
  // Without a path sample next to the stop the turn is not measured.
  path.valid[10] = path.valid[11] = false;
  EXPECT_FALSE(StopTurns(t, camera, path, sign, 0.25)[0].measured);
}

// Turning 90 deg left on the spot and back again nets no turn across the
// stop, but sweeps the camera far: those turns stay.
TEST(YawSource, TurnsOnTheSpotThatCancelOutStay) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight};
  const Action spin_left{Linear::kStop, Angular::kLeft}, spin_right{Linear::kStop, Angular::kRight};
  std::vector<Action> truth;
  auto motions = GazeWalk({{1, 0, 0, stop},
                           {3, 0.65, 0, fwd},
                           {0.5, 0, 0, stop},
                           {kPi / 2 / 0.8, 0, 0.8, spin_left},
                           {0.5, 0, 0, stop},
                           {kPi / 2 / 0.8, 0, -0.8, spin_right},
                           {0.5, 0, 0, stop},
                           {3, 0.65, 0, fwd},
                           {1, 0, 0, stop}},
                          8, 60, &truth);
  auto labels = [&](double stop_turn_min_deg) {
    MotionOptions o = DefaultPreset();
    o.stop_turn_min_deg = stop_turn_min_deg;
    std::vector<Action> out;
    for (const FrameSignals& f : RunMotionPipeline(motions, o, 60).frames) out.push_back(f.action);
    return out;
  };
  const std::vector<Action> with_rule = labels(20);
  EXPECT_EQ(with_rule, labels(0));
  LabelEvaluation e = EvaluateLabels(with_rule, truth);
  EXPECT_EQ(e.missed_turn_onsets, 0);
  EXPECT_GE(e.accuracy, 0.85);
}

// Looking around +-25 deg while standing between two walks is no turn on
// the spot (a sweep of 50 deg: within stop_turn_max_sweep_deg); a real one
// (90 deg) still is.
TEST(YawSource, GlancesInAStopWithoutATurnAreNotTurns) {
  const Action stop{}, fwd{Linear::kForward, Angular::kStraight}, spin_left{Linear::kStop, Angular::kLeft};
  std::vector<Action> truth;
  auto motions = GazeWalk({{1, 0, 0, stop},
                           {3, 0.65, 0, fwd},
                           {3, 0, 0, stop},
                           {3, 0.65, 0, fwd},
                           {0.5, 0, 0, stop},
                           {kPi / 2 / 0.8, 0, 0.8, spin_left},
                           {0.5, 0, 0, stop},
                           {3, 0.65, 0, fwd},
                           {1, 0, 0, stop}},
                          25, 60, &truth);
  auto turned_frames = [&](double stop_turn_min_deg, size_t begin, size_t end) {
    MotionOptions o = DefaultPreset();
    o.stop_turn_min_deg = stop_turn_min_deg;
    MotionResult r = RunMotionPipeline(motions, o, 60);
    int turned = 0;
    for (size_t k = begin; k < end; ++k) turned += r.frames[k].action.angular != Angular::kStraight;
    return turned;
  };
  // The glancing stop, from half a second in (the walk's deceleration) to its end:
  // turns without the rule, none with it.
  EXPECT_GT(turned_frames(0, 270, 420), 30);
  EXPECT_EQ(turned_frames(20, 270, 420), 0);
  // The spin (10.5-12.5 s) is still a turn, untouched by the rule.
  EXPECT_GT(turned_frames(20, 630, 750), 60);
  EXPECT_EQ(turned_frames(20, 630, 750), turned_frames(0, 630, 750));
}

}  // namespace
}  // namespace egonav::motion
