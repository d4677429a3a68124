#include "ui/gfx/imgui_host.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include "core/util/error.h"
#include "ui/gfx/gl.h"
#include "ui/gfx/incremental_renderer.h"
#include "ui/gfx/texture_registry.h"
#include "ui/gfx/theme.h"

namespace egonav::ui {

void InstallGlfwKeyMap() {
  ImGuiIO& io = ImGui::GetIO();
  io.KeyMap[ImGuiKey_Tab] = GLFW_KEY_TAB;
  io.KeyMap[ImGuiKey_LeftArrow] = GLFW_KEY_LEFT;
  io.KeyMap[ImGuiKey_RightArrow] = GLFW_KEY_RIGHT;
  io.KeyMap[ImGuiKey_UpArrow] = GLFW_KEY_UP;
  io.KeyMap[ImGuiKey_DownArrow] = GLFW_KEY_DOWN;
  io.KeyMap[ImGuiKey_PageUp] = GLFW_KEY_PAGE_UP;
  io.KeyMap[ImGuiKey_PageDown] = GLFW_KEY_PAGE_DOWN;
  io.KeyMap[ImGuiKey_Home] = GLFW_KEY_HOME;
  io.KeyMap[ImGuiKey_End] = GLFW_KEY_END;
  io.KeyMap[ImGuiKey_Insert] = GLFW_KEY_INSERT;
  io.KeyMap[ImGuiKey_Delete] = GLFW_KEY_DELETE;
  io.KeyMap[ImGuiKey_Backspace] = GLFW_KEY_BACKSPACE;
  io.KeyMap[ImGuiKey_Space] = GLFW_KEY_SPACE;
  io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
  io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
  io.KeyMap[ImGuiKey_KeyPadEnter] = GLFW_KEY_KP_ENTER;
  io.KeyMap[ImGuiKey_A] = GLFW_KEY_A;
  io.KeyMap[ImGuiKey_C] = GLFW_KEY_C;
  io.KeyMap[ImGuiKey_V] = GLFW_KEY_V;
  io.KeyMap[ImGuiKey_X] = GLFW_KEY_X;
  io.KeyMap[ImGuiKey_Y] = GLFW_KEY_Y;
  io.KeyMap[ImGuiKey_Z] = GLFW_KEY_Z;
}

ImGuiHost::ImGuiHost(bool manual_input, float ui_scale) {
  IMGUI_CHECKVERSION();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layout is computed, not persisted
  if (manual_input) {
    io.BackendPlatformName = "egonav_manual";
    InstallGlfwKeyMap();
  }
  ApplyStudioLook(ui_scale);
  scale_ = wanted_scale_ = UiScale();
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    throw Error("imgui", "ImGui_ImplOpenGL3_Init", "could not initialise the OpenGL3 backend");
  renderer_ = std::make_unique<IncrementalRenderer>();
}

ImGuiHost::~ImGuiHost() {
  ImGui::SetCurrentContext(context_);
  renderer_.reset();
  if (noted_font_) ForgetTexture(noted_font_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(context_);
}

void ImGuiHost::BeginFrame(const InputFrame& in) {
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(in.display_w, in.display_h);
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = in.dt_s > 0 ? in.dt_s : 1e-3f;
  io.MousePos = ImVec2(in.mouse_x, in.mouse_y);
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = in.mouse_down[b];
  io.MouseWheel = in.wheel;
  for (bool& down : io.KeysDown) down = false;
  for (int key : in.keys_down)
    if (key >= 0 && key < static_cast<int>(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[key] = true;
  io.KeyCtrl = in.ctrl;
  io.KeyShift = in.shift;
  io.KeyAlt = in.alt;
  if (!in.text.empty()) io.AddInputCharactersUTF8(in.text.c_str());
  NewFrame();
}

void ImGuiHost::BeginFrameExternal() {
  ImGui::SetCurrentContext(context_);
  NewFrame();
}

void ImGuiHost::NewFrame() {
  if (wanted_scale_ != scale_ || UiScale() != scale_) {  // another host's scale may be the global one
    const bool on_gpu = ImGui::GetIO().Fonts->TexID != nullptr;  // else the backend makes it below
    if (on_gpu) {
      if (noted_font_) ForgetTexture(noted_font_);
      noted_font_ = 0;
      ImGui_ImplOpenGL3_DestroyFontsTexture();
    }
    ApplyStudioLook(wanted_scale_);
    scale_ = wanted_scale_ = UiScale();
    if (on_gpu) ImGui_ImplOpenGL3_CreateFontsTexture();
  }
  ImGui_ImplOpenGL3_NewFrame();  // creates the font atlas texture on the first frame
  const auto font = reinterpret_cast<uintptr_t>(ImGui::GetIO().Fonts->TexID);
  if (font != noted_font_) {  // its own notes, whatever a texture of that name had before
    NoteTextureContentChanged(font, /*opaque=*/false);
    noted_font_ = font;
  }
  ImGui::NewFrame();
}

void ImGuiHost::EndFrame() { EndFrame(KeptFrame::kOwnBuffer); }

void ImGuiHost::EndFrame(KeptFrame kept) {
  ImGui::Render();
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  renderer_->Render(*ImGui::GetDrawData(), static_cast<GLuint>(target), {0.08f, 0.08f, 0.09f, 1.0f}, kept);
}

}  // namespace egonav::ui
