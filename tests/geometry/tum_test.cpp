#include "core/geometry/tum.h"

#include <cmath>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav::geometry {
namespace {
using testing::TempDir;

TEST(Tum, RoundTrip) {
  TempDir dir;
  std::vector<TimedPose> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].t_s = 100.0 + i / 60.0;
    poses[i].world_from_cam.linear() =
        Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
    poses[i].world_from_cam.translation() = Eigen::Vector3d(i, -2.0 * i, 0.5);
  }
  WriteTum(dir / "t.tum", poses, "egonav test\nsecond line");
  auto back = ReadTum(dir / "t.tum");
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(back[i].t_s, poses[i].t_s, 1e-6);
    EXPECT_TRUE(back[i].world_from_cam.isApprox(poses[i].world_from_cam, 1e-8));
  }
}

TEST(Tum, InterpolatesWithSlerp) {
  std::vector<TimedPose> poses(2);
  poses[1].t_s = 1.0;
  poses[1].world_from_cam.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  poses[1].world_from_cam.translation() = Eigen::Vector3d(2, 0, 0);
  auto mid = InterpolatePose(poses, 0.25);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->rotation()).angle(), 0.25, 1e-9);
  EXPECT_FALSE(InterpolatePose(poses, 1.5));
}

TEST(Tum, MalformedLineNamesFileAndLine) {
  TempDir dir;
  WriteFileAtomic(dir / "bad.tum", "# header\n0 0 0 0 0 0 0 1\n1 2 3\n");
  try {
    ReadTum(dir / "bad.tum");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egonav::geometry
