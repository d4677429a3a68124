// Timeline lanes: one base type, one subclass per lane kind (Tracy's
// TimelineItem). A lane draws its value for each frame as coloured runs over
// the shared TimeAxis; `paintable` lanes take brush strokes.
#pragma once

#include <cstdint>
#include <memory>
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
  virtual float Height() const { return 18.0f; }
  virtual bool paintable() const { return false; }
  virtual void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const = 0;
};

// The default lanes, top to bottom: final labels, corrections, automatic
// labels, VO status, episodes and prompts.
std::vector<std::unique_ptr<TimelineLane>> MakeDefaultLanes();

}  // namespace egonav::ui
