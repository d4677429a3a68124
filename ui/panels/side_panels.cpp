// The side tabs: trajectory, parameters, episodes (prompts, tags, trim,
// split), review (statistics + queue) and history (undo list).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <utility>

#include <imgui.h>
#include <imgui_internal.h>  // ImGui::GetActiveID: whose edit is under way
#include <imgui_stdlib.h>

#include "core/dataset/episodes.h"
#include "core/geometry/rotation.h"
#include "core/motion/motion_options.h"
#include "core/pipeline/assets.h"
#include "core/util/json_io.h"
#include "core/util/text.h"
#include "ui/app/app_state.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/palette.h"
#include "ui/gfx/theme.h"
#include "ui/panels/layout.h"
#include "ui/panels/panel.h"
#include "ui/panels/soft_wrap.h"

namespace egonav::ui {
namespace fs = std::filesystem;
namespace {

// A Selectable whose label wraps at the panel's width (ImGui 1.86's does not,
// and a narrow side panel cut the review queue's notes off). `id` keeps rows
// with the same text apart.
bool WrappedSelectable(int id, const std::string& text, bool selected) {
  const float wrap_w = std::max(Px(40), ImGui::GetContentRegionAvail().x);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float text_h = ImGui::CalcTextSize(text.c_str(), nullptr, false, wrap_w).y;
  ImGui::PushID(id);
  const bool pressed = ImGui::Selectable("##row", selected, 0, ImVec2(0, text_h));
  ImGui::PopID();
  ImGui::GetWindowDrawList()->AddText(ImGui::GetFont(), ImGui::GetFontSize(), at, ImGui::GetColorU32(ImGuiCol_Text),
                                      text.c_str(), nullptr, wrap_w);
  return pressed;
}

void WarningText(const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.7f, 0.2f, 1));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

// The frame counts above are given for the preset's frame_counts_fps; says
// what they become at this video's rate, where that differs.
void FrameCountsAtThisRate(const motion::MotionOptions& o, double fps) {
  if (!(o.frame_counts_fps > 0 && fps > 0) || motion::SameFrameRate(fps, o.frame_counts_fps)) return;
  const motion::MotionOptions at_rate = motion::ScaledToFrameRate(o, fps);
  char text[256];
  std::snprintf(text, sizeof text,
                "frame counts for %.4g fps; at this video's %.4g fps: median %d, min run %d, kalman q %.4f",
                o.frame_counts_fps, fps, at_rate.median_window_frames, at_rate.min_run_frames, at_rate.kalman_q);
  HintText(text);
}

// Fits the point sets together into the rectangle (90% of its shorter side), forward up.
PlanMap FitPlan(std::initializer_list<const std::vector<std::array<double, 2>>*> sets, ImVec2 p0, ImVec2 size) {
  PlanMap m;
  const auto& first = (*sets.begin())->front();
  double lo_x = first[0], hi_x = first[0], lo_y = first[1], hi_y = first[1];
  for (const auto* pts : sets)
    for (const auto& p : *pts) {
      lo_x = std::min(lo_x, p[0]);
      hi_x = std::max(hi_x, p[0]);
      lo_y = std::min(lo_y, p[1]);
      hi_y = std::max(hi_y, p[1]);
    }
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 1e-6});
  m.scale_px = 0.88 * std::min(size.x, size.y) / span;
  m.mid_x = (lo_x + hi_x) / 2;
  m.mid_y = (lo_y + hi_y) / 2;
  m.center_x = p0.x + size.x / 2;
  m.center_y = p0.y + size.y / 2;
  return m;
}

