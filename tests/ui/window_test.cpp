// The GLFW window path of egonav-gui, under Xvfb: the screenshot it renders
// through a real X window matches the EGL offscreen one of the same session.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include <sys/wait.h>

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

// Runs a shell command: its exit status (-1 when it did not exit) and its output.
std::pair<int, std::string> RunCommand(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed: " + command};
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A frame the session does not have is refused, naming the session's frames,
// and no screenshot is written: a picture of the last frame would pass for it.
TEST(GuiCommandLine, FrameOutsideTheSessionIsAnErrorNamingItsFrames) {
  egonav::testing::TempDir dir;
  const dataset::Session session = testing::MakeSession();
  dataset::SaveSession(session, dir / "s.json");
  const int64_t first = session.frames.front().index, last = session.frames.back().index;
  for (const int64_t frame : {last + 1, first - 5}) {
    const std::string command = "HOME=" + dir.path().string() + " XDG_CONFIG_HOME= " + EGONAV_GUI_EXE + " " +
                                (dir / "s.json").string() + " --frame " + std::to_string(frame) + " --screenshot " +
                                (dir / "shot.png").string() + " 2>&1";
    const auto [status, out] = RunCommand(command);
    EXPECT_EQ(status, 1) << out;
    EXPECT_NE(out.find("--frame " + std::to_string(frame) + ": not a frame of " + (dir / "s.json").string() +
                       " (its frames are " + std::to_string(first) + " to " + std::to_string(last) + ")"),
              std::string::npos)
        << out;
    EXPECT_FALSE(fs::exists(dir / "shot.png"));
  }
}

// A misspelt flag is one line and status 2 naming the nearest flag, as in
// egonav (CLI11's own exit had been status 109).
TEST(GuiCommandLine, UsageMistakesExitWithStatus2AndOneLine) {
  const auto [status, out] = RunCommand(std::string(EGONAV_GUI_EXE) + " --scrip x.txt 2>&1");
  EXPECT_EQ(status, 2) << out;
  EXPECT_EQ(out, "egonav-gui: error: --scrip is not a flag of egonav-gui (did you mean --script?); see egonav-gui "
                 "--help\n");
  const auto [short_status, short_out] = RunCommand(std::string(EGONAV_GUI_EXE) + " -x 2>&1");
  EXPECT_EQ(short_status, 2);
  EXPECT_EQ(short_out, "egonav-gui: error: -x is not a flag of egonav-gui; see egonav-gui --help\n");
  const auto [value_status, value_out] = RunCommand(std::string(EGONAV_GUI_EXE) + " --width abc 2>&1");
  EXPECT_EQ(value_status, 2);
  EXPECT_NE(value_out.find("--width"), std::string::npos) << value_out;
  const auto [scale_status, scale_out] = RunCommand(std::string(EGONAV_GUI_EXE) + " --ui-scale 9 2>&1");
  EXPECT_EQ(scale_status, 2);
  EXPECT_NE(scale_out.find("--ui-scale: must be a number in [0.5, 4] or auto"), std::string::npos) << scale_out;
  const auto [env_status, env_out] =
      RunCommand("EGONAV_UI_SCALE=big " + std::string(EGONAV_GUI_EXE) + " --script x.txt 2>&1");
  EXPECT_EQ(env_status, 2);
  EXPECT_EQ(env_out, "egonav-gui: error: EGONAV_UI_SCALE=big: must be a number in [0.5, 4]\n");
}

}  // namespace
}  // namespace egonav::ui
