#include "ui/timeline/timeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <imgui.h>

#include "core/dataset/episodes.h"
#include "ui/app/app_state.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/palette.h"
#include "ui/gfx/theme.h"
#include "ui/plot/time_plot.h"

namespace egonav::ui {

Timeline::Timeline() : lanes_(MakeDefaultLanes()) {}

float Timeline::Height() const {
  float h = Px(16) + Px(2);  // ruler
  for (const auto& lane : lanes_) h += Px(lane->Height()) + Px(2);
  return h + ImGui::GetFrameHeightWithSpacing() + Px(2);  // legend row
}

namespace {

// The frame ranges that no episode holds: trimmed off, they are not exported.
std::vector<dataset::FrameRange> OutsideEpisodes(const AppState& app) {
  std::vector<dataset::FrameRange> kept, outside;
  for (const auto& e : app.doc->session.episodes) kept.push_back(e.range);
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.begin < b.begin; });
  int64_t covered_to = app.first_frame();
  for (const auto& k : kept) {
    if (k.begin > covered_to) outside.push_back({covered_to, k.begin});
    covered_to = std::max(covered_to, k.end);
  }
  const int64_t end = app.first_frame() + app.frame_count();
  if (end > covered_to) outside.push_back({covered_to, end});
  return outside;
}

// Darkens those frames in `r` (the strip had shown them like the rest).
void Dim(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, int64_t first,
         const std::vector<dataset::FrameRange>& ranges) {
  const float w = r.x1 - r.x0;
  for (const auto& range : ranges) {
    const float xa = std::max(r.x0, axis.ToPixel(static_cast<double>(range.begin - first), r.x0, w));
    const float xb = std::min(r.x1, axis.ToPixel(static_cast<double>(range.end - first), r.x0, w));
    if (xb > xa) dl->AddRectFilled(ImVec2(xa, r.y0), ImVec2(xb, r.y1), IM_COL32(10, 10, 12, 170));
  }
}

// The episode edge (a source frame where an episode begins or ends) within a
// few pixels of screen x `mouse_x`, the nearest one in view; -1 if none.
int64_t EpisodeEdgeNear(const AppState& app, const TimeAxis& axis, float x0, float w, float mouse_x) {
  const float grab_px = Px(4);
  int64_t best = -1;
  float best_px = grab_px + 1;
  for (const auto& ep : app.doc->session.episodes)
    for (const int64_t edge : {ep.range.begin, ep.range.end}) {
      const float x = axis.ToPixel(static_cast<double>(edge - app.first_frame()), x0, w);
      if (x < x0 - 1 || x > x0 + w + 1) continue;  // scrolled out of view (under the lane names, say)
      const float px = std::abs(x - mouse_x);
      if (px < best_px) {
        best_px = px;
        best = edge;
      }
    }
  return best;
}

}  // namespace

