#include "ui/gfx/palette.h"

#include <imgui.h>

namespace egonav::ui {

uint32_t ActionColor(int i) {
  // Forward: greens, stop: greys/blues, backward: reds; left darker-warm,
  // right cooler, so a turn reads at a glance against its straight neighbour.
  static const uint32_t kColors[9] = {
      IM_COL32(40, 170, 90, 255),   IM_COL32(70, 210, 70, 255),   IM_COL32(150, 220, 60, 255),   // forward L S R
      IM_COL32(230, 160, 40, 255),  IM_COL32(120, 120, 130, 255), IM_COL32(60, 140, 230, 255),   // stop L S R
      IM_COL32(220, 60, 140, 255),  IM_COL32(210, 50, 50, 255),   IM_COL32(160, 70, 210, 255)};  // backward L S R
  return (i >= 0 && i < 9) ? kColors[i] : IM_COL32(255, 0, 255, 255);
}

uint32_t VoStatusColor(int s) {
  // Kept apart from every action colour (the two lanes sit side by side; see
  // the palette test): ok is a dim green, the state nobody needs to look at;
  // pure rotation is the teal of the turn-in-place threshold; failed is white,
  // a gap where nothing was measured, since red already means backward.
  static const uint32_t kColors[5] = {IM_COL32(40, 80, 60, 255),     // ok
                                      IM_COL32(190, 160, 80, 255),   // low parallax
                                      IM_COL32(40, 190, 190, 255),   // pure rotation
                                      IM_COL32(110, 85, 65, 255),    // stationary
                                      IM_COL32(245, 245, 245, 255)}; // failed
  return (s >= 0 && s < 5) ? kColors[s] : IM_COL32(255, 0, 255, 255);
}

const char* VoStatusColorName(int s) {
  static const char* kNames[5] = {"dim green", "amber", "teal", "brown", "white"};
  return (s >= 0 && s < 5) ? kNames[s] : "magenta";
}

void ColorToRgb(uint32_t c, uint8_t& r, uint8_t& g, uint8_t& b) {
  r = c & 0xff;
  g = (c >> 8) & 0xff;
  b = (c >> 16) & 0xff;
}

}  // namespace egonav::ui
