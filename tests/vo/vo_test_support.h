// Shared pieces of the VO tests: the TUM camera and images warped by exact
// rotations (no renderer needed: a pure rotation is a homography K R K^-1).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"

namespace egonav::vo::testing {

// A classical extractor and the default matcher, as VO is given them.
struct Pipeline {
  std::unique_ptr<features::FeatureExtractor> extractor;
  std::unique_ptr<features::FeatureMatcher> matcher;
  explicit Pipeline(const std::string& type = "orb", int max_keypoints = 1000) {
    features::ExtractorOptions eo;
    eo.type = type;
    eo.max_keypoints = max_keypoints;
    extractor = features::CreateClassicalExtractor(eo);
    matcher = features::CreateClassicalMatcher({});
  }
};

inline geometry::CameraIntrinsics TumCamera() {
  geometry::CameraIntrinsics c;
  c.width = 640;
  c.height = 480;
  c.fx = 535.4;
  c.fy = 539.2;
  c.cx = 320.1;
  c.cy = 247.6;
  return c;
}

inline const char* kTumImage = "images/1341847980.722988.png";

// The image a camera rotated by R1_from_0 would see (points at infinity).
inline cv::Mat Rotated(const cv::Mat& gray, const geometry::CameraIntrinsics& cam, const Eigen::Matrix3d& R1_from_0) {
  Eigen::Matrix3d K = cam.K();
  Eigen::Matrix3d H = K * R1_from_0 * K.inverse();
  cv::Mat Hcv, out;
  cv::eigen2cv(H, Hcv);
  cv::warpPerspective(gray, out, Hcv, gray.size(), cv::INTER_LINEAR);
  return out;
}

inline double AngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  Eigen::AngleAxisd aa(a.transpose() * b);
  return std::abs(aa.angle()) * 180 / 3.14159265358979323846;
}

}  // namespace egonav::vo::testing
