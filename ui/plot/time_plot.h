// A small plotting component for per-frame signals (ImPlot is not packaged):
// line series over the shared TimeAxis, one cursor, horizontal threshold
// lines and a legend. Long series (36000 frames and more) are decimated to a
// min/max envelope per pixel column, so drawing cost follows the plot width,
// not the series length.
//
//   PlotSeries v{"v filtered", v.data(), v.size(), IM_COL32(80,160,255,255)};
//   PlotLine thr{"forward", options.forward_threshold, IM_COL32(255,200,0,255)};
//   PlotResult r = TimePlot("v", axis, cursor, {&v, 1}, {&thr, 1}, {.y_min = -1, .y_max = 1});
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ui/plot/time_axis.h"

struct ImDrawList;

namespace egonav::ui {

struct PlotSeries {
  std::string label;
  const float* y = nullptr;  // y[k] belongs to frame k
  size_t size = 0;
  uint32_t color = 0xffffffff;  // ImU32 (IM_COL32)
  float thickness_px = 1.0f;
};

struct PlotLine {
  std::string label;
  double y = 0;
  uint32_t color = 0xffffffff;
};

struct PlotOptions {
  double y_min = -1, y_max = 1;  // vertical range, in series units
  float height_px = 120;
  std::string y_unit;            // shown beside the range labels
  // The series' and lines' names in a box at the plot's top left; off where
  // the controls above the plot name them (it hides the data under it).
  bool legend = true;
  // For the hover read-out: the video frame of the plot's frame 0, and the
  // time of a plot frame, seconds (the video's own timestamps, which a phone's
  // variable frame rate makes uneven); empty = no time shown.
  int64_t frame_offset = 0;
  std::function<double(int64_t)> time_of_frame_s;
};

// Pixel geometry of a drawn plot (for hit tests and tests).
struct PlotResult {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // plotting area, screen pixels
  bool cursor_moved = false;
  bool hovered = false;
  int64_t hover_frame = -1;  // the plot's frame under the mouse, -1 when not hovered
  float YToPixel(double y, const PlotOptions& o) const {
    return y1 - static_cast<float>((y - o.y_min) / (o.y_max - o.y_min)) * (y1 - y0);
  }
};

// One column of the min/max envelope: every sample whose frame falls in it.
struct ColumnEnvelope {
  float first = 0, last = 0, lo = 0, hi = 0;
  bool valid = false;
};

// Envelope of y over [x_begin, x_end) frames in `columns` equal columns.
std::vector<ColumnEnvelope> DecimateMinMax(const float* y, size_t n, double x_begin, double x_end,
                                           int columns);

// What the hover read-out says at `frame` (a plot frame): a heading with the
// video frame and its time, then one line per series that has a value there.
struct ReadoutLine {
  std::string text;
  uint32_t color;
};
std::vector<ReadoutLine> HoverReadout(std::span<const PlotSeries> series, int64_t frame, const PlotOptions& options);

// The cursor's line at frame `cursor` over [y0, y1), or, when zooming or
// panning has put it outside the view, an arrow at the edge it lies beyond,
// so that a curator knows which way the current frame is. (Shared by the
// plots and the action strip.)
void DrawCursor(ImDrawList* dl, const TimeAxis& axis, int64_t cursor, float x0, float x1, float y0, float y1);

// The left margin of the plots, the timeline's lanes and the thumbnail strip
// (the y range labels, the lane names), so that their x axes line up.
float AxisLabelWidth();

// Draws into the current ImGui window at the cursor position, full width.
// Mouse: left drag moves the cursor, wheel zooms around the mouse, right or
// middle drag pans; hovering shows each series' value at the frame under the
// mouse (HoverReadout). `cursor` is a frame index.
PlotResult TimePlot(const char* id, TimeAxis& axis, int64_t& cursor, std::span<const PlotSeries> series,
                    std::span<const PlotLine> lines, const PlotOptions& options);

}  // namespace egonav::ui
