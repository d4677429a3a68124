#include "ui/app/offscreen_app.h"

#include <chrono>

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"
#include "ui/app/app_state.h"

namespace egonav::ui {

OffscreenStudio::OffscreenStudio(AppState& state, int width_px, int height_px)
    : width_(width_px), height_(height_px) {
  gl_ = std::make_unique<OffscreenGl>();
  fbo_ = std::make_unique<Framebuffer>(width_px, height_px);
  host_ = std::make_unique<ImGuiHost>(true, state.ui_scale);
  app_ = std::make_unique<StudioApp>(state);
  state_ = &state;
}

cv::Mat OffscreenStudio::Render(int frames, const std::function<void(int, InputFrame&)>& input,
                                const std::string& panel_alone) {
  for (int i = 0; i < frames; ++i) {
    InputFrame in;
    in.display_w = static_cast<float>(width_);
    in.display_h = static_cast<float>(height_);
    if (input) input(i, in);
    fbo_->Bind();
    host_->SetUiScale(state_->ui_scale);
    host_->BeginFrame(in);
    if (panel_alone.empty()) app_->Frame(0.0);
    else app_->FramePanelAlone(panel_alone);
    host_->EndFrame();
  }
  return fbo_->ReadBgr();
}

void OffscreenStudio::Step(double dt_s) {
  InputFrame in;
  in.display_w = static_cast<float>(width_);
  in.display_h = static_cast<float>(height_);
  in.dt_s = static_cast<float>(dt_s);
  const auto t0 = std::chrono::steady_clock::now();
  fbo_->Bind();
  host_->SetUiScale(state_->ui_scale);
  host_->BeginFrame(in);
  app_->Frame(dt_s);
  const auto t1 = std::chrono::steady_clock::now();
  host_->EndFrame();
  glFinish();
  const auto t2 = std::chrono::steady_clock::now();
  last_build_ms_ = std::chrono::duration<double, std::milli>(t1 - t0).count();
  last_render_ms_ = std::chrono::duration<double, std::milli>(t2 - t1).count();
}

void OffscreenStudio::Screenshot(const std::filesystem::path& png, int frames) {
  cv::Mat img = Render(frames);
  if (!cv::imwrite(png.string(), img)) throw Error("screenshot", png.string(), "could not write the PNG");
}

}  // namespace egonav::ui
