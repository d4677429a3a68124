// Two-view geometry used by VO and the relative-pose evaluation: a robust
// rotation-only fit, the derotated parallax, and the essential matrix with
// the cheirality check. Frames: optical (x right, y down, z forward);
// R1_from_0 maps camera-0 coordinates to camera-1 coordinates (X1 = R X0 + t),
// the convention of cv::recoverPose.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"

namespace egonav::vo {

// Matched keypoints as undistorted pixels and unit bearing vectors.
struct Correspondences {
  std::vector<cv::Point2d> px0, px1;          // undistorted pixels
  std::vector<cv::Point2d> normalized0, normalized1;  // (x/z, y/z) on the z = 1 plane
  std::vector<Eigen::Vector3d> bearing0, bearing1;    // unit rays
  size_t size() const { return px0.size(); }
};

// `camera0`/`camera1` may differ (relative-pose pairs); VO passes the same one.
Correspondences MakeCorrespondences(const geometry::CameraIntrinsics& camera0,
                                    const geometry::CameraIntrinsics& camera1, const features::Features& f0,
                                    const features::Features& f1, const std::vector<features::Match>& matches);

struct RotationFit {
  bool valid = false;  // at least `min_inliers` inliers
  Eigen::Matrix3d R1_from_0 = Eigen::Matrix3d::Identity();
  std::vector<uint8_t> inlier;  // per correspondence
  int inliers = 0;
};

// RANSAC over 2-point Kabsch fits of bearing pairs (b1 = R b0), scored by the
// reprojection error in image 1 (pixels, `threshold_px`), refined by Kabsch
// on all inliers. Deterministic for a given `seed`.
RotationFit FitRotation(const Correspondences& c, const geometry::CameraIntrinsics& camera1, double threshold_px,
                        double confidence, int min_inliers, uint64_t seed);

// The `quantile` (0..1; 0.5 = median) over correspondences of
// |x1 - project(R1_from_0 * b0)| in pixels: the image motion that rotation
// does not explain (0 for pure rotation).
double DerotatedParallaxPx(const Correspondences& c, const geometry::CameraIntrinsics& camera1,
                           const Eigen::Matrix3d& R1_from_0, double quantile = 0.5);

// Each E inlier's inverse range in camera `camera` (0 or 1), in units of the
// baseline |T| (t1_from_0 is a direction): |T| / range. NaN for outliers and
// for points within `min_angle_to_travel_rad` of +-t (no depth from them;
// the angle is measured in camera 1 for camera 0's ranges and in camera 0
// for camera 1's, the view in which the other camera's ray is triangulated).
// Noise can make a far point's value negative (past infinity).
std::vector<double> InverseRanges(const Correspondences& c, const Eigen::Matrix3d& R1_from_0,
                                  const Eigen::Vector3d& t1_from_0, const std::vector<uint8_t>& inlier,
                                  double min_angle_to_travel_rad, int camera);

// The translation's image motion corrected for each point's angle to the
// direction of travel: f * median over E inliers of |T| / range_i, in pixels
// (the parallax a point at its range would show seen at 90 degrees to the
// travel direction). A point's derotated parallax is about |T| / range times
// the sine of its angle to t, so walking towards the middle of the view shows
// little parallax for the same speed; dividing that sine out makes the value
// track speed over scene depth whatever the gaze. Points within
// `min_angle_to_travel_rad` of +-t are skipped (their sine is noise).
// 0 when no point qualifies.
double TransverseParallaxPx(const Correspondences& c, double mean_focal_px, const Eigen::Matrix3d& R1_from_0,
                            const Eigen::Vector3d& t1_from_0, const std::vector<uint8_t>& inlier,
                            double min_angle_to_travel_rad);

// The motion from camera 0 to camera 1 when camera 0's points have known
// inverse ranges (from the interval before, in its baselines): minimises the
// reprojection error in image 1 of X = b0 / u over R and T by Gauss-Newton
// with Cauchy weights (`threshold_px`), starting from `R_init` and T = 0. In
// inverse-range form, R b0 + u T, so points at infinity (u = 0) constrain
// the rotation only. T comes out in the inverse ranges' baselines: its
// norm is this interval's baseline over the one before.
struct ScaledMotionFit {
  // Converged within 20 iterations, |T| determined (finite, positive
  // variance), and at least `min_points` inliers with a positive inverse range.
  bool valid = false;
  Eigen::Matrix3d R1_from_0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T1_from_0 = Eigen::Vector3d::Zero();
  double log_norm_sigma = 0;  // 1-sigma of log |T| from the fit's covariance
  int points = 0;             // correspondences with a positive inverse range (only those see T)
  std::vector<uint8_t> inlier;  // per correspondence: reprojects within 2 * threshold_px (empty unless converged)
};
ScaledMotionFit FitScaledMotion(const Correspondences& c, const std::vector<double>& inverse_range0,
                                const Eigen::Matrix3d& R_init, double mean_focal_px, double threshold_px,
                                int min_points);

struct EssentialOptions {
  std::string method = "ransac";    // "ransac" | "magsac"
  double threshold_px = 1.0;        // epipolar threshold, pixels (divided by the mean focal length)
  double confidence = 0.99999;      // RANSAC success probability
  double distance_thresh = 1e4;     // recoverPose distanceThresh (camera-0 depth, in baselines)
  int seed = 0;                     // cv::setRNGSeed before the RANSAC call, for determinism
  // Polish (R, t) on the RANSAC inliers (Levenberg-Marquardt on their Sampson
  // errors, Cauchy-weighted at the threshold), then re-select the inliers
  // with the polished E (RANSAC only). OpenCV's RANSAC returns the best
  // 5-point sample's E. The sample's pose is kept where the polished one's
  // sign support is lower by more than 0.02.
  bool refine = true;
};

struct EssentialFit {
  bool valid = false;  // an E was found and at least one point passed the cheirality check
  Eigen::Matrix3d R1_from_0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t1_from_0 = Eigen::Vector3d::Zero();  // unit
  // Inliers of E, per correspondence: RANSAC's, or with `refine` the points
  // within the threshold of the polished E (MAGSAC: its own mask either way).
  std::vector<uint8_t> inlier;
  int inliers = 0;              // count of `inlier`
  int cheiral = 0;              // inliers triangulated in front of both cameras (recoverPose count)
  int cheiral_flipped = 0;      // inliers behind both cameras: they would support -t
  // Fraction of triangulated inliers that prefer t over -t (1 = unambiguous).
  double SignSupport() const {
    return cheiral + cheiral_flipped > 0 ? static_cast<double>(cheiral) / (cheiral + cheiral_flipped) : 0.0;
  }
};

// cv::findEssentialMat on normalized coordinates + cv::recoverPose with an
// explicit distanceThresh (the default of 50 drops every point of a small
// baseline). When OpenCV returns several E candidates, keeps the one with
// most points passing the cheirality check.
EssentialFit FitEssential(const Correspondences& c, double mean_focal_px, const EssentialOptions& options);

}  // namespace egonav::vo
