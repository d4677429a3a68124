#include "ui/plot/time_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "ui/gfx/theme.h"

namespace egonav::ui {

std::vector<ColumnEnvelope> DecimateMinMax(const float* y, size_t n, double x_begin, double x_end,
                                           int columns) {
  std::vector<ColumnEnvelope> out(std::max(columns, 0));
  if (columns <= 0 || n == 0 || x_end <= x_begin) return out;
  const double per_column = (x_end - x_begin) / columns;
  for (int c = 0; c < columns; ++c) {
    // Frames k with x_begin + c*pc <= k < x_begin + (c+1)*pc; NaN (not measured) left out.
    const double lo_x = x_begin + c * per_column, hi_x = lo_x + per_column;
    int64_t k0 = static_cast<int64_t>(std::ceil(lo_x)), k1 = static_cast<int64_t>(std::ceil(hi_x));
    k0 = std::max<int64_t>(k0, 0);
    k1 = std::min<int64_t>(k1, static_cast<int64_t>(n));
    ColumnEnvelope& e = out[c];
    for (int64_t k = k0; k < k1; ++k) {
      if (std::isnan(y[k])) continue;
      if (!e.valid) {
        e.valid = true;
        e.first = e.lo = e.hi = y[k];
      }
      e.last = y[k];
      e.lo = std::min(e.lo, y[k]);
      e.hi = std::max(e.hi, y[k]);
    }
  }
  return out;
}

namespace {

float ClampY(float y, float y0, float y1) { return std::clamp(y, y0, y1); }

void DrawSeries(ImDrawList* dl, const PlotSeries& s, const TimeAxis& axis, const PlotResult& r,
                const PlotOptions& o) {
  const float width = r.x1 - r.x0;
  const int columns = std::max(1, static_cast<int>(width));
  const double frames_per_px = axis.span() / columns;
  if (frames_per_px > 1.0) {
    // Envelope: vertical min-max bar per column, joined to the neighbour.
    auto env = DecimateMinMax(s.y, s.size, axis.begin, axis.end, columns);
    bool have_prev = false;
    ImVec2 prev;
    for (int c = 0; c < columns; ++c) {
      const ColumnEnvelope& e = env[c];
      if (!e.valid) {
        have_prev = false;
        continue;
      }
      const float x = r.x0 + c;
      const ImVec2 first(x, ClampY(r.YToPixel(e.first, o), r.y0, r.y1));
      if (have_prev) dl->AddLine(prev, first, s.color, Px(s.thickness_px));
      const float ylo = ClampY(r.YToPixel(e.lo, o), r.y0, r.y1), yhi = ClampY(r.YToPixel(e.hi, o), r.y0, r.y1);
      dl->AddLine(ImVec2(x, ylo), ImVec2(x, yhi - 1.0f), s.color, Px(s.thickness_px));
      prev = ImVec2(x, ClampY(r.YToPixel(e.last, o), r.y0, r.y1));
      have_prev = true;
    }
    return;
  }
  const int64_t k0 = std::max<int64_t>(0, static_cast<int64_t>(std::floor(axis.begin)));
  const int64_t k1 = std::min<int64_t>(static_cast<int64_t>(s.size), static_cast<int64_t>(std::ceil(axis.end)) + 1);
  // One polyline per run of measured samples: a NaN (VO measured nothing) is a gap.
  std::vector<ImVec2> points;
  points.reserve(std::max<int64_t>(0, k1 - k0));
  const auto flush = [&] {
    if (points.size() >= 2)
      dl->AddPolyline(points.data(), static_cast<int>(points.size()), s.color, 0, Px(s.thickness_px));
    points.clear();
  };
  for (int64_t k = k0; k < k1; ++k) {
    if (std::isnan(s.y[k])) {
      flush();
      continue;
    }
    points.emplace_back(axis.ToPixel(k, r.x0, width), ClampY(r.YToPixel(s.y[k], o), r.y0, r.y1));
  }
  flush();
}

// The hover read-out in a tooltip, each series' line in its colour.
void DrawReadout(std::span<const PlotSeries> series, int64_t frame, const PlotOptions& o) {
  ImGui::BeginTooltip();
  for (const ReadoutLine& line : HoverReadout(series, frame, o))
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(line.color), "%s", line.text.c_str());
  ImGui::EndTooltip();
}

}  // namespace