class TrajectoryPanel : public Panel {
 public:
  const char* Title() const override { return "Trajectory"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc || app.doc->session.frames.empty()) return;
    const auto& vo = app.derived.path_vo;
    const auto& uni = app.derived.path_unicycle;
    const auto& vo_placed = app.derived.path_vo_placed;  // the VO path in the unicycle's frame
    if (vo.empty() || uni.size() != vo.size() || vo_placed.size() != vo.size()) return;
    auto legend = [](const char* text, uint32_t colour) {
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float fs = ImGui::GetFontSize();
      ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + fs * 0.45f),
                                                ImVec2(p.x + Px(16), p.y + fs * 0.45f + Px(3)), colour);
      ImGui::Dummy(ImVec2(Px(18), fs));
      ImGui::SameLine(0, Px(4));
      ImGui::TextWrapped("%s", text);
    };
    // Both paths start at the first frame's robot pose, forward up, VO at the
    // unicycle's length, in one fit (fitting each to the panel on its own had
    // given them different scales and starts).
    const double vo_scale = app.derived.path_vo_scale;
    constexpr const char* kVoLegend = "VO camera path (at the unicycle's length)";
    constexpr const char* kUnicycleLegend = "unicycle of the final actions";
    legend(kVoLegend, theme::kVoPath);
    SameLineIfFitsWidth(Px(22) + ImGui::CalcTextSize(kUnicycleLegend).x, Px(18));
    legend(kUnicycleLegend, theme::kUnicyclePath);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    constexpr const char* kFooter =
        "hollow dot: start   square: end   filled dot: current frame   forward is up   faint: outside every "
        "episode   click: go to that frame   wheel: zoom   drag: pan   double-click: fit";
    // As many lines as the hint wraps to in this width.
    const float footer_h = ImGui::CalcTextSize(kFooter, nullptr, false, ImGui::GetContentRegionAvail().x).y +
                           ImGui::GetStyle().ItemSpacing.y;
    const ImVec2 size(ImGui::GetContentRegionAvail().x, ImGui::GetContentRegionAvail().y - footer_h);
    if (size.x < Px(20) || size.y < Px(20)) return;
    ImGui::InvisibleButton("plan", size);
    const PlanMouse mouse{ImGui::IsItemHovered(), ImGui::IsItemActive(), ImGui::IsItemDeactivated()};
    HintText(kFooter);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), theme::kCanvasBg);
    dl->PushClipRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), true);
    if (app.document_serial != view_document_) {  // another session: fit it afresh
      view_document_ = app.document_serial;
      zoom_ = 1, pan_x_ = pan_y_ = 0;
    }
    PlanMap map = FitPlan({&uni, &vo_placed}, p0, size);
    const PlanMap fitted = map;
    HandleInput(app, mouse, fitted, uni, vo_placed);
    map.scale_px *= zoom_;
    map.center_x += pan_x_;
    map.center_y += pan_y_;
    PlanMap vo_map = map;  // the VO path's own units on screen: the inverse of the placement above
    vo_map.scale_px = map.scale_px * vo_scale;
    vo_map.mid_x = vo[0][0] + (map.mid_x - uni[0][0]) / vo_scale;
    vo_map.mid_y = vo[0][1] + (map.mid_y - uni[0][1]) / vo_scale;
    app.geometry.trajectory_vo = vo_map;
    app.geometry.trajectory_unicycle = map;
    DrawGrid(dl, map, p0, size);
    const size_t cur = static_cast<size_t>(app.Position(app.view.frame));
    const std::vector<bool>& exported = ExportedPositions(app);
    auto draw = [&](const std::vector<std::array<double, 2>>& pts, uint32_t colour) {
      // A polyline of at most ~4000 vertices: enough for any panel width;
      // one per run of frames in or out of the episodes, the latter faint.
      const size_t stride = std::max<size_t>(1, pts.size() / 4000);
      const uint32_t faint = (colour & 0x00FFFFFFu) | (70u << 24);
      float x, y;
      auto in_episode = [&](size_t k) { return k >= exported.size() || exported[k]; };  // sized as the frames
      for (size_t begin = 0; begin < pts.size();) {
        size_t end = begin + 1;
        while (end < pts.size() && in_episode(end) == in_episode(begin)) ++end;
        line_.clear();
        for (size_t k = begin; k < end; k += stride) {
          map.ToScreen(pts[k][0], pts[k][1], x, y);
          line_.emplace_back(x, y);
        }
        const size_t last = std::min(end, pts.size() - 1);  // joined to the next run's first point
        map.ToScreen(pts[last][0], pts[last][1], x, y);
        line_.emplace_back(x, y);
        dl->AddPolyline(line_.data(), static_cast<int>(line_.size()), in_episode(begin) ? colour : faint, 0, Px(2));
        begin = end;
      }
      map.ToScreen(pts.back()[0], pts.back()[1], x, y);
      dl->AddRect(ImVec2(x - Px(4), y - Px(4)), ImVec2(x + Px(4), y + Px(4)), colour, 0, 0, Px(1.5f));  // end
      float sx, sy;
      map.ToScreen(pts.front()[0], pts.front()[1], sx, sy);
      map.ToScreen(pts[std::min(cur, pts.size() - 1)][0], pts[std::min(cur, pts.size() - 1)][1], x, y);
      x = std::floor(x) + 0.5f, y = std::floor(y) + 0.5f;  // on a pixel centre: a crisp, symmetric ring
      dl->AddCircleFilled(ImVec2(x, y), Px(6), colour, 16);  // current frame
      dl->AddCircle(ImVec2(x, y), Px(7), IM_COL32(255, 255, 255, 230), 16, Px(1.5f));
      // The start after it, wider than the current frame's ring: at frame 0 it had been hidden under it.
      dl->AddCircle(ImVec2(sx, sy), Px(cur == 0 ? 10.0f : 5.0f), colour, 16, Px(1.5f));
    };
    draw(vo_placed, theme::kVoPath);
    draw(uni, theme::kUnicyclePath);
    if (mouse.hovered && hover_position_ >= 0) {
      const int64_t frame = app.first_frame() + hover_position_;
      ImGui::SetTooltip("frame %lld (%.2f s)", static_cast<long long>(frame),
                        app.doc->session.frames[static_cast<size_t>(hover_position_)].t_s);
    }
    dl->PopClipRect();
  }

 private:
  // Wheel zooms about the mouse, a drag pans, a click goes to the frame of
  // the path point nearest to it, a double-click fits the paths again.
  struct PlanMouse {
    bool hovered, active, released;  // of the plan's canvas, this frame
  };
  void HandleInput(AppState& app, const PlanMouse& mouse, const PlanMap& fitted,
                   const std::vector<std::array<double, 2>>& uni, const std::vector<std::array<double, 2>>& vo) {
    const ImGuiIO& io = ImGui::GetIO();
    PlanMap map = fitted;
    map.scale_px *= zoom_;
    map.center_x += pan_x_;
    map.center_y += pan_y_;
    hover_position_ = mouse.hovered ? NearestPosition(map, {&uni, &vo}, io.MousePos.x, io.MousePos.y, Px(12)) : -1;
    if (!mouse.hovered && !mouse.active && !mouse.released) return;
    if (mouse.hovered && io.MouseWheel != 0) {
      const float factor = std::pow(1.25f, io.MouseWheel);
      const float new_zoom = std::clamp(zoom_ * factor, 0.25f, 200.0f);
      // The point under the mouse stays there: its offset from the centre scales.
      const float applied = new_zoom / zoom_;
      pan_x_ = io.MousePos.x - fitted.center_x - (io.MousePos.x - map.center_x) * applied;
      pan_y_ = io.MousePos.y - fitted.center_y - (io.MousePos.y - map.center_y) * applied;
      zoom_ = new_zoom;
    }
    if (mouse.active && ImGui::IsMouseDragging(ImGuiMouseButton_Left, Px(3))) {
      pan_x_ += io.MouseDelta.x;
      pan_y_ += io.MouseDelta.y;
      dragged_ = true;
    }
    if (mouse.hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
      zoom_ = 1, pan_x_ = pan_y_ = 0;
      dragged_ = true;  // the release that ends it is no click
      // Its first click went to a frame: back to where the playhead was.
      if (frame_before_click_ >= 0) app.SetFrame(frame_before_click_);
      frame_before_click_ = -1;
    } else if (mouse.released) {
      if (!dragged_ && hover_position_ >= 0) {
        frame_before_click_ = app.view.frame;
        app.SetFrame(app.first_frame() + hover_position_);
        app.view.axis.Follow(static_cast<double>(hover_position_));
      }
      dragged_ = false;
    }
  }

  // The position (index into the paths) of the point nearest to (x, y) on
  // screen within `radius_px`, -1 when none is that near.
  static int64_t NearestPosition(const PlanMap& map, std::initializer_list<const std::vector<std::array<double, 2>>*> paths,
                                 float x, float y, float radius_px) {
    int64_t best = -1;
    float best_d2 = radius_px * radius_px;
    for (const auto* pts : paths)
      for (size_t k = 0; k < pts->size(); ++k) {
        float sx, sy;
        map.ToScreen((*pts)[k][0], (*pts)[k][1], sx, sy);
        const float d2 = (sx - x) * (sx - x) + (sy - y) * (sy - y);
        if (d2 < best_d2) best_d2 = d2, best = static_cast<int64_t>(k);
      }
    return best;
  }

  // Per position of the session's frames: inside some episode (exported);
  // made again when the session changes.
  const std::vector<bool>& ExportedPositions(const AppState& app) {
    if (exported_revision_ == app.derived.revision && exported_document_ == app.document_serial) return exported_;
    exported_ = dataset::FramesInEpisodes(app.doc->session);
    exported_revision_ = app.derived.revision;
    exported_document_ = app.document_serial;
    return exported_;
  }

  float zoom_ = 1, pan_x_ = 0, pan_y_ = 0;  // on top of the fit: scale factor, screen pixels
  uint64_t view_document_ = 0;
  int64_t hover_position_ = -1;
  bool dragged_ = false;
  int64_t frame_before_click_ = -1;  // where the playhead was before the last click moved it
  std::vector<bool> exported_;
  uint64_t exported_revision_ = ~0ull, exported_document_ = 0;

  // Metric grid of the unicycle map, with its spacing written in the corner.
  static void DrawGrid(ImDrawList* dl, const PlanMap& m, ImVec2 p0, ImVec2 size) {
    double step_m = 0.1;
    for (double cand : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0})
      if (cand * m.scale_px >= Px(48)) {
        step_m = cand;
        break;
      }
    const float step_px = static_cast<float>(step_m * m.scale_px);
    for (float x = m.center_x - std::floor((m.center_x - p0.x) / step_px) * step_px; x < p0.x + size.x; x += step_px)
      dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p0.y + size.y), IM_COL32(40, 43, 50, 255));
    for (float y = m.center_y - std::floor((m.center_y - p0.y) / step_px) * step_px; y < p0.y + size.y; y += step_px)
      dl->AddLine(ImVec2(p0.x, y), ImVec2(p0.x + size.x, y), IM_COL32(40, 43, 50, 255));
    char buf[48];
    std::snprintf(buf, sizeof(buf), "grid %g m (unicycle)", step_m);
    dl->AddText(ImVec2(p0.x + Px(8), p0.y + Px(6)), theme::kTextDim, buf);
  }

  std::vector<ImVec2> line_;
};

