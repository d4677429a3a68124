#include "ui/gfx/window_presenter.h"

#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include "ui/gfx/gl.h"  // before GLX's GL/gl.h, so the 3.x prototypes are declared

#include <GLFW/glfw3.h>
#include <GL/glx.h>

#include "ui/gfx/imgui_host.h"
#include "ui/gfx/incremental_renderer.h"

namespace egonav::ui {

namespace {

// Mesa's software rasterisers: the GLX whose back buffer stays as drawn and
// where copying part of it is cheaper than swapping. (GPU drivers offer the
// same extension, but there swapping is cheap and keeps vsync.)
bool SoftwareRenderer() {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  if (!renderer) return false;
  for (const char* name : {"llvmpipe", "softpipe", "swrast"})
    if (std::strstr(renderer, name)) return true;
  return false;
}

}  // namespace

GLFWwindow* CreateGl33Window(int width_px, int height_px, const char* title) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* window = glfwCreateWindow(width_px, height_px, title, nullptr, nullptr);
  if (window) glfwMakeContextCurrent(window);
  return window;
}

WindowPresenter::WindowPresenter(GLFWwindow* window) : window_(window) {
  const char* present = std::getenv("EGONAV_PRESENT");
  if (present && std::strcmp(present, "swap") == 0) return;
  if (glfwGetCurrentContext() != window || !SoftwareRenderer() || !glfwExtensionSupported("GLX_MESA_copy_sub_buffer"))
    return;
  display_ = glXGetCurrentDisplay();
  drawable_ = glXGetCurrentDrawable();
  copy_sub_buffer_ = reinterpret_cast<CopySubBufferFn>(glfwGetProcAddress("glXCopySubBufferMESA"));
  if (!display_ || !drawable_) copy_sub_buffer_ = nullptr;
}

void WindowPresenter::Present(ImGuiHost& host) {
  if (!partial()) {
    host.EndFrame(KeptFrame::kOwnBuffer);
    glfwSwapBuffers(window_);
    return;
  }
  // Mesa's software GLX learns a new window size only when it swaps, and then
  // gives the window a new, blank back buffer. So after a resize the frames
  // are drawn whole and swapped, and the last of them, drawn whole into the
  // buffer at its new size, is copied, not swapped: later frames build on it.
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  if (w != width_ || h != height_) {
    width_ = w;
    height_ = h;
    settle_frames_ = kSettleFrames;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (settle_frames_ > 0) {
    host.renderer().Invalidate();
    host.EndFrame(KeptFrame::kInTarget);
    if (--settle_frames_ > 0) {
      glfwSwapBuffers(window_);
      return;
    }
    show_all_ = true;
  } else {
    host.EndFrame(KeptFrame::kInTarget);
  }
  const RenderStats& drawn = host.renderer().last();
  if (w != drawn.width_px || h != drawn.height_px) {  // ImGui was given another size: settle again
    settle_frames_ = kSettleFrames;
    return;
  }
  if (show_all_) {
    copy_sub_buffer_(display_, drawable_, 0, 0, w, h);
    show_all_ = false;
    return;
  }
  for (const PixelRect& r : host.renderer().last_rects())  // GLX counts rows from the bottom
    copy_sub_buffer_(display_, drawable_, r.x0, h - r.y1, r.x1 - r.x0, r.y1 - r.y0);
}

}  // namespace egonav::ui
