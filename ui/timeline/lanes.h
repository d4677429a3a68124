// Timeline lanes: one base type, one subclass per lane kind (Tracy's
// TimelineItem). A lane draws its value for each frame as coloured runs over
// the shared TimeAxis; `paintable` lanes take brush strokes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ui/plot/time_axis.h"

struct ImDrawList;

namespace egonav::ui {

class AppState;

struct LaneRect {
  float x0, y0, x1, y1;  // screen pixels
};

class TimelineLane {
 public:
  virtual ~TimelineLane() = default;
  virtual const char* Name() const = 0;
  virtual float Height() const { return 18.0f; }  // at 1x (theme.h); the timeline draws it Px(Height())
  virtual bool paintable() const { return false; }
  // The episodes lane: its episode edges drag (Timeline::Draw).
  virtual bool moves_episode_edges() const { return false; }
  // Frames outside every episode (trimmed off: not exported) are dimmed.
  virtual bool dims_outside_episodes() const { return true; }
  virtual void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const = 0;
  // What the lane shows at position `pos` (an index of session.frames), for
  // the tooltip under the mouse; empty: nothing there.
  virtual std::string Describe(const AppState& app, int64_t pos) const = 0;
};

// The default lanes, top to bottom: final labels, corrections, automatic
// labels, VO status, episodes, prompts.
std::vector<std::unique_ptr<TimelineLane>> MakeDefaultLanes();

}  // namespace egonav::ui
