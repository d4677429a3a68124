// A GL context with no display: EGL on Mesa's surfaceless platform, an
// OpenGL 3.3 core context, and a framebuffer object to render into. Used by
// tests, `egonav-gui --screenshot` and `--script` when no window is wanted.
//
//   egonav::ui::OffscreenGl gl;            // throws Error when EGL is unusable
//   egonav::ui::Framebuffer fbo(1280, 800);
//   fbo.Bind(); ... draw ...; cv::Mat bgr = fbo.ReadBgr();
#pragma once

#include <opencv2/core.hpp>

#include "ui/gfx/gl.h"

namespace egonav::ui {

class OffscreenGl {
 public:
  OffscreenGl();  // creates and makes current; throws Error naming the failing EGL call
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;
  // Makes this context current again (after another one was).
  void MakeCurrent();

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

// RGBA8 colour renderbuffer + FBO of a fixed size, in pixels.
class Framebuffer {
 public:
  Framebuffer(int width_px, int height_px);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void Bind() const;  // binds as draw + read target and sets the viewport
  int width() const { return width_; }
  int height() const { return height_; }
  // The current contents as 8-bit BGR, top row first (ready for cv::imwrite).
  cv::Mat ReadBgr() const;

 private:
  int width_, height_;
  GLuint fbo_ = 0, color_ = 0;
};

// Reads the currently bound read framebuffer (window or FBO) as BGR, top row first.
cv::Mat ReadPixelsBgr(int width_px, int height_px);

}  // namespace egonav::ui
