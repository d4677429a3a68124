#include "core/geometry/camera.h"

#include <cmath>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace egonav::geometry {
namespace {
using testing::ErrorOf;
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

// A phone's field of view is across the long side: a portrait video (filmed
// upright) has the focal length of the same phone held sideways.
TEST(Camera, FieldOfViewIsAcrossTheLongSide) {
  const CameraIntrinsics landscape = CameraFromLongSideFov(1920, 1080, 67.0);
  const CameraIntrinsics portrait = CameraFromLongSideFov(1080, 1920, 67.0);
  EXPECT_DOUBLE_EQ(landscape.fx, CameraFromHorizontalFov(1920, 1080, 67.0).fx);
  EXPECT_DOUBLE_EQ(portrait.fx, landscape.fx);
  EXPECT_DOUBLE_EQ(portrait.fy, landscape.fy);
  EXPECT_EQ(portrait.width, 1080);
  EXPECT_EQ(portrait.height, 1920);
  EXPECT_DOUBLE_EQ(portrait.cx, 539.5);
  EXPECT_DOUBLE_EQ(portrait.cy, 959.5);
}

// OpenCV's distortion model (k1 k2 p1 p2 k3) of normalised coordinates, in pixels.
Eigen::Vector2d ProjectDistorted(const CameraIntrinsics& c, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z(), r2 = x * x + y * y;
  const auto& d = c.distortion;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

// A calibration keeps its lens model on a rotation-tagged video: a point
// projects where the rotated picture shows it (the distortion had been dropped).
TEST(Camera, RotationKeepsTheDistortion) {
  const CameraIntrinsics cam{640, 480, 500, 510, 330, 250, {0.12, -0.25, 0.004, -0.007, 0.05}};
  const Eigen::Vector3d point(0.4, -0.3, 1.2);
  const Eigen::Vector2d uv = ProjectDistorted(cam, point);
  for (int deg : {90, 180, 270}) {
    const CameraIntrinsics r = cam.Rotated(deg);
    ASSERT_EQ(r.distortion.size(), 5u);
    EXPECT_EQ(r.distortion[0], 0.12);
    // The point and its pixel, turned with the picture 90 degrees clockwise each time.
    Eigen::Vector3d turned = point;
    Eigen::Vector2d pixel = uv;
    int w = cam.width, h = cam.height;
    for (int t = 0; t < deg / 90; ++t) {
      turned = Eigen::Vector3d(-turned.y(), turned.x(), turned.z());
      pixel = Eigen::Vector2d(h - 1 - pixel.y(), pixel.x());
      std::swap(w, h);
    }
    const Eigen::Vector2d seen = ProjectDistorted(r, turned);
    EXPECT_NEAR(seen.x(), pixel.x(), 1e-9) << deg;
    EXPECT_NEAR(seen.y(), pixel.y(), 1e-9) << deg;
  }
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
  WriteFileAtomic(dir / "element.json",
                  R"({"width": 640, "height": 480, "fx": 1, "fy": 500, "cx": 320, "cy": 240, "distortion": [0, 0, 0, 0, null]})");
  EXPECT_NE(ErrorOf([&] { LoadCameraJson(dir / "element.json"); })
                .find("field 'distortion' element 4 has the wrong type (null)"),
            std::string::npos)
      << "the list is an array: its null element is the mistake";
}

// A calibration file's focal length that no camera of its image size has
// (another image size's) is refused: fx = 1e308 had run VO into infinite
// rates and a session its own export could not read. A saved session's
// camera is not checked so (one an earlier egonav accepted still opens).
TEST(Camera, CalibrationFocalLengthsOutsideAnyFieldOfViewAreRefused) {
  TempDir dir;
  auto write = [&](double fx, double fy) {
    CameraIntrinsics cam{640, 360, fx, fy, 319.5, 179.5, {}};
    WriteFileAtomic(dir / "cam.json", CameraToJson(cam).dump());
    return dir / "cam.json";
  };
  EXPECT_NO_THROW(LoadCameraJson(write(480, 480)));
  EXPECT_NE(ErrorOf([&] { LoadCameraJson(write(1e308, 480)); }).find("fx = 1e+308 px gives a field of view of"),
            std::string::npos)
      << ErrorOf([&] { LoadCameraJson(write(1e308, 480)); });
  EXPECT_NE(ErrorOf([&] { LoadCalibrationJson(write(480, 0.5)); }).find("across the height (360 px)"),
            std::string::npos);
  EXPECT_NO_THROW(LoadCameraJson(write(100, 100))) << "a fisheye's pinhole focal length: 145 deg";
  const double telephoto = 360.0 / (2.0 * std::tan(0.3 * 3.14159265358979323846 / 180.0));  // 0.6 deg high
  EXPECT_NO_THROW(LoadCameraJson(write(telephoto, telephoto)));
  EXPECT_THROW(LoadCameraJson(write(2 * telephoto, 2 * telephoto)), Error);
  CameraIntrinsics saved{640, 360, 1e308, 480, 319.5, 179.5, {}};
  EXPECT_NO_THROW(saved.Check("session.json"));
}

}  // namespace
}  // namespace egonav::geometry
