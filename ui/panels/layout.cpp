#include "ui/panels/layout.h"

#include <imgui.h>

namespace egonav::ui {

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
