// The GLFW window path of egonav-gui, under Xvfb: the screenshot it renders
// through a real X window matches the EGL offscreen one of the same session.
#include <cstdlib>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/dataset/session.h"
#include "tests/test_support.h"
#include "tests/ui/session_fixture.h"

namespace egonav::ui {
namespace {

namespace fs = std::filesystem;

bool HaveXvfbRun() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

TEST(Window, XvfbScreenshotMatchesTheOffscreenOne) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb); skipping the GLFW window test";
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");  // no video: labels, plots and lanes only
  const std::string gui = EGONAV_GUI_EXE;
  const std::string common = " " + (dir / "s.json").string() + " --frame 250 --width 1000 --height 640 --screenshot ";
  // HOME points at the temp dir so the test leaves no recent-files entry behind.
  const std::string env = "HOME=" + dir.path().string() + " XDG_CONFIG_HOME= ";
  ASSERT_EQ(std::system((env + gui + common + (dir / "egl.png").string() + " >/dev/null 2>&1").c_str()), 0);
  const int rc = std::system((env + "xvfb-run -a -s '-screen 0 1000x640x24' " + gui + common +
                              (dir / "win.png").string() + " --window >/dev/null 2>&1").c_str());
  ASSERT_EQ(rc, 0) << "egonav-gui --window under xvfb-run failed";
  cv::Mat egl = cv::imread((dir / "egl.png").string()), win = cv::imread((dir / "win.png").string());
  ASSERT_FALSE(egl.empty());
  ASSERT_FALSE(win.empty());
  ASSERT_EQ(win.size(), cv::Size(1000, 640));
  ASSERT_EQ(egl.size(), win.size());
  cv::Mat diff;
  cv::absdiff(egl, win, diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT(mean[0] + mean[1] + mean[2], 3.0) << "window and offscreen renders differ";
  // And it is not blank: the final-label lane's colours are there.
  cv::Mat gray;
  cv::cvtColor(win, gray, cv::COLOR_BGR2GRAY);
  double lo, hi;
  cv::minMaxLoc(gray, &lo, &hi);
  EXPECT_GT(hi - lo, 100);
}

}  // namespace
}  // namespace egonav::ui
