#include "ui/gfx/offscreen_gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace egonav::ui {
namespace {

[[noreturn]] void EglFail(const char* call) {
  char code[32];
  std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(eglGetError()));
  throw Error("offscreen GL", call, std::string("failed with EGL error ") + code +
                                        " (needs Mesa's EGL with the surfaceless platform)");
}

// The surfaceless EGL display is one per process, shared by every
// OffscreenGl: eglTerminate on it would end the others' contexts too, so the
// last one to go terminates it.
int g_live_contexts = 0;

}  // namespace

OffscreenGl::OffscreenGl() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) EglFail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  EGLDisplay dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) EglFail("eglGetPlatformDisplayEXT");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) EglFail("eglInitialize");
  if (!eglBindAPI(EGL_OPENGL_API)) EglFail("eglBindAPI");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  // Surfaceless rendering needs no particular config; fall back to none.
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &num_configs) || num_configs == 0) config = nullptr;
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, context_attribs);
  if (ctx == EGL_NO_CONTEXT) EglFail("eglCreateContext(3.3 core)");
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) EglFail("eglMakeCurrent");
  display_ = dpy;
  context_ = ctx;
  ++g_live_contexts;
}

void OffscreenGl::MakeCurrent() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) EglFail("eglMakeCurrent");
}

OffscreenGl::~OffscreenGl() {
  if (!display_) return;
  if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  if (--g_live_contexts == 0) eglTerminate(display_);
}

Framebuffer::Framebuffer(int width_px, int height_px) : width_(width_px), height_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw Error("framebuffer", "", "size must be positive");
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error("framebuffer", std::to_string(width_px) + "x" + std::to_string(height_px), "incomplete");
}

Framebuffer::~Framebuffer() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteRenderbuffers(1, &color_);
}

void Framebuffer::Bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

cv::Mat Framebuffer::ReadBgr() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  return ReadPixelsBgr(width_, height_);
}

cv::Mat ReadPixelsBgr(int width_px, int height_px) {
  cv::Mat rgba(height_px, width_px, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_px, height_px, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // GL's first row is the bottom one
  return bgr;
}

}  // namespace egonav::ui
