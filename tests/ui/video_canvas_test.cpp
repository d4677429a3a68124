// The GLSL canvas of the video panel: frame texture plus GL_POINTS / GL_LINES
// overlays land on the pixels their image coordinates map to.
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "tests/ui/gl_fixture.h"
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
  canvas.Render({640, 360, 1, 1.0f}, &frame, g);
  cv::Mat img = canvas.ReadBgr();
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 360);
  EXPECT_TRUE(testing::Near(testing::Px(img, 600, 340), 20, 40, 200, 3)) << testing::Px(img, 600, 340);  // frame
  for (int i : {0, 49, 777, 1999}) {
    const int x = static_cast<int>((10.0f + (i % 50) * 6) * 2), y = static_cast<int>((60.0f + (i / 50) * 3) * 2);
    EXPECT_TRUE(testing::Near(testing::Px(img, x, y), 255, 220, 40, 3)) << "point " << i << " " << testing::Px(img, x, y);
  }
  EXPECT_TRUE(testing::Near(testing::Px(img, 300, 40), 0, 255, 0, 3)) << testing::Px(img, 300, 40);
  EXPECT_TRUE(testing::Near(testing::Px(img, 300, 46), 20, 40, 200, 3));  // off the line
  // Unchanged input is not redrawn; a new geometry version is.
  const int64_t draws = canvas.draws();
  canvas.Render({640, 360, 1, 1.0f}, &frame, g);
  EXPECT_EQ(canvas.draws(), draws);
  g.points.clear();
  ++g.version;
  canvas.Render({640, 360, 1, 1.0f}, &frame, g);
  EXPECT_EQ(canvas.draws(), draws + 1);
  img = canvas.ReadBgr();
  EXPECT_TRUE(testing::Near(testing::Px(img, 20, 120), 20, 40, 200, 3)) << "points removed";
}

TEST(VideoCanvas, ShaderSourcesComeFromTheShadersFolder) {
  const std::string src = ShaderSource("overlay_point.frag");
  EXPECT_NE(src.find("gl_PointCoord"), std::string::npos);
  EXPECT_THROW(ShaderSource("missing.frag"), Error);
}

}  // namespace
}  // namespace egonav::ui
