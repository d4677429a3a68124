#include "core/vo/two_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace egonav::vo {
namespace {

std::vector<cv::Point2d> Undistort(const geometry::CameraIntrinsics& cam, const std::vector<cv::Point2f>& px) {
  std::vector<cv::Point2d> out(px.begin(), px.end());
  if (cam.distortion.empty() || px.empty()) return out;
  cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::undistortPoints(std::vector<cv::Point2d>(out), out, K, cam.distortion, cv::noArray(), K);
  return out;
}

// Rotation R minimising sum |b1 - R b0|^2 over the given pairs (Kabsch).
Eigen::Matrix3d Kabsch(const Correspondences& c, const std::vector<int>& ids) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int i : ids) H += c.bearing1[i] * c.bearing0[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// Reprojection error in image 1 of b0 rotated by R; infinity behind the camera.
double RotatedError(const Correspondences& c, const geometry::CameraIntrinsics& cam, const Eigen::Matrix3d& R,
                    size_t i) {
  Eigen::Vector3d p = R * c.bearing0[i];
  if (p.z() <= 1e-9) return std::numeric_limits<double>::infinity();
  double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
  return std::hypot(u - c.px1[i].x, v - c.px1[i].y);
}

int Score(const Correspondences& c, const geometry::CameraIntrinsics& cam, const Eigen::Matrix3d& R,
          double threshold_px, std::vector<uint8_t>* inlier) {
  int n = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    bool in = RotatedError(c, cam, R, i) < threshold_px;
    if (inlier) (*inlier)[i] = in;
    n += in;
  }
  return n;
}

}  // namespace

Correspondences MakeCorrespondences(const geometry::CameraIntrinsics& camera0,
                                    const geometry::CameraIntrinsics& camera1, const features::Features& f0,
                                    const features::Features& f1, const std::vector<features::Match>& matches) {
  std::vector<cv::Point2f> raw0, raw1;
  for (const features::Match& m : matches) {
    raw0.push_back(f0.keypoints_px[m.index0]);
    raw1.push_back(f1.keypoints_px[m.index1]);
  }
  Correspondences c;
  c.px0 = Undistort(camera0, raw0);
  c.px1 = Undistort(camera1, raw1);
  auto lift = [](const geometry::CameraIntrinsics& cam, const cv::Point2d& p, cv::Point2d* n, Eigen::Vector3d* b) {
    *n = {(p.x - cam.cx) / cam.fx, (p.y - cam.cy) / cam.fy};
    *b = Eigen::Vector3d(n->x, n->y, 1.0).normalized();
  };
  c.normalized0.resize(c.size());
  c.normalized1.resize(c.size());
  c.bearing0.resize(c.size());
  c.bearing1.resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    lift(camera0, c.px0[i], &c.normalized0[i], &c.bearing0[i]);
    lift(camera1, c.px1[i], &c.normalized1[i], &c.bearing1[i]);
  }
  return c;
}

RotationFit FitRotation(const Correspondences& c, const geometry::CameraIntrinsics& camera1, double threshold_px,
                        double confidence, int min_inliers, uint64_t seed) {
  RotationFit fit;
  const int n = static_cast<int>(c.size());
  fit.inlier.assign(c.size(), 0);
  if (n < 2) return fit;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  constexpr int kMinIterations = 30, kMaxIterations = 500;
  int best = -1, needed = kMaxIterations;
  Eigen::Matrix3d best_R = Eigen::Matrix3d::Identity();
  for (int it = 0; it < needed && it < kMaxIterations; ++it) {
    int a = pick(rng), b = pick(rng);
    if (a == b || c.bearing0[a].cross(c.bearing0[b]).norm() < 1e-3) continue;
    Eigen::Matrix3d R = Kabsch(c, {a, b});
    int score = Score(c, camera1, R, threshold_px, nullptr);
    if (score > best) {
      best = score;
      best_R = R;
      double w = static_cast<double>(score) / n;
      double denom = std::log(std::max(1e-12, 1.0 - w * w));
      needed = denom < 0 ? std::max(kMinIterations, static_cast<int>(std::ceil(std::log(1 - confidence) / denom)))
                         : kMinIterations;
    }
  }
  if (best < 2) return fit;
  // Refine on the inliers; two rounds settle the inlier set.
  Eigen::Matrix3d R = best_R;
  for (int round = 0; round < 2; ++round) {
    Score(c, camera1, R, threshold_px, &fit.inlier);
    std::vector<int> ids;
    for (int i = 0; i < n; ++i)
      if (fit.inlier[i]) ids.push_back(i);
    if (ids.size() < 2) break;
    R = Kabsch(c, ids);
  }
  fit.inliers = Score(c, camera1, R, threshold_px, &fit.inlier);
  fit.R1_from_0 = R;
  fit.valid = fit.inliers >= min_inliers;
  return fit;
}

