// The UI size factor (theme.h): text, style and the panels' own pixel sizes
// grow together, so that the studio at 2x in a window twice as large is the
// 1x layout, twice as large; it changes between frames and can be kept.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <imgui.h>

#include "tests/test_support.h"
#include "tests/ui/panel_harness.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/gfx/theme.h"

namespace egonav::ui {
namespace {

struct Layout {
  float font = 0, video_x1 = 0, video_y1 = 0, timeline_y0 = 0, thumbs_x0 = 0, thumbs_h = 0;
};

Layout RenderedLayout(AppState& state, int width, int height) {
  OffscreenStudio studio(state, width, height);
  studio.Render(3);
  const UiGeometry& g = state.geometry;
  return {ImGui::GetFontSize(), g.video_x1, g.video_y1, g.timeline_y0, g.thumbs_x0, g.thumbs_y1 - g.thumbs_y0};
}

// Everything measured in pixels doubles: the panes (proportional), the text,
// the lane names' margin the plots and strip share, the thumbnail strip.
TEST(UiScale, TwiceTheScaleInTwiceTheWindowIsTheSameLayoutTwiceAsLarge) {
  egonav::testing::TempDir dir;
  AppState state;
  // A real video: the thumbnail strip needs frames.
  testing::OpenVideoSession(state, dir.path(), testing::TestVideoSpec(dir / "walk.avi", 120));
  const Layout one = RenderedLayout(state, 1280, 1000);
  state.SetUiScale(2);
  const Layout two = RenderedLayout(state, 2560, 2000);
  EXPECT_NEAR(two.font, 2 * one.font, 1);
  EXPECT_NEAR(two.video_x1, 2 * one.video_x1, 2);
  EXPECT_NEAR(two.video_y1, 2 * one.video_y1, 3);
  EXPECT_NEAR(two.timeline_y0, 2 * one.timeline_y0, 3);
  EXPECT_NEAR(two.thumbs_x0, 2 * one.thumbs_x0, 2) << "the lane names' margin had stayed 70 px";
  EXPECT_NEAR(two.thumbs_h, 2 * one.thumbs_h, 1) << "the thumbnail strip had stayed 50 px";
  EXPECT_GT(one.thumbs_h, 0);
  // The scale is the studio's, not the session's: another session keeps it.
  testing::OpenTestSessionWithoutVideo(state);
  EXPECT_EQ(state.ui_scale, 2.0f);
}

// Ctrl+= and Ctrl+- step through View > UI size, Ctrl+0 goes back to 100 %;
// the new size applies from the next frame (fonts rebuilt between frames).
TEST(UiScale, ShortcutsChangeTheSizeBetweenFrames) {
  AppState state;
  testing::OpenTestSessionWithoutVideo(state);
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(2);
  const float font_1x = ImGui::GetFontSize();
  const ImGuiStyle style_1x = ImGui::GetStyle();
  const auto ctrl = [&](int key) {
    studio.Render(2, [key](int i, InputFrame& in) {
      in.ctrl = true;
      if (i == 0) in.keys_down = {key};
    });
  };
  ctrl(GLFW_KEY_EQUAL);
  EXPECT_EQ(state.ui_scale, 1.25f);
  ctrl(GLFW_KEY_EQUAL);
  EXPECT_EQ(state.ui_scale, 1.5f);
  EXPECT_NEAR(ImGui::GetFontSize(), 1.5f * font_1x, 1);
  EXPECT_FLOAT_EQ(UiScale(), 1.5f);
  ctrl(GLFW_KEY_MINUS);
  ctrl(GLFW_KEY_MINUS);
  ctrl(GLFW_KEY_MINUS);
  EXPECT_EQ(state.ui_scale, 0.75f);
  ctrl(GLFW_KEY_MINUS);
  EXPECT_EQ(state.ui_scale, 0.75f) << "the smallest size stays";
  state.SetUiScale(0.5f);  // below the steps (--ui-scale 0.5): smaller keeps it
  ctrl(GLFW_KEY_MINUS);
  EXPECT_EQ(state.ui_scale, 0.5f);
  ctrl(GLFW_KEY_0);
  EXPECT_EQ(state.ui_scale, 1.0f);
  EXPECT_FLOAT_EQ(ImGui::GetFontSize(), font_1x);
  // Every style size is the 1x one again (the theme sets only some; the
  // others had been multiplied on top of the last scale each time).
  const ImGuiStyle& style = ImGui::GetStyle();
  EXPECT_FLOAT_EQ(style.IndentSpacing, style_1x.IndentSpacing);
  EXPECT_FLOAT_EQ(style.WindowMinSize.x, style_1x.WindowMinSize.x);
  EXPECT_FLOAT_EQ(style.GrabMinSize, style_1x.GrabMinSize);
  EXPECT_FLOAT_EQ(style.CellPadding.y, style_1x.CellPadding.y);
  EXPECT_FLOAT_EQ(style.ItemSpacing.x, style_1x.ItemSpacing.x);
  // Text is still drawn after the font atlas was rebuilt three times: the
  // menu bar has its light letters.
  const cv::Mat img = studio.Render(2);
  int light = 0;
  for (int y = 0; y < static_cast<int>(font_1x); ++y)
    for (int x = 0; x < 200; ++x)
      if (testing::Px(img, x, y)[1] > 180) ++light;
  EXPECT_GT(light, 40);
}

// Prompts and file names beyond ASCII are drawn with their own glyphs, at
// every size (ImGui's default ranges had baked Latin-1 only: the rest was '?').
TEST(UiScale, TextBeyondLatin1HasItsGlyphs) {
  if (!std::filesystem::is_regular_file("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"))
    GTEST_SKIP() << "DejaVu Sans is not installed (fonts-dejavu-core): the built-in font has Latin-1 only";
  AppState state;
  testing::OpenTestSessionWithoutVideo(state);
  for (float scale : {1.0f, 2.0f}) {
    state.SetUiScale(scale);
    OffscreenStudio studio(state, 800, 600);
    studio.Render(2);
    ImFont* font = ImGui::GetFont();
    // em dash, right double quote, ellipsis, Czech e caron, Cyrillic Zhe,
    // Greek omega, right arrow, minus sign
    for (ImWchar c : {0x2014, 0x201D, 0x2026, 0x011B, 0x0416, 0x03C9, 0x2192, 0x2212})
      EXPECT_NE(font->FindGlyphNoFallback(c), nullptr) << "U+" << std::hex << c << " at " << scale << "x";
    EXPECT_EQ(font->FindGlyphNoFallback(0x4E2D), nullptr) << "CJK is not in DejaVu Sans: not baked";
  }
}

// The size chosen in the studio is kept for the next start (beside the recent
// files), and only when the studio says so: tests and scripts leave it alone.
TEST(UiScale, TheChosenSizeIsKeptWhenTheStudioAsks) {
  egonav::testing::TempDir dir;
  const char* old = std::getenv("XDG_CONFIG_HOME");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  ::setenv("XDG_CONFIG_HOME", dir.path().c_str(), 1);
  AppState state;
  state.SetUiScale(1.75f);
  EXPECT_FALSE(SavedUiScale()) << "not asked to remember";
  state.remember_ui_scale = true;
  state.SetUiScale(1.75f);
  EXPECT_EQ(SavedUiScale(), std::optional<float>(1.75f));
  state.SetUiScale(40);
  EXPECT_EQ(state.ui_scale, kMaxUiScale) << "clamped";
  std::ofstream(dir / "egonav" / "ui_scale.txt") << "large\n";
  EXPECT_FALSE(SavedUiScale()) << "a file that holds no size is no choice";
  if (saved) ::setenv("XDG_CONFIG_HOME", saved->c_str(), 1);
  else ::unsetenv("XDG_CONFIG_HOME");
}

}  // namespace
}  // namespace egonav::ui
