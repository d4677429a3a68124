#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/geometry/rotation.h"
#include "core/motion/motion_pipeline.h"
#include "core/util/error.h"

namespace egonav::motion {
namespace {
using geometry::RelativeMotion;

// Relative camera motion for a body step (rotation + translation in the robot
// frame of the previous body pose), seen by a camera with robot_from_cam B.
RelativeMotion BodyStep(const Eigen::Matrix3d& B, const Eigen::Matrix3d& body_R, const Eigen::Vector3d& body_t,
                        double dt) {
  RelativeMotion m;
  m.dt_s = dt;
  m.prev_R_curr = B.transpose() * body_R * B;
  m.direction_in_prev = (B.transpose() * body_t).normalized();
  m.rotation_valid = m.translation_valid = true;
  return m;
}

Eigen::Matrix3d Yaw(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(Project, LevelCameraForwardAndLeftTurn) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  RelativeMotion m;
  m.dt_s = 1.0 / 60;
  // Left turn = positive rotation about -y of the optical frame.
  m.prev_R_curr = Eigen::AngleAxisd(0.01, -Eigen::Vector3d::UnitY()).toRotationMatrix();
  m.direction_in_prev = Eigen::Vector3d(0, 0, 1);
  m.rotation_valid = m.translation_valid = true;
  ProjectedSignals p = Project({m}, B, ForwardSignal::kCosine);
  EXPECT_NEAR(p.w[0], 0.6, 1e-9);
  EXPECT_NEAR(p.v[0], 1.0, 1e-12);
  p = Project({m}, B, ForwardSignal::kUnitTranslationPerSecond);
  EXPECT_NEAR(p.v[0], 60.0, 1e-9);
}

TEST(Project, RemovesMountingAndHeadPitchRollAndBob) {
  const Eigen::Matrix3d B = geometry::RobotFromCamera(-0.3, 0.1);
  const double dt = 1.0 / 30;
  // Body: yaw 0.02 rad with a nod (pitch) and sway (roll) of the head, moving
  // forward with a strong vertical component (bob) and 20 deg to the left.
  Eigen::Matrix3d body_R = Yaw(0.02);
  Eigen::Matrix3d nod = (Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(-0.01, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const double heading = 20 * std::numbers::pi / 180;
  Eigen::Vector3d t(std::cos(heading), std::sin(heading), 0.6);
  ProjectedSignals cos = Project({BodyStep(B, body_R, t, dt)}, B, ForwardSignal::kCosine);
  EXPECT_NEAR(cos.w[0], 0.02 / dt, 1e-9);
  // Horizontal cosine: the bob does not shrink v, the gaze offset does.
  EXPECT_NEAR(cos.v[0], std::cos(heading), 1e-9);
  ProjectedSignals lit = Project({BodyStep(B, body_R, t, dt)}, B, ForwardSignal::kUnitTranslationPerSecond);
  EXPECT_NEAR(lit.v[0], std::cos(heading) / t.norm() / dt, 1e-9);
  // Pure nod/sway: no yaw.
  ProjectedSignals n = Project({BodyStep(B, nod, Eigen::Vector3d(1, 0, 0), dt)}, B, ForwardSignal::kCosine);
  EXPECT_NEAR(n.w[0], 0.0, 2e-4);  // second-order coupling of two 0.01 rad rotations only
}

TEST(Project, MostlyVerticalStepIsDampedByTheNormFloor) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  RelativeMotion m = BodyStep(B, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.2, 0, 1), 0.1);
  // |horizontal| = 0.196 < 0.5: v = t_x / 0.5.
  EXPECT_NEAR(Project({m}, B, ForwardSignal::kCosine, 0.5).v[0], 0.2 / std::sqrt(1.04) / 0.5, 1e-9);
}

TEST(Project, BackwardGivesMinusOneAndStationaryZero) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  RelativeMotion back = BodyStep(B, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1, 0, 0), 0.1);
  RelativeMotion still;
  still.dt_s = 0.1;
  still.rotation_valid = still.translation_valid = still.stationary = true;
  ProjectedSignals p = Project({back, still}, B, ForwardSignal::kCosine);
  EXPECT_NEAR(p.v[0], -1.0, 1e-12);
  EXPECT_EQ(p.v[1], 0.0);
  EXPECT_TRUE(p.v_valid[1]);
}

