// Word wrap for the instruction box: ImGui 1.86's InputTextMultiline has
// none, so a long instruction ran off the side panel and scrolled sideways.
// An instruction is one paragraph (a language prompt): the box holds it with
// some spaces turned into '\n' so that no line is wider than the box, and
// what it holds is the instruction with every '\n' a space again. The text
// keeps its length, so the cursor stays where it was when the breaks move as
// one types; a pasted or undone line break is a space like any other.
//
//   std::string shown = SoftWrap(Flattened(instruction), width_of, inner_width);
//   ... the box edits `shown`; on each edit: shown = SoftWrap(Flattened(shown), ...)
//   std::string typed = Flattened(shown);
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace egonav::ui {

// Pixel width of a run of text (ImGui::CalcTextSize in the studio).
using TextWidth = std::function<float(std::string_view)>;

// `text` as one paragraph: every line break ("\n", "\r") a space.
std::string Flattened(std::string text);

// `paragraph` (no line breaks) with spaces turned into '\n' wherever a line
// would be wider than `max_width`; a word wider than that stays whole on its
// own line. The same length as `paragraph`.
std::string SoftWrap(const std::string& paragraph, const TextWidth& width_of, float max_width);

}  // namespace egonav::ui
