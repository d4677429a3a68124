// Runs Dear ImGui frames on the current GL context with the OpenGL3 backend.
// Input comes either from GLFW (the window path installs the GLFW backend
// itself) or from an InputFrame filled by hand: tests, scripts and screenshots
// drive the UI with no platform backend at all.
//
//   ImGuiHost host;                         // after a GL context is current
//   InputFrame in{.display_w = 1280, .display_h = 800};
//   host.BeginFrame(in); DrawUi(); host.EndFrame();   // renders into the bound framebuffer
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct ImGuiContext;

namespace egonav::ui {

class IncrementalRenderer;
enum class KeptFrame;

// Hand-fed input for one frame. Key codes are GLFW key codes (GLFW_KEY_*), the
// same numbering the GLFW backend uses, so shortcuts behave alike on both paths.
struct InputFrame {
  float display_w = 1280, display_h = 800;  // pixels
  float dt_s = 1.0f / 60.0f;
  float mouse_x = -1e6f, mouse_y = -1e6f;   // pixels from the top-left; far away = no mouse
  std::array<bool, 3> mouse_down{};         // left, right, middle
  float wheel = 0;                          // vertical scroll, notches
  std::vector<int> keys_down;               // GLFW key codes held this frame
  bool ctrl = false, shift = false, alt = false;
  std::string text;                         // UTF-8 characters typed this frame
};

class ImGuiHost {
 public:
  // `manual_input`: true when frames are fed with InputFrame (no GLFW backend).
  // `ui_scale`: the UI's size factor (theme.h).
  explicit ImGuiHost(bool manual_input = true, float ui_scale = 1.0f);
  ~ImGuiHost();
  ImGuiHost(const ImGuiHost&) = delete;
  ImGuiHost& operator=(const ImGuiHost&) = delete;

  void BeginFrame(const InputFrame& input);  // manual path
  void BeginFrameExternal();                 // platform backend already called its NewFrame
  // Renders into the bound framebuffer: the pixels that changed since the
  // last frame are redrawn into a kept copy of the frame, which is then
  // copied whole into the framebuffer (incremental_renderer.h).
  void EndFrame();
  // The same with the kept frame where `kept` says (incremental_renderer.h).
  void EndFrame(KeptFrame kept);
  IncrementalRenderer& renderer() const { return *renderer_; }
  // The UI's size factor from the next frame on (fonts and style rebuilt
  // then, between frames); clamped as ApplyStudioLook does.
  void SetUiScale(float scale) { wanted_scale_ = scale; }
  float ui_scale() const { return scale_; }

 private:
  void NewFrame();
  ImGuiContext* context_ = nullptr;
  std::unique_ptr<IncrementalRenderer> renderer_;
  uintptr_t noted_font_ = 0;  // the font atlas texture as noted in texture_registry.h
  float scale_ = 1.0f, wanted_scale_ = 1.0f;
};

// Sets the GLFW-numbered key map into io.KeyMap (ImGui 1.86 legacy key API).
void InstallGlfwKeyMap();

}  // namespace egonav::ui
