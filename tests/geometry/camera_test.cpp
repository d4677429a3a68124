#include "core/geometry/camera.h"

#include <cmath>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav::geometry {
namespace {
using testing::TempDir;

TEST(Camera, FromHorizontalFov) {
  CameraIntrinsics cam = CameraFromHorizontalFov(1920, 1080, 90.0);
  EXPECT_NEAR(cam.fx, 960.0, 1e-9);
  EXPECT_NEAR(cam.fy, 960.0, 1e-9);
  EXPECT_NEAR(cam.cx, 959.5, 1e-9);
  EXPECT_NEAR(cam.cy, 539.5, 1e-9);
  EXPECT_THROW(CameraFromHorizontalFov(640, 480, 0.0), Error);
}

TEST(Camera, ScalingKeepsRaysThroughPixelCentres) {
  CameraIntrinsics cam = CameraFromHorizontalFov(1920, 1080, 67.0);
  CameraIntrinsics small = cam.Scaled(640, 360);
  EXPECT_NEAR(small.fx, cam.fx / 3.0, 1e-9);
  // The ray through the image centre stays the same.
  EXPECT_NEAR((small.cx + 0.5) * 3.0 - 0.5, cam.cx, 1e-9);
  EXPECT_NEAR(small.cx, 319.5, 1e-9);
}

TEST(Camera, RotationBy90SwapsAxes) {
  CameraIntrinsics cam{640, 480, 500, 510, 300, 200, {}};
  CameraIntrinsics r = cam.Rotated(90);
  EXPECT_EQ(r.width, 480);
  EXPECT_EQ(r.height, 640);
  EXPECT_DOUBLE_EQ(r.fx, 510);
  EXPECT_DOUBLE_EQ(r.cx, 480 - 1 - 200);
  EXPECT_DOUBLE_EQ(r.cy, 300);
  CameraIntrinsics back = r.Rotated(270);
  EXPECT_DOUBLE_EQ(back.cx, cam.cx);
  EXPECT_DOUBLE_EQ(back.cy, cam.cy);
}

TEST(Camera, JsonRoundTripAndValidation) {
  TempDir dir;
  CameraIntrinsics cam{1920, 1080, 1400, 1401, 960, 540, {0.1, -0.05, 0, 0, 0.01}};
  WriteFileAtomic(dir / "cam.json", CameraToJson(cam).dump());
  CameraIntrinsics loaded = LoadCameraJson(dir / "cam.json");
  EXPECT_EQ(loaded.width, 1920);
  EXPECT_DOUBLE_EQ(loaded.fy, 1401);
  EXPECT_EQ(loaded.distortion, cam.distortion);

  WriteFileAtomic(dir / "bad.json", R"({"width": 640, "height": 480, "fx": -1, "fy": 500, "cx": 320, "cy": 240})");
  try {
    LoadCameraJson(dir / "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("focal"), std::string::npos) << e.what();
  }
  WriteFileAtomic(dir / "type.json", R"({"width": "640", "height": 480, "fx": 1, "fy": 500, "cx": 320, "cy": 240})");
  EXPECT_THROW(LoadCameraJson(dir / "type.json"), Error);
}

}  // namespace
}  // namespace egonav::geometry
