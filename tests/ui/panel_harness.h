// Renders one panel alone (or the full studio) offscreen and clicks at pixels.
#pragma once

#include <functional>

#include <imgui.h>

#include "tests/ui/gl_fixture.h"
#include "ui/app/app_state.h"
#include "ui/app/offscreen_app.h"
#include "ui/gfx/palette.h"

namespace egonav::ui::testing {

// Frames that move the mouse to (x, y), press the left button and release it.
inline std::function<void(int, InputFrame&)> ClickAt(float x, float y) {
  return [x, y](int i, InputFrame& in) {
    in.mouse_x = x;
    in.mouse_y = y;
    in.mouse_down[0] = i == 1 || i == 2;
  };
}

// Frames that move the mouse to (x, y) and click twice, 2 frames (33 ms) apart:
// a double click.
inline std::function<void(int, InputFrame&)> DoubleClickAt(float x, float y) {
  return [x, y](int i, InputFrame& in) {
    in.mouse_x = x;
    in.mouse_y = y;
    in.mouse_down[0] = i == 1 || i == 3;
  };
}

inline bool HasColour(const cv::Mat& img, int x, int y, uint32_t colour, int tol = 8) {
  uint8_t r, g, b;
  ColorToRgb(colour, r, g, b);
  return Near(Px(img, x, y), r, g, b, tol);
}

// True when some pixel within `radius` of (x, y) has the colour.
inline bool ColourNear(const cv::Mat& img, float x, float y, uint32_t colour, int radius = 2, int tol = 8) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = static_cast<int>(x) + dx, py = static_cast<int>(y) + dy;
      if (px >= 0 && py >= 0 && px < img.cols && py < img.rows && HasColour(img, px, py, colour, tol)) return true;
    }
  return false;
}

}  // namespace egonav::ui::testing
