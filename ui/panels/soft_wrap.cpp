#include "ui/panels/soft_wrap.h"

#include <algorithm>

namespace egonav::ui {

SoftWrapped SoftWrap(const std::string& text, const TextWidth& width_of, float max_width) {
  SoftWrapped out{text, {}};
  const std::string_view all(text);
  auto soft_break = [&](size_t at) {
    out.shown[at] = '\n';
    out.soft.push_back(at);
  };
  size_t line_start = 0;
  size_t fit_space = std::string::npos;  // the line's last space before which it fits
  for (size_t i = 0; i <= text.size(); ++i) {
    const bool hard_end = i == text.size() || text[i] == '\n';
    if (!hard_end && text[i] != ' ') continue;
    const auto fits = [&] { return width_of(all.substr(line_start, i - line_start)) <= max_width; };
    if (fit_space != std::string::npos && !fits()) {  // the word before i goes to the next line
      soft_break(fit_space);
      line_start = fit_space + 1;
      fit_space = std::string::npos;
    }
    if (hard_end) {
      line_start = i + 1;
      fit_space = std::string::npos;
    } else if (fits()) {
      fit_space = i;
    } else {  // one word wider than the box: alone on its line
      soft_break(i);
      line_start = i + 1;
    }
  }
  return out;
}

std::string Unwrapped(const SoftWrapped& wrapped) {
  std::string text = wrapped.shown;
  for (const size_t at : wrapped.soft)
    if (at < text.size() && text[at] == '\n') text[at] = ' ';
  return text;
}

SoftWrapped Rewrap(const SoftWrapped& before, const std::string& after, const TextWidth& width_of, float max_width) {
  // The edited span: what is between the common start and the common end.
  const std::string& old_text = before.shown;
  size_t prefix = 0;
  while (prefix < old_text.size() && prefix < after.size() && old_text[prefix] == after[prefix]) ++prefix;
  size_t suffix = 0;
  while (suffix < old_text.size() - prefix && suffix < after.size() - prefix &&
         old_text[old_text.size() - 1 - suffix] == after[after.size() - 1 - suffix])
    ++suffix;
  const size_t old_end = old_text.size() - suffix, new_end = after.size() - suffix;
  SoftWrapped carried{after, {}};
  for (const size_t at : before.soft) {
    if (at < prefix) carried.soft.push_back(at);
    else if (at >= old_end) carried.soft.push_back(at - old_end + new_end);
  }
  return SoftWrap(Unwrapped(carried), width_of, max_width);
}

}  // namespace egonav::ui
