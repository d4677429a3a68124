#include "ui/gfx/theme.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <imgui.h>

namespace egonav::ui {
namespace {
float g_ui_scale = 1.0f;  // the UI thread's; one ImGui context is drawn at a time

void ApplyStudioTheme() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0;
  s.ChildRounding = 2;
  s.FrameRounding = 3;
  s.GrabRounding = 3;
  s.TabRounding = 3;
  s.PopupRounding = 4;
  s.ScrollbarRounding = 3;
  s.WindowBorderSize = 1;
  s.FrameBorderSize = 0;
  s.WindowPadding = ImVec2(8, 6);
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(7, 5);
  s.ItemInnerSpacing = ImVec2(5, 4);
  s.ScrollbarSize = 12;
  s.WindowTitleAlign = ImVec2(0, 0.5f);
  ImVec4* c = s.Colors;
  auto rgb = [](int r, int g, int b, float a = 1.0f) { return ImVec4(r / 255.f, g / 255.f, b / 255.f, a); };
  c[ImGuiCol_Text] = rgb(222, 225, 230);
  c[ImGuiCol_TextDisabled] = rgb(130, 136, 148);
  c[ImGuiCol_WindowBg] = rgb(30, 32, 36);
  c[ImGuiCol_ChildBg] = rgb(26, 28, 32);
  c[ImGuiCol_PopupBg] = rgb(34, 36, 41, 0.98f);
  c[ImGuiCol_Border] = rgb(52, 55, 62);
  c[ImGuiCol_FrameBg] = rgb(44, 47, 54);
  c[ImGuiCol_FrameBgHovered] = rgb(56, 60, 70);
  c[ImGuiCol_FrameBgActive] = rgb(64, 70, 82);
  c[ImGuiCol_TitleBg] = rgb(38, 40, 46);
  c[ImGuiCol_TitleBgActive] = rgb(38, 40, 46);
  c[ImGuiCol_TitleBgCollapsed] = rgb(38, 40, 46);
  c[ImGuiCol_MenuBarBg] = rgb(24, 25, 29);
  c[ImGuiCol_ScrollbarBg] = rgb(26, 28, 32);
  c[ImGuiCol_ScrollbarGrab] = rgb(66, 70, 80);
  c[ImGuiCol_CheckMark] = rgb(64, 160, 224);
  c[ImGuiCol_SliderGrab] = rgb(64, 160, 224);
  c[ImGuiCol_SliderGrabActive] = rgb(96, 180, 240);
  c[ImGuiCol_Button] = rgb(50, 54, 62);
  c[ImGuiCol_ButtonHovered] = rgb(64, 110, 160);
  c[ImGuiCol_ButtonActive] = rgb(64, 160, 224);
  c[ImGuiCol_Header] = rgb(48, 82, 120);
  c[ImGuiCol_HeaderHovered] = rgb(58, 100, 146);
  c[ImGuiCol_HeaderActive] = rgb(64, 120, 176);
  c[ImGuiCol_Separator] = rgb(52, 55, 62);
  c[ImGuiCol_Tab] = rgb(40, 43, 50);
  c[ImGuiCol_TabHovered] = rgb(58, 100, 146);
  c[ImGuiCol_TabActive] = rgb(48, 82, 120);
  c[ImGuiCol_TabUnfocused] = rgb(40, 43, 50);
  c[ImGuiCol_TabUnfocusedActive] = rgb(48, 82, 120);
  c[ImGuiCol_PlotHistogram] = rgb(64, 160, 224);
  c[ImGuiCol_ModalWindowDimBg] = rgb(0, 0, 0, 0.5f);
}

// What prompts, tags and file names are written in, beyond ASCII: ImGui
// bakes only the glyphs asked for, and its default (Latin-1) had drawn an em
// dash, curly quotes, a Czech "ě" or a Russian "Ж" as '?'. All are in DejaVu
// Sans; scripts it lacks (CJK, emoji) still show '?'. Kept to what text
// needs: each range is baked at every UI size change.
constexpr ImWchar kStudioGlyphRanges[] = {
    0x0020, 0x024F,  // Basic Latin, Latin-1, Latin Extended-A and -B
    0x0370, 0x03FF,  // Greek
    0x0400, 0x052F,  // Cyrillic and its supplement
    0x1E00, 0x1EFF,  // Latin Extended Additional (Vietnamese)
    0x2000, 0x206F,  // General Punctuation: dashes, curly quotes, ellipsis
    0x20A0, 0x20CF,  // currency signs
    0x2190, 0x21FF,  // arrows
    0x2212, 0x2212,  // minus sign
    0x2248, 0x2248,  // almost equal to
    0x2260, 0x2265,  // not equal, less- and greater-or-equal
    0,
};

// DejaVu Sans at 15 px x scale; without it, ImGui's built-in 13 px font
// scaled alike (a bitmap font: blurred above 1x, but the same layout).
void LoadStudioFont(float scale) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  const char* env = std::getenv("EGONAV_UI_FONT");
  const std::filesystem::path path = env && *env ? env : "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  ImFontConfig config;
  if (std::filesystem::is_regular_file(path, ec)) {
    config.OversampleH = 2;
    config.PixelSnapH = true;
    if (io.Fonts->AddFontFromFileTTF(path.c_str(), std::round(15.0f * scale), &config, kStudioGlyphRanges)) return;
  }
  config.SizePixels = std::round(13.0f * scale);
  io.Fonts->AddFontDefault(&config);
}
}  // namespace

void ApplyStudioLook(float scale) {
  g_ui_scale = std::clamp(std::isfinite(scale) ? scale : 1.0f, kMinUiScale, kMaxUiScale);
  // From ImGui's own sizes each time: ScaleAllSizes multiplies what is there,
  // and the theme sets only some of them (the rest had grown with every change).
  ImGui::GetStyle() = ImGuiStyle();
  ApplyStudioTheme();
  ImGui::GetStyle().ScaleAllSizes(g_ui_scale);
  LoadStudioFont(g_ui_scale);
}

float UiScale() { return g_ui_scale; }

}  // namespace egonav::ui