double DerotatedParallaxPx(const Correspondences& c, const geometry::CameraIntrinsics& camera1,
                           const Eigen::Matrix3d& R1_from_0, double quantile) {
  std::vector<double> e;
  e.reserve(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    double d = RotatedError(c, camera1, R1_from_0, i);
    if (std::isfinite(d)) e.push_back(d);
  }
  if (e.empty()) return 0;
  const auto rank = std::min(e.size() - 1, static_cast<size_t>(std::clamp(quantile, 0.0, 1.0) * e.size()));
  auto mid = e.begin() + static_cast<std::ptrdiff_t>(rank);
  std::nth_element(e.begin(), mid, e.end());
  return *mid;
}

std::vector<double> InverseRanges(const Correspondences& c, const Eigen::Matrix3d& R1_from_0,
                                  const Eigen::Vector3d& t1_from_0, const std::vector<uint8_t>& inlier,
                                  double min_angle_to_travel_rad, int camera) {
  const Eigen::Vector3d t = t1_from_0.normalized();
  const double min_sine = std::sin(min_angle_to_travel_rad);
  std::vector<double> out(c.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t i = 0; i < c.size() && i < inlier.size(); ++i) {
    if (!inlier[i]) continue;
    // X1 = range0 R b0 + t with b1 parallel to X1, so range0 (b1 x R b0) = -(b1 x t);
    // seen from camera 1, range1 (b0 x R^T b1) = b0 x R^T t. Dotting with the
    // right-hand side keeps the result linear in the parallax (stable when small).
    const Eigen::Vector3d b = camera == 0 ? c.bearing1[i] : c.bearing0[i];
    const Eigen::Vector3d other = camera == 0 ? Eigen::Vector3d(R1_from_0 * c.bearing0[i])
                                              : Eigen::Vector3d(R1_from_0.transpose() * c.bearing1[i]);
    const Eigen::Vector3d travel = camera == 0 ? t : Eigen::Vector3d(R1_from_0.transpose() * t);
    const Eigen::Vector3d across_t = b.cross(travel);
    const double sine = across_t.norm();
    if (sine < min_sine) continue;
    const double sign = camera == 0 ? -1.0 : 1.0;
    out[i] = sign * b.cross(other).dot(across_t) / (sine * sine);
  }
  return out;
}

double TransverseParallaxPx(const Correspondences& c, double mean_focal_px, const Eigen::Matrix3d& R1_from_0,
                            const Eigen::Vector3d& t1_from_0, const std::vector<uint8_t>& inlier,
                            double min_angle_to_travel_rad) {
  std::vector<double> inverse_range;
  for (double u : InverseRanges(c, R1_from_0, t1_from_0, inlier, min_angle_to_travel_rad, 0))
    if (!std::isnan(u)) inverse_range.push_back(u);
  if (inverse_range.empty()) return 0;
  auto mid = inverse_range.begin() + static_cast<std::ptrdiff_t>(inverse_range.size() / 2);
  std::nth_element(inverse_range.begin(), mid, inverse_range.end());
  return std::max(0.0, *mid) * mean_focal_px;
}

namespace {

// [v]x: the matrix of v x (.).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Reprojection residual of X = b0 / u under (R, T) in normalized image
// coordinates, in the inverse-range form R b0 + u T; false behind camera 1.
bool ScaledResidual(const Correspondences& c, size_t i, double u, const Eigen::Matrix3d& R, const Eigen::Vector3d& T,
                    Eigen::Vector3d* p, Eigen::Vector2d* r) {
  *p = R * c.bearing0[i] + u * T;
  if (p->z() <= 1e-6) return false;
  *r = Eigen::Vector2d(p->x() / p->z() - c.normalized1[i].x, p->y() / p->z() - c.normalized1[i].y);
  return true;
}

}  // namespace

