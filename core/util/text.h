// Small helpers for the wording of messages.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace egonav {

// `text` without its leading and trailing spaces, tabs and line ends ("ep000,
// ep001" split at commas, a manifest line written on Windows).
inline std::string Trimmed(const std::string& text) {
  constexpr const char* kBlank = " \t\r\n";
  const size_t first = text.find_first_not_of(kBlank);
  return first == std::string::npos ? std::string() : text.substr(first, text.find_last_not_of(kBlank) - first + 1);
}

// "1 frame", "0 frames", "2 frames": `noun` is the singular, made plural with "s".
inline std::string CountOf(int64_t count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

// "30 Hz", "12.5 Hz": a sampling rate as messages write it.
inline std::string RateText(double hz) {
  char text[32];
  std::snprintf(text, sizeof text, "%g Hz", hz);
  return text;
}

}  // namespace egonav
