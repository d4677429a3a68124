// One EGL surfaceless context per test process (creating it costs ~50 ms), and
// helpers to run ImGui frames into an FBO and read pixels back.
#pragma once

#include <functional>
#include <memory>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "ui/gfx/imgui_host.h"
#include "ui/gfx/offscreen_gl.h"

namespace egonav::ui::testing {

// Current on return: a test's OffscreenStudio makes (and on destruction
// unmakes) a context of its own.
inline OffscreenGl& SharedGl() {
  static OffscreenGl gl;
  gl.MakeCurrent();
  return gl;
}

// Runs `frames` ImGui frames of `draw` at w x h and returns the last one as BGR.
// `input` is applied to every frame (mouse, keys).
inline cv::Mat RenderFrames(int w, int h, const std::function<void()>& draw, int frames = 2,
                            const std::function<void(int, InputFrame&)>& input = {}) {
  SharedGl();
  Framebuffer fbo(w, h);
  ImGuiHost host;
  for (int i = 0; i < frames; ++i) {
    InputFrame in;
    in.display_w = static_cast<float>(w);
    in.display_h = static_cast<float>(h);
    if (input) input(i, in);
    fbo.Bind();
    host.BeginFrame(in);
    draw();
    host.EndFrame();
  }
  return fbo.ReadBgr();
}

inline cv::Vec3b Px(const cv::Mat& bgr, int x, int y) { return bgr.at<cv::Vec3b>(y, x); }

// True when the pixel is within `tol` of (r, g, b) on every channel.
inline bool Near(const cv::Vec3b& px, int r, int g, int b, int tol = 12) {
  return std::abs(px[2] - r) <= tol && std::abs(px[1] - g) <= tol && std::abs(px[0] - b) <= tol;
}

}  // namespace egonav::ui::testing
