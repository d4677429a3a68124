// Jumps in a video's frame times: frames a phone dropped (a stall while
// recording, a hiccup in a screen capture) or a cut where two clips were
// joined. Phone video varies its frame interval (60 fps falling to 30 or 15
// in dim light), which is not a jump; a fifth of a second between frames is.
// Across a jump VO measures one step as long as the jump, and an export at a
// fixed rate repeats the frames on either side of it: the user should know.
//
//   for (const TimeGap& gap : FindTimeGaps(session)) warn(gap.position, gap.gap_s);
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/dataset/session.h"

namespace egonav::dataset {

// A step between frames longer than this many times the median step and
// than kMinTimeGapS counts as a jump.
inline constexpr double kTimeGapMedianFactor = 3.0;
inline constexpr double kMinTimeGapS = 0.2;

struct TimeGap {
  size_t position = 0;  // into Session::frames: the first frame after the jump
  double gap_s = 0;     // its time since the frame before (the step across the jump), seconds
};

// In frame order (Session::frames); none when there are fewer than 3 frames.
std::vector<TimeGap> FindTimeGaps(const Session& session);

// One line for the session's warnings; empty when there is no gap.
std::string TimeGapWarning(const Session& session, const std::vector<TimeGap>& gaps);

}  // namespace egonav::dataset