class ParametersPanel : public Panel {
 public:
  const char* Title() const override { return "Parameters"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    motion::MotionOptions o = app.doc->session.motion;
    bool changed = false;
    std::string what;
    if (rejected_document_ != app.document_serial) rejected_.clear();
    auto track = [&](bool edited, const char* name) {
      // One slider drag = one undo entry: the group belongs to the widget
      // that opened it and spans its activation..deactivation. Another
      // widget activated first (a click from one slider onto another) ends
      // it and opens its own.
      const ImGuiID id = ImGui::GetItemID();
      if (ImGui::IsItemActivated() && group_item_ != id) {
        if (group_item_ != 0) EndGroup(app);
        app.doc->undo.BeginGroup(std::string("change ") + name);
        group_item_ = id;
        group_document_ = app.document_serial;
      }
      app.geometry.panel_buttons[std::string("parameter ") + name] = LastItemCentre();  // for tests and scripts
      if (edited) {
        changed = true;
        what = name;
      }
      if (ImGui::IsItemDeactivated() && group_item_ == id && id != 0) EndGroup(app);
    };
    // In a narrow panel the sliders give their names room ("turn thr",
    // "stop turn mi" had been cut); in a wide one ImGui's usual split.
    const float label_w = ImGui::CalcTextSize("walking turn hold").x + ImGui::GetStyle().ItemInnerSpacing.x;
    const bool narrow = ImGui::GetContentRegionAvail().x * 0.35f < label_w;
    ImGui::PushItemWidth(narrow ? -label_w : ImGui::CalcItemWidth());
    struct PopWidth {
      ~PopWidth() { ImGui::PopItemWidth(); }
    } pop_width;
    ImGui::Text("preset: %s", o.name.c_str());
    DrawBundledPresets(app);
    track(ImGui::SliderScalar("forward thr", ImGuiDataType_Double, &o.forward_threshold, &kZero, &kOne, "%.3f"), "forward threshold");
    track(ImGui::SliderScalar("backward thr", ImGuiDataType_Double, &o.backward_threshold, &kMinusOne, &kZero, "%.3f"), "backward threshold");
    const char* turn_format =
        o.turn_threshold_unit == motion::TurnThresholdUnit::kRadPerSecond ? "%.3f rad/s" : "%.3f rad/frame";
    track(ImGui::SliderScalar("turn thr", ImGuiDataType_Double, &o.turn_threshold, &kZero, &kTwo, turn_format),
          "turn threshold");
    track(ImGui::SliderScalar("in-place turn thr", ImGuiDataType_Double, &o.in_place_turn_threshold_rad_s, &kZero, &kTwo,
                              "%.3f rad/s"), "in-place turn threshold");
    track(ImGui::SliderScalar("stop turn min", ImGuiDataType_Double, &o.stop_turn_min_deg, &kZero, &kMaxStopTurnDeg,
                              "%.0f deg"), "stop turn minimum");
    track(ImGui::SliderScalar("stop max sweep", ImGuiDataType_Double, &o.stop_turn_max_sweep_deg, &kOne,
                              &kMaxSweepDeg, "%.0f deg"), "stop turn maximum sweep");
    track(ImGui::SliderScalar("turn release", ImGuiDataType_Double, &o.turn_release_fraction, &kReleaseMin, &kOne,
                              "%.2f x thr"), "turn release");
    track(ImGui::SliderScalar("walking turn hold", ImGuiDataType_Double, &o.walking_turn_hold_s, &kZero, &kOne,
                              "%.2f s"), "walking turn hold");
    // How the gaze is read: head-worn presets tolerate the camera looking off
    // the path and take less of its rotation into a walking turn.
    track(ImGui::SliderScalar("gaze tolerance", ImGuiDataType_Double, &o.cosine_gaze_tolerance_deg, &kZero,
                              &kMaxGazeToleranceDeg, "%.0f deg"), "gaze tolerance");
    track(ImGui::SliderScalar("camera in walking turn", ImGuiDataType_Double, &o.path_camera_weight, &kZero, &kOne,
                              "%.2f"), "camera weight in walking turns");
    double v_clip[2] = {o.v_clip_min, o.v_clip_max}, w_clip[2] = {o.w_clip_min_rad_s, o.w_clip_max_rad_s};
    track(ImGui::DragScalarN("v clip", ImGuiDataType_Double, v_clip, 2, 0.01f, nullptr, nullptr, "%.2f"), "v clip");
    track(ImGui::DragScalarN("w clip", ImGuiDataType_Double, w_clip, 2, 0.01f, nullptr, nullptr, "%.2f rad/s"), "w clip");
    o.v_clip_min = v_clip[0];
    o.v_clip_max = v_clip[1];
    o.w_clip_min_rad_s = w_clip[0];
    o.w_clip_max_rad_s = w_clip[1];
    track(ImGui::SliderInt("median window", &o.median_window_frames, 1, 31), "median window");
    if (o.median_window_frames % 2 == 0) o.median_window_frames += 1;
    track(ImGui::SliderInt("min run", &o.min_run_frames, 1, 120), "min run");
    track(ImGui::SliderScalar("kalman q", ImGuiDataType_Double, &o.kalman_q, &kQMin, &kOne, "%.4f", ImGuiSliderFlags_Logarithmic), "kalman q");
    track(ImGui::SliderScalar("kalman r", ImGuiDataType_Double, &o.kalman_r, &kQMin, &kTen, "%.3f", ImGuiSliderFlags_Logarithmic), "kalman r");
    int smoother = static_cast<int>(o.smoother);
    track(ImGui::Combo("smoother", &smoother, "kalman\0rts\0none\0"), "smoother");
    o.smoother = static_cast<motion::Smoother>(smoother);
    FrameCountsAtThisRate(o, app.fps());
    if (changed) ApplyEdit(app, o, what);
    // A value the options refuse (typing "0.01" passes through "0", a clip
    // range dragged inside out) is not applied: it is named here, and the
    // sliders show the values in effect once the edit ends.
    if (!rejected_.empty()) WarningText(rejected_);
    ImGui::Text("labels rebuilt in %.1f ms", app.derived.refresh_ms);
    // What the last relabelling said about these options on this video (the
    // preset's own warnings, the mounting, a head-worn look with a phone's preset).
    const std::string prefix = dataset::kMotionWarningPrefix;
    for (const std::string& w : app.doc->session.warnings)
      if (w.rfind(prefix, 0) == 0) WarningText(w.substr(prefix.size()));
    ImGui::Separator();
    ImGui::InputText("preset file", &preset_path_);
    app.geometry.panel_buttons["preset file"] = LastItemCentre();
    if (ImGui::Button("Load preset")) {
      try {
        app.Do(std::make_unique<SetMotionOptionsCommand>(pipeline::LoadPreset(preset_path_), "preset " + preset_path_));
      } catch (const std::exception& e) {
        app.ShowError(e.what());
      }
    }
    ImGui::SameLine();
    const bool save_clicked = ImGui::Button("Save preset");
    app.geometry.panel_buttons["save preset"] = LastItemCentre();
    if (save_clicked) {
      const fs::path target = fs::absolute(preset_path_).lexically_normal();
      std::error_code ec;
      // A file there is replaced only when the user says so (it had been, in silence).
      if (fs::exists(target, ec)) replace_asked_ = target;
      else SavePreset(app, target);
    }
    if (!replace_asked_.empty()) {
      WarningText(replace_asked_.string() + " exists.");
      const bool replace = ImGui::SmallButton("Replace it");
      app.geometry.panel_buttons["replace preset"] = LastItemCentre();
      if (replace) SavePreset(app, replace_asked_);
      ImGui::SameLine();
      if (ImGui::SmallButton("Cancel")) replace_asked_.clear();
    }
  }

