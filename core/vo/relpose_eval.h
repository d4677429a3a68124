// Relative-pose accuracy on image pairs with ground truth, the standard
// two-view benchmark of SuperGlue/LightGlue: rotation error, translation
// direction error, pose error = max of the two, AUC at 5/10/20 degrees.
//
//   auto pairs = egonav::vo::ReadRelPosePairs(data / "pairs_with_gt.txt");
//   RelPoseReport r = egonav::vo::EvaluateRelativePose(pairs, data, *extractor, *matcher, {});
//   std::cout << r.auc5 << " " << r.auc10 << " " << r.auc20;
//
// Pairs file (one pair a line): `name0 name1 rot0 rot1 K0(9, row-major)
// K1(9) T_0to1(16, row-major)`, T_0to1 maps camera-0 to camera-1 coordinates
// (X1 = R X0 + t, the convention of cv::recoverPose).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"
#include "core/util/progress.h"

namespace egonav::vo {

struct RelPosePair {
  std::string name0, name1;  // image paths relative to the pairs file's folder
  geometry::CameraIntrinsics camera0, camera1;
  Eigen::Matrix3d R1_from_0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t1_from_0 = Eigen::Vector3d::Zero();  // metres (only the direction is compared)
};

// Throws Error naming the file and line on malformed input (EXIF rotations
// other than 0 are rejected: the images would need rotating).
std::vector<RelPosePair> ReadRelPosePairs(const std::filesystem::path& path);

struct RelPoseOptions {
  // Defaults: VO's estimator, RANSAC 1 px with the pose polished on its
  // inliers. On tum_fr3_office with SIFT + mutual NN + ratio 0.8: AUC@5/10/20
  // 75.7 / 88.0 / 94.0 (without the polish 62.7 / 78.7 / 89.3; MAGSAC 0.5 px
  // 73.9 / 86.7 / 93.3, polished 73.7 / 86.8 / 93.4), against OpenCV's
  // reference 68.0 / 82.6 / 91.3 (RANSAC 1 px, no mutual check, no polish).
  std::string method = "ransac";  // "ransac" | "magsac"
  double threshold_px = 1.0;      // epipolar threshold, pixels (divided by the mean focal length)
  double confidence = 0.99999;    // RANSAC success probability
  int seed = 0;                   // cv::setRNGSeed before each pair, for reproducible figures
  bool refine = true;             // polish (R, t) on the inliers (EssentialOptions::refine)
  void Check() const;
};
nlohmann::json ToJson(const RelPoseOptions& o);

struct RelPoseRow {
  std::string name0, name1;
  int keypoints0 = 0, keypoints1 = 0, matches = 0, inliers = 0;
  bool failed = true;            // no pose (too few matches, no E): errors are infinite
  double rot_err_deg = 0;        // angle of R_est^T R_gt
  double t_err_deg = 0;          // min(angle, 180 - angle): sign-agnostic, the standard metric
  double t_err_unfolded_deg = 0;  // angle between t_est and t_gt, in [0, 180]
  double pose_err_deg = 0;       // max(rot_err_deg, t_err_deg)
};

struct RelPoseReport {
  std::vector<RelPoseRow> rows;
  double auc5 = 0, auc10 = 0, auc20 = 0;  // percent
  double median_rot_err_deg = 0, median_t_err_deg = 0;
  int sign_flips = 0;  // pairs with t_err_unfolded_deg > 90
  int failures = 0;
};
nlohmann::json ToJson(const RelPoseReport& r);

// Cumulative pose-error AUC up to `threshold_deg`, in [0, 1], exactly as
// SuperGlue's `pose_auc` (infinite errors count as misses).
double PoseAuc(std::vector<double> errors_deg, double threshold_deg);

RelPoseReport EvaluateRelativePose(const std::vector<RelPosePair>& pairs, const std::filesystem::path& image_root,
                                   features::FeatureExtractor& extractor, features::FeatureMatcher& matcher,
                                   const RelPoseOptions& options, const Progress& progress = {});

}  // namespace egonav::vo
