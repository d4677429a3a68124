// The GLSL canvas of the video panel: frame texture plus GL_POINTS dots and
// instanced-quad lines land on the pixels their image coordinates map to.
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "tests/ui/gl_fixture.h"
#include "ui/gfx/offscreen_gl.h"
#include "ui/gfx/shader_program.h"
#include "ui/gfx/theme.h"
#include "ui/gfx/video_canvas.h"

namespace egonav::ui {
namespace {

TEST(VideoCanvas, DrawsFramePointsAndLinesAtTheirPixels) {
  testing::SharedGl();
  ASSERT_TRUE(HasGl33());
  VideoCanvas canvas;
  ASSERT_TRUE(canvas.available()) << canvas.error();
  Texture frame;
  frame.Upload(cv::Mat(90, 160, CV_8UC3, cv::Scalar(200, 40, 20)));  // BGR: blue-ish
  OverlayGeometry g;
  g.image_width_px = 320;  // overlay space: twice the canvas/2 -> canvas 640x360 is 2x
  g.image_height_px = 180;
  g.point_size_px = 7;
  // A grid of 2000 points away from the line.
  for (int i = 0; i < 2000; ++i) g.points.push_back({10.0f + (i % 50) * 6, 60.0f + (i / 50) * 3, theme::kKeypoint});
  g.lines.push_back({20, 20, 0xFF00FF00u});   // green horizontal line at y = 20
  g.lines.push_back({300, 20, 0xFF00FF00u});
  g.version = 1;
  Framebuffer fbo(640, 360);
  fbo.Bind();
  CanvasPlacement whole;
  whole.framebuffer_height_px = 360;
  whole.scissor_gl[2] = 640, whole.scissor_gl[3] = 360;
  canvas.Draw({640, 360, 1, 1.0f}, &frame, g, whole);
  cv::Mat img = fbo.ReadBgr();
  EXPECT_TRUE(testing::Near(testing::Px(img, 600, 340), 20, 40, 200, 3)) << testing::Px(img, 600, 340);  // frame
  for (int i : {0, 49, 777, 1999}) {
    const int x = static_cast<int>((10.0f + (i % 50) * 6) * 2), y = static_cast<int>((60.0f + (i / 50) * 3) * 2);
    EXPECT_TRUE(testing::Near(testing::Px(img, x, y), 255, 220, 40, 3)) << "point " << i << " " << testing::Px(img, x, y);
  }
  EXPECT_TRUE(testing::Near(testing::Px(img, 300, 40), 0, 255, 0, 3)) << testing::Px(img, 300, 40);
  EXPECT_TRUE(testing::Near(testing::Px(img, 300, 46), 20, 40, 200, 3));  // off the line
  // A new geometry version is uploaded and drawn.
  g.points.clear();
  ++g.version;
  canvas.Draw({640, 360, 1, 1.0f}, &frame, g, whole);
  img = fbo.ReadBgr();
  EXPECT_TRUE(testing::Near(testing::Px(img, 20, 120), 20, 40, 200, 3)) << "points removed";
  EXPECT_EQ(canvas.draws(), 2);
}

// Core-profile GL_LINES are one pixel wide at any UI size; the quads are as
// wide as asked, across the segment whatever its direction.
TEST(VideoCanvas, MatchLinesAreAsWideAsAsked) {
  testing::SharedGl();
  VideoCanvas canvas;
  ASSERT_TRUE(canvas.available()) << canvas.error();
  Texture frame;
  frame.Upload(cv::Mat(90, 160, CV_8UC3, cv::Scalar(0, 0, 0)));
  OverlayGeometry g;
  g.image_width_px = 160;
  g.image_height_px = 90;
  g.line_width_px = 6;
  g.lines = {{10, 20, 0xFF00FF00u}, {150, 20, 0xFF00FF00u},    // horizontal, green
             {20, 30, 0xFF0000FFu}, {80, 90, 0xFF0000FFu},     // diagonal, red
             {120, 50, 0xFF0000FFu}, {120, 50, 0xFF0000FFu}};  // a match that did not move: nothing
  g.version = 1;
  Framebuffer fbo(320, 180);
  fbo.Bind();
  CanvasPlacement whole;
  whole.framebuffer_height_px = 180;
  whole.scissor_gl[2] = 320, whole.scissor_gl[3] = 180;
  canvas.Draw({320, 180, 1, 1.0f}, &frame, g, whole);
  const cv::Mat img = fbo.ReadBgr();
  // The horizontal line is at canvas row 40: 6 rows (37..42) wide.
  int green_rows = 0;
  for (int y = 30; y < 50; ++y) green_rows += testing::Near(testing::Px(img, 160, y), 0, 255, 0, 3);
  EXPECT_EQ(green_rows, 6);
  EXPECT_TRUE(testing::Near(testing::Px(img, 160, 38), 0, 255, 0, 3));
  EXPECT_TRUE(testing::Near(testing::Px(img, 160, 41), 0, 255, 0, 3));
  // The diagonal from (40, 60) to (160, 180) on the canvas crosses row 100 at
  // x = 80: 6 px across is 8.5 px along a row.
  int red_columns = 0;
  for (int x = 60; x < 100; ++x) red_columns += testing::Near(testing::Px(img, x, 100), 255, 0, 0, 3);
  EXPECT_GE(red_columns, 8);
  EXPECT_LE(red_columns, 9);
  EXPECT_TRUE(testing::Near(testing::Px(img, 240, 100), 0, 0, 0, 3)) << "the match that did not move";
}

TEST(VideoCanvas, DrawsStraightIntoTheBoundFramebufferWithinItsScissorOnly) {
  testing::SharedGl();
  VideoCanvas canvas;
  ASSERT_TRUE(canvas.available()) << canvas.error();
  Texture frame;
  frame.Upload(cv::Mat(90, 160, CV_8UC3, cv::Scalar(200, 40, 20)));
  OverlayGeometry g;
  g.image_width_px = 160;
  g.image_height_px = 90;
  g.point_size_px = 15;
  g.points.push_back({0, 0, theme::kKeypoint});  // at the picture's corner: half of the dot lies outside
  g.version = 1;
  Framebuffer fbo(300, 200);
  fbo.Bind();
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  // A 160x90 picture with its top-left at (40, 30); only its left half may be drawn.
  CanvasPlacement at;
  at.x_px = 40;
  at.y_px = 30;
  at.framebuffer_height_px = 200;
  at.scissor_gl[0] = 40, at.scissor_gl[1] = 200 - 120, at.scissor_gl[2] = 80, at.scissor_gl[3] = 90;
  canvas.Draw({160, 90, 1, 1.0f}, &frame, g, at);
  const cv::Mat img = fbo.ReadBgr();
  EXPECT_TRUE(testing::Near(testing::Px(img, 100, 100), 20, 40, 200, 3)) << "the frame, inside";
  EXPECT_TRUE(testing::Near(testing::Px(img, 160, 100), 0, 0, 0, 0)) << "right half: outside the scissor";
  EXPECT_TRUE(testing::Near(testing::Px(img, 43, 33), 255, 220, 40, 3)) << "the dot, inside";
  EXPECT_TRUE(testing::Near(testing::Px(img, 36, 26), 0, 0, 0, 0)) << "the dot, past the picture's corner";
  EXPECT_TRUE(testing::Near(testing::Px(img, 100, 125), 0, 0, 0, 0)) << "below the picture";
}

TEST(VideoCanvas, ShaderSourcesComeFromTheShadersFolder) {
  const std::string src = ShaderSource("overlay_point.frag");
  EXPECT_NE(src.find("gl_PointCoord"), std::string::npos);
  EXPECT_THROW(ShaderSource("missing.frag"), Error);
}

}  // namespace
}  // namespace egonav::ui