TEST(Project, GazeToleranceCountsAWalkLookingToTheSideAsForward) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  const double deg = std::numbers::pi / 180;
  auto v_at = [&](double heading_deg, double tolerance_deg) {
    Eigen::Vector3d t(std::cos(heading_deg * deg), std::sin(heading_deg * deg), 0.3);
    return Project({BodyStep(B, Eigen::Matrix3d::Identity(), t, 0.1)}, B, ForwardSignal::kCosine, 0.5,
                   tolerance_deg).v[0];
  };
  // A head 50 deg off the path: the plain cosine says 0.64, under the default
  // forward threshold's reach once the speed gate scales it; within a 60 deg
  // tolerance it is straight ahead.
  EXPECT_NEAR(v_at(50, 0), std::cos(50 * deg), 1e-9);
  EXPECT_NEAR(v_at(-50, 60), 1.0, 1e-12);
  // Beyond the tolerance the angle is stretched onto [0, 180]: 120 deg is
  // half-way (v = 0), straight back stays -1.
  EXPECT_NEAR(v_at(120, 60), 0.0, 1e-9);
  EXPECT_NEAR(v_at(180, 60), -1.0, 1e-9);
  EXPECT_NEAR(v_at(150, 60), std::cos(135 * deg), 1e-9);
  // No tolerance: exactly the plain cosine t_x / max(|t_xy|, floor); a tiny
  // tolerance agrees with it to rounding.
  const Eigen::Vector3d steep(0.2, 0.1, 1);
  const Eigen::Vector3d u = steep.normalized();
  const double plain = u.x() / std::max(std::hypot(u.x(), u.y()), 0.5);
  RelativeMotion step = BodyStep(B, Eigen::Matrix3d::Identity(), steep, 0.1);
  EXPECT_DOUBLE_EQ(Project({step}, B, ForwardSignal::kCosine, 0.5, 0).v[0], plain);
  EXPECT_NEAR(Project({step}, B, ForwardSignal::kCosine, 0.5, 1e-9).v[0], plain, 1e-10);
  EXPECT_NEAR(GazeTolerantCosine(0.7, 0), std::cos(0.7), 1e-12);
}

TEST(Project, InvalidStepsAreFlaggedPerChannel) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  RelativeMotion first;  // dt = 0
  first.rotation_valid = first.translation_valid = true;
  RelativeMotion no_t = BodyStep(B, Yaw(0.05), Eigen::Vector3d(1, 0, 0), 0.1);
  no_t.translation_valid = false;  // pure rotation: direction unknown
  RelativeMotion no_r = BodyStep(B, Yaw(0.05), Eigen::Vector3d(1, 0, 0), 0.1);
  no_r.rotation_valid = false;
  ProjectedSignals p = Project({first, no_t, no_r}, B, ForwardSignal::kCosine);
  EXPECT_EQ(p.v_valid, (std::vector<bool>{false, false, true}));
  EXPECT_EQ(p.w_valid, (std::vector<bool>{false, true, false}));
  EXPECT_NEAR(p.w[1], 0.5, 1e-9);  // the turn is still measured without translation
}

