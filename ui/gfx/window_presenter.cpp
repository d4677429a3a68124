#include "ui/gfx/window_presenter.h"

#include <cstdlib>
#include <cstring>

#include "ui/gfx/gl.h"  // before GLX's GL/gl.h, so the 3.x prototypes are declared

#include <GLFW/glfw3.h>
#include <GL/glx.h>

#include "ui/gfx/imgui_host.h"
#include "ui/gfx/incremental_renderer.h"

namespace egonav::ui {

WindowPresenter::WindowPresenter(GLFWwindow* window) : window_(window) {
  const char* present = std::getenv("EGONAV_PRESENT");
  if (present && std::strcmp(present, "swap") == 0) return;
  if (glfwGetCurrentContext() != window || !glfwExtensionSupported("GLX_MESA_copy_sub_buffer")) return;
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
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  host.EndFrame(KeptFrame::kInTarget);
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  if (show_all_) {
    copy_sub_buffer_(display_, drawable_, 0, 0, w, h);
    show_all_ = false;
    return;
  }
  for (const PixelRect& r : host.renderer().last_rects())  // GLX counts rows from the bottom
    copy_sub_buffer_(display_, drawable_, r.x0, h - r.y1, r.x1 - r.x0, r.y1 - r.y0);
}

}  // namespace egonav::ui
