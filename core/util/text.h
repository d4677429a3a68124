// Small helpers for the wording of messages.
#pragma once

#include <cstdint>
#include <string>

namespace egonav {

// "1 frame", "0 frames", "2 frames": `noun` is the singular, made plural with "s".
inline std::string CountOf(int64_t count, const std::string& noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

}  // namespace egonav
