// Small layout helpers shared by the panels, so rows of controls wrap in a
// narrow window (800x600) instead of running off its edge.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace egonav::ui {

// The centre of the item just drawn, screen pixels (x, y): where tests and
// scripts click it (UiGeometry).
std::array<float, 2> LastItemCentre();

// Width of a button labelled `label`, pixels.
float ButtonWidth(const char* label);
// Width of a checkbox or radio button labelled `label`, pixels.
float CheckboxWidth(const char* label);

// Keeps the next item, `next_width` pixels wide, on this line (`spacing`
// pixels after the last item; < 0 = the style's) when it fits in the window,
// else starts a new line.
void SameLineIfFitsWidth(float next_width, float spacing = -1);
// The same for a button labelled `next_label`.
void SameLineIfFits(const char* next_label);

// A checkbox followed by a colour swatch (a toolbar that doubles as the
// legend), and a legend entry alone (swatch, then label). Each after the
// first goes on the row when it fits, else starts the next. `colour` is an
// ImU32.
void CheckboxWithSwatch(const char* label, bool* on, uint32_t colour, bool first = false);
void LegendEntry(const char* label, uint32_t colour, bool first = false);
// Width of CheckboxWithSwatch's or LegendEntry's item, pixels.
float CheckboxWithSwatchWidth(const char* label);
float LegendEntryWidth(const char* label);

// `text` cut to at most `max_width` pixels with "..." (whole UTF-8
// characters); "" when not even "..." fits.
std::string CutToWidth(const std::string& text, float max_width);

// A dim explanatory line, wrapped at the panel's width (TextDisabled cuts it
// off in a narrow side panel).
void HintText(const std::string& text);

}  // namespace egonav::ui
