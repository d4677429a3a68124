// Colours shared by every view: one per discrete action (index 0..8 as in
// motion::Action::Index, row-major forward/stop/backward x left/straight/right)
// and one per VO status, so the strip, legend and histogram agree.
#pragma once

#include <cstdint>

namespace egonav::ui {

// ImU32 colours (IM_COL32 layout: 0xAABBGGRR).
uint32_t ActionColor(int action_index);
uint32_t VoStatusColor(int status_index);  // vo::FrameStatus as int
// The name of VoStatusColor's colour, for tooltips that explain the VO lane.
const char* VoStatusColorName(int status_index);
// Same colours as 8-bit RGB, for tests that read pixels back.
void ColorToRgb(uint32_t color, uint8_t& r, uint8_t& g, uint8_t& b);

}  // namespace egonav::ui
