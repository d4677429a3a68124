// The window presenter in a real GLFW window on Xvfb (ctest runs this binary
// through xvfb-run): after every presented frame, what the X server shows is
// the whole kept frame, although only the redrawn rectangles were copied.
#include "ui/gfx/gl.h"  // before GLFW: no legacy GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include <opencv2/imgproc.hpp>

#include "tests/test_support.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/app/app_state.h"
#include "ui/app/studio_app.h"
#include "ui/gfx/imgui_host.h"
#include "ui/gfx/incremental_renderer.h"
#include "ui/gfx/offscreen_gl.h"
#include "ui/gfx/window_presenter.h"
// Xlib last: its macros (Success, Expose, ...) clash with names above.
#include <GL/glx.h>
#include <X11/Xutil.h>

namespace egonav::ui {
namespace {

constexpr int kWidth = 1000, kHeight = 700;

cv::Mat ReadBackBuffer(int w, int h) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  return ReadPixelsBgr(w, h);
}

// The X window of this size among the root's children (Xvfb has no window
// manager: GLFW's window is the one there).
Window FindOurWindow(Display* display, int w, int h) {
  Window root = 0, parent = 0, found = 0, *children = nullptr;
  unsigned int n = 0;
  if (!XQueryTree(display, DefaultRootWindow(display), &root, &parent, &children, &n)) return 0;
  for (unsigned int i = 0; i < n && !found; ++i) {
    XWindowAttributes a;
    if (XGetWindowAttributes(display, children[i], &a) && a.width == w && a.height == h) found = children[i];
  }
  if (children) XFree(children);
  return found;
}

// What the X server shows in the window (24-bit TrueColor: BGRX bytes).
cv::Mat ReadScreen(int w, int h) {
  Display* display = glXGetCurrentDisplay();
  const Window window = FindOurWindow(display, w, h);
  if (!window) return {};
  XImage* image = XGetImage(display, window, 0, 0, w, h, AllPlanes, ZPixmap);
  if (!image) return {};
  cv::Mat bgrx(h, w, CV_8UC4, image->data, static_cast<size_t>(image->bytes_per_line)), bgr;
  cv::cvtColor(bgrx, bgr, cv::COLOR_BGRA2BGR);
  XDestroyImage(image);
  return bgr;
}

int DifferingValues(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1));
}

TEST(WindowPresenter, TheScreenShowsTheWholeFrameAfterEveryPartialCopy) {
  if (!std::getenv("DISPLAY") || !glfwInit())
    GTEST_SKIP() << "no X display (ctest runs this test through xvfb-run, Debian package xvfb)";
  GLFWwindow* window = CreateGl33Window(kWidth, kHeight, "presenter test");
  ASSERT_TRUE(window);
  {
    egonav::testing::TempDir dir;
    testing::SyntheticSpec spec;
    spec.frames = 120;
    spec.turn_begin = 30, spec.turn_end = 60, spec.stop_begin = 100;
    AppState state;
    testing::OpenVideoSession(state, dir.path(), spec);
    ImGuiHost host(true);
    StudioApp app(state);
    WindowPresenter presenter(window);
    if (!presenter.partial()) GTEST_SKIP() << "this GLX has no GLX_MESA_copy_sub_buffer: frames are swapped whole";

    int w = kWidth, h = kHeight;
    auto frame = [&](double dt_s, float mouse_x = -1e6f, float mouse_y = -1e6f) {
      glfwPollEvents();
      glfwGetFramebufferSize(window, &w, &h);
      InputFrame in;
      in.display_w = static_cast<float>(w);
      in.display_h = static_cast<float>(h);
      in.mouse_x = mouse_x;
      in.mouse_y = mouse_y;
      host.BeginFrame(in);
      app.Frame(dt_s);
      presenter.Present(host);
      glFinish();
    };
    for (int i = 0; i < 3; ++i) frame(0);
    state.view.playing = true;
    double redrawn = 0;
    for (int i = 0; i < 20; ++i) {
      frame(1.0 / 60, 300.0f + 20 * i, 500);  // the mouse wanders over the timeline too
      redrawn += static_cast<double>(host.renderer().last().pixels_redrawn) / host.renderer().last().pixels_total;
      const cv::Mat kept = ReadBackBuffer(w, h), screen = ReadScreen(w, h);
      ASSERT_EQ(screen.size(), kept.size());
      ASSERT_EQ(DifferingValues(kept, screen), 0) << "frame " << i << ": the screen is not the kept frame";
    }
    EXPECT_GT(state.view.frame, 10);
    EXPECT_LT(redrawn / 20, 0.5) << "the copies were not partial";

    // Resized while playing: a new back buffer, drawn and shown whole.
    glfwSetWindowSize(window, 880, 620);
    for (int i = 0; i < 30 && (w != 880 || h != 620); ++i) frame(1.0 / 60);
    ASSERT_EQ(w, 880);
    for (int i = 0; i < 5; ++i) {
      frame(1.0 / 60);
      const cv::Mat kept = ReadBackBuffer(w, h), screen = ReadScreen(w, h);
      ASSERT_EQ(screen.size(), kept.size());
      ASSERT_EQ(DifferingValues(kept, screen), 0) << "after the resize, frame " << i;
    }
  }
  glfwDestroyWindow(window);
  glfwTerminate();
}

}  // namespace
}  // namespace egonav::ui
