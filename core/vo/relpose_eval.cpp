#include "core/vo/relpose_eval.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "core/geometry/rotation.h"
#include "core/util/error.h"
#include "core/vo/two_view.h"

namespace egonav::vo {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr int kMinMatches = 5;

geometry::CameraIntrinsics CameraFromK(const double* k, int width, int height) {
  geometry::CameraIntrinsics c;
  c.width = width;
  c.height = height;
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
  return c;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void RelPoseOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw Error("relpose options", "", "field '" + field + "' " + problem);
  };
  if (method != "ransac" && method != "magsac") fail("method", "must be \"ransac\" or \"magsac\"");
  if (!(threshold_px > 0)) fail("threshold_px", "must be > 0 pixels");
  if (!(confidence > 0 && confidence < 1)) fail("confidence", "must be in (0, 1)");
}

nlohmann::json ToJson(const RelPoseOptions& o) {
  return {{"method", o.method}, {"threshold_px", o.threshold_px}, {"confidence", o.confidence}, {"seed", o.seed},
          {"refine", o.refine}};
}

namespace {

// A mistyped line is refused rather than scored: a value too many in K
// shifts every later field, and a column-major T reads as no translation
// (each such pair had scored a direction error of 0).
void CheckIntrinsics(const double k[9], const char* name, const std::string& where) {
  if (!(k[0] > 0) || !(k[4] > 0) || !std::isfinite(k[0] + k[2] + k[4] + k[5]))
    throw Error("relpose pairs", where, std::string(name) + " needs fx, fy > 0 (its values 1 and 5)");
  if (k[1] != 0 || k[3] != 0 || k[6] != 0 || k[7] != 0 || k[8] != 1)
    throw Error("relpose pairs", where, std::string(name) + " must read fx 0 cx 0 fy cy 0 0 1 (row-major)");
}

void CheckPose(const double T[16], const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const std::string& where) {
  if (T[12] != 0 || T[13] != 0 || T[14] != 0 || T[15] != 1)
    throw Error("relpose pairs", where, "T_0to1's last row must be 0 0 0 1 (row-major 4x4; column-major?)");
  constexpr double kTolerance = 1e-3;  // what 9 printed digits and a normalised quaternion leave
  if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kTolerance ||
      R.determinant() < 0)
    throw Error("relpose pairs", where, "T_0to1's rotation is not a rotation matrix (orthonormal, determinant 1)");
  if (!t.allFinite() || t.norm() == 0)
    throw Error("relpose pairs", where,
                "T_0to1 has no translation: a pair without a baseline has no direction to score");
}

}  // namespace

std::vector<RelPosePair> ReadRelPosePairs(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error("relpose pairs", path.string(), "does not exist");
  std::ifstream in(path);
  if (!in) throw Error("relpose pairs", path.string(), "cannot be read");
  std::vector<RelPosePair> pairs;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    RelPosePair p;
    int rot0 = 0, rot1 = 0;
    double k0[9], k1[9], T[16];
    fields >> p.name0 >> p.name1 >> rot0 >> rot1;
    for (double& v : k0) fields >> v;
    for (double& v : k1) fields >> v;
    for (double& v : T) fields >> v;
    std::string where = path.string() + ":" + std::to_string(line_no);
    constexpr const char* kFields = "expected name0 name1 rot0 rot1 K0(9) K1(9) T_0to1(16, row-major)";
    if (!fields) throw Error("relpose pairs", where, kFields);
    if (std::string extra; fields >> extra)
      throw Error("relpose pairs", where, std::string(kFields) + ", then the line ends; found '" + extra + "' after them");
    if (rot0 != 0 || rot1 != 0) throw Error("relpose pairs", where, "image rotations other than 0 are not supported");
    CheckIntrinsics(k0, "K0", where);
    CheckIntrinsics(k1, "K1", where);
    // Image size is only known once the image is read; set it then.
    p.camera0 = CameraFromK(k0, 0, 0);
    p.camera1 = CameraFromK(k1, 0, 0);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.R1_from_0(r, c) = T[r * 4 + c];
      p.t1_from_0(r) = T[r * 4 + 3];
    }
    CheckPose(T, p.R1_from_0, p.t1_from_0, where);
    pairs.push_back(std::move(p));
  }
  if (pairs.empty()) throw Error("relpose pairs", path.string(), "holds no pair");
  return pairs;
}

double PoseAuc(std::vector<double> errors, double threshold) {
  if (errors.empty()) return 0;
  std::sort(errors.begin(), errors.end());
  const size_t n = errors.size();
  // Recall curve through (0, 0) and (e_i, (i+1)/n), integrated up to the threshold.
  std::vector<double> e{0.0}, r{0.0};
  for (size_t i = 0; i < n; ++i) {
    e.push_back(errors[i]);
    r.push_back(static_cast<double>(i + 1) / n);
  }
  size_t last = std::lower_bound(e.begin(), e.end(), threshold) - e.begin();
  std::vector<double> xs(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(last));
  std::vector<double> ys(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(last));
  xs.push_back(threshold);
  ys.push_back(r[last - 1]);
  double area = 0;
  for (size_t i = 1; i < xs.size(); ++i) area += 0.5 * (ys[i] + ys[i - 1]) * (xs[i] - xs[i - 1]);
  return area / threshold;
}

