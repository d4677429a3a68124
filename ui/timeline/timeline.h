// The action strip: a ruler and the lanes over the shared TimeAxis, the
// cursor, the selection, and mouse editing.
//
// Mouse: left click/drag on the ruler scrubs; on a paintable lane, the Paint
// tool paints the brush action (one undo entry per stroke), the Select tool
// (or Shift) selects a range, the Scrub tool scrubs; wheel zooms, right or
// middle drag pans.
#pragma once

#include <memory>
#include <vector>

#include "core/dataset/episodes.h"
#include "ui/timeline/lanes.h"

namespace egonav::ui {

struct TimelineLayout {
  float x0 = 0, x1 = 0;          // lane area, screen pixels
  std::vector<LaneRect> lanes;   // per lane, in order
};

class Timeline {
 public:
  Timeline();
  // Draws at the ImGui cursor, full width; returns where things were drawn.
  TimelineLayout Draw(AppState& app);
  // Pixels Draw takes: ruler, lanes and the legend row.
  float Height() const;
  const std::vector<std::unique_ptr<TimelineLane>>& lanes() const { return lanes_; }

 private:
  std::vector<std::unique_ptr<TimelineLane>> lanes_;
  bool stroke_open_ = false;
  int64_t stroke_last_pos_ = -1;
  int64_t select_anchor_ = -1;
  // An episode edge being dragged in the episodes lane: where it was, where
  // the mouse puts it, and how far it may go (source frames); -1: none. The
  // drag belongs to the document and revision it began on: an undo or a
  // newly opened session meanwhile cancels it.
  static constexpr int64_t kNoEdge = -1, kEdgeDragCancelled = -2;  // edge_from_ when no edge moves
  int64_t edge_from_ = kNoEdge, edge_to_ = kNoEdge;
  dataset::EdgeLimits edge_limits_;
  uint64_t edge_document_ = 0;  // AppState::document_serial
  uint64_t edge_revision_ = 0;
};

}  // namespace egonav::ui