 private:
  // The group ends with the edit that opened it however that ends: without
  // a deactivation when a modal takes the focus, or the tab goes to the back
  // (N during a drag), which had left it open with every later edit inside.
  void AfterFrame(AppState& app) override {
    if (group_item_ != 0 && (ImGui::GetActiveID() != group_item_ || group_document_ != app.document_serial))
      EndGroup(app);
  }

  void EndGroup(AppState& app) {
    if (app.doc && group_document_ == app.document_serial && app.doc->undo.InGroup()) app.doc->undo.EndGroup();
    group_item_ = 0;
  }

  // The session's options written as a preset named after its file, which
  // says what it was saved from (it had kept "default" and that preset's
  // notes on how it was measured, whatever the edits).
  void SavePreset(AppState& app, fs::path target) {  // by value: often replace_asked_, cleared here
    replace_asked_.clear();
    try {
      const motion::MotionOptions& o = app.doc->session.motion;
      nlohmann::json preset = motion::ToJson(o);
      preset["name"] = target.stem().string();
      preset["notes"] = "Saved in egonav studio from the options '" + o.name + "'.";
      WriteJsonFile(target, preset);
      app.Notify("preset saved to " + target.string());
    } catch (const std::exception& e) {
      app.ShowError(e.what());
    }
  }

  void ApplyEdit(AppState& app, motion::MotionOptions o, const std::string& what) {
    // Edited options are not the preset they started from: the session, its
    // exports and the panel say so.
    constexpr const char* kEdited = " (edited)";
    if (!o.name.ends_with(kEdited)) o.name += kEdited;
    try {
      o.Check();
    } catch (const std::exception& e) {
      rejected_ = what + " not applied: " + e.what();
      rejected_document_ = app.document_serial;
      return;
    }
    rejected_.clear();
    try {
      app.Do(std::make_unique<SetMotionOptionsCommand>(o, what));
    } catch (const std::exception& e) {
      app.ShowError(e.what());
    }
  }

  // The presets shipped in assets/presets (default, head-worn, paper), one click each.
  void DrawBundledPresets(AppState& app) {
    if (!bundled_listed_) {
      bundled_listed_ = true;
      bundled_ = pipeline::BundledPresetNames();
    }
    for (const std::string& name : bundled_) {
      // Onto the next row when the panel is narrow ("paper" had been out of reach at 640 px).
      SameLineIfFitsWidth(ImGui::CalcTextSize(name.c_str()).x + 2 * ImGui::GetStyle().FramePadding.x);
      if (ImGui::SmallButton(name.c_str())) {
        try {
          app.Do(std::make_unique<SetMotionOptionsCommand>(pipeline::LoadPreset(name), "preset " + name));
        } catch (const std::exception& e) {
          app.ShowError(e.what());
        }
      }
    }
  }

  static constexpr double kZero = 0, kOne = 1, kTwo = 2, kTen = 10, kMinusOne = -1, kQMin = 1e-4, kReleaseMin = 0.05,
                          kMaxGazeToleranceDeg = 85, kMaxStopTurnDeg = 90,
                          kMaxSweepDeg = 360;
  std::vector<std::string> bundled_;
  bool bundled_listed_ = false;
  std::string preset_path_ = "preset.json";
  fs::path replace_asked_;  // Save preset found this file there: replace it?
  // The widget whose undo group (one drag, one typed value) is open, 0: none;
  // and the document it is open on.
  ImGuiID group_item_ = 0;
  uint64_t group_document_ = 0;
  std::string rejected_;         // why the last edit was not applied; empty once one is
  uint64_t rejected_document_ = 0;
};

