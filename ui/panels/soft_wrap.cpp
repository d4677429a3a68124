#include "ui/panels/soft_wrap.h"

#include <algorithm>

namespace egonav::ui {

std::string Flattened(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

std::string SoftWrap(const std::string& paragraph, const TextWidth& width_of, float max_width) {
  std::string shown = paragraph;
  const std::string_view all(paragraph);
  size_t line_start = 0;
  size_t fit_space = std::string::npos;  // the line's last space before which it fits
  for (size_t i = 0; i <= paragraph.size(); ++i) {
    if (i < paragraph.size() && paragraph[i] != ' ') continue;
    const auto fits = [&] { return width_of(all.substr(line_start, i - line_start)) <= max_width; };
    if (fit_space != std::string::npos && !fits()) {  // the word before i goes to the next line
      shown[fit_space] = '\n';
      line_start = fit_space + 1;
      fit_space = std::string::npos;
    }
    if (i == paragraph.size()) break;
    if (fits()) {
      fit_space = i;
    } else {  // one word wider than the box: alone on its line
      shown[i] = '\n';
      line_start = i + 1;
    }
  }
  return shown;
}

}  // namespace egonav::ui
