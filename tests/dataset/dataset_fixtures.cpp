#include "dataset_fixtures.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/util/error.h"

namespace egonav::dataset::testing {

Session MakeSession(int n, double fps) {
  Session s;
  s.egonav_version = "0.1.0-test";
  s.source = {"/videos/walk.mp4", 1920, 1080, fps, n, 90, "123456-00ff00ff00ff00ff", {}};
  s.source.content.width = 16;  // two thumbnails of the picture, a gradient and its inverse
  s.source.content.height = 9;
  for (int64_t frame : {int64_t{0}, int64_t{15}}) {
    std::vector<uint8_t> grey(16 * 9);
    for (size_t i = 0; i < grey.size(); ++i) grey[i] = static_cast<uint8_t>(frame == 0 ? i : 255 - i);
    s.source.content.samples.push_back({frame, grey});
  }
  s.camera = geometry::CameraFromHorizontalFov(640, 360, 67.0);
  s.camera.distortion = {0.01, -0.002, 0.0, 0.0, 0.0005};
  s.extractor.type = "sift";
  s.extractor.max_keypoints = 1234;
  s.matcher.ratio = 0.7f;
  s.vo.min_parallax_px = 7.5;
  s.vo.ransac_method = "magsac";
  s.motion.name = "test-preset";
  s.motion.forward_threshold = 0.4;
  s.motion.forward_speed_m_s = 0.25;
  s.motion.turn_rate_rad_s = 0.5;
  s.mounting = {0.12, -0.03, true};
  s.warnings = {"motion: forward threshold is high", "vo: 3 frames failed"};
  s.id = "0123456789abcdef";
  using motion::Action;
  using motion::Angular;
  using motion::Linear;
  const vo::FrameStatus statuses[] = {vo::FrameStatus::kOk, vo::FrameStatus::kLowParallax,
                                      vo::FrameStatus::kPureRotation, vo::FrameStatus::kStationary,
                                      vo::FrameStatus::kFailed};
  for (int k = 0; k < n; ++k) {
    FrameRecord f;
    f.index = k;
    f.t_s = k / fps + 1e-4 * std::sin(k);  // slightly variable frame rate
    f.vo.keypoints = 1000 + k;
    f.vo.matches = 500 + k % 17;
    f.vo.inliers = 300 + k % 13;
    f.vo.inlier_ratio = f.vo.inliers / static_cast<double>(f.vo.matches);
    f.vo.parallax_px = 0.37 * k;
    f.vo.keyframe = k - k % 5;
    f.vo.status = statuses[k % 5];
    f.vo.measured = k % 4 != 1;
    f.motion.t_s = f.t_s;
    f.motion.dt_s = k == 0 ? 0.0 : 1.0 / fps;
    f.motion.prev_R_curr = Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d(0.1, -1, 0.05).normalized()).toRotationMatrix();
    f.motion.direction_in_prev = Eigen::Vector3d(0.05 * std::sin(k), 0.02, 1).normalized();
    f.motion.rotation_valid = k % 5 != 4;
    f.motion.translation_valid = k % 5 == 0;
    f.motion.stationary = k % 5 == 3;
    f.world_from_cam.linear() = Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitY()).toRotationMatrix();
    f.world_from_cam.translation() = Eigen::Vector3d(0.01 * k, -0.001 * k, 0.05 * k);
    f.signals.v_raw = 0.9 + 0.001 * k;
    f.signals.w_raw = -0.1 * std::cos(k);
    f.signals.v_clipped = 0.8 + 0.001 * k;
    f.signals.w_clipped = -0.09 * std::cos(k);
    f.signals.v_median = 0.7 + 0.001 * k;
    f.signals.w_median = 0.01 * k;
    f.signals.v_filtered = 0.6 + 0.001 * k;
    f.signals.w_filtered = 0.02 * k;
    f.signals.valid = k % 3 != 0;
    f.signals.v_valid = k % 2 == 0;
    f.signals.w_valid = k % 3 != 1;
    f.signals.discrete = Action::FromIndex(k % motion::kNumActions);
    if (k < n / 3)
      f.signals.action = {Linear::kForward, Angular::kStraight};
    else if (k < 2 * n / 3)
      f.signals.action = {Linear::kForward, Angular::kLeft};
    else
      f.signals.action = {Linear::kStop, Angular::kStraight};
    s.frames.push_back(f);
  }
  Episode e0;
  e0.id = "ep000";
  e0.range = {0, 2 * n / 3};
  e0.instruction = "Move to find a red apple in the room.";
  e0.prompts = {{{0, n / 3}, "walk forward"}, {{n / 3, 2 * n / 3}, "turn left"}};
  e0.tags = {{"source", "human"}, {"fruit", "red apple"}, {"condition", "NoD"}};
  Episode e1;
  e1.id = "ep001";
  e1.range = {2 * n / 3, n};
  e1.instruction = "Move to find an orange in the room.";
  e1.tags = {{"source", "human"}, {"fruit", "orange"}};
  s.episodes = {e0, e1};
  s.corrections = {{{std::max(0, n / 2 - 5), n / 2 + 5}, {Linear::kBackward, Angular::kRight}},
                   {{n / 2, n / 2 + 2}, {Linear::kStop, Angular::kLeft}}};
  return s;
}

void MakeVideo(const std::filesystem::path& path, int frames, double fps) {
  cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                         cv::Size(kVideoWidth, kVideoHeight));
  if (!writer.isOpened()) throw Error("test video", path.string(), "cannot open writer");
  for (int k = 0; k < frames; ++k) {
    int g = GrayLevel(k);
    cv::Mat image(kVideoHeight, kVideoWidth, CV_8UC3, cv::Scalar(g, g, g));
    image(cv::Rect(0, 0, 150, kVideoHeight)).setTo(cv::Scalar(0, 0, 255));
    image(cv::Rect(kVideoWidth - 150, 0, 150, kVideoHeight)).setTo(cv::Scalar(0, 0, 255));
    image(cv::Rect(170, 0, 30, kVideoHeight)).setTo(cv::Scalar(0, 255, 0));
    image(cv::Rect(1080, 0, 30, kVideoHeight)).setTo(cv::Scalar(0, 255, 0));
    writer.write(image);
  }
}

cv::Scalar PatchMean(const cv::Mat& image, int x, int y, int half) {
  cv::Rect r(x - half, y - half, 2 * half + 1, 2 * half + 1);
  return cv::mean(image(r & cv::Rect(0, 0, image.cols, image.rows)));
}

}  // namespace egonav::dataset::testing
