// Shows the studio's frames in a GLFW window.
//
// With Mesa's software rasteriser (llvmpipe: Xvfb, machines without a GPU
// driver), whose GLX can copy a rectangle of the back buffer to the screen
// (GLX_MESA_copy_sub_buffer), the back buffer is not swapped, so it keeps
// its pixels: it is the kept frame, drawn into directly, and only the
// rectangles redrawn are copied to the screen. (Only after a resize are a
// couple of whole frames swapped: Mesa learns the new size on a swap.) (Copying the renderer's own
// RGBA buffer into the window's BGRA back buffer cost 7 ms a frame at
// 1600x1000 with llvmpipe: a format conversion, not a copy.) Elsewhere the
// frame is kept off-screen, copied in whole and swapped, as usual.
// $EGONAV_PRESENT=swap forces the usual way (A/B comparisons).
//
//   WindowPresenter presenter(window);   // after making the window's context current
//   host.BeginFrameExternal(); app.Frame(dt); presenter.Present(host);
#pragma once

#include <cstdint>

struct GLFWwindow;

namespace egonav::ui {

class ImGuiHost;

// A GLFW window (glfwInit done) with an OpenGL 3.3 core context, what the
// studio's shaders need, current on return; null when GLFW cannot make one.
GLFWwindow* CreateGl33Window(int width_px, int height_px, const char* title);

class WindowPresenter {
 public:
  explicit WindowPresenter(GLFWwindow* window);
  // Ends the ImGui frame (renders it) and shows it.
  void Present(ImGuiHost& host);
  // The screen lost the window's pixels (an Expose): show all of them next time.
  void Expose() { show_all_ = true; }
  // True when frames are shown by copying rectangles, without swapping.
  bool partial() const { return copy_sub_buffer_ != nullptr; }

 private:
  using CopySubBufferFn = void (*)(void* display, unsigned long drawable, int x, int y, int w, int h);
  GLFWwindow* window_;
  void* display_ = nullptr;
  unsigned long drawable_ = 0;
  CopySubBufferFn copy_sub_buffer_ = nullptr;
  bool show_all_ = true;
  static constexpr int kSettleFrames = 3;  // frames drawn whole after a resize (the first ones swapped)
  int width_ = 0, height_ = 0, settle_frames_ = 0;
};

}  // namespace egonav::ui
