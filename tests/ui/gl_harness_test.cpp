// The offscreen harness: EGL surfaceless context, FBO, ImGui frames fed by hand.
#include <imgui.h>

#include "tests/ui/gl_fixture.h"
#include "ui/gfx/gl.h"
#include "ui/gfx/texture.h"

namespace egonav::ui {
namespace {

using testing::Near;
using testing::Px;
using testing::RenderFrames;

TEST(GlHarness, ContextIsOpenGl33Core) {
  testing::SharedGl();
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 33);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
}

TEST(GlHarness, DrawListRectLandsAtItsPixelsTopRowFirst) {
  cv::Mat img = RenderFrames(320, 200, [] {
    ImGui::GetForegroundDrawList()->AddRectFilled(ImVec2(10, 20), ImVec2(60, 40), IM_COL32(255, 0, 0, 255));
  });
  ASSERT_EQ(img.cols, 320);
  ASSERT_EQ(img.rows, 200);
  EXPECT_TRUE(Near(Px(img, 30, 30), 255, 0, 0));
  EXPECT_FALSE(Near(Px(img, 30, 45), 255, 0, 0));   // below the rect
  EXPECT_FALSE(Near(Px(img, 30, 170), 255, 0, 0));  // not flipped to the bottom
}

TEST(GlHarness, ManualMouseInputClicksAButton) {
  int clicks = 0;
  ImVec2 button_min;
  auto draw = [&] {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(200, 100));
    ImGui::Begin("w", nullptr, ImGuiWindowFlags_NoDecoration);
    button_min = ImGui::GetCursorScreenPos();
    if (ImGui::Button("press", ImVec2(80, 30))) ++clicks;
    ImGui::End();
  };
  // Frame 0 lays out; 1 moves the mouse in; 2 presses; 3 releases (click).
  RenderFrames(200, 100, draw, 5, [&](int i, InputFrame& in) {
    if (i >= 1) {
      in.mouse_x = button_min.x + 20;
      in.mouse_y = button_min.y + 10;
    }
    in.mouse_down[0] = (i == 2);
  });
  EXPECT_EQ(clicks, 1);
}

TEST(GlHarness, TextureUploadShowsImageColours) {
  testing::SharedGl();
  cv::Mat frame(64, 64, CV_8UC3, cv::Scalar(255, 0, 0));  // BGR blue
  frame(cv::Rect(32, 0, 32, 64)).setTo(cv::Scalar(0, 255, 0));
  Texture tex;
  cv::Mat img = RenderFrames(128, 64, [&] {
    if (tex.empty()) tex.Upload(frame);
    ImGui::GetBackgroundDrawList()->AddImage(tex.imgui_id(), ImVec2(0, 0), ImVec2(128, 64));
  });
  EXPECT_TRUE(Near(Px(img, 20, 32), 0, 0, 255));
  EXPECT_TRUE(Near(Px(img, 100, 32), 0, 255, 0));
}

}  // namespace
}  // namespace egonav::ui
