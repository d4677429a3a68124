#include "ui/panels/layout.h"

#include <imgui.h>

#include "ui/gfx/theme.h"

namespace egonav::ui {

std::array<float, 2> LastItemCentre() {
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  return {(lo.x + hi.x) / 2, (lo.y + hi.y) / 2};
}

float ButtonWidth(const char* label) {
  return ImGui::CalcTextSize(label).x + 2 * ImGui::GetStyle().FramePadding.x;
}

float CheckboxWidth(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
}

void SameLineIfFitsWidth(float next_width, float spacing) {
  const float gap = spacing < 0 ? ImGui::GetStyle().ItemSpacing.x : spacing;
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + gap + next_width <= right) ImGui::SameLine(0, gap);
}

void SameLineIfFits(const char* next_label) { SameLineIfFitsWidth(ButtonWidth(next_label)); }

namespace {
constexpr float kSwatchGap = 4, kSwatch = 10, kEntryGap = 14;  // pixels at 1x (theme.h Px)

// A swatch at the cursor, on the text's middle, and the room it takes.
void Swatch(uint32_t colour) {
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float fs = ImGui::GetFontSize();
  ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + fs * 0.3f + Px(2)),
                                            ImVec2(p.x + Px(kSwatch), p.y + fs * 0.3f + Px(12)), colour | 0xFF000000u,
                                            Px(2));
  ImGui::Dummy(ImVec2(Px(kSwatch), fs));
}
}  // namespace

float CheckboxWithSwatchWidth(const char* label) { return CheckboxWidth(label) + Px(kSwatchGap + kSwatch); }
float LegendEntryWidth(const char* label) {
  return Px(kSwatch + kSwatchGap) + ImGui::CalcTextSize(label).x;
}

void CheckboxWithSwatch(const char* label, bool* on, uint32_t colour, bool first) {
  if (!first) SameLineIfFitsWidth(CheckboxWithSwatchWidth(label), Px(kEntryGap));
  ImGui::Checkbox(label, on);
  ImGui::SameLine(0, Px(kSwatchGap));
  Swatch(colour);
}

void LegendEntry(const char* label, uint32_t colour, bool first) {
  if (!first) SameLineIfFitsWidth(LegendEntryWidth(label), Px(kEntryGap));
  // The frame's padding above the text, as a checkbox beside it has.
  ImGui::AlignTextToFramePadding();
  Swatch(colour);
  ImGui::SameLine(0, Px(kSwatchGap));
  ImGui::TextUnformatted(label);
}

void HintText(const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

std::string CutToWidth(const std::string& text, float max_width) {
  if (ImGui::CalcTextSize(text.c_str()).x <= max_width) return text;
  size_t keep = text.size();
  std::string shown;
  do {
    keep = keep * 9 / 10;
    while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;  // not inside a UTF-8 character
    shown = text.substr(0, keep) + "...";
  } while (keep > 0 && ImGui::CalcTextSize(shown.c_str()).x > max_width);
  return ImGui::CalcTextSize(shown.c_str()).x <= max_width ? shown : "";
}

}  // namespace egonav::ui
