// The studio's look: one dark theme (neutral greys, one blue accent), flat
// panels with thin borders so the fixed layout reads as docked panes, and
// DejaVu Sans as the UI font when it is installed (fonts-dejavu-core;
// $EGONAV_UI_FONT overrides the path), else ImGui's built-in font.
#pragma once

#include <cstdint>

namespace egonav::ui {

// Call once after ImGui::CreateContext and before the first frame.
void ApplyStudioTheme();
// Loads the UI font at `size_px`; returns false (built-in font kept) when the file is missing.
bool LoadStudioFont(float size_px = 15.0f);

// Shared UI colours (ImU32, IM_COL32 layout) for things drawn by hand.
namespace theme {
inline constexpr uint32_t kAccent = 0xFFE0A040;       // IM_COL32(64, 160, 224, 255)
inline constexpr uint32_t kCanvasBg = 0xFF1C1816;     // IM_COL32(22, 24, 28, 255)
inline constexpr uint32_t kTextDim = 0xFFA89C96;      // IM_COL32(150, 156, 168, 255)
inline constexpr uint32_t kKeypoint = 0xFF28DCFF;     // IM_COL32(255, 220, 40, 255)
inline constexpr uint32_t kInlier = 0xDC5AE63C;       // IM_COL32(60, 230, 90, 220)
inline constexpr uint32_t kOutlier = 0xC83C3CF0;      // IM_COL32(240, 60, 60, 200)
inline constexpr uint32_t kHorizon = 0xE6FFC850;      // IM_COL32(80, 200, 255, 230)
inline constexpr uint32_t kVoPath = 0xFFFFC850;       // IM_COL32(80, 200, 255, 255)
inline constexpr uint32_t kUnicyclePath = 0xFF3296FF; // IM_COL32(255, 150, 50, 255)
}  // namespace theme

}  // namespace egonav::ui