ScaledMotionFit FitScaledMotion(const Correspondences& c, const std::vector<double>& inverse_range0,
                                const Eigen::Matrix3d& R_init, double mean_focal_px, double threshold_px,
                                int min_points) {
  ScaledMotionFit fit;
  const int needed = std::max(6, min_points);
  std::vector<size_t> ids;
  for (size_t i = 0; i < c.size() && i < inverse_range0.size(); ++i) {
    if (!std::isfinite(inverse_range0[i])) continue;
    ids.push_back(i);  // u <= 0 (noise past infinity) still constrains the rotation
    fit.points += inverse_range0[i] > 0;
  }
  if (fit.points < needed) return fit;
  const double scale = threshold_px / mean_focal_px;  // Cauchy scale, normalized image units
  // Cauchy reweighting converges linearly: 1e-7 within 10 iterations
  // rejected most fits on the walks (labels -2 points); a diverged fit
  // (started tens of degrees off) still takes steps far above 1e-4.
  constexpr int kMaxIterations = 20;
  constexpr double kConvergedStep = 1e-4;  // radians / baselines of the ranges
  Eigen::Matrix3d R = R_init;
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> H;
  double weighted_sq = 0, weight_sum = 0;
  bool converged = false;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    H.setZero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    weighted_sq = weight_sum = 0;
    for (size_t i : ids) {
      const double u = std::max(0.0, inverse_range0[i]);
      Eigen::Vector3d p;
      Eigen::Vector2d r;
      if (!ScaledResidual(c, i, u, R, T, &p, &r)) continue;
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << 1 / p.z(), 0, -p.x() / (p.z() * p.z()), 0, 1 / p.z(), -p.y() / (p.z() * p.z());
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = -Jp * Skew(R * c.bearing0[i]);  // d(R b0) / d(theta) for R <- exp(theta) R
      J.rightCols<3>() = u * Jp;
      const double w = 1.0 / (1.0 + r.squaredNorm() / (scale * scale));
      H += w * J.transpose() * J;
      g += w * J.transpose() * r;
      weighted_sq += w * r.squaredNorm();
      weight_sum += w;
    }
    const Eigen::Matrix<double, 6, 1> step = H.ldlt().solve(-g);
    if (!step.allFinite()) return fit;
    // A step this small leaves H and the residuals as they are at the
    // solution, which the covariance below needs: stop before applying it.
    converged = step.norm() < kConvergedStep;
    if (converged) break;
    const Eigen::Vector3d dtheta = step.head<3>();
    if (dtheta.norm() > 1e-12) R = Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized()).toRotationMatrix() * R;
    T += step.tail<3>();
  }
  const double norm = T.norm();
  if (!converged || !(norm > 0) || weight_sum <= 0) return fit;
  fit.R1_from_0 = R;
  fit.T1_from_0 = T;
  fit.inlier.assign(c.size(), 0);
  int inliers_with_range = 0;
  for (size_t i : ids) {
    Eigen::Vector3d p;
    Eigen::Vector2d r;
    if (!ScaledResidual(c, i, std::max(0.0, inverse_range0[i]), R, T, &p, &r)) continue;
    fit.inlier[i] = r.norm() < 2 * scale;
    inliers_with_range += fit.inlier[i] && inverse_range0[i] > 0;
  }
  // Residual variance per coordinate of the weighted fit, then the variance of |T| along T.
  const double sigma2 = weighted_sq / std::max(1.0, 2 * weight_sum - 6);
  const Eigen::Matrix<double, 6, 6> cov = H.inverse() * sigma2;
  const Eigen::Vector3d along = T / norm;
  const double variance = along.dot(cov.bottomRightCorner<3, 3>() * along);
  if (!(std::isfinite(variance) && variance > 0)) return fit;  // singular: T is not determined
  fit.log_norm_sigma = std::sqrt(variance) / norm;
  fit.valid = inliers_with_range >= needed;
  return fit;
}

namespace {

// Signed Sampson error of correspondence i under E, normalized image units:
// the epipolar residual over its gradient's norm (what OpenCV's RANSAC
// thresholds, squared).
double SignedSampson(const Correspondences& c, size_t i, const Eigen::Matrix3d& E) {
  const Eigen::Vector3d x0(c.normalized0[i].x, c.normalized0[i].y, 1), x1(c.normalized1[i].x, c.normalized1[i].y, 1);
  const Eigen::Vector3d Ex0 = E * x0, Etx1 = E.transpose() * x1;
  const double gradient_sq = Ex0.head<2>().squaredNorm() + Etx1.head<2>().squaredNorm();
  return gradient_sq > 0 ? x1.dot(Ex0) / std::sqrt(gradient_sq) : 0;
}

// The pose moved by `d`: rotation exp(d[0..2]) R, direction t + d[3] b1 + d[4] b2 normalised
// (b1, b2 span the plane orthogonal to t).
struct SphericalPose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t, b1, b2;