TimelineLayout Timeline::Draw(AppState& app) {
  TimelineLayout layout;
  if (!app.doc) return layout;
  const float label_w = AxisLabelWidth(), ruler_h = Px(16);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = std::max(ImGui::GetContentRegionAvail().x, label_w + Px(20));
  float height = ruler_h;
  for (const auto& lane : lanes_) height += Px(lane->Height()) + Px(2);
  ImGui::InvisibleButton("##timeline", ImVec2(width, height),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  layout.x0 = origin.x + label_w;
  layout.x1 = origin.x + width;
  const float w = layout.x1 - layout.x0;
  TimeAxis& axis = app.view.axis;
  ImDrawList* dl = ImGui::GetWindowDrawList();

  // Ruler with second ticks.
  dl->AddRectFilled(ImVec2(layout.x0, origin.y), ImVec2(layout.x1, origin.y + ruler_h), IM_COL32(35, 37, 42, 255));
  const double fps = app.fps();
  const double px_per_s = w / (axis.span() / fps);
  double tick_s = 1;
  for (double cand : {1.0, 2.0, 5.0, 10.0, 30.0, 60.0, 120.0, 300.0})
    if (cand * px_per_s >= Px(60)) {
      tick_s = cand;
      break;
    }
  const double t_begin = axis.begin / fps, t_end = axis.end / fps;
  char buf[64];
  for (double t = std::ceil(t_begin / tick_s) * tick_s; t < t_end; t += tick_s) {
    const float x = axis.ToPixel(t * fps, layout.x0, w);
    dl->AddLine(ImVec2(x, origin.y + ruler_h - Px(5)), ImVec2(x, origin.y + ruler_h), IM_COL32(150, 150, 160, 255));
    std::snprintf(buf, sizeof(buf), "%d:%02d", static_cast<int>(t) / 60, static_cast<int>(t) % 60);
    dl->AddText(ImVec2(x + Px(2), origin.y), IM_COL32(150, 150, 160, 255), buf);
  }

  const std::vector<dataset::FrameRange> outside = OutsideEpisodes(app);
  float y = origin.y + ruler_h + Px(1);
  const auto n = static_cast<int64_t>(app.derived.labels.size());
  int hovered_lane = -1;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (size_t i = 0; i < lanes_.size(); ++i) {
    const LaneRect r{layout.x0, y, layout.x1, y + Px(lanes_[i]->Height())};
    layout.lanes.push_back(r);
    dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), IM_COL32(28, 29, 33, 255));
    dl->AddText(ImVec2(origin.x + 2, r.y0 + (r.y1 - r.y0 - ImGui::GetFontSize()) / 2), IM_COL32(190, 190, 200, 255),
                lanes_[i]->Name());
    lanes_[i]->Draw(dl, r, axis, app);
    if (lanes_[i]->dims_outside_episodes()) Dim(dl, r, axis, app.first_frame(), outside);
    if (mouse.y >= r.y0 && mouse.y < r.y1) hovered_lane = static_cast<int>(i);
    y = r.y1 + Px(2);
  }

  // Selection and cursor over the lanes.
  const int64_t first = app.first_frame();
  if (app.view.selection) {
    const float xa = axis.ToPixel(static_cast<double>(app.view.selection->begin - first), layout.x0, w);
    const float xb = axis.ToPixel(static_cast<double>(app.view.selection->end - first), layout.x0, w);
    dl->AddRectFilled(ImVec2(xa, origin.y), ImVec2(xb, origin.y + height), IM_COL32(255, 255, 255, 40));
    dl->AddRect(ImVec2(xa, origin.y), ImVec2(xb, origin.y + height), IM_COL32(255, 255, 255, 160));
  }
  DrawCursor(dl, axis, app.Position(app.view.frame), layout.x0, layout.x0 + w, origin.y, origin.y + height);

  // Mouse.
  ImGuiIO& io = ImGui::GetIO();
  auto pos_at_mouse = [&] {
    return std::clamp<int64_t>(static_cast<int64_t>(std::floor(axis.FromPixel(mouse.x, layout.x0, w))), 0,
                               std::max<int64_t>(0, n - 1));
  };
  if (hovered && io.MouseWheel != 0) axis.Zoom(axis.FromPixel(mouse.x, layout.x0, w), std::pow(0.8, io.MouseWheel));
  if (active && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)))
    axis.Pan(-io.MouseDelta.x / w * axis.span());

  // Episode edges drag in the episodes lane, in any tool: the boundary of a
  // split moves for both episodes, as one undoable edit when released.
  const bool on_episodes = hovered_lane >= 0 && lanes_[hovered_lane]->moves_episode_edges();
  const int64_t edge_near =
      hovered && on_episodes && mouse.x >= layout.x0 ? EpisodeEdgeNear(app, axis, layout.x0, w, mouse.x) : -1;
  if (edge_near >= 0 && ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    edge_from_ = edge_to_ = edge_near;
    edge_limits_ = dataset::EpisodeEdgeLimits(app.doc->session, edge_near);
    edge_document_ = app.document_serial;
    edge_revision_ = app.doc->undo.revision();
  }
  // Escape, an undo or redo, or another session opened mid-drag: the edge
  // may be gone, so the drag ends without an edit.
  // (Until the button is let go, the mouse neither scrubs nor paints.)
  if (edge_from_ >= 0 && (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false) ||
                          app.document_serial != edge_document_ || app.doc->undo.revision() != edge_revision_))
    edge_from_ = edge_to_ = kEdgeDragCancelled;
  if (edge_from_ == kEdgeDragCancelled && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) edge_from_ = edge_to_ = kNoEdge;
  if (edge_near >= 0 || edge_from_ >= 0) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  if (edge_from_ >= 0) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const auto at_mouse = first + static_cast<int64_t>(std::lround(axis.FromPixel(mouse.x, layout.x0, w)));
      edge_to_ = std::clamp(at_mouse, edge_limits_.first_frame, edge_limits_.last_frame);
      const float x = axis.ToPixel(static_cast<double>(edge_to_ - first), layout.x0, w);
      dl->AddLine(ImVec2(x, origin.y), ImVec2(x, origin.y + height), IM_COL32(255, 230, 90, 255), 2.0f);
      ImGui::SetTooltip("%s: edge %lld -> %lld", dataset::EpisodeIdsAtEdge(app.doc->session, edge_from_).c_str(),
                        static_cast<long long>(edge_from_), static_cast<long long>(edge_to_));
    } else {
      if (edge_to_ != edge_from_)
        app.Do([&] { return ui::MoveEpisodeEdge(app.doc->session, edge_from_, edge_to_); });
      edge_from_ = edge_to_ = kNoEdge;
    }
  }

  // What is under the mouse, in words (the VO lane's colours are explained there).
  if (edge_near >= 0 && edge_from_ == kNoEdge && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    ImGui::SetTooltip("frame %lld: edge of %s\ndrag to move it", static_cast<long long>(edge_near),
                      dataset::EpisodeIdsAtEdge(app.doc->session, edge_near).c_str());
  } else if (hovered && hovered_lane >= 0 && mouse.x >= layout.x0 && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const std::string text = lanes_[hovered_lane]->Describe(app, pos_at_mouse());
    if (!text.empty()) {
      // Wrapped to the window: an episode's long instruction had run off it.
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(std::min(ImGui::GetIO().DisplaySize.x * 0.6f, Px(640)));
      ImGui::Text("frame %lld", static_cast<long long>(first + pos_at_mouse()));
      ImGui::TextUnformatted(text.c_str());
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
  }
  const bool on_paintable = hovered_lane >= 0 && lanes_[hovered_lane]->paintable();
  if (edge_from_ == kNoEdge && ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) &&
      mouse.x >= layout.x0) {
    const int64_t p = pos_at_mouse();
    if (app.view.tool == Tool::kPaint && on_paintable && !io.KeyShift) {
      app.doc->undo.BeginGroup("paint " + motion::ToString(motion::Action::FromIndex(app.view.paint_action)));
      stroke_open_ = true;
      stroke_last_pos_ = p;
      app.PaintFrames({first + p, first + p + 1}, app.view.paint_action);
    } else if ((app.view.tool == Tool::kSelect || io.KeyShift) && hovered_lane >= 0) {
      select_anchor_ = p;
      app.view.selection = dataset::FrameRange{first + p, first + p + 1};
    } else {
      app.view.selection.reset();
      select_anchor_ = -1;
    }
  }
  if (active && ImGui::IsMouseDown(ImGuiMouseButton_Left) && mouse.x >= layout.x0) {
    const int64_t p = pos_at_mouse();
    if (stroke_open_) {
      if (p != stroke_last_pos_) {
        // Paint every frame between the last and this mouse position: fast
        // strokes leave no gaps.
        const int64_t a = std::min(p, stroke_last_pos_), b = std::max(p, stroke_last_pos_);
        app.PaintFrames({first + a, first + b + 1}, app.view.paint_action);
        stroke_last_pos_ = p;
      }
    } else if (select_anchor_ >= 0) {
      app.view.selection = dataset::FrameRange{first + std::min(p, select_anchor_), first + std::max(p, select_anchor_) + 1};
    }
    if (!stroke_open_ && select_anchor_ < 0 && edge_from_ == kNoEdge) app.SetFrame(first + p);
  }
  if (stroke_open_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    app.doc->undo.EndGroup();
    stroke_open_ = false;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) select_anchor_ = -1;

  // Legend: the nine actions in their numpad layout order; short names
  // ("fwd L", "stop", "back R") where the full ones would run off the window.
  ImGui::Dummy(ImVec2(0, Px(2)));
  static const char* kShortNames[motion::kNumActions] = {"fwd L",  "fwd",  "fwd R",  "stop L", "stop",
                                                         "stop R", "back L", "back", "back R"};
  static const std::array<std::string, motion::kNumActions> kNames = [] {
    std::array<std::string, motion::kNumActions> names;
    for (int i = 0; i < motion::kNumActions; ++i) names[i] = motion::ToString(motion::Action::FromIndex(i));
    return names;
  }();
  const float kSwatch = Px(12), kSwatchGap = Px(3), kEntryGap = Px(10);
  float full_width = 0;
  for (const std::string& name : kNames) full_width += kSwatch + kSwatchGap + kEntryGap + ImGui::CalcTextSize(name.c_str()).x;
  const bool short_names = full_width > ImGui::GetContentRegionAvail().x;
  for (int i = 0; i < motion::kNumActions; ++i) {
    uint8_t r, g, b;
    ColorToRgb(ActionColor(i), r, g, b);
    ImGui::ColorButton(("##a" + std::to_string(i)).c_str(), ImVec4(r / 255.f, g / 255.f, b / 255.f, 1),
                       ImGuiColorEditFlags_NoTooltip, ImVec2(kSwatch, kSwatch));
    ImGui::SameLine(0, kSwatchGap);
    const bool brush = app.view.paint_action == i;
    ImGui::TextColored(brush ? ImVec4(1, 1, 0.4f, 1) : ImVec4(0.8f, 0.8f, 0.85f, 1), "%s",
                       short_names ? kShortNames[i] : kNames[i].c_str());
    if (short_names && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", kNames[i].c_str());
    if (ImGui::IsItemClicked()) app.view.paint_action = i;
    if (i + 1 < motion::kNumActions) ImGui::SameLine(0, kEntryGap);
  }
  return layout;
}

}  // namespace egonav::ui
