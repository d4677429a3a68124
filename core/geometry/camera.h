// Pinhole camera intrinsics, with optional OpenCV-style distortion.
//
//   auto cam = egonav::geometry::LoadCameraJson("phone.json");     // or:
//   auto cam = egonav::geometry::CameraFromHorizontalFov(1920, 1080, kPhoneMainCameraHfovDeg);
//   auto small = cam.Scaled(640, 360);                               // frames resized for VO
//
// Calibration JSON: {"width": 1920, "height": 1080, "fx": .., "fy": .., "cx": ..,
// "cy": .., "distortion": [k1, k2, p1, p2, k3]}  (distortion optional).
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace egonav::geometry {

// Field of view of a typical phone main camera across the long side of 16:9
// video (26 mm-equivalent lens, video crop): about 67 degrees.
inline constexpr double kPhoneMainCameraHfovDeg = 67.0;

struct CameraIntrinsics {
  int width = 0;   // image width in pixels
  int height = 0;  // image height in pixels
  double fx = 0, fy = 0;  // focal lengths in pixels
  double cx = 0, cy = 0;  // principal point in pixels (0,0 = centre of top-left pixel)
  std::vector<double> distortion;  // OpenCV order k1 k2 p1 p2 [k3 ...]; empty = none

  // Intrinsics of the same camera with frames resized to new_width x new_height.
  CameraIntrinsics Scaled(int new_width, int new_height) const;
  // Same camera after the image was rotated by a multiple of 90 degrees clockwise.
  CameraIntrinsics Rotated(int clockwise_deg) const;
  Eigen::Matrix3d K() const;
  // Throws Error naming `where` when a value is nonsense.
  void Check(const std::string& where) const;
};

CameraIntrinsics CameraFromHorizontalFov(int width, int height, double hfov_deg);
// `fov_deg` across the picture's long side: a phone's field of view is its
// landscape one, also for a video filmed upright (portrait), whose width is
// the sensor's short side (taking it as the width had made the focal length
// 1.78x too short for 9:16 video).
CameraIntrinsics CameraFromLongSideFov(int width, int height, double fov_deg);

CameraIntrinsics LoadCameraJson(const std::filesystem::path& path);

// A calibration file: the intrinsics and which frames they were measured on
// ("orientation"), which matters for a rotation-tagged video (a phone's).
enum class CalibrationOrientation {
  kAuto,       // "auto" (the default): as displayed, unless the aspect says the sensor's (90/270 deg only)
  kDisplayed,  // "displayed": frames as the video shows them, after its rotation tag
  kStored,     // "stored": frames as the file stores them, before the tag (the sensor's); also tells 180 deg
};
struct Calibration {
  CameraIntrinsics camera;
  CalibrationOrientation orientation = CalibrationOrientation::kAuto;
};
// The camera JSON with an optional "orientation": "auto" | "displayed" | "stored".
Calibration LoadCalibrationJson(const std::filesystem::path& path);
nlohmann::json CameraToJson(const CameraIntrinsics& camera);
CameraIntrinsics CameraFromJson(const nlohmann::json& j, const std::string& what,
                                const std::string& where);

}  // namespace egonav::geometry