  explicit SphericalPose(const Eigen::Matrix3d& R_, const Eigen::Vector3d& t_) : R(R_), t(t_.normalized()) {
    b1 = t.unitOrthogonal();
    b2 = t.cross(b1);
  }
  SphericalPose Moved(const Eigen::Matrix<double, 5, 1>& d) const {
    const Eigen::Vector3d w = d.head<3>();
    const Eigen::Matrix3d turn = w.norm() > 1e-15 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                                  : Eigen::Matrix3d::Identity();
    return SphericalPose(turn * R, t + d[3] * b1 + d[4] * b2);
  }
  Eigen::Matrix3d Essential() const { return Skew(t) * R; }
};

// Levenberg-Marquardt on the Sampson errors of `inlier`'s correspondences,
// Cauchy-weighted at `scale` (normalized units). OpenCV returns the E of the
// best 5-point sample; polishing it on every inlier is what mature pipelines
// do (COLMAP refines E on its inliers). Stops on a step below 1e-7 rad, a
// relative cost change below 1e-10 or after 15 iterations. False when no
// step lowered the cost (or it cannot be evaluated); (R, t) are then unchanged.
bool RefineEssentialPose(const Correspondences& c, const std::vector<uint8_t>& inlier, double scale,
                         Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  std::vector<size_t> ids;
  for (size_t i = 0; i < c.size() && i < inlier.size(); ++i)
    if (inlier[i]) ids.push_back(i);
  if (ids.size() < 8) return false;
  const auto cost = [&](const SphericalPose& pose) {
    const Eigen::Matrix3d E = pose.Essential();
    double sum = 0;
    for (size_t i : ids) sum += std::log1p(std::pow(SignedSampson(c, i, E) / scale, 2));
    return sum;
  };
  constexpr int kMaxIterations = 15;
  constexpr double kDelta = 1e-7;          // numeric-derivative step, radians
  constexpr double kConvergedStep = 1e-7;  // radians
  SphericalPose pose(R, t);
  double current = cost(pose), lambda = 1e-3;
  const double initial = current;
  bool converged = false;
  for (int iteration = 0; iteration < kMaxIterations && !converged; ++iteration) {
    // Gauss-Newton on the Cauchy-weighted residuals (IRLS), central differences.
    const Eigen::Matrix3d E = pose.Essential();
    Eigen::Matrix<double, 5, 5> H = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> g = Eigen::Matrix<double, 5, 1>::Zero();
    std::array<Eigen::Matrix3d, 10> shifted;
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> d = Eigen::Matrix<double, 5, 1>::Zero();
      d[k] = kDelta;
      shifted[2 * k] = pose.Moved(d).Essential();
      shifted[2 * k + 1] = pose.Moved(-d).Essential();
    }
    for (size_t i : ids) {
      const double r = SignedSampson(c, i, E);
      Eigen::Matrix<double, 5, 1> J;
      for (int k = 0; k < 5; ++k)
        J[k] = (SignedSampson(c, i, shifted[2 * k]) - SignedSampson(c, i, shifted[2 * k + 1])) / (2 * kDelta);
      const double w = 1.0 / (1.0 + r * r / (scale * scale));
      H += w * J * J.transpose();
      g += w * J * r;
    }
    for (;;) {  // damped until the cost goes down
      Eigen::Matrix<double, 5, 5> damped = H;
      damped.diagonal() *= 1 + lambda;
      const Eigen::Matrix<double, 5, 1> step = damped.ldlt().solve(-g);
      if (!step.allFinite()) return false;
      const SphericalPose trial = pose.Moved(step);
      const double trial_cost = cost(trial);
      if (trial_cost <= current) {
        converged = step.norm() < kConvergedStep || current - trial_cost < 1e-10 * current;
        pose = trial;
        current = trial_cost;
        lambda = std::max(1e-7, lambda / 10);
        break;
      }
      lambda *= 10;
      if (lambda > 1e6) {
        converged = true;  // no descent left: at a minimum within numeric precision
        break;
      }
    }
  }
  if (!(current < initial)) return false;
  R = pose.R;
  t = pose.t;
  return true;
}

