// The studio's look: one dark theme (neutral greys, one blue accent), flat
// panels with thin borders so the fixed layout reads as docked panes, and
// DejaVu Sans as the UI font when it is installed (fonts-dejavu-core;
// $EGONAV_UI_FONT overrides the path), else ImGui's built-in font.
#pragma once

#include <cstdint>

namespace egonav::ui {

// The UI's size factor: 1 is the design size (15 px text), 2 suits a
// 192-dpi screen. ImGui's style sizes and the font follow it; what panels
// draw in pixels of their own goes through Px().
inline constexpr float kMinUiScale = 0.5f, kMaxUiScale = 4.0f;
// Sets the theme, the style sizes and the font of the current ImGui context
// for `scale` (clamped to [kMinUiScale, kMaxUiScale]); the font atlas is
// rebuilt, so the renderer's font texture must be remade after it (ImGuiHost
// does). Call before the first frame and between frames only.
void ApplyStudioLook(float scale);
// The scale ApplyStudioLook last set (1 before any).
float UiScale();
// A length of the 1x design in pixels at the current scale.
inline float Px(float design_px) { return design_px * UiScale(); }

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