void DrawCursor(ImDrawList* dl, const TimeAxis& axis, int64_t cursor, float x0, float x1, float y0, float y1) {
  const uint32_t colour = IM_COL32(255, 255, 255, 220);
  // The line is drawn at the frame's centre, so that is what must be in view.
  const double centre = cursor + 0.5;
  const bool before = centre < axis.begin, after = centre > axis.end;
  if (!before && !after) {
    const float xc = std::floor(axis.ToPixel(centre, x0, x1 - x0));
    dl->AddLine(ImVec2(xc, y0), ImVec2(xc, y1), colour, Px(1));
    return;
  }
  const float half = std::min(Px(6), (y1 - y0) / 2), yc = (y0 + y1) / 2;
  if (before)
    dl->AddTriangleFilled(ImVec2(x0 + 1, yc), ImVec2(x0 + 1 + half, yc - half), ImVec2(x0 + 1 + half, yc + half), colour);
  else
    dl->AddTriangleFilled(ImVec2(x1 - 1, yc), ImVec2(x1 - 1 - half, yc - half), ImVec2(x1 - 1 - half, yc + half), colour);
}

std::vector<ReadoutLine> HoverReadout(std::span<const PlotSeries> series, int64_t frame, const PlotOptions& o) {
  char buf[128];
  const int64_t video_frame = frame + o.frame_offset;
  if (o.time_of_frame_s)
    std::snprintf(buf, sizeof buf, "frame %lld  %.2f s", static_cast<long long>(video_frame), o.time_of_frame_s(frame));
  else
    std::snprintf(buf, sizeof buf, "frame %lld", static_cast<long long>(video_frame));
  std::vector<ReadoutLine> lines = {{buf, IM_COL32(220, 220, 230, 255)}};
  for (const PlotSeries& s : series) {
    if (!s.y || frame < 0 || static_cast<size_t>(frame) >= s.size) continue;
    if (std::isnan(s.y[frame]))
      std::snprintf(buf, sizeof buf, "%-9s not measured", s.label.empty() ? "value" : s.label.c_str());
    else
      std::snprintf(buf, sizeof buf, "%-9s %+.3f%s", s.label.empty() ? "value" : s.label.c_str(), s.y[frame],
                    o.y_unit.c_str());
    lines.push_back({buf, s.color});
  }
  return lines;
}

// The widest label it holds ("automatic", the strip's lane; "-1.8 rad/s") and
// a margin: a fixed 70 px had let "automatic" run into its lane.
float AxisLabelWidth() { return std::max(Px(70), ImGui::CalcTextSize("automatic").x + Px(14)); }