// recoverPose on one E: the pose (t unit) and the cheirality counts of `mask`'s inliers.
EssentialFit PoseOfEssential(const cv::Mat& E, const Correspondences& c, const cv::Mat& mask, double distance_thresh) {
  EssentialFit fit;
  const cv::Mat I = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat R, t, m = mask.clone(), points;
  fit.cheiral = cv::recoverPose(E, c.normalized0, c.normalized1, I, R, t, distance_thresh, m, points);
  if (fit.cheiral <= 0) return fit;
  fit.valid = true;
  cv::cv2eigen(R, fit.R1_from_0);
  Eigen::Vector3d tv;
  cv::cv2eigen(t, tv);
  fit.t1_from_0 = tv.normalized();
  // Points behind both cameras would lie in front of both for -t.
  for (int i = 0; i < points.cols; ++i) {
    if (!mask.at<uint8_t>(i)) continue;
    double w = points.at<double>(3, i);
    if (std::abs(w) < 1e-12) continue;
    Eigen::Vector3d X(points.at<double>(0, i) / w, points.at<double>(1, i) / w, points.at<double>(2, i) / w);
    double z1 = (fit.R1_from_0 * X + tv).z();
    if (X.z() < 0 && z1 < 0) ++fit.cheiral_flipped;
  }
  return fit;
}

void SetInliers(const cv::Mat& mask, EssentialFit& fit) {
  fit.inlier.resize(static_cast<size_t>(mask.rows * mask.cols));
  for (size_t i = 0; i < fit.inlier.size(); ++i) fit.inlier[i] = mask.at<uint8_t>(static_cast<int>(i)) != 0;
  fit.inliers = cv::countNonZero(mask);
}

}  // namespace

// How much less sign support than the 5-point sample's a polished pose may
// have (inliers move in and out of the triangulation with the pose).
constexpr double kSignSupportSlack = 0.02;

EssentialFit FitEssential(const Correspondences& c, double mean_focal_px, const EssentialOptions& options) {
  EssentialFit fit;
  fit.inlier.assign(c.size(), 0);
  if (c.size() < 5 || !(mean_focal_px > 0)) return fit;
  const cv::Mat I = cv::Mat::eye(3, 3, CV_64F);
  int method = options.method == "magsac" ? cv::USAC_MAGSAC : cv::RANSAC;
  cv::setRNGSeed(options.seed);
  cv::Mat mask;
  const double threshold = options.threshold_px / mean_focal_px;  // normalized image units
  cv::Mat E = cv::findEssentialMat(c.normalized0, c.normalized1, I, method, options.confidence, threshold, mask);
  if (E.empty() || E.cols != 3 || mask.empty()) return fit;
  for (int k = 0; k + 3 <= E.rows; k += 3) {
    EssentialFit candidate = PoseOfEssential(E.rowRange(k, k + 3), c, mask, options.distance_thresh);
    if (candidate.valid && candidate.cheiral > fit.cheiral) fit = std::move(candidate);
  }
  SetInliers(mask, fit);
  if (!fit.valid || !options.refine) return fit;
  Eigen::Matrix3d R = fit.R1_from_0;
  Eigen::Vector3d t = fit.t1_from_0;
  if (!RefineEssentialPose(c, fit.inlier, threshold, R, t)) return fit;
  const Eigen::Matrix3d refined = Skew(t) * R;
  // RANSAC's inliers are the points within the threshold of its E: those of
  // the polished E, by the same rule. MAGSAC's own mask is stricter than that
  // rule (139 against 212 points at 0.5 px), so it is kept.
  cv::Mat refined_mask = mask;
  if (method == cv::RANSAC) {
    refined_mask.create(static_cast<int>(c.size()), 1, CV_8U);
    for (size_t i = 0; i < c.size(); ++i)
      refined_mask.at<uint8_t>(static_cast<int>(i)) = std::abs(SignedSampson(c, i, refined)) <= threshold;
  }
  cv::Mat refined_cv;
  cv::eigen2cv(refined, refined_cv);
  EssentialFit polished = PoseOfEssential(refined_cv, c, refined_mask, options.distance_thresh);
  // recoverPose picks the polished E's branch again by cheirality: keep the
  // sample's pose if that makes the sign less certain than it was.
  if (!polished.valid || polished.SignSupport() < fit.SignSupport() - kSignSupportSlack) return fit;
  SetInliers(refined_mask, polished);
  return polished;
}

}  // namespace egonav::vo
