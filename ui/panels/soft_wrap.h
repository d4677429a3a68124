// Word wrap for a multiline text box: ImGui 1.86's InputTextMultiline has
// none, so a long instruction ran off the side panel and scrolled sideways.
// The box is given the text with some spaces turned into '\n' ("soft" breaks)
// so that no line is wider than the box; the text keeps its length, so the
// cursor stays where it was when the breaks move as one types. The user's own
// line breaks are kept apart from the soft ones, and the text committed is
// the one typed, without soft breaks.
//
//   SoftWrapped box = SoftWrap(instruction, width_of, inner_width);
//   ... the box edits box.shown; on each edit:
//   box = Rewrap(box, new_buffer, width_of, inner_width);
//   std::string typed = Unwrapped(box);
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace egonav::ui {

// Pixel width of a run of text (ImGui::CalcTextSize in the studio).
using TextWidth = std::function<float(std::string_view)>;

struct SoftWrapped {
  std::string shown;        // what the box holds
  std::vector<size_t> soft;  // ascending positions in `shown` of the '\n' that stand for spaces
};

// `text` with spaces turned into soft breaks wherever a line would be wider
// than `max_width`; a word wider than that stays whole on its own line.
SoftWrapped SoftWrap(const std::string& text, const TextWidth& width_of, float max_width);

// The text as typed: `shown` with its soft breaks back as spaces.
std::string Unwrapped(const SoftWrapped& wrapped);

// After the box turned `before.shown` into `after` (one edit: typing,
// deleting, pasting over a selection), the same text wrapped again: soft
// breaks outside the edited span stand for spaces still, and so are not
// taken for line breaks the user typed.
SoftWrapped Rewrap(const SoftWrapped& before, const std::string& after, const TextWidth& width_of, float max_width);

}  // namespace egonav::ui
