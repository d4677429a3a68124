#include "core/vo/match_refinement.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace egonav::vo {
namespace {

// Smooth random texture, and the same texture moved by `shift` pixels.
cv::Mat Texture(cv::Size size) {
  cv::Mat image(size, CV_8UC1);
  cv::RNG rng(11);
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.5);
  cv::normalize(image, image, 0, 255, cv::NORM_MINMAX);
  return image;
}

cv::Mat Shifted(const cv::Mat& image, cv::Point2f shift) {
  cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift.x, 0, 1, shift.y), out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}

std::vector<cv::Point2f> Grid(cv::Size size, int step, int margin) {
  std::vector<cv::Point2f> points;
  for (int y = margin; y < size.height - margin; y += step)
    for (int x = margin; x < size.width - margin; x += step) points.emplace_back(x, y);
  return points;
}

double MeanError(const std::vector<cv::Point2f>& points, const std::vector<cv::Point2f>& truth) {
  double sum = 0;
  for (size_t i = 0; i < points.size(); ++i) sum += cv::norm(points[i] - truth[i]);
  return sum / static_cast<double>(points.size());
}

// A detector's whole-pixel match of a patch that moved by a fraction of a
// pixel is moved onto the patch: from about half a pixel off to a few
// hundredths.
TEST(RefineByTracking, MovesWholePixelMatchesOntoTheSubPixelMotion) {
  const cv::Size size(320, 240);
  const cv::Point2f shift(3.37f, -1.61f);
  const cv::Mat gray0 = Texture(size), gray1 = Shifted(gray0, shift);
  const std::vector<cv::Point2f> points0 = Grid(size, 20, 24);
  std::vector<cv::Point2f> truth, points1;
  for (const cv::Point2f& p : points0) {
    truth.push_back(p + shift);
    points1.emplace_back(std::round(p.x + shift.x), std::round(p.y + shift.y));
  }
  const double before = MeanError(points1, truth);
  ASSERT_GT(before, 0.4);
  const int moved = RefineByTracking(gray0, gray1, points0, points1, {});
  EXPECT_EQ(moved, static_cast<int>(points0.size()));
  EXPECT_LT(MeanError(points1, truth), 0.05) << "before " << before << " px";
}

// A match farther from the patch's true position than max_shift_px is a
// different point, not an imprecise one: it keeps the detector's position.
TEST(RefineByTracking, AMatchFarFromWhereThePatchWentKeepsItsPosition) {
  const cv::Size size(320, 240);
  const cv::Point2f shift(0.4f, 0.3f);
  const cv::Mat gray0 = Texture(size), gray1 = Shifted(gray0, shift);
  const std::vector<cv::Point2f> points0 = Grid(size, 40, 30);
  std::vector<cv::Point2f> points1, start;
  for (size_t i = 0; i < points0.size(); ++i) {
    // Every other match starts 4 px off (a near-miss of the matcher).
    const cv::Point2f off = i % 2 ? cv::Point2f(4, 0) : cv::Point2f(0, 0);
    points1.push_back(points0[i] + off);
    start.push_back(points1.back());
  }
  TrackingRefinement options;
  options.max_shift_px = 2.0;
  RefineByTracking(gray0, gray1, points0, points1, options);
  for (size_t i = 0; i < points0.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const double moved = cv::norm(points1[i] - start[i]);
    if (i % 2) {
      // Tracked from 4 px off, LK either lands on the true patch (4 px away) or nowhere near: kept either way.
      EXPECT_LE(moved, options.max_shift_px);
      EXPECT_GT(cv::norm(points1[i] - (points0[i] + shift)), 1.5);
    } else {
      EXPECT_LT(cv::norm(points1[i] - (points0[i] + shift)), 0.1);
    }
  }
}

TEST(RefineByTracking, MismatchedInputIsAnError) {
  const cv::Mat a = Texture(cv::Size(64, 48)), b = Texture(cv::Size(48, 64));
  std::vector<cv::Point2f> one{{10, 10}}, none;
  EXPECT_THROW(RefineByTracking(a, a, one, none, {}), Error);
  EXPECT_THROW(RefineByTracking(a, b, one, one, {}), Error);
  cv::Mat colour;
  cv::cvtColor(a, colour, cv::COLOR_GRAY2BGR);
  EXPECT_THROW(RefineByTracking(colour, colour, one, one, {}), Error);
}

}  // namespace
}  // namespace egonav::vo