RelPoseReport EvaluateRelativePose(const std::vector<RelPosePair>& pairs, const std::filesystem::path& image_root,
                                   features::FeatureExtractor& extractor, features::FeatureMatcher& matcher,
                                   const RelPoseOptions& options, const Progress& progress) {
  options.Check();
  const double inf = std::numeric_limits<double>::infinity();
  RelPoseReport report;
  for (size_t k = 0; k < pairs.size(); ++k) {
    progress.Update("relpose", static_cast<int64_t>(k), static_cast<int64_t>(pairs.size()));
    const RelPosePair& pair = pairs[k];
    RelPoseRow row;
    row.name0 = pair.name0;
    row.name1 = pair.name1;
    cv::Mat g0 = cv::imread((image_root / pair.name0).string(), cv::IMREAD_GRAYSCALE);
    cv::Mat g1 = cv::imread((image_root / pair.name1).string(), cv::IMREAD_GRAYSCALE);
    if (g0.empty()) throw Error("relpose", (image_root / pair.name0).string(), "is not a readable image");
    if (g1.empty()) throw Error("relpose", (image_root / pair.name1).string(), "is not a readable image");
    features::Features f0 = extractor.Extract(g0), f1 = extractor.Extract(g1);
    std::vector<features::Match> matches = matcher.MatchFeatures(f0, f1);
    row.keypoints0 = static_cast<int>(f0.size());
    row.keypoints1 = static_cast<int>(f1.size());
    row.matches = static_cast<int>(matches.size());
    row.rot_err_deg = row.t_err_deg = row.t_err_unfolded_deg = row.pose_err_deg = inf;
    if (row.matches >= kMinMatches) {
      Correspondences c = MakeCorrespondences(pair.camera0, pair.camera1, f0, f1, matches);
      double mean_focal = 0.25 * (pair.camera0.fx + pair.camera0.fy + pair.camera1.fx + pair.camera1.fy);
      EssentialOptions eo;
      eo.method = options.method;
      eo.threshold_px = options.threshold_px;
      eo.confidence = options.confidence;
      eo.distance_thresh = 1e9;
      eo.seed = options.seed;
      eo.refine = options.refine;
      EssentialFit e = FitEssential(c, mean_focal, eo);
      if (e.valid) {
        row.failed = false;
        row.inliers = e.inliers;
        row.rot_err_deg = geometry::RotationAngle(e.R1_from_0.transpose() * pair.R1_from_0) * kRadToDeg;
        row.t_err_unfolded_deg = geometry::AngleBetween(e.t1_from_0, pair.t1_from_0) * kRadToDeg;
        row.t_err_deg = std::min(row.t_err_unfolded_deg, 180.0 - row.t_err_unfolded_deg);
        row.pose_err_deg = std::max(row.rot_err_deg, row.t_err_deg);
      }
    }
    report.rows.push_back(row);
  }
  std::vector<double> pose, rot, trans;
  for (const RelPoseRow& r : report.rows) {
    pose.push_back(r.pose_err_deg);
    rot.push_back(r.rot_err_deg);
    trans.push_back(r.t_err_deg);
    report.failures += r.failed;
    report.sign_flips += !r.failed && r.t_err_unfolded_deg > 90;
  }
  report.auc5 = 100 * PoseAuc(pose, 5);
  report.auc10 = 100 * PoseAuc(pose, 10);
  report.auc20 = 100 * PoseAuc(pose, 20);
  report.median_rot_err_deg = Median(rot);
  report.median_t_err_deg = Median(trans);
  progress.Update("relpose", static_cast<int64_t>(pairs.size()), static_cast<int64_t>(pairs.size()));
  return report;
}

nlohmann::json ToJson(const RelPoseReport& r) {
  // JSON has no infinity: failed pairs carry null errors.
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json rows = nlohmann::json::array();
  for (const RelPoseRow& row : r.rows)
    rows.push_back({{"name0", row.name0}, {"name1", row.name1}, {"keypoints0", row.keypoints0},
                    {"keypoints1", row.keypoints1}, {"matches", row.matches}, {"inliers", row.inliers},
                    {"failed", row.failed}, {"rot_err_deg", num(row.rot_err_deg)}, {"t_err_deg", num(row.t_err_deg)},
                    {"t_err_unfolded_deg", num(row.t_err_unfolded_deg)}, {"pose_err_deg", num(row.pose_err_deg)}});
  return {{"auc5", r.auc5}, {"auc10", r.auc10}, {"auc20", r.auc20},
          {"median_rot_err_deg", num(r.median_rot_err_deg)}, {"median_t_err_deg", num(r.median_t_err_deg)},
          {"sign_flips", r.sign_flips}, {"failures", r.failures}, {"pairs", rows}};
}

}  // namespace egonav::vo