class EpisodesPanel : public Panel {
 public:
  const char* Title() const override { return "Episodes"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    auto& s = app.doc->session;
    auto& v = app.view;
    app.geometry.episode_rows.clear();
    app.geometry.panel_buttons.clear();
    app.geometry.instruction_box_x = app.geometry.instruction_box_y = 0;
    if (s.episodes.empty()) {
      DrawWithoutEpisodes(app);
      return;
    }
    // Six rows at most, scrolling: with two dozen episodes the list had
    // pushed the instruction, tags and buttons below the panel.
    const float row_h = ImGui::GetTextLineHeightWithSpacing();
    const bool scrolls = s.episodes.size() > kListRows;
    if (scrolls) ImGui::BeginChild("episode list", ImVec2(0, row_h * kListRows + ImGui::GetStyle().ItemSpacing.y), false);
    for (size_t i = 0; i < s.episodes.size(); ++i) {
      const auto& ep = s.episodes[i];
      app.geometry.episode_rows.push_back(ImGui::GetCursorScreenPos().y + ImGui::GetTextLineHeight() / 2);
      char head[128];
      std::snprintf(head, sizeof(head), "%s  %s  %.1f s", ep.id.c_str(), FramesText(ep.range).c_str(),
                    ep.range.size() / app.fps());
      // Its instruction's start, so that one need not click through every
      // episode to find one (the row's id after "##" keeps it one widget).
      const std::string gap = "   ";
      const float room = ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize((head + gap).c_str()).x;
      std::string instruction = ep.instruction.empty() ? "(no instruction)" : ep.instruction;
      std::replace(instruction.begin(), instruction.end(), '\n', ' ');  // one row
      const std::string label = head + gap + CutToWidth(instruction, room) + "##" + ep.id;
      if (ImGui::Selectable(label.c_str(), v.episode == i)) {
        app.SelectEpisode(i);  // commits an instruction being typed for the last one
        app.SetFrame(ep.range.begin);
      }
      if (scrolls && v.episode == i && shown_episode_ != i) {  // chosen elsewhere (strip, queue): the list follows
        ImGui::SetScrollHereY(0.5f);
        shown_episode_ = i;
      }
    }
    if (scrolls) ImGui::EndChild();
    app.geometry.episode_not_at_playhead = false;
    if (v.episode >= s.episodes.size()) return;
    const size_t e = v.episode;
    ImGui::Separator();
    // Between episodes the tab keeps the one chosen last: said, so that an
    // edit here is not taken for one of the frame on screen.
    if (!s.episodes[e].range.Contains(v.frame)) {
      app.geometry.episode_not_at_playhead = true;
      const bool in_another = std::any_of(s.episodes.begin(), s.episodes.end(),
                                          [&](const dataset::Episode& other) { return other.range.Contains(v.frame); });
      HintText("frame " + std::to_string(v.frame) + (in_another ? " is in another episode" : " is in no episode") +
               "; below: " + s.episodes[e].id);
    }
    HintText("instruction (the language prompt every export stores)");
    // Wrapped at the box's width (soft_wrap.h): again when the episode or
    // the document changed, and when the box got another width while idle.
    const ImGuiStyle& style = ImGui::GetStyle();
    const float wrap_w = ImGui::GetContentRegionAvail().x - 2 * style.FramePadding.x - style.ScrollbarSize;
    // The tag and prompt boxes are of one episode of one document too: a tag
    // typed for one had stood ready to set on the next, or in another session.
    if (boxes_for_ != std::pair{app.document_serial, s.episodes[e].id}) {
      boxes_for_ = {app.document_serial, s.episodes[e].id};
      tag_key_.clear();
      tag_value_.clear();
      prompt_.clear();
      changed_prompt_.reset();
    }
    if (edit_for_ != &s.episodes[e] || edit_rev_ != app.doc->undo.revision()) {
      SetInstructionBox(s.episodes[e].instruction, wrap_w);
      edit_for_ = &s.episodes[e];
      edit_rev_ = app.doc->undo.revision();
    } else if (wrap_w != wrap_w_ && !box_active_) {  // while typing, ImGui holds the text
      SetInstructionBox(instruction_, wrap_w);
    }
    // One box per episode and document: an edit never carries over to
    // another (ImGui keeps an active box's text while its owner changes).
    ImGui::PushID(static_cast<int>(app.document_serial));
    ImGui::PushID(s.episodes[e].id.c_str());
    const float lines = static_cast<float>(std::count(instruction_.begin(), instruction_.end(), '\n') + 1);
    const float box_h = std::clamp(lines, 2.0f, 6.0f) * ImGui::GetTextLineHeight() + 2 * style.FramePadding.y;
    // Enter ends the edit (a prompt is one paragraph); Ctrl+Enter would add a space.
    ImGui::InputTextMultiline("##instruction", &instruction_, ImVec2(-1, box_h),
                              ImGuiInputTextFlags_CallbackEdit | ImGuiInputTextFlags_CtrlEnterForNewLine,
                              &EpisodesPanel::RewrapWhileTyping, this);
    box_active_ = ImGui::IsItemActive();
    app.geometry.instruction_box_x = (ImGui::GetItemRectMin().x + ImGui::GetItemRectMax().x) / 2;
    app.geometry.instruction_box_y = (ImGui::GetItemRectMin().y + ImGui::GetItemRectMax().y) / 2;
    ImGui::PopID();
    ImGui::PopID();
    const std::string typed = Flattened(instruction_);
    // Made a command when the box loses focus (one undo step per edit), or
    // before a save, a close or a change of episode that comes first
    // (AppState::commit_pending_edit): into the episode it was typed for.
    // (The command changes the undo revision, so the box reads the episode again.)
    auto commit = [&app, id = s.episodes[e].id, serial = app.document_serial, text = typed] {
      if (!app.doc || app.document_serial != serial) return;
      const auto& episodes = app.doc->session.episodes;
      const auto at = std::find_if(episodes.begin(), episodes.end(), [&](const auto& ep) { return ep.id == id; });
      if (at == episodes.end() || Flattened(at->instruction) == text) return;
      const size_t index = static_cast<size_t>(at - episodes.begin());
      app.Do([&] { return SetInstruction(app.doc->session, index, text); });
    };
    if (ImGui::IsItemDeactivated() && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
      // Escape: ImGui put back the text from before the edit; the episode's
      // own (maybe saved by Ctrl+S meanwhile) stays, and the box shows it.
      app.commit_pending_edit = nullptr;
      SetInstructionBox(s.episodes[e].instruction, wrap_w);
    } else if (ImGui::IsItemDeactivatedAfterEdit()) {
      app.commit_pending_edit = nullptr;
      commit();
    } else if (ImGui::IsItemActive() && typed != Flattened(s.episodes[e].instruction)) {
      app.commit_pending_edit = commit;
    } else if (!ImGui::IsItemActive()) {
      app.commit_pending_edit = nullptr;
    }
    ImGui::TextDisabled("tags");
    int row_id = 0;
    // A click on a tag puts it in the boxes below, to change or remove it.
    for (const auto& [k, val] : s.episodes[e].tags) {
      const bool clicked = WrappedSelectable(++row_id, k + " = " + val, k == tag_key_);
      app.geometry.panel_buttons["tag " + k] = LastItemCentre();
      if (clicked) {
        tag_key_ = k;
        tag_value_ = val;
      }
    }
    ImGui::SetNextItemWidth(Px(80));
    // Empty, with the usual keys as the hint: a key filled in ("fruit") had
    // been set by a click on 'set tag' after typing only a value.
    ImGui::InputTextWithHint("##tk", "key", &tag_key_);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("usual keys: source (human/robot), fruit, goal, start, condition");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(Px(120));
    ImGui::InputTextWithHint("##tv", "value", &tag_value_);
    ImGui::SameLine();
    // An empty value removes the key's tag, when there is one.
    const auto tag = s.episodes[e].tags.find(tag_key_);
    const bool has_tag = tag != s.episodes[e].tags.end(), removes = tag_value_.empty() && has_tag;
    const bool unchanged = has_tag && tag->second == tag_value_;
    ImGui::BeginDisabled(tag_key_.empty() || (tag_value_.empty() && !removes) || unchanged);
    const bool tag_clicked = NotedButton(app, removes ? "remove tag" : "set tag");
    ImGui::EndDisabled();
    if (tag_clicked) {
      auto tags = s.episodes[e].tags;
      if (tag_value_.empty()) tags.erase(tag_key_);
      else tags[tag_key_] = tag_value_;
      app.Do([&] { return SetTags(s, e, tags); });
    }
    ImGui::TextDisabled("prompts");
    DrawPrompts(app, e);
    // A prompt clicked in the list, its frames still selected, is changed by
    // the button; otherwise it adds one (a changed text had been added as a
    // second prompt over the same frames).
    const auto& prompts_now = s.episodes[e].prompts;
    const bool changes = changed_prompt_ && *changed_prompt_ < prompts_now.size() &&
                         v.selection == prompts_now[*changed_prompt_].range;
    const char* kAddPrompt = changes ? "change prompt" : "add prompt on selection";
    // The input takes what the button leaves (the button goes below it in a narrow panel).
    const float beside = ImGui::GetContentRegionAvail().x - ButtonWidth(kAddPrompt) - ImGui::GetStyle().ItemSpacing.x;
    ImGui::SetNextItemWidth(beside >= Px(120) ? beside : -1);
    ImGui::InputTextWithHint("##prompt", "prompt for the selected frames", &prompt_);
    app.geometry.panel_buttons["prompt box"] = LastItemCentre();
    if (beside >= Px(120)) ImGui::SameLine();
    // The selection-based edits are greyed out, with the reason, until frames are selected.
    const bool selected = v.selection.has_value();
    // On the selected frames inside the episode: a selection reaching past
    // its edge had been refused as "outside the episode".
    const dataset::FrameRange episode_range = s.episodes[e].range;
    const dataset::FrameRange on = selected ? dataset::FrameRange{std::max(v.selection->begin, episode_range.begin),
                                                                  std::min(v.selection->end, episode_range.end)}
                                            : dataset::FrameRange{};
    ImGui::BeginDisabled(on.size() <= 0 || Trimmed(prompt_).empty());
    if (NotedButton(app, kAddPrompt)) {
      auto prompts = s.episodes[e].prompts;
      if (changes) prompts[*changed_prompt_].text = prompt_;
      else prompts.push_back({on, prompt_});
      app.Do([&] { return SetPrompts(s, e, prompts); });
      changed_prompt_.reset();
    }
    ImGui::EndDisabled();
    if (selected && on.size() <= 0 && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("the selection is outside episode %s", s.episodes[e].id.c_str());
    ImGui::Separator();
    // A trim keeps part of the episode: greyed out for a selection reaching past it.
    const dataset::FrameRange range = s.episodes[e].range;
    const bool inside = selected && v.selection->begin >= range.begin && v.selection->end <= range.end;
    ImGui::BeginDisabled(!inside);
    if (ImGui::Button("trim to selection")) app.Do([&] { return TrimEpisode(s, e, *v.selection); });
    ImGui::EndDisabled();
    if (selected && !inside && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("the selection reaches past the episode; drag its edge in the episodes lane to extend it");
    SameLineIfFits("split at cursor");
    // Both parts must keep a frame: greyed out on the episode's first frame or outside it.
    const bool can_split = v.frame > range.begin && v.frame < range.end;
    ImGui::BeginDisabled(!can_split);
    if (ImGui::Button("split at cursor")) app.Do([&] { return SplitEpisode(s, e, v.frame); });
    app.geometry.split_button_x = (ImGui::GetItemRectMin().x + ImGui::GetItemRectMax().x) / 2;
    app.geometry.split_button_y = (ImGui::GetItemRectMin().y + ImGui::GetItemRectMax().y) / 2;
    ImGui::EndDisabled();
    if (!can_split && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("move the cursor inside the episode, past its first frame, to split it there");
    SameLineIfFits("new from selection");
    ImGui::BeginDisabled(!selected);
    if (ImGui::Button("new from selection")) app.Do([&] { return AddEpisode(s, *v.selection); });
    ImGui::EndDisabled();
    SameLineIfFits("remove");
    if (ImGui::Button("remove")) app.Do([&] { return RemoveEpisode(s, e); });
    if (!selected)
      HintText("Select frames in the strip (select tool, or Shift+drag) to trim, make an episode, or add the "
               "prompt typed above.");
  }

 private:
  static constexpr size_t kListRows = 6;

  // The episode's prompts, one wrapped row each: a click selects its frames
  // and puts its text in the box below (to add it again changed), 'x' removes
  // it. They had been bullets that nothing could change.
  void DrawPrompts(AppState& app, size_t e) {
    const auto& prompts = app.doc->session.episodes[e].prompts;
    for (size_t k = 0; k < prompts.size(); ++k) {
      const dataset::PromptSpan& p = prompts[k];
      ImGui::PushID(static_cast<int>(k));
      const std::string remove_label = "remove prompt " + std::to_string(k);
      const bool remove = ImGui::SmallButton("x");
      app.geometry.panel_buttons[remove_label] = LastItemCentre();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("remove this prompt");
      ImGui::SameLine();
      const bool chosen = changed_prompt_ == k;
      const bool clicked = WrappedSelectable(static_cast<int>(k), FramesText(p.range) + "  " + p.text, chosen);
      app.geometry.panel_buttons["prompt " + std::to_string(k)] = LastItemCentre();
      ImGui::PopID();
      if (clicked) {
        app.view.selection = p.range;
        app.SetFrame(p.range.begin);
        prompt_ = p.text;
        changed_prompt_ = k;
      }
      if (remove) {
        changed_prompt_.reset();
        auto kept = prompts;
        kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(k));
        app.Do([&] { return SetPrompts(app.doc->session, e, kept); });
        return;  // the list changed under the loop
      }
    }
  }

  // A session whose last episode was removed exports nothing: the way back
  // (it had been a blank tab, with only undo to get out).
  static void DrawWithoutEpisodes(AppState& app) {
    const auto& s = app.doc->session;
    ImGui::TextWrapped("No episodes: nothing exports. Make one from the selected frames, or of the whole video.");
    const bool selected = app.view.selection.has_value();
    ImGui::BeginDisabled(!selected);
    if (NotedButton(app, "new from selection")) app.Do([&] { return AddEpisode(s, *app.view.selection); });
    ImGui::EndDisabled();
    SameLineIfFits("whole video");
    ImGui::BeginDisabled(s.frames.empty());
    if (NotedButton(app, "whole video"))
      app.Do([&] { return AddEpisode(s, {s.frames.front().index, s.frames.back().index + 1}); });
    ImGui::EndDisabled();
  }
  // ImGui::Button, its centre noted for tests (UiGeometry::panel_buttons).
  static bool NotedButton(AppState& app, const char* label) {
    const bool pressed = ImGui::Button(label);
    app.geometry.panel_buttons[label] = LastItemCentre();
    return pressed;
  }

  // The instruction box's text: `text` as one paragraph wrapped at `wrap_w`
  // (soft_wrap.h). A line break in an instruction made elsewhere (a JSON
  // file) is shown as a space, and becomes one only when the instruction is
  // edited here.
  void SetInstructionBox(const std::string& text, float wrap_w) {
    instruction_ = SoftWrap(Flattened(text), TextWidthInFont, wrap_w);
    wrap_w_ = wrap_w;
  }
  static float TextWidthInFont(std::string_view text) {
    return ImGui::CalcTextSize(text.data(), text.data() + text.size()).x;
  }
  // Each edit: wrapped again (the same length, so the cursor stays).
  static int RewrapWhileTyping(ImGuiInputTextCallbackData* data) {
    const auto* self = static_cast<const EpisodesPanel*>(data->UserData);
    const std::string shown = SoftWrap(Flattened(std::string(data->Buf, data->BufTextLen)), TextWidthInFont, self->wrap_w_);
    std::copy(shown.begin(), shown.end(), data->Buf);
    data->BufDirty = true;
    return 0;
  }
  const void* edit_for_ = nullptr;
  size_t shown_episode_ = static_cast<size_t>(-1);  // the row last scrolled into view
  uint64_t edit_rev_ = 0;
  std::string instruction_, tag_key_, tag_value_, prompt_;
  std::pair<uint64_t, std::string> boxes_for_;  // the document and episode the tag and prompt boxes belong to
  std::optional<size_t> changed_prompt_;        // the prompt clicked in the list, for "change prompt"
  float wrap_w_ = 0;
  bool box_active_ = false;  // being typed into, as of the last frame
};

class ReviewPanel : public Panel {
 public:
  const char* Title() const override { return "Review"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    const ReviewStats& st = StatsShown(app);
    int64_t total = 0, top = 1;
    for (auto n : st.action_frames) {
      total += n;
      top = std::max(top, n);
    }
    const std::vector<std::string>& warnings = app.doc->session.warnings;
    if (!warnings.empty() &&
        ImGui::CollapsingHeader(("Warnings (" + std::to_string(warnings.size()) + ")###warnings").c_str(),
                                ImGuiTreeNodeFlags_DefaultOpen))
      for (const std::string& w : warnings) WarningText(w);
    // The queue first, what a reviewer works through; the figures below it
    // (under them, it had been below the fold of a 900 px window).
    DrawQueue(app);
    ImGui::Separator();
    if (std::isfinite(app.doc->session.gaze_off_path_median_deg))
      ImGui::TextWrapped("camera off its path while walking: median %.1f deg", app.doc->session.gaze_off_path_median_deg);
    {  // what the labels and the horizon rest on
      const motion::Mounting& m = app.doc->session.mounting;
      constexpr double kDeg = 180 / std::numbers::pi;
      ImGui::TextWrapped("camera mounting: pitch %.1f deg down, roll %+.1f deg (%s)", m.pitch_down_rad * kDeg,
                         m.roll_rad * kDeg, dataset::Describe(dataset::MountingSourceOf(app.doc->session)));
    }
    const auto& episodes = app.doc->session.episodes;
    if (episodes.size() > 1 && app.view.episode < episodes.size()) {  // whose figures: all episodes or the selected one
      ImGui::RadioButton("all episodes", &app.view.review_stats_scope, 0);
      ImGui::SameLine();
      ImGui::RadioButton(("episode " + episodes[app.view.episode].id).c_str(), &app.view.review_stats_scope, 1);
    }
    if (shown_episode_ >= 0)
      ImGui::TextWrapped("final labels of episode %s (%lld frames, %lld corrected)",
                         episodes[static_cast<size_t>(shown_episode_)].id.c_str(), static_cast<long long>(total),
                         static_cast<long long>(st.corrected_frames));
    else if (total == st.session_frames)
      ImGui::TextWrapped("final labels (%lld frames, %lld corrected)", static_cast<long long>(total),
                  static_cast<long long>(st.corrected_frames));
    else  // trimmed: the frames that export
      ImGui::TextWrapped("final labels in episodes (%lld of %lld frames, %lld corrected)", static_cast<long long>(total),
                  static_cast<long long>(st.session_frames), static_cast<long long>(st.corrected_frames));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    UiGeometry& geo = app.geometry;
    // Histogram: name, percentage, then a bar scaled to the most frequent action.
    const float name_w = ImGui::CalcTextSize("backward_straight").x + Px(12),
                pct_w = ImGui::CalcTextSize("100.0 %").x + Px(12);
    const float bar_x0 = ImGui::GetCursorScreenPos().x + name_w + pct_w;
    const float bar_w = std::max(Px(20), ImGui::GetContentRegionAvail().x - name_w - pct_w - Px(8));
    const float fs = ImGui::GetFontSize();
    geo.histogram_bar_x0 = bar_x0;
    for (int i = 0; i < motion::kNumActions; ++i) {
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float w = bar_w * static_cast<float>(st.action_frames[i]) / static_cast<float>(top);
      dl->AddRectFilled(ImVec2(bar_x0, p.y + 2), ImVec2(bar_x0 + bar_w, p.y + fs - 1), IM_COL32(40, 43, 50, 255));
      if (st.action_frames[i] > 0)
        dl->AddRectFilled(ImVec2(bar_x0, p.y + 2), ImVec2(bar_x0 + std::max(1.0f, w), p.y + fs - 1), ActionColor(i));
      geo.histogram_bar_x1[i] = bar_x0 + (st.action_frames[i] > 0 ? std::max(1.0f, w) : 0.0f);
      geo.histogram_bar_y[i] = p.y + (fs + 1) / 2;
      ImGui::TextUnformatted(motion::ToString(motion::Action::FromIndex(i)).c_str());
      ImGui::SameLine(name_w);
      ImGui::Text("%5.1f %%", total ? 100.0 * st.action_frames[i] / total : 0.0);
    }
    ImGui::Separator();
    ImGui::TextDisabled("VO status");
    // Two columns where they fit: in one, the last rows had needed a scroll
    // in a 1600x1000 window under a queue of a few items.
    const float status_w = name_w + ImGui::CalcTextSize("00000.0 s").x + Px(16);
    const float row_x = ImGui::GetCursorPosX();  // the window's padding: where the first column's swatch is
    const bool two_columns = ImGui::GetContentRegionAvail().x >= 2 * status_w;
    for (int s = 0; s < 5; ++s) {
      const bool second = two_columns && s % 2 == 1;
      const float x0 = second ? status_w : 0.0f;  // the seconds of either column at x0 + name_w
      if (second) ImGui::SameLine(row_x + x0);
      const ImVec2 p = ImGui::GetCursorScreenPos();
      dl->AddRectFilled(ImVec2(p.x, p.y + Px(3)), ImVec2(p.x + Px(9), p.y + fs - Px(2)), VoStatusColor(s), Px(2));
      ImGui::Dummy(ImVec2(Px(10), fs));
      ImGui::SameLine(0, Px(6));
      ImGui::TextUnformatted(vo::ToString(static_cast<vo::FrameStatus>(s)));
      ImGui::SameLine(x0 + name_w);
      ImGui::Text("%6.1f s", st.status_seconds[s]);
      geo.vo_status_rows_y1 = p.y + fs;
    }
  }
  // The figures of every episode (AppState's), or of the selected one when
  // asked for, recomputed when the session or the episode changes.
  const ReviewStats& StatsShown(AppState& app) {
    const auto& episodes = app.doc->session.episodes;
    const bool one = app.view.review_stats_scope == 1 && episodes.size() > 1 && app.view.episode < episodes.size();
    shown_episode_ = one ? static_cast<int64_t>(app.view.episode) : -1;
    if (!one) return app.derived.stats;
    if (episode_stats_revision_ != app.derived.revision || episode_stats_of_ != app.view.episode ||
        episode_stats_document_ != app.document_serial) {
      episode_stats_ = ComputeReviewStats(app.doc->session, app.derived.labels, episodes[app.view.episode].range);
      episode_stats_revision_ = app.derived.revision;
      episode_stats_of_ = app.view.episode;
      episode_stats_document_ = app.document_serial;
    }
    return episode_stats_;
  }
  // The queue as the filter shows it; N and P walk this one.
  static std::vector<ReviewItem> ShownQueue(const AppState& app) {
    ReviewFilter filter;
    if (app.view.review_kind_shown >= 0) filter.kind = static_cast<ReviewKind>(app.view.review_kind_shown);
    const auto& episodes = app.doc->session.episodes;
    if (app.view.review_episode_only && app.view.episode < episodes.size())
      filter.within = episodes[app.view.episode].range;
    return FilterReviewItems(app.derived.review, filter);
  }
  void DrawFilter(AppState& app) {
    static constexpr ReviewKind kKinds[] = {ReviewKind::kVoFailure,           ReviewKind::kWeakVo,
                                            ReviewKind::kTimeGap,             ReviewKind::kLabelFlicker,
                                            ReviewKind::kTurnWithoutRotation, ReviewKind::kNoInstruction};
    ImGui::SetNextItemWidth(Px(190));
    const char* shown = app.view.review_kind_shown < 0 ? "every kind"
                                                       : ToString(static_cast<ReviewKind>(app.view.review_kind_shown));
    if (ImGui::BeginCombo("##kind", shown)) {
      if (ImGui::Selectable("every kind", app.view.review_kind_shown < 0)) app.view.review_kind_shown = -1;
      for (const ReviewKind kind : kKinds)
        if (ImGui::Selectable(ToString(kind), app.view.review_kind_shown == static_cast<int>(kind)))
          app.view.review_kind_shown = static_cast<int>(kind);
      ImGui::EndCombo();
    }
    if (app.doc->session.episodes.size() > 1) {
      SameLineIfFitsWidth(CheckboxWidth("this episode only"), Px(10));
      ImGui::Checkbox("this episode only", &app.view.review_episode_only);
    }
  }
  void DrawQueue(AppState& app) {
    UiGeometry& geo = app.geometry;
    const std::vector<ReviewItem> q = ShownQueue(app);
    const size_t all = app.derived.review.size();
    if (q.size() == all)
      ImGui::Text("review queue: %zu item%s", q.size(), q.size() == 1 ? "" : "s");
    else
      ImGui::Text("review queue: %zu of %zu items", q.size(), all);
    ImGui::SameLine();
    if (ImGui::Button("prev (P)")) Jump(app, -1);
    ImGui::SameLine();
    if (ImGui::Button("next (N)")) Jump(app, +1);
    DrawFilter(app);
    // As tall as its items, up to eight rows, then scrolling: the label and
    // VO figures follow it (a wrapped item takes more than its row).
    const float rows = static_cast<float>(std::clamp<size_t>(q.size() + 1, 2, 8));
    const float rows_h = ImGui::GetTextLineHeightWithSpacing() * rows + ImGui::GetStyle().WindowPadding.y * 2;
    ImGui::BeginChild("queue", ImVec2(0, rows_h), true);
    geo.review_rows.clear();
    if (q.empty() && all > 0)
      ImGui::TextWrapped("Nothing of this kind here (%zu other item%s: see every kind).", all, all == 1 ? "" : "s");
    else if (q.empty())
      ImGui::TextWrapped("Nothing to review: no VO failures, weak VO, label flicker, turns without rotation or "
                         "episodes without an instruction.");
    for (size_t i = 0; i < q.size(); ++i) {
      geo.review_rows.push_back(ImGui::GetCursorScreenPos().y + ImGui::GetTextLineHeight() / 2);
      char label[200];
      std::snprintf(label, sizeof(label), "%6lld  %-22s %s", static_cast<long long>(q[i].range.begin), ToString(q[i].kind),
                    q[i].note.c_str());
      const bool chosen = app.view.review_item == q[i];
      if (WrappedSelectable(static_cast<int>(i), label, chosen)) Choose(app, q[i]);
      // N / P move through the queue from anywhere: the list follows.
      if (chosen && i != shown_index_) {
        ImGui::SetScrollHereY(0.5f);
        shown_index_ = i;
      }
    }
    ImGui::EndChild();
  }
  static void Go(AppState& app, const ReviewItem& item) {
    app.SetFrame(item.range.begin);
    // Its episode, also where it begins inside another one that was selected.
    if (!item.episode_id.empty()) app.SelectEpisode(item.episode_id);
    // A span of frames is selected, for a digit to relabel it. An item about
    // a whole episode (its instruction) is fixed in the Episodes tab, which
    // comes to the front: selecting the episode had let the next digit key
    // relabel every frame of it.
    if (item.kind == ReviewKind::kNoInstruction) {
      app.view.selection.reset();
      app.view.side_tab = "Episodes";
      app.view.review_brought_episodes = true;
    } else {
      app.view.selection = item.range;
      // Back to the queue, which the Episodes tab had hidden for the rest of the review.
      if (app.view.review_brought_episodes) app.view.side_tab = "Review";
      app.view.review_brought_episodes = false;
    }
    app.view.axis.Follow(static_cast<double>(app.Position(item.range.begin)));
  }
  static void Choose(AppState& app, const ReviewItem& item) {
    app.view.review_item = item;
    Go(app, item);
  }
  static void Jump(AppState& app, int dir) {
    const std::vector<ReviewItem> q = ShownQueue(app);
    if (q.empty()) return;
    const size_t next = StepReviewQueue(q, app.view.review_item, dir);
    // Past the last item N starts again at the first (P the other way): said,
    // so that going round is not taken for more items.
    // No item beyond the current one in the queue's order; also where an
    // item just fixed has left the queue (where it stood still counts).
    if (const std::optional<ReviewItem>& current = app.view.review_item) {
      const auto beyond = [&](const ReviewItem& item) {
        return dir > 0 ? ReviewOrder(*current, item) : ReviewOrder(item, *current);
      };
      if (std::none_of(q.begin(), q.end(), beyond))
        app.Notify(dir > 0 ? "review queue: past the last item, back to the first"
                           : "review queue: before the first item, on to the last");
    }
    Choose(app, q[next]);
  }

 private:
  size_t shown_index_ = static_cast<size_t>(-1);  // the item last scrolled into view
  ReviewStats episode_stats_;                     // of episode episode_stats_of_ at that revision
  uint64_t episode_stats_revision_ = ~0ull;
  size_t episode_stats_of_ = 0;
  uint64_t episode_stats_document_ = 0;
  int64_t shown_episode_ = -1;                    // the episode whose figures are drawn; -1: all
};

class HistoryPanel : public Panel {
 public:
  const char* Title() const override { return "History"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    auto& undo = app.doc->undo;
    auto& rows = app.geometry.history_rows;
    rows.clear();
    HintText(std::to_string(undo.size()) + " edits, " + std::to_string(undo.applied()) +
             " applied; click an entry to go back to it");
    rows.push_back(ImGui::GetCursorScreenPos().y + ImGui::GetTextLineHeight() / 2);
    if (ImGui::Selectable("(opened)", undo.applied() == 0)) undo.JumpTo(0, app.doc->session);
    const auto history = undo.History();
    for (size_t i = 0; i < history.size(); ++i) {
      rows.push_back(ImGui::GetCursorScreenPos().y + ImGui::GetTextLineHeight() / 2);
      const bool applied = i < undo.applied();
      ImGui::PushStyleColor(ImGuiCol_Text, applied ? ImVec4(0.9f, 0.9f, 0.9f, 1) : ImVec4(0.5f, 0.5f, 0.5f, 1));
      if (ImGui::Selectable((std::to_string(i + 1) + ". " + history[i]).c_str(), i + 1 == undo.applied()))
        undo.JumpTo(i + 1, app.doc->session);
      ImGui::PopStyleColor();
    }
    app.Refresh();
  }
};

}  // namespace

void ReviewJump(AppState& app, int dir) { ReviewPanel::Jump(app, dir); }

std::unique_ptr<Panel> MakeTrajectoryPanel() { return std::make_unique<TrajectoryPanel>(); }
std::unique_ptr<Panel> MakeParametersPanel() { return std::make_unique<ParametersPanel>(); }
std::unique_ptr<Panel> MakeEpisodesPanel() { return std::make_unique<EpisodesPanel>(); }
std::unique_ptr<Panel> MakeReviewPanel() { return std::make_unique<ReviewPanel>(); }
std::unique_ptr<Panel> MakeHistoryPanel() { return std::make_unique<HistoryPanel>(); }

}  // namespace egonav::ui
