#include "core/geometry/camera.h"

#include <cmath>
#include <cstdio>

#include "core/util/json_io.h"

namespace egonav::geometry {

CameraIntrinsics CameraIntrinsics::Scaled(int new_width, int new_height) const {
  CameraIntrinsics out = *this;
  double sx = static_cast<double>(new_width) / width;
  double sy = static_cast<double>(new_height) / height;
  out.width = new_width;
  out.height = new_height;
  out.fx = fx * sx;
  out.fy = fy * sy;
  // Pixel centres: a pixel at index i covers [i, i+1), centre i+0.5.
  out.cx = (cx + 0.5) * sx - 0.5;
  out.cy = (cy + 0.5) * sy - 0.5;
  return out;
}

CameraIntrinsics CameraIntrinsics::Rotated(int clockwise_deg) const {
  int r = ((clockwise_deg % 360) + 360) % 360;
  CameraIntrinsics out = *this;
  if (r == 90) {
    out.width = height; out.height = width;
    out.fx = fy; out.fy = fx;
    out.cx = height - 1 - cy; out.cy = cx;
  } else if (r == 180) {
    out.cx = width - 1 - cx; out.cy = height - 1 - cy;
  } else if (r == 270) {
    out.width = height; out.height = width;
    out.fx = fy; out.fy = fx;
    out.cx = cy; out.cy = width - 1 - cx;
  }
  // Normalised image coordinates turn with the picture ((x, y) -> (-y, x) per
  // 90 degrees clockwise): radial terms stay, the tangential pair (p1, p2)
  // becomes (p2, -p1). (The distortion had been dropped, and with it the
  // calibration's lens model, for every rotation-tagged phone video.)
  if (out.distortion.size() >= 4)
    for (int turn = 0; turn < r / 90; ++turn) {
      const double p1 = out.distortion[2], p2 = out.distortion[3];
      out.distortion[2] = p2;
      out.distortion[3] = -p1;
    }
  return out;
}

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

void CameraIntrinsics::Check(const std::string& where) const {
  auto fail = [&](const std::string& problem) { throw Error("calibration", where, problem); };
  if (width <= 0 || height <= 0) fail("image size must be positive");
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy))
    fail("focal lengths fx, fy must be positive numbers");
  if (!std::isfinite(cx) || !std::isfinite(cy)) fail("principal point must be finite");
  if (cx < -width || cx > 2.0 * width || cy < -height || cy > 2.0 * height)
    fail("principal point lies far outside the image");
  if (!distortion.empty() && distortion.size() != 4 && distortion.size() != 5 &&
      distortion.size() != 8)
    fail("distortion must have 4, 5 or 8 coefficients");
}

CameraIntrinsics CameraFromHorizontalFov(int width, int height, double hfov_deg) {
  if (!(hfov_deg > 1.0 && hfov_deg < 179.0))
    throw Error("camera", "", "horizontal field of view must be in (1, 179) degrees");
  CameraIntrinsics cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  cam.cx = 0.5 * width - 0.5;
  cam.cy = 0.5 * height - 0.5;
  return cam;
}

CameraIntrinsics CameraFromLongSideFov(int width, int height, double fov_deg) {
  if (width >= height) return CameraFromHorizontalFov(width, height, fov_deg);
  CameraIntrinsics cam = CameraFromHorizontalFov(height, width, fov_deg);  // as filmed in landscape
  std::swap(cam.width, cam.height);
  std::swap(cam.cx, cam.cy);
  return cam;
}

CameraIntrinsics CameraFromJson(const nlohmann::json& j, const std::string& what,
                                const std::string& where) {
  JsonFields f(j, what, where);
  CameraIntrinsics cam;
  cam.width = f.Required<int>("width");
  cam.height = f.Required<int>("height");
  cam.fx = f.Required<double>("fx");
  cam.fy = f.Required<double>("fy");
  cam.cx = f.Required<double>("cx");
  cam.cy = f.Required<double>("cy");
  f.Optional("distortion", cam.distortion);
  f.RejectUnknown();
  cam.Check(where);
  return cam;
}

namespace {
// A calibration file's focal lengths, not a saved session's (one that an
// earlier egonav accepted still opens): a focal length for another image
// size gives a field of view no camera has, and VO rates past a double's range
// (fx = 1e308). Per axis, a little wider than --hfov's 1-179 deg across the
// long side (at 1.5 deg on 16:9 the short side spans 0.84 deg).
void CheckFieldOfView(const CameraIntrinsics& cam, const std::string& where) {
  auto check = [&](double focal, int size_px, const char* name, const char* across) {
    const double view_deg = 2.0 * std::atan(0.5 * size_px / focal) * 180.0 / 3.14159265358979323846;
    if (view_deg < 0.5 || view_deg > 179.5) {
      char problem[200];
      std::snprintf(problem, sizeof problem,
                    "%s = %g px gives a field of view of %.3g deg across the %s (%d px); it must be 0.5 to 179.5 "
                    "deg (a focal length in pixels of this image size)",
                    name, focal, view_deg, across, size_px);
      throw Error("calibration", where, problem);
    }
  };
  check(cam.fx, cam.width, "fx", "width");
  check(cam.fy, cam.height, "fy", "height");
}
}  // namespace

CameraIntrinsics LoadCameraJson(const std::filesystem::path& path) {
  CameraIntrinsics cam = CameraFromJson(ReadJsonFile(path, "calibration"), "calibration", path.string());
  CheckFieldOfView(cam, path.string());
  return cam;
}

Calibration LoadCalibrationJson(const std::filesystem::path& path) {
  nlohmann::json j = ReadJsonFile(path, "calibration");
  Calibration calibration;
  if (j.is_object() && j.contains("orientation")) {
    const nlohmann::json& o = j["orientation"];
    const std::string text = o.is_string() ? o.get<std::string>() : o.dump();
    if (text == "displayed") calibration.orientation = CalibrationOrientation::kDisplayed;
    else if (text == "stored") calibration.orientation = CalibrationOrientation::kStored;
    else if (text != "auto")
      throw Error("calibration", path.string(),
                  "field 'orientation' must be \"auto\", \"displayed\" or \"stored\", got " + o.dump());
    j.erase("orientation");
  }
  calibration.camera = CameraFromJson(j, "calibration", path.string());
  CheckFieldOfView(calibration.camera, path.string());
  return calibration;
}

nlohmann::json CameraToJson(const CameraIntrinsics& c) {
  nlohmann::json j = {{"width", c.width}, {"height", c.height}, {"fx", c.fx},
                      {"fy", c.fy},       {"cx", c.cx},         {"cy", c.cy}};
  if (!c.distortion.empty()) j["distortion"] = c.distortion;
  return j;
}

}  // namespace egonav::geometry