TEST(Pipeline, InvalidStepsHoldTheLastValueAndKeepTheFlag) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  std::vector<RelativeMotion> motions;
  for (int k = 0; k < 40; ++k) {
    RelativeMotion m = BodyStep(B, Yaw(0.02), Eigen::Vector3d(1, 0, 0), 1.0 / 30);  // 0.6 rad/s
    if (k >= 20) m.translation_valid = false;
    motions.push_back(m);
  }
  MotionOptions o;
  o.estimate_mounting = false;
  MotionResult r = RunMotionPipeline(motions, o, 30);
  EXPECT_FALSE(r.frames[30].valid);
  EXPECT_FALSE(r.frames[30].v_valid);
  EXPECT_TRUE(r.frames[30].w_valid);
  EXPECT_DOUBLE_EQ(r.frames[30].v_raw, 1.0);  // held from frame 19
  EXPECT_EQ(r.frames[39].action, (Action{Linear::kForward, Angular::kLeft}));
}

// VO lost for 2 s while walking straight, the last rotation before it a
// noisy 0.35 rad/s: the frames keep the label before them, and no turn is
// made of the value held through the gap (it had labelled 95 frames
// forward_left on a grey-out of a simulated walk).
TEST(Pipeline, AFailureKeepsTheLabelBeforeItAndInventsNoTurn) {
  const Eigen::Matrix3d B = geometry::RobotFromOpticalLevel();
  std::vector<RelativeMotion> motions;
  for (int k = 0; k < 300; ++k) {
    RelativeMotion m = BodyStep(B, Yaw(k == 59 ? 0.35 / 60 : 0.0), Eigen::Vector3d(1, 0, 0), 1.0 / 60);
    if (k >= 60 && k < 180) {  // failed: nothing measured
      m.rotation_valid = m.translation_valid = false;
      m.prev_R_curr.setIdentity();
    }
    motions.push_back(m);
  }
  MotionOptions o;
  o.estimate_mounting = false;
  const MotionResult r = RunMotionPipeline(motions, o, 60);
  for (int k = 60; k < 180; ++k) {
    ASSERT_EQ(r.frames[k].action, r.frames[59].action) << "frame " << k;
    EXPECT_LT(std::abs(r.frames[k].w_filtered), 0.05) << "frame " << k;
  }
  EXPECT_EQ(r.frames[59].action, (Action{Linear::kForward, Angular::kStraight}));
}

}  // namespace
}  // namespace egonav::motion

