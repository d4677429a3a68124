// The incremental renderer against drawing every frame whole, on the full
// studio with a real decoded video and every overlay on: each frame's pixels
// must be identical while it plays, the mouse hovers, a menu opens and
// closes, a parameter changes and the playhead jumps; and playing must redraw
// only a small part of the window (else the renderer saves nothing).
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <GLFW/glfw3.h>

#include "tests/test_support.h"
#include "tests/ui/gl_fixture.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/app/app_state.h"
#include "ui/app/studio_app.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/incremental_renderer.h"

namespace egonav::ui {
namespace {

constexpr int kWidth = 1200, kHeight = 760;
constexpr std::array<float, 4> kClear = {0.08f, 0.08f, 0.09f, 1.0f};

// Each ImGui frame of the studio drawn twice from the same draw data: by an
// IncrementalRenderer into one framebuffer and whole into another.
struct TwoWayStudio {
  egonav::testing::TempDir dir;
  AppState state;
  Framebuffer incremental{kWidth, kHeight}, whole{kWidth, kHeight};
  ImGuiHost host;
  IncrementalRenderer renderer;
  std::unique_ptr<StudioApp> app;

  TwoWayStudio() {
    testing::SyntheticSpec spec;
    spec.frames = 160;
    spec.turn_begin = 40, spec.turn_end = 80, spec.stop_begin = 130;
    testing::OpenVideoSession(state, dir.path(), spec);
    auto& v = state.view;
    v.show_keypoints = v.show_matches = v.show_outliers = v.show_horizon = v.show_vo_status = true;
    v.show_raw = v.show_clipped = v.show_median = v.show_filtered = true;
    app = std::make_unique<StudioApp>(state);
  }

  // One frame; returns how many pixels differ between the two ways.
  int Frame(double dt_s, InputFrame in = {}) {
    in.display_w = kWidth;
    in.display_h = kHeight;
    in.dt_s = static_cast<float>(dt_s > 0 ? dt_s : 1.0 / 60);
    incremental.Bind();
    host.BeginFrame(in);
    app->Frame(dt_s);
    ImGui::Render();
    GLint target = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    renderer.Render(*ImGui::GetDrawData(), static_cast<GLuint>(target), kClear);
    whole.Bind();
    glClearColor(kClear[0], kClear[1], kClear[2], kClear[3]);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    const cv::Mat a = incremental.ReadBgr(), b = whole.ReadBgr();
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    return cv::countNonZero(diff.reshape(1));
  }
  double RedrawnFraction() const {
    return static_cast<double>(renderer.last().pixels_redrawn) / renderer.last().pixels_total;
  }
};

InputFrame MouseAt(float x, float y, bool down = false) {
  InputFrame in;
  in.mouse_x = x;
  in.mouse_y = y;
  in.mouse_down[0] = down;
  return in;
}

TEST(IncrementalRenderer, EveryFrameEqualsTheWholeFrameDrawnAfresh) {
  testing::SharedGl();
  TwoWayStudio s;
  int frame = 0;
  auto expect_same = [&](int differing) {
    EXPECT_EQ(differing, 0) << "frame " << frame;
    ++frame;
  };
  for (int i = 0; i < 3; ++i) expect_same(s.Frame(0));

  s.state.view.playing = true;
  double redrawn = 0;
  const int played = 40;
  for (int i = 0; i < played; ++i) {
    expect_same(s.Frame(1.0 / 60));
    redrawn += s.RedrawnFraction();
  }
  s.state.view.playing = false;
  EXPECT_GT(s.state.view.frame, 30);
  EXPECT_LT(redrawn / played, 0.35) << "playing redrew " << 100 * redrawn / played << " % of the window a frame";

  // Hover across the whole window: buttons, plots and lanes light up and go out.
  for (int y = 15; y < kHeight; y += 90)
    for (int x = 20; x < kWidth; x += 230) expect_same(s.Frame(0, MouseAt(float(x), float(y))));
  // The File menu opens over the panels, then closes.
  expect_same(s.Frame(0, MouseAt(18, 10)));
  expect_same(s.Frame(0, MouseAt(18, 10, true)));
  expect_same(s.Frame(0, MouseAt(18, 10)));
  expect_same(s.Frame(0, MouseAt(40, 60)));
  InputFrame escape = MouseAt(600, 400);
  escape.keys_down = {GLFW_KEY_ESCAPE};
  expect_same(s.Frame(0, escape));
  expect_same(s.Frame(0, MouseAt(600, 400)));
  // A parameter changes every label; the playhead jumps.
  motion::MotionOptions o = s.state.doc->session.motion;
  o.turn_threshold *= 0.5;
  s.state.Do(std::make_unique<SetMotionOptionsCommand>(o, "turn threshold"));
  expect_same(s.Frame(0));
  s.state.SetFrame(120);
  for (int i = 0; i < 3; ++i) expect_same(s.Frame(0));
}

TEST(IncrementalRenderer, AStillFrameRedrawsNothing) {
  testing::SharedGl();
  TwoWayStudio s;
  for (int i = 0; i < 4; ++i) s.Frame(0);
  EXPECT_EQ(s.Frame(0), 0);
  EXPECT_EQ(s.renderer.last().pixels_redrawn, 0);
  EXPECT_EQ(s.renderer.last().pixels_total, int64_t{kWidth} * kHeight);
}

}  // namespace
}  // namespace egonav::ui