PlotResult TimePlot(const char* id, TimeAxis& axis, int64_t& cursor, std::span<const PlotSeries> series,
                    std::span<const PlotLine> lines, const PlotOptions& o) {
  PlotResult r;
  ImGui::PushID(id);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float label_w = AxisLabelWidth();  // room for the y range labels
  const float width = std::max(ImGui::GetContentRegionAvail().x, label_w + Px(10));
  const ImVec2 size(width, o.height_px);
  ImGui::InvisibleButton("##plot", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                             ImGuiButtonFlags_MouseButtonMiddle);
  r.x0 = origin.x + label_w;
  r.y0 = origin.y + 2;
  r.x1 = origin.x + size.x;
  r.y1 = origin.y + size.y - 2;
  r.hovered = ImGui::IsItemHovered();
  const float plot_w = r.x1 - r.x0;

  ImGuiIO& io = ImGui::GetIO();
  if (r.hovered && io.MouseWheel != 0) {
    axis.Zoom(axis.FromPixel(io.MousePos.x, r.x0, plot_w), std::pow(0.8, io.MouseWheel));
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                                ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
    axis.Pan(-io.MouseDelta.x / plot_w * axis.span());
  }
  if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const double f = axis.FromPixel(io.MousePos.x, r.x0, plot_w);
    const int64_t k = std::clamp<int64_t>(static_cast<int64_t>(std::floor(f)), 0,
                                          static_cast<int64_t>(axis.limit_end) - 1);
    if (k != cursor) {
      cursor = k;
      r.cursor_moved = true;
    }
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), IM_COL32(22, 24, 28, 255));
  dl->PushClipRect(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), true);
  // Zero line and thresholds under the data.
  if (o.y_min < 0 && o.y_max > 0) {
    const float yz = r.YToPixel(0, o);
    dl->AddLine(ImVec2(r.x0, yz), ImVec2(r.x1, yz), IM_COL32(70, 70, 80, 255), Px(1));
  }
  for (const PlotLine& line : lines) {
    const float y = std::floor(r.YToPixel(line.y, o));  // AddLine adds the half-pixel itself
    dl->AddLine(ImVec2(r.x0, y), ImVec2(r.x1, y), line.color, Px(1));
  }
  for (const PlotSeries& s : series)
    if (s.y && s.size) DrawSeries(dl, s, axis, r, o);
  DrawCursor(dl, axis, cursor, r.x0, r.x1, r.y0, r.y1);
  // While the mouse is over the data (not dragging): a faint line at its frame.
  const bool dragging = ImGui::IsItemActive() && ImGui::IsAnyMouseDown();
  if (r.hovered && !dragging && io.MousePos.x >= r.x0) {
    r.hover_frame = std::clamp<int64_t>(static_cast<int64_t>(std::floor(axis.FromPixel(io.MousePos.x, r.x0, plot_w))),
                                        0, static_cast<int64_t>(axis.limit_end) - 1);
    const float xh = std::floor(axis.ToPixel(r.hover_frame + 0.5, r.x0, plot_w));
    dl->AddLine(ImVec2(xh, r.y0), ImVec2(xh, r.y1), IM_COL32(255, 255, 255, 70), Px(1));
  }
  dl->PopClipRect();

  // Range labels and legend (legend top-left inside the plot).
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.2g%s", o.y_max, o.y_unit.c_str());
  dl->AddText(ImVec2(origin.x, r.y0), IM_COL32(160, 160, 170, 255), buf);
  std::snprintf(buf, sizeof(buf), "%.2g", o.y_min);
  dl->AddText(ImVec2(origin.x, r.y1 - ImGui::GetFontSize()), IM_COL32(160, 160, 170, 255), buf);
  float lx = r.x0 + Px(6);
  const float ly = r.y0 + Px(3), fs = ImGui::GetFontSize();
  // The legend sits on a dark backing, so that a trace under it does not
  // strike its words through.
  // An entry: an 8 px swatch, 3 px, the label, 10 px to the next (at 1x).
  auto entry_width = [](const std::string& label) { return Px(11) + ImGui::CalcTextSize(label.c_str()).x + Px(10); };
  float legend_w = 0;
  for (const PlotSeries& s : series)
    if (!s.label.empty()) legend_w += entry_width(s.label);
  for (const PlotLine& l : lines)
    if (!l.label.empty()) legend_w += entry_width(l.label);
  if (!o.legend) legend_w = 0;
  if (legend_w > 0)
    dl->AddRectFilled(ImVec2(lx - Px(3), ly - 1), ImVec2(lx - Px(3) + legend_w, ly + fs + 1), IM_COL32(22, 24, 28, 210),
                      Px(3));
  // Each threshold's value in the margin at its line's height, in its colour,
  // as an axis tick (at the plot's right end it had been written over the
  // data). One that would overlap the range labels or a value already written
  // (thresholds close together in a short plot) is left out: its line, and
  // the legend, still say it.
  std::vector<float> value_rows = {r.y0, r.y1 - fs};  // the range labels'
  for (const PlotLine& line : lines) {
    std::snprintf(buf, sizeof(buf), "%.2f", line.y);
    const ImVec2 size = ImGui::CalcTextSize(buf);
    const float y = std::clamp(r.YToPixel(line.y, o) - size.y / 2, r.y0, r.y1 - size.y);
    if (std::any_of(value_rows.begin(), value_rows.end(), [&](float row) { return std::abs(row - y) < size.y; }))
      continue;
    value_rows.push_back(y);
    dl->AddText(ImVec2(r.x0 - size.x - Px(4), y), line.color, buf);
  }
  auto legend = [&](const std::string& label, uint32_t color) {
    if (label.empty()) return;
    dl->AddRectFilled(ImVec2(lx, ly + fs * 0.3f), ImVec2(lx + Px(8), ly + fs * 0.3f + Px(8)), color);
    dl->AddText(ImVec2(lx + Px(11), ly), IM_COL32(200, 200, 210, 255), label.c_str());
    lx += entry_width(label);
  };
  if (o.legend) {
    for (const PlotSeries& s : series) legend(s.label, s.color);
    for (const PlotLine& l : lines) legend(l.label, l.color);
  }
  if (r.hover_frame >= 0) DrawReadout(series, r.hover_frame, o);
  ImGui::PopID();
  return r;
}

}  // namespace egonav::ui
