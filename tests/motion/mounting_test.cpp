#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/geometry/relative_motion.h"
#include "core/geometry/rotation.h"
#include "core/motion/motion_pipeline.h"
#include "synthetic_walk.h"

namespace egonav::motion {
namespace {
using testing::WalkParams;
using testing::WalkPhase;
constexpr double kDeg = std::numbers::pi / 180;

// VO measured nothing at this motion (failed): it holds the orientation.
void Fail(geometry::RelativeMotion& m) {
  m.rotation_valid = m.translation_valid = false;
  m.prev_R_curr.setIdentity();
}

void ExpectEstimatedNear(const Mounting& m, double pitch_rad, double roll_rad, double tol_deg) {
  ASSERT_TRUE(m.estimated);
  EXPECT_NEAR(m.pitch_down_rad, pitch_rad, tol_deg * kDeg);
  EXPECT_NEAR(m.roll_rad, roll_rad, tol_deg * kDeg);
}

TEST(Mounting, MountingFromUpInvertsRobotFromCamera) {
  for (double pitch : {-0.5, -0.1, 0.0, 0.2, 0.6})
    for (double roll : {-0.3, 0.0, 0.15}) {
      Eigen::Vector3d up = geometry::RobotFromCamera(pitch, roll).transpose() * Eigen::Vector3d::UnitZ();
      Mounting m = MountingFromUp(up);
      EXPECT_NEAR(m.pitch_down_rad, pitch, 1e-9);
      EXPECT_NEAR(m.roll_rad, roll, 1e-9);
      EXPECT_TRUE(m.estimated);
    }
}

// What eval labels scores the estimate against: the poses' mean
// orientation to gravity, the nod about it averaging out.
TEST(Mounting, MeanMountingOfPosesIsTheMountUnderTheNod) {
  WalkParams p;
  p.mount_pitch_rad = 0.2;
  p.mount_roll_rad = -0.1;
  p.nod_amplitude_deg = 4;
  const Mounting truth = MeanMountingOfPoses(testing::GenerateWalk(testing::StandardScenario(), p).poses);
  ExpectEstimatedNear(truth, 0.2, -0.1, 0.1);
  EXPECT_FALSE(MeanMountingOfPoses({}).estimated);
  EXPECT_NEAR(MountingErrorRad({0.2, 0.0, true}, {0.25, 0.0, true}), 0.05, 1e-9);
  EXPECT_NEAR(MountingErrorRad({0.0, 0.1, true}, {0.0, -0.1, true}), 0.2, 1e-9);
}

void ExpectMounting(const std::vector<WalkPhase>& phases, WalkParams params, double tol_deg) {
  for (auto [pitch, roll] : {std::pair{-0.25, 0.05}, {0.2, -0.1}, {0.0, 0.0}}) {
    params.mount_pitch_rad = pitch;
    params.mount_roll_rad = roll;
    auto walk = testing::GenerateWalk(phases, params);
    Mounting m = EstimateMounting(geometry::RelativeMotionsFromPoses(walk.poses));
    ASSERT_TRUE(m.estimated);
    EXPECT_NEAR(m.pitch_down_rad, pitch, tol_deg * kDeg) << "pitch " << pitch << " roll " << roll;
    EXPECT_NEAR(m.roll_rad, roll, tol_deg * kDeg) << "pitch " << pitch << " roll " << roll;
  }
}

TEST(Mounting, RecoveredFromARealisticWalkWithBobNodAndGaze) {
  ExpectMounting(testing::StandardScenario(), WalkParams{}, 1.0);
}

// VO failing a third of the time (nothing measured: rotations held): the
// estimate holds up. (A window across a failure had summed directions in the
// wrong camera frame: a simulated clip with a 2 s grey-out gave roll -14 deg
// instead of 0.)
TEST(Mounting, FailuresDoNotTiltTheEstimate) {
  const double pitch = 0.2, roll = -0.1;
  WalkParams params;
  params.mount_pitch_rad = pitch;
  params.mount_roll_rad = roll;
  auto walk = testing::GenerateWalk(testing::StandardScenario(), params);
  std::vector<geometry::RelativeMotion> motions = geometry::RelativeMotionsFromPoses(walk.poses);
  ASSERT_GT(motions.size(), 600u);
  for (size_t k = 0; k < motions.size(); ++k)
    if (k % 90 >= 60) Fail(motions[k]);  // failed a third of the time
  ExpectEstimatedNear(EstimateMounting(motions), pitch, roll, 1.0);
}

// The nod a failure hides: the chain of rotations after it is off by the
// tilt VO missed (up to 8 deg here), unless the estimate starts afresh.
TEST(Mounting, ARotationMissedInAFailureDoesNotTiltTheEstimate) {
  WalkParams p;
  p.mount_pitch_rad = 0.2;
  p.mount_roll_rad = -0.1;
  p.nod_amplitude_deg = 4;
  const std::vector<WalkPhase> standard = testing::StandardScenario();
  const WalkPhase& stand = standard[0];
  const WalkPhase& walk_8s = standard[1];
  const WalkPhase& turn_90 = standard[3];
  const auto walk = testing::GenerateWalk({stand, walk_8s, turn_90, walk_8s, turn_90, walk_8s, stand}, p);
  std::vector<geometry::RelativeMotion> motions = geometry::RelativeMotionsFromPoses(walk.poses);
  for (size_t start : {size_t{500}, size_t{1100}})  // a quarter cycle of the 2 Hz nod, in the walks
    for (size_t k = start; k < start + 8; ++k) Fail(motions[k]);
  ExpectEstimatedNear(EstimateMounting(motions), 0.2, -0.1, 0.5);
}

// Joined mid-stride: the first camera is nodded down 4 deg, and an up found
// in it must be carried to every frame's camera.
TEST(Mounting, AWalkJoinedMidStrideIsAveragedOverItsFrames) {
  WalkParams p;
  p.mount_pitch_rad = 0.2;
  p.mount_roll_rad = -0.1;
  p.nod_amplitude_deg = 4;
  auto walk = testing::GenerateWalk(testing::StandardScenario(), p);
  // The first frame of the walk's second second with the nod at a peak.
  size_t first = 120;
  auto nod_of = [&](size_t k) {
    return std::abs(Eigen::AngleAxisd(walk.poses[k].world_from_cam.linear() * walk.poses[k - 1].world_from_cam.linear().transpose()).angle());
  };
  for (size_t k = 121; k < 150; ++k)
    if (nod_of(k) < nod_of(first)) first = k;  // nod rate smallest: at an extreme of the nod
  walk.poses.erase(walk.poses.begin(), walk.poses.begin() + static_cast<std::ptrdiff_t>(first));
  const Mounting truth = MeanMountingOfPoses(walk.poses);
  const Mounting m = EstimateMounting(geometry::RelativeMotionsFromPoses(walk.poses));
  ASSERT_TRUE(m.estimated);
  EXPECT_LT(MountingErrorRad(m, truth), 0.5 * kDeg) << "pitch " << m.pitch_down_rad << " roll " << m.roll_rad;
}

// The nod of each step at 2 Hz: every 1 s window starts at one phase of it
// (stops restart the gait), so directions in each window's first camera were
// all tilted by that phase's nod, and so was the plane they span.
TEST(Mounting, TheGaitsNodDoesNotTiltTheEstimate) {
  WalkParams p;
  p.nod_amplitude_deg = 4;
  ExpectMounting(testing::StandardScenario(), p, 0.5);
}

TEST(Mounting, StraightWalkWithSteadyGazeFallsBackOnTheTurnAxis) {
  const Action f{Linear::kForward, Angular::kStraight}, l{Linear::kStop, Angular::kLeft};
  WalkParams p;
  p.gaze_amplitude_deg = 0;  // travel directions lie on one line: no plane
  p.nod_amplitude_deg = 0;
  p.camera_ahead_of_neck_m = 0;  // (a camera ahead of the neck travels an arc while turning: a plane)
  ExpectMounting({{f, 6, 0.65, 0}, {l, 2, 0, 0.8}}, p, 1.5);
}

// A few seconds of walking either side of a turn on the spot, with VO's
// directions tilted 12 deg about the camera's x (a short baseline's
// rotation-translation ambiguity): the plane of 3 windows gives way to the
// turn's axis.
TEST(Mounting, AClearTurnAxisOutweighsAPlaneOfFewWindows) {
  const std::vector<WalkPhase> standard = testing::StandardScenario();
  WalkParams p;
  p.mount_pitch_rad = 0.2;
  p.mount_roll_rad = -0.1;
  p.gaze_amplitude_deg = 0;
  const WalkPhase walk_2s{standard[1].intent, 2.0, 0.65, 0}, walk_1_5s{standard[1].intent, 1.5, 0.65, 0};
  const auto walk = testing::GenerateWalk({standard[0], walk_2s, standard[0], standard[3], walk_1_5s}, p);
  std::vector<geometry::RelativeMotion> motions = geometry::RelativeMotionsFromPoses(walk.poses);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(12 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (geometry::RelativeMotion& m : motions) m.direction_in_prev = tilt * m.direction_in_prev;
  ExpectEstimatedNear(EstimateMounting(motions), 0.2, -0.1, 1.0);
}

// A straight walk with a steady gaze whose only rotation is the step's nod:
// no plane of travel, and the nod's axis (the camera's x) is no vertical.
// Level is assumed (with process's warning) rather than a roll of 84 deg.
TEST(Mounting, ANodIsNoTurnAxis) {
  WalkParams p;
  p.gaze_amplitude_deg = 0;
  p.nod_amplitude_deg = 4;
  const auto walk = testing::GenerateWalk({testing::StandardScenario()[1]}, p);
  EXPECT_FALSE(EstimateMounting(geometry::RelativeMotionsFromPoses(walk.poses)).estimated);
}

TEST(Mounting, PureRotationUsesTheRotationAxis) {
  const Action l{Linear::kStop, Angular::kLeft};
  WalkParams p;
  p.camera_ahead_of_neck_m = 0;  // camera on the axis: no translation at all
  ExpectMounting({{l, 3, 0, 0.8}}, p, 0.5);
}

TEST(Mounting, NoEvidenceMeansNotEstimated) {
  const Action s{Linear::kStop, Angular::kStraight};
  auto walk = testing::GenerateWalk({{s, 2, 0, 0}}, WalkParams{});
  EXPECT_FALSE(EstimateMounting(geometry::RelativeMotionsFromPoses(walk.poses)).estimated);
  EXPECT_FALSE(EstimateMounting({}).estimated);
}

}  // namespace
}  // namespace egonav::motion
