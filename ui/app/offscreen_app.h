// The full studio UI rendered with no display (EGL surfaceless + FBO): for
// `--screenshot`, `--script`, tests and the benchmark.
//
//   AppState state; state.wait_for_frames = true; state.OpenSession("s.json");
//   OffscreenStudio studio(state, 1600, 1000);
//   studio.Screenshot("ui.png");
#pragma once

#include <filesystem>
#include <functional>
#include <memory>

#include <opencv2/core.hpp>

#include "ui/app/studio_app.h"
#include "ui/gfx/imgui_host.h"
#include "ui/gfx/incremental_renderer.h"
#include "ui/gfx/offscreen_gl.h"

namespace egonav::ui {

class OffscreenStudio {
 public:
  OffscreenStudio(AppState& state, int width_px, int height_px);
  // Renders `frames` frames (layout settles after 2), returns the last as BGR.
  // `input` may set the mouse and keys per frame.
  cv::Mat Render(int frames = 3, const std::function<void(int, InputFrame&)>& input = {},
                 const std::string& panel_alone = "");
  // One full-UI frame advancing playback by `dt_s`, finished on the GPU
  // (glFinish) but not read back: what a window would show (benchmark).
  void Step(double dt_s);
  // Where the last Step's time went: building the UI (CPU, incl. our GL
  // canvas and texture uploads) and ImGui's draw + glFinish.
  double last_build_ms() const { return last_build_ms_; }
  double last_render_ms() const { return last_render_ms_; }
  // How much of the last frame was redrawn (the rest was kept from the frame before).
  const RenderStats& last_render_stats() const { return host_->renderer().last(); }
  void Screenshot(const std::filesystem::path& png, int frames = 3);
  StudioApp& app() { return *app_; }

 private:
  std::unique_ptr<OffscreenGl> gl_;
  std::unique_ptr<Framebuffer> fbo_;
  std::unique_ptr<ImGuiHost> host_;
  AppState* state_ = nullptr;  // for its view.ui_scale, each frame
  std::unique_ptr<StudioApp> app_;
  int width_, height_;
  double last_build_ms_ = 0, last_render_ms_ = 0;
};

}  // namespace egonav::ui
