// The text of the video panel's VO box for one frame: its status, its
// keyframe, and the match counts and parallax that explain them.
//
// Every number in it is one frame's. A frame between measured ones (frame
// stride) has no counts of its own; it shows those of the measured frame whose
// overlay is drawn, naming that frame, or none. (Mixing the two had shown
// "matches 0, inliers 904 (0%)" on every other frame.)
//
//   VoInfoOverlay drawn{.frame = 600, .keyframe = 586, .matches = 982, .inliers = 904, .from_log = true};
//   std::string text = VoInfoText(session, position, &drawn);
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/dataset/session.h"

namespace egonav::ui {

// The match overlay drawn over the frame (a measured frame's pair).
struct VoInfoOverlay {
  int64_t frame = -1, keyframe = -1;  // source frame indices
  int matches = 0, inliers = 0;       // of the pair drawn
  bool from_log = false;              // VO's own (the feature log), else recomputed for the viewer
};

// `position` indexes session.frames; `overlay` may be null (none drawn yet).
std::string VoInfoText(const dataset::Session& session, size_t position, const VoInfoOverlay* overlay);

}  // namespace egonav::ui
