// Per-frame action tables as CSV with a header row; columns are found by name,
// so readers accept extra columns. Used for the simulator's ground truth
// (`sim walk` writes DIR/actions.csv) and the open folder export.
//
// Columns written:
//   frame,t_s,linear,angular,action,linear_m_s,angular_rad_s,source
//   linear/angular in {-1,0,1}; action e.g. "forward_left"; linear_m_s /
//   angular_rad_s the robot command; source "ground_truth" | "automatic" |
//   "manual" | kLabelsFromExactPoses.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/motion/action.h"

namespace egonav::dataset {

// The source of the simulator's labels along a given trajectory: a motion
// preset run on the exact poses, not commands a walker followed.
inline constexpr char kLabelsFromExactPoses[] = "preset_on_exact_poses";

struct ActionRow {
  int64_t frame = 0;
  double t_s = 0;
  motion::Action action;
  double linear_m_s = 0;
  double angular_rad_s = 0;
  std::string source;
};

void WriteActionsCsv(const std::filesystem::path& path, const std::vector<ActionRow>& rows);  // atomic
// Needs at least the columns frame and action; errors name the file and line.
std::vector<ActionRow> ReadActionsCsv(const std::filesystem::path& path);

}  // namespace egonav::dataset