namespace egonav::motion {
namespace {

TEST(SpeedGate, ScalesByRateOverTheMedianCappedAtOne) {
  std::vector<geometry::RelativeMotion> m(5);
  const double rates[] = {0, 40, 20, 10, 80};  // median of the measured ones (10, 20, 40, 80) -> 40
  for (int k = 0; k < 5; ++k) {
    m[k].translation_valid = k > 0;
    m[k].parallax_rate_px_s = rates[k];
  }
  std::vector<double> v = {0.9, 1.0, 1.0, -1.0, 0.8};
  std::vector<double> gated = ApplySpeedGate(v, m);
  EXPECT_DOUBLE_EQ(gated[0], 0.9);   // no rate measured: unchanged
  EXPECT_DOUBLE_EQ(gated[1], 1.0);   // at the median
  EXPECT_DOUBLE_EQ(gated[2], 0.5);   // half the usual pace
  EXPECT_DOUBLE_EQ(gated[3], -0.25); // slow backward step keeps its sign
  EXPECT_DOUBLE_EQ(gated[4], 0.8);   // faster than usual: capped at 1
}

// Half the video standing with a swaying hand (5 px/s), half walking (40 px/s):
// the median would fall between the two, so the pace is the walking group's.
TEST(SpeedGate, ABimodalSessionComparesWithItsWalkingGroup) {
  std::vector<geometry::RelativeMotion> m(100);
  for (int k = 0; k < 100; ++k) {
    m[k].translation_valid = true;
    m[k].parallax_rate_px_s = k < 55 ? 4.0 + 0.05 * k : 36.0 + 0.2 * (k - 55);
  }
  EXPECT_NEAR(WalkingPaceRate(m), 36.0 + 0.2 * 22, 1e-9);  // median of the 45 walking steps
  std::vector<double> v(100, 1.0);
  std::vector<double> gated = ApplySpeedGate(v, m);
  EXPECT_LT(gated[10], 0.15);  // standing: far below half the walking pace
  EXPECT_GT(gated[60], 0.85);
  // One group spread over a factor of 2.5 (a walk with slow and fast parts): plain median.
  for (int k = 0; k < 100; ++k) m[k].parallax_rate_px_s = 16.0 + 0.24 * k;
  EXPECT_NEAR(WalkingPaceRate(m), 16.0 + 0.24 * 50, 1e-9);
}

// A short walk with a long stop and a turn on the spot in which the phone,
// held ahead of the turning body, translates: 40 % of the translating steps
// walk (100-130 px/s), 60 % are the turn (20-50 px/s), not 5x apart. The
// median is the turn's; the pace quantile above the median is the walk's.
TEST(SpeedGate, PaceQuantileAboveTheMedianKeepsAStopHeavyWalkComparedWithWalking) {
  std::vector<geometry::RelativeMotion> m(100);
  for (int k = 0; k < 100; ++k) {
    m[k].translation_valid = true;
    m[k].parallax_rate_px_s = k < 60 ? 20.0 + 0.5 * k : 100.0 + 0.75 * (k - 60);
  }
  EXPECT_NEAR(WalkingPaceRate(m), 20.0 + 0.5 * 50, 1e-9);       // 0.5: inside the turn
  EXPECT_NEAR(WalkingPaceRate(m, 0.65), 100.0 + 0.75 * 5, 1e-9);  // the walking group
  std::vector<double> v(100, 1.0);
  EXPECT_GT(ApplySpeedGate(v, m)[20], 0.6);         // the turn's translation counts as walking...
  EXPECT_LT(ApplySpeedGate(v, m, false, 0.65)[20], 0.35);  // ...not against the walking pace
  // The default preset's quantile.
  EXPECT_DOUBLE_EQ(MotionOptions{}.speed_gate_pace_quantile, 0.65);
  MotionOptions bad;
  bad.speed_gate_pace_quantile = 1.0;
  EXPECT_THROW(bad.Check(), Error);
}

// Two intervals of 10 steps at 60 fps (rates 30 and 20 px/s), then standing
// still: the second one, which ends in the stop, falls from 40 to 0 px/s
// (mean kept); the first one, followed by more walking, is left alone.
TEST(SpeedGate, AnIntervalEndingInAStopRampsDown) {
  std::vector<geometry::RelativeMotion> m(25);
  const double dt = 1.0 / 60;
  for (int k = 0; k < 25; ++k) {
    m[k].t_s = k * dt;
    m[k].dt_s = k > 0 ? dt : 0;
    m[k].translation_valid = k > 0;
    m[k].parallax_rate_px_s = k == 0 ? 0 : k <= 10 ? 30 : k <= 20 ? 20 : 0;
    m[k].stationary = k > 20;
  }
  std::vector<double> plain = SpeedProxyRates(m, false), ramped = SpeedProxyRates(m, true);
  for (int k = 0; k < 25; ++k) EXPECT_EQ(plain[k], m[k].parallax_rate_px_s) << k;
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(ramped[k], 30.0) << k;
  double sum = 0;
  for (int k = 11; k <= 20; ++k) {
    // The step k covers [(k-1) dt, k dt]; the interval [10 dt, 20 dt].
    EXPECT_NEAR(ramped[k], 40.0 * (20 - (k - 0.5)) / 10, 1e-9) << k;
    if (k > 11) EXPECT_LT(ramped[k], ramped[k - 1]);
    sum += ramped[k];
  }
  EXPECT_NEAR(sum / 10, 20.0, 1e-9);
  for (int k = 21; k < 25; ++k) EXPECT_EQ(ramped[k], 0.0);
}

TEST(SpeedGate, NoRatesLeaveTheSignalUnchanged) {
  std::vector<geometry::RelativeMotion> m(3);
  std::vector<double> v = {0.1, 0.7, -0.4};
  EXPECT_EQ(ApplySpeedGate(v, m), v);
}

}  // namespace
}  // namespace egonav::motion
